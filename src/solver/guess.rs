//! Cold-start guesses: for revolute legs the rigid model with chord legs
//! (`model.md`, "As a starting guess for the pre-curved rod"), for
//! prismatic legs a straight rod from the hole to the platform joint.

use nalgebra::Vector3;

use super::leg::LegVars;
use super::system::Unknowns;
use crate::model::{Pose, Robot, TipKind, Wrench, LEGS};
use crate::rigid::{RigidError, RigidRobot};

/// Guess for the configuration at `pose`. A revolute leg: rigid chord IK,
/// the U-joint angle `q3` turned back by `|u*| L / 2`, zero base moment. A
/// prismatic leg: the straight distance from its hole as the inserted
/// length, zero base moment. Base forces from the rigid statics of a 6-RUS
/// robot, or an even share of the platform load otherwise, plus the rod's
/// weight.
pub(crate) fn at_pose(robot: &Robot, pose: &Pose, wrench: &Wrench) -> Result<Unknowns, RigidError> {
    let rigid = RigidRobot::new(robot);
    let n_leg = if robot.is_rus() {
        let q = rigid.ik(pose)?.map(|a| a.q1);
        match rigid.statics(pose, &q, wrench) {
            Ok(st) => st.f_leg.map(|f| -f),
            Err(_) => [Vector3::zeros(); LEGS],
        }
    } else {
        [robot.total_force(wrench) / LEGS as f64; LEGS]
    };
    let mut legs = [LegVars::default(); LEGS];
    for (i, lv) in legs.iter_mut().enumerate() {
        let leg = robot.leg(i);
        if leg.is_revolute() {
            let angles = rigid.leg_ik(i, pose)?;
            let half_arc = 0.5 * leg.precurvature.norm() * leg.length;
            *lv = LegVars {
                n0: n_leg[i] + leg.rod_weight * leg.length,
                mz: 0.0,
                q1: angles.q1,
                q2: angles.q2,
                q3: angles.q3 - half_arc,
            };
        } else {
            let (lateral, moment, length) = bent_rod(robot, i, pose);
            let m0 = robot.motor_rot[i].tr_mul(&moment);
            *lv = LegVars {
                n0: n_leg[i] + lateral + leg.rod_weight * length,
                mz: m0.x,
                q1: length,
                q2: m0.y,
                q3: if leg.base.free_twist() { 0.0 } else { m0.z },
            };
        }
    }
    Ok(Unknowns { legs, pose: *pose })
}

/// Guess for actuator coordinates `q` (rad or m): for a 6-RUS robot the
/// rigid FK from the home pose, otherwise the home pose; then [`at_pose`]
/// with the given actuator coordinates kept.
pub(crate) fn at_motor_angles(
    robot: &Robot,
    q: &[f64; LEGS],
    wrench: &Wrench,
) -> Result<Unknowns, RigidError> {
    let pose = if robot.is_rus() {
        RigidRobot::new(robot).fk(q, &robot.home())?
    } else {
        robot.home()
    };
    let mut x = at_pose(robot, &pose, wrench)?;
    for (lv, qi) in x.legs.iter_mut().zip(q) {
        lv.q1 = *qi;
    }
    Ok(x)
}

/// The linear beam that joins prismatic leg `leg`'s hole to its platform
/// joint at `pose`: the lateral tip force (N, world) and base moment (N·m,
/// world) that bend a rod leaving the hole along its axis `d` by the
/// joint's offset `δ` across it, and the straight distance (m) as its
/// length. A tip that holds the tangent makes a guided beam
/// (`F = 12 EI δ / L³`, `m(0) = L/2 d × F`), a spherical one a cantilever
/// (`F = 3 EI δ / L³`, `m(0) = L d × F`).
fn bent_rod(robot: &Robot, leg: usize, pose: &Pose) -> (Vector3<f64>, Vector3<f64>, f64) {
    let l = robot.leg(leg);
    let d = robot.motor_rot[leg].column(2).into_owned();
    let span = robot.joint_world(leg, pose) - robot.motor_pos[leg];
    let length = span.norm();
    let offset = span - d * span.dot(&d);
    let ei = 1.0 / l.kbt_inv.x;
    let (stiffness, arm) = match l.tip {
        TipKind::Spherical => (3.0, 1.0),
        _ => (12.0, 0.5),
    };
    let force = offset * (stiffness * ei / length.powi(3));
    (force, d.cross(&force) * (arm * length), length)
}
