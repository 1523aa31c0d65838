//! Forward kinematics of the rigid 6-RUS by Newton on the loop equations
//! `|s_i(pose) - c_i(q1_i)|² = L2²`.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::robot::{RigidError, RigidRobot};
use crate::model::rotation::{exp_so3, orthonormalize};
use crate::model::{Pose, LEGS};

const FK_TOL: f64 = 1e-13;
const FK_MAX_ITER: u32 = 50;

impl RigidRobot {
    /// Platform pose reached with motor angles `q` (rad), starting Newton at
    /// `guess` (the home pose is a good guess near the workspace centre).
    pub fn fk(&self, q: &[f64; LEGS], guess: &Pose) -> Result<Pose, RigidError> {
        let rob = &self.robot;
        let l2 = self.leg_length;
        let tips: [Vector3<f64>; LEGS] = std::array::from_fn(|i| rob.crank_tip(i, q[i]));
        let mut pose = *guess;
        let mut residual = f64::INFINITY;
        for it in 0..FK_MAX_ITER {
            let mut r = Vector6::zeros();
            let mut jac = Matrix6::zeros();
            for i in 0..LEGS {
                let arm = pose.rotation * rob.joint_pos[i];
                let e = pose.position + arm - tips[i];
                r[i] = 0.5 * (e.norm_squared() - l2 * l2) / l2;
                // d r / d p = eᵀ / L2 ; d r / d θ = (arm × e)ᵀ / L2 (world θ)
                let dth = arm.cross(&e);
                for c in 0..3 {
                    jac[(i, c)] = e[c] / l2;
                    jac[(i, 3 + c)] = dth[c] / l2;
                }
            }
            residual = r.amax();
            if residual < FK_TOL {
                return Ok(pose);
            }
            if !residual.is_finite() {
                break;
            }
            let dx = jac.lu().solve(&(-r)).ok_or(RigidError::Singular)?;
            let step = dx.fixed_rows::<3>(0).into_owned();
            let rot = dx.fixed_rows::<3>(3).into_owned();
            pose.position += step;
            pose.rotation = orthonormalize(&(exp_so3(&rot) * pose.rotation));
            if it + 1 == FK_MAX_ITER {
                break;
            }
        }
        Err(RigidError::NotConverged {
            iterations: FK_MAX_ITER,
            residual,
        })
    }
}
