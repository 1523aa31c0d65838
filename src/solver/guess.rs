//! Cold-start guesses from the rigid model with chord legs (`model.md`,
//! "As a starting guess for the pre-curved rod").

use super::leg::LegVars;
use super::system::Unknowns;
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::rigid::{RigidError, RigidRobot};

/// Guess for the configuration at `pose`: rigid chord IK, the U-joint angle
/// `q3` turned back by `kappa L / 2`, base forces from the rigid statics
/// (plus the rod weight), zero base moments.
pub(crate) fn at_pose(robot: &Robot, pose: &Pose, wrench: &Wrench) -> Result<Unknowns, RigidError> {
    let rigid = RigidRobot::new(robot);
    let angles = rigid.ik(pose)?;
    let q = angles.map(|a| a.q1);
    let half_arc = 0.5 * robot.params().precurvature * robot.params().rod_length;
    let weight = robot.rod_weight * robot.params().rod_length;
    let n0 = match rigid.statics(pose, &q, wrench) {
        Ok(st) => st.f_leg.map(|f| -f + weight),
        Err(_) => [weight; LEGS],
    };
    let legs = std::array::from_fn(|i| LegVars {
        n0: n0[i],
        mz: 0.0,
        q1: angles[i].q1,
        q2: angles[i].q2,
        q3: angles[i].q3 - half_arc,
    });
    Ok(Unknowns { legs, pose: *pose })
}

/// Guess for motor angles `q` (rad): rigid FK from the home pose, then
/// [`at_pose`] with the given motor angles kept.
pub(crate) fn at_motor_angles(
    robot: &Robot,
    q: &[f64; LEGS],
    wrench: &Wrench,
) -> Result<Unknowns, RigidError> {
    let rigid = RigidRobot::new(robot);
    let pose = rigid.fk(q, &Pose::home())?;
    let mut x = at_pose(robot, &pose, wrench)?;
    for (lv, qi) in x.legs.iter_mut().zip(q) {
        lv.q1 = *qi;
    }
    Ok(x)
}
