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
    /// The branch of solutions followed from the last solution turns back
    /// (a fold, or turning point) before it reaches the inputs: along it
    /// the inputs are out of reach ([`crate::solver`]'s continuation).
    #[error(
        "unreachable: the solution branch folds back at {fraction:.4} of the way from the last \
         solution to the inputs (a workspace boundary or a limit point)"
    )]
    Fold {
        /// Largest fraction `t ∈ [0, 1)` of the input path reached.
        fraction: f64,
    },
    /// A platform joint is farther from every position of its crank tip
    /// than the rod can span: no configuration reaches the pose.
    #[error(
        "unreachable: leg {leg}'s platform joint is {distance:.4} m from the nearest point of its \
         crank circle, beyond the rod's reach of {reach:.4} m"
    )]
    OutOfReach {
        /// Leg (1-based).
        leg: usize,
        /// Distance from the joint to the crank-tip circle, m.
        distance: f64,
        /// Longest chord the rod spans (its length at 1 % strain), m.
        reach: f64,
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
