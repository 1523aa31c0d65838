//! The bridge from the FMU's flat input/output vectors to the core solvers.
//!
//! Inputs are the solver's 12-vector (`IN_*` layout: PcrInverse `[p (m),
//! rpy (rad), F (N), M (N·m)]`, PcrForward `[q (rad, 6), F, M]`), outputs
//! its 52-vector (`OUT_*` layout). The solvers keep the warm start.

use nalgebra::Vector3;

use super::table::Model;
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::solver::{
    ForwardSolver, InverseSolver, OutputJacobian, Snapshot, Solution, SolveError, INPUTS, IN_F,
    IN_M, IN_POSE_OR_Q, IN_RPY, OUTPUTS, OUT_F_LEG, OUT_P, OUT_Q, OUT_QUAT, OUT_Q_U, OUT_RPY,
    OUT_TAU,
};

use crate::model::MOTOR_LIMITS;

/// The solver of one model, with its warm start.
#[derive(Clone)]
pub(crate) enum Core {
    /// PcrForward.
    Forward(ForwardSolver),
    /// PcrInverse.
    Inverse(InverseSolver),
}

/// Number of quality outputs ([`quality_of`]).
pub(crate) const QUALITY: usize = 64;
/// `stable` (1 or 0) in the quality vector.
pub(crate) const Q_STABLE: usize = 0;
/// `stability_margin`, N/m.
pub(crate) const Q_MARGIN: usize = 1;
/// `error_estimate`, rad or m.
pub(crate) const Q_ERROR: usize = 2;
/// `branch_changed` (1 or 0).
pub(crate) const Q_BRANCH: usize = 3;
/// `K[1..6, 1..6]`, row-major.
pub(crate) const Q_K: usize = 4;
/// `n0[1..6, 1..3]` (N, world frame), row-major by leg.
pub(crate) const Q_N0: usize = 40;
/// `mz[1..6]`, N·m.
pub(crate) const Q_MZ: usize = 58;

/// The result of a converged solve, flattened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solved {
    /// Outputs in the `OUT_*` layout.
    pub(crate) outputs: [f64; OUTPUTS],
    /// Quality outputs in the `Q_*` layout.
    pub(crate) quality: [f64; QUALITY],
    /// Per leg, the arc length (m) of a conjugate point of the rod, if any.
    pub(crate) conjugate_points: [Option<f64>; LEGS],
    /// Newton iterations.
    pub(crate) iterations: u32,
    /// Residual max-norm (mixed units).
    pub(crate) residual_norm: f64,
}

fn vec3(u: &[f64; INPUTS], at: usize) -> Vector3<f64> {
    Vector3::new(u[at], u[at + 1], u[at + 2])
}

impl Core {
    /// A solver for `model` on `robot`, without a solution yet.
    pub(crate) fn new(model: Model, robot: Robot) -> Self {
        match model {
            Model::Forward => Core::Forward(ForwardSolver::new(robot)),
            Model::Inverse => Core::Inverse(InverseSolver::new(robot)),
        }
    }

    /// Solve for the inputs `u` (warm start, continuation on failure).
    pub(crate) fn solve(&mut self, u: &[f64; INPUTS]) -> Result<Solved, SolveError> {
        let wrench = Wrench::new(vec3(u, IN_F), vec3(u, IN_M));
        let sol = match self {
            Core::Forward(s) => {
                let q: [f64; LEGS] = std::array::from_fn(|i| u[IN_POSE_OR_Q + i]);
                s.solve(&q, &wrench)?
            }
            Core::Inverse(s) => {
                let pose = Pose::from_rpy(vec3(u, IN_POSE_OR_Q), vec3(u, IN_RPY));
                s.solve(&pose, &wrench)?
            }
        };
        Ok(Solved {
            outputs: outputs_of(sol),
            quality: quality_of(sol),
            conjugate_points: sol
                .quality
                .stability
                .map_or([None; LEGS], |s| s.conjugate_points),
            iterations: sol.iterations,
            residual_norm: sol.residual_norm,
        })
    }

    /// The solver's warm state as plain data (None before the first solve).
    pub(crate) fn snapshot(&self) -> Option<Snapshot> {
        match self {
            Core::Forward(s) => s.snapshot(),
            Core::Inverse(s) => s.snapshot(),
        }
    }

    /// Restore a warm state of [`Core::snapshot`]: the next solve is then
    /// bit-identical to the original solver's.
    pub(crate) fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        match self {
            Core::Forward(s) => s.restore(snap),
            Core::Inverse(s) => s.restore(snap),
        }
    }

    /// `∂outputs/∂inputs` (52×12) at the last converged solution.
    pub(crate) fn jacobian(&self) -> Result<OutputJacobian, SolveError> {
        match self {
            Core::Forward(s) => s.output_jacobian(),
            Core::Inverse(s) => s.output_jacobian(),
        }
    }
}

/// The 52 outputs of `sol` in the `OUT_*` layout.
pub(crate) fn outputs_of(sol: &Solution) -> [f64; OUTPUTS] {
    let mut y = [0.0; OUTPUTS];
    y[OUT_P..OUT_P + 3].copy_from_slice(sol.pose.position.as_slice());
    y[OUT_RPY..OUT_RPY + 3].copy_from_slice(sol.rpy().as_slice());
    y[OUT_QUAT..OUT_QUAT + 4].copy_from_slice(&sol.quat());
    y[OUT_Q..OUT_Q + LEGS].copy_from_slice(&sol.q);
    y[OUT_TAU..OUT_TAU + LEGS].copy_from_slice(&sol.tau);
    for i in 0..LEGS {
        y[OUT_F_LEG + 3 * i..OUT_F_LEG + 3 * i + 3].copy_from_slice(sol.f_leg[i].as_slice());
        y[OUT_Q_U + 2 * i..OUT_Q_U + 2 * i + 2].copy_from_slice(&sol.q_u[i]);
    }
    y
}

/// The quality outputs of `sol` in the `Q_*` layout: stability (NaN
/// margin and K, `stable` false, when the check is off), error estimate,
/// branch flag, rod base forces `n0` and moments `mz`.
pub(crate) fn quality_of(sol: &Solution) -> [f64; QUALITY] {
    let mut y = [f64::NAN; QUALITY];
    let q = &sol.quality;
    let st = q.stability;
    y[Q_STABLE] = f64::from(u8::from(st.is_some_and(|s| s.stable)));
    y[Q_MARGIN] = st.map_or(f64::NAN, |s| s.margin);
    y[Q_ERROR] = q.error_estimate;
    y[Q_BRANCH] = f64::from(u8::from(q.branch_changed));
    if let Some(s) = st {
        for r in 0..6 {
            for c in 0..6 {
                y[Q_K + 6 * r + c] = s.stiffness[(r, c)];
            }
        }
    }
    for i in 0..LEGS {
        y[Q_N0 + 3 * i..Q_N0 + 3 * i + 3].copy_from_slice(sol.base_force[i].as_slice());
        y[Q_MZ + i] = sol.legs()[i].mz;
    }
    y
}

/// The legs whose motor angle (rad) lies outside [`MOTOR_LIMITS`], 1-based.
pub(crate) fn legs_outside_limits(q: &[f64]) -> Vec<usize> {
    let (lo, hi) = MOTOR_LIMITS;
    (0..q.len())
        .filter(|&i| !(lo..=hi).contains(&q[i]))
        .map(|i| i + 1)
        .collect()
}
