//! A converged configuration with the derived outputs of `model.md`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::leg::LegVars;
use super::stability::Stability;
use super::system::Unknowns;
use crate::model::{Pose, Robot, LEGS};
use crate::rod::Rod;

/// Fewest points per rod returned by [`Solution::centerlines`].
pub const CENTERLINE_POINTS: u32 = 33;

/// How good a converged solution is: its accuracy, whether it is a stable
/// equilibrium, and whether it continued the previous solution's branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quality {
    /// Estimated discretisation error of the primary outputs (max-norm):
    /// motor angles `q` (rad) for the inverse problem, platform position
    /// (m) and roll, pitch, yaw (rad) for the forward problem
    /// ([`crate::solver::Checks::error_estimate`]; NaN when not computed,
    /// serialised as a missing value, `null` in JSON, which has no NaN).
    #[serde(with = "nan_as_none")]
    pub error_estimate: f64,
    /// Runge-Kutta steps per rod of the grid the solution was computed on.
    pub rod_steps: u32,
    /// The solve did not continue the branch of the previous solution: it
    /// restarted cold after the warm walk failed, or a joint angle jumped
    /// by more than 0.5 rad within one continuation increment.
    pub branch_changed: bool,
    /// Elastic stability with the motors held and the platform stiffness
    /// (None when [`crate::solver::Checks::stability`] is off).
    pub stability: Option<Stability>,
}

/// A number that is NaN where it was not computed, serialised as an
/// optional one: formats without NaN (JSON writes it as `null`) read it
/// back.
mod nan_as_none {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        match v.is_nan() {
            true => s.serialize_none(),
            false => s.serialize_some(v),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// A converged solution with its derived outputs. Frames: world unless said.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Platform pose.
    pub pose: Pose,
    /// Actuator coordinates of legs 1–6: motor angles `q1` (rad) or
    /// inserted lengths (m).
    pub q: [f64; LEGS],
    /// Universal-joint angles `[q2, q3]` of each revolute leg, rad (0 for
    /// prismatic legs).
    pub q_u: [[f64; 2]; LEGS],
    /// Force of each leg on the platform `f_i = -n_i(L)`, N.
    pub f_leg: [Vector3<f64>; LEGS],
    /// Actuator efforts: motor torques about `a_i = Rm_i e_x` (N·m), or
    /// insertion forces along the hole axes (N).
    pub tau: [f64; LEGS],
    /// Force of each rod on its crank tip, `n_i(0)`, N.
    pub base_force: [Vector3<f64>; LEGS],
    /// Moment of each rod on its crank tip, `m_i(0)`, N·m.
    pub base_moment: [Vector3<f64>; LEGS],
    /// Newton iterations of the solve that produced this solution.
    pub iterations: u32,
    /// Max-norm of the final residual (mixed units m, N, N·m).
    pub residual_norm: f64,
    /// The raw unknowns (inputs included).
    pub unknowns: Unknowns,
    /// Accuracy, stability and branch of this solution.
    pub quality: Quality,
}

impl Solution {
    /// Derive the outputs of the configuration `x` of `robot`.
    pub(crate) fn new(
        robot: &Robot,
        x: &Unknowns,
        iterations: u32,
        residual_norm: f64,
        quality: Quality,
    ) -> Self {
        let legs = &x.legs;
        let weight = |i: usize| robot.leg(i).rod_weight * legs[i].rod_length(robot, i);
        Self {
            pose: x.pose,
            q: legs.map(|l| l.q1),
            q_u: std::array::from_fn(|i| {
                if robot.leg(i).is_revolute() {
                    [legs[i].q2, legs[i].q3]
                } else {
                    [0.0; 2]
                }
            }),
            f_leg: std::array::from_fn(|i| weight(i) - legs[i].n0),
            tau: std::array::from_fn(|i| legs[i].motor_torque(robot, i)),
            base_force: legs.map(|l| l.n0),
            base_moment: std::array::from_fn(|i| legs[i].base_moment(robot, i)),
            iterations,
            residual_norm,
            unknowns: *x,
            quality,
        }
    }

    /// Platform roll, pitch, yaw (ZYX), rad.
    pub fn rpy(&self) -> Vector3<f64> {
        self.pose.rpy()
    }

    /// Platform orientation as a unit quaternion `(w, x, y, z)`, w ≥ 0.
    pub fn quat(&self) -> [f64; 4] {
        self.pose.quat()
    }

    /// Whether the solution is a stable equilibrium with the motors held
    /// (None when the stability check is off).
    pub fn stable(&self) -> Option<bool> {
        self.quality.stability.map(|s| s.stable)
    }

    /// Whether every actuator coordinate lies within its leg's limits
    /// (PACOMA: [`crate::model::MOTOR_LIMITS`]).
    pub fn within_limits(&self, robot: &Robot) -> bool {
        (0..LEGS).all(|i| {
            let (lo, hi) = robot.leg(i).limits;
            (lo..=hi).contains(&self.q[i])
        })
    }

    /// Per-leg variables of this solution.
    pub fn legs(&self) -> &[LegVars; LEGS] {
        &self.unknowns.legs
    }

    /// Centre lines of the six rods (world frame, m), for plotting: at
    /// [`CENTERLINE_POINTS`] points, or `rod_steps + 1` (of the solution's
    /// grid) if that is more.
    /// The finer grid moves the points by less than the discretisation
    /// error of the solve (about 1e-9 m).
    pub fn centerlines(&self, robot: &Robot) -> [Vec<Vector3<f64>>; LEGS] {
        let steps = self.quality.rod_steps.max(CENTERLINE_POINTS - 1);
        std::array::from_fn(|i| {
            let lv = &self.unknowns.legs[i];
            Rod::of_leg(robot, i)
                .with_steps(steps)
                .with_length(lv.rod_length(robot, i))
                .centerline(&lv.base_state(robot, i))
                .0
        })
    }
}
