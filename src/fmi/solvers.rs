//! The bridge from the FMU's flat input vector to the core solvers.
//!
//! Inputs are the solver's 12-vector (`IN_*` layout: PcrInverse `[p (m),
//! rpy (rad), F (N), M (N·m)]`, PcrForward `[q (rad, 6), F, M]`). The
//! solvers keep the warm start.

use nalgebra::Vector3;

use super::table::Model;
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::solver::{
    ForwardSolver, InverseSolver, OutputJacobian, Snapshot, Solution, SolveError, INPUTS, IN_F,
    IN_M, IN_POSE_OR_Q, IN_RPY,
};

/// The solver of one model, with its warm start.
#[derive(Clone)]
pub(crate) enum ModelSolver {
    /// PcrForward.
    Forward(ForwardSolver),
    /// PcrInverse.
    Inverse(InverseSolver),
}

fn vec3(u: &[f64; INPUTS], at: usize) -> Vector3<f64> {
    Vector3::new(u[at], u[at + 1], u[at + 2])
}

impl ModelSolver {
    /// A solver for `model` on `robot`, without a solution yet.
    pub(crate) fn new(model: Model, robot: Robot) -> Self {
        match model {
            Model::Forward => ModelSolver::Forward(ForwardSolver::new(robot)),
            Model::Inverse => ModelSolver::Inverse(InverseSolver::new(robot)),
        }
    }

    /// Solve for the inputs `u` (warm start, continuation on failure).
    pub(crate) fn solve(&mut self, u: &[f64; INPUTS]) -> Result<Solution, SolveError> {
        let wrench = Wrench::new(vec3(u, IN_F), vec3(u, IN_M));
        let sol = match self {
            ModelSolver::Forward(s) => {
                let q: [f64; LEGS] = std::array::from_fn(|i| u[IN_POSE_OR_Q + i]);
                s.solve(&q, &wrench)?
            }
            ModelSolver::Inverse(s) => {
                let pose = Pose::from_rpy(vec3(u, IN_POSE_OR_Q), vec3(u, IN_RPY));
                s.solve(&pose, &wrench)?
            }
        };
        Ok(*sol)
    }

    /// The solver's warm state as plain data (None before the first solve).
    pub(crate) fn snapshot(&self) -> Option<Snapshot> {
        match self {
            ModelSolver::Forward(s) => s.snapshot(),
            ModelSolver::Inverse(s) => s.snapshot(),
        }
    }

    /// Restore a warm state of [`ModelSolver::snapshot`]: the next solve is then
    /// bit-identical to the original solver's.
    pub(crate) fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        match self {
            ModelSolver::Forward(s) => s.restore(snap),
            ModelSolver::Inverse(s) => s.restore(snap),
        }
    }

    /// `∂outputs/∂inputs` (motion outputs × 12) at the last converged solution.
    pub(crate) fn jacobian(&self) -> Result<OutputJacobian, SolveError> {
        match self {
            ModelSolver::Forward(s) => s.output_jacobian(),
            ModelSolver::Inverse(s) => s.output_jacobian(),
        }
    }
}
