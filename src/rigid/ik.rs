//! Closed-form inverse kinematics of the rigid legs (`model.md`, "Rigid 6-RUS").

use nalgebra::Vector3;

use super::robot::{RigidError, RigidRobot};
use crate::model::{Pose, LEGS};

/// Joint angles of one leg, rad: motor `q1`, universal joint `q2` (about the
/// motor frame's y) and `q3` (about the once-turned x).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegAngles {
    /// Motor (crank) angle, rad.
    pub q1: f64,
    /// First universal-joint angle, rad.
    pub q2: f64,
    /// Second universal-joint angle, rad.
    pub q3: f64,
}

impl RigidRobot {
    /// Closed-form IK of leg `leg` (0-based) for `pose`.
    ///
    /// With `w = Rm_iᵀ (s_i - M_i)`, the crank angle solves
    /// `w_y cos q1 + w_z sin q1 = (|w|² + l1² - L2²) / (2 l1)`; of its two
    /// branches this takes the one of the home pose (crank below the leg,
    /// `q1 = φ - acos(·)`). The leg direction then gives `q3` and `q2`.
    pub fn leg_ik(&self, leg: usize, pose: &Pose) -> Result<LegAngles, RigidError> {
        let rob = &self.robot;
        let l1 = rob.leg(leg).crank_length;
        let l2 = self.leg_length;
        let s = rob.joint_world(leg, pose);
        let w = rob.motor_rot[leg].tr_mul(&(s - rob.motor_pos[leg]));
        let rho = w.y.hypot(w.z);
        let k = (w.norm_squared() + l1 * l1 - l2 * l2) / (2.0 * l1);
        let ratio = k / rho;
        if !ratio.is_finite() || ratio.abs() > 1.0 {
            return Err(RigidError::Unreachable {
                leg: leg + 1,
                ratio,
            });
        }
        let phi = w.z.atan2(w.y);
        let q1 = phi - ratio.acos();
        let (sq, cq) = q1.sin_cos();
        let dir = (w - Vector3::new(0.0, l1 * cq, l1 * sq)) / l2;
        let q3 = (-dir.y).clamp(-1.0, 1.0).asin();
        let q2 = dir.x.atan2(dir.z);
        Ok(LegAngles { q1, q2, q3 })
    }

    /// Closed-form IK of all six legs.
    pub fn ik(&self, pose: &Pose) -> Result<[LegAngles; LEGS], RigidError> {
        let mut out = [LegAngles::default(); LEGS];
        for (leg, a) in out.iter_mut().enumerate() {
            *a = self.leg_ik(leg, pose)?;
        }
        Ok(out)
    }

    /// Motor angles `q1` of all six legs for `pose`, rad.
    pub fn motor_angles(&self, pose: &Pose) -> Result<[f64; LEGS], RigidError> {
        Ok(self.ik(pose)?.map(|a| a.q1))
    }
}
