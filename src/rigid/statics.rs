//! Statics of the rigid 6-RUS: each leg is a two-force member, so its force
//! on the platform lies along the leg; the 6×6 platform balance gives the six
//! leg tensions, and the crank balance gives the motor torques.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::robot::{RigidError, RigidRobot};
use crate::model::{Pose, Wrench, LEGS};

/// Result of the rigid statics at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidStatics {
    /// Tension of each leg, N (> 0 pulls the platform towards the crank).
    pub tension: [f64; LEGS],
    /// Force of each leg on the platform, world frame, N.
    pub f_leg: [Vector3<f64>; LEGS],
    /// Motor torques about `a_i = Rm_i e_x`, N·m (same sign convention as
    /// the continuum model).
    pub tau: [f64; LEGS],
}

impl RigidRobot {
    /// Leg forces and motor torques holding the platform at `pose` with motor
    /// angles `q` (rad) under `wrench` plus the platform weight. Legs are
    /// massless.
    pub fn statics(
        &self,
        pose: &Pose,
        q: &[f64; LEGS],
        wrench: &Wrench,
    ) -> Result<RigidStatics, RigidError> {
        let rob = &self.robot;
        let w = rob.total_force(wrench);
        let mut a = Matrix6::zeros();
        let mut dirs = [Vector3::zeros(); LEGS];
        for i in 0..LEGS {
            let s = rob.joint_world(i, pose);
            let e = (rob.crank_tip(i, q[i]) - s).normalize();
            dirs[i] = e;
            let mom = s.cross(&e);
            for c in 0..3 {
                a[(c, i)] = e[c];
                a[(3 + c, i)] = mom[c];
            }
        }
        // Σ t_i e_i + W = 0 ; Σ s_i × t_i e_i + p_e × W + M = 0
        let mut rhs = Vector6::zeros();
        let mom = pose.position.cross(&w) + wrench.moment;
        for c in 0..3 {
            rhs[c] = -w[c];
            rhs[3 + c] = -mom[c];
        }
        let t = a.lu().solve(&rhs).ok_or(RigidError::Singular)?;
        let tension: [f64; LEGS] = std::array::from_fn(|i| t[i]);
        let f_leg: [Vector3<f64>; LEGS] = std::array::from_fn(|i| dirs[i] * t[i]);
        let tau = std::array::from_fn(|i| {
            // Force of the leg on the crank tip is -f_leg (as n(0) of a rod).
            let arm = rob.crank_tip(i, q[i]) - rob.motor_pos[i];
            -rob.motor_axis(i).dot(&arm.cross(&(-f_leg[i])))
        });
        Ok(RigidStatics {
            tension,
            f_leg,
            tau,
        })
    }
}
