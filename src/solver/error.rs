//! Typed errors of the shooting solver.

use thiserror::Error;

use crate::model::ParamError;
use crate::rigid::RigidError;

/// Why a solve failed. A failed solve never changes the solver's last good
/// solution.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SolveError {
    /// Newton stopped without meeting the tolerance.
    #[error("not converged after {iterations} iterations: residual max-norm {residual:e}")]
    NotConverged {
        /// Iterations done.
        iterations: u32,
        /// Max-norm of the best residual reached (mixed units m, N, N·m).
        residual: f64,
    },
    /// The Newton matrix could not be factored.
    #[error("singular Jacobian at iteration {iteration}")]
    Singular {
        /// Iteration at which the factorisation failed.
        iteration: u32,
    },
    /// An input is NaN or infinite.
    #[error("input `{name}` = {value} is not finite")]
    NonFiniteInput {
        /// Input name (FMU-style, e.g. `q[3]`, `F[1]`).
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The cold-start guess could not be built from the rigid model.
    #[error("no initial guess: {0}")]
    NoInitialGuess(#[from] RigidError),
    /// The robot parameters are invalid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A solver snapshot of the other problem (forward vs inverse).
    #[error("the snapshot belongs to the other problem (forward vs inverse)")]
    WrongSnapshot,
    /// The solve converged to an equilibrium that is unstable with the
    /// motors held, and the caller asked to refuse such solutions (the FMU
    /// parameter `discard_unstable`).
    #[error("the equilibrium is unstable with the motors held: stability margin {margin:.4} N/m")]
    Unstable {
        /// Stability margin of the refused solution, N/m.
        margin: f64,
    },
    /// A derivative was asked for before any solve converged.
    #[error("no converged solution yet")]
    NoSolution,
}
