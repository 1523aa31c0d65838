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

/// One kind of failure: the integer `code` of the `failure` output (the
/// FMU variable, the CLI column, the C API's `failure` field), a short
/// `name` and what it means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FailureKind {
    /// The code (its index in [`FAILURES`]).
    pub code: i32,
    /// A short identifier (the FMU's enumeration item).
    pub name: &'static str,
    /// What the code means.
    pub description: &'static str,
}

/// Every failure code, indexed by code; code 0 is a converged solve.
pub const FAILURES: [FailureKind; 7] = [
    FailureKind {
        code: 0,
        name: "converged",
        description: "the solve converged",
    },
    FailureKind {
        code: 1,
        name: "not_converged",
        description: "not converged, no proof of unreachability (the solver gave up)",
    },
    FailureKind {
        code: 2,
        name: "fold",
        description: "the solution branch followed from the last solution turns back before \
                      the inputs (out of reach along it)",
    },
    FailureKind {
        code: 3,
        name: "out_of_reach",
        description: "a platform joint lies farther from its crank circle than a rod can span",
    },
    FailureKind {
        code: 4,
        name: "unstable",
        description: "the equilibrium is unstable with the motors held, refused as asked \
                      (discard_unstable)",
    },
    FailureKind {
        code: 5,
        name: "singular",
        description: "singular Jacobian or no initial guess from the rigid model",
    },
    FailureKind {
        code: 6,
        name: "invalid",
        description: "invalid input or parameters (non-finite input, bad parameter, no \
                      solution or snapshot to work from)",
    },
];

impl SolveError {
    /// The failure code of this error ([`FAILURES`]).
    pub fn code(&self) -> i32 {
        match self {
            SolveError::NotConverged { .. } => 1,
            SolveError::Fold { .. } => 2,
            SolveError::OutOfReach { .. } => 3,
            SolveError::Unstable { .. } => 4,
            SolveError::Singular { .. } | SolveError::NoInitialGuess(_) => 5,
            SolveError::NonFiniteInput { .. }
            | SolveError::Params(_)
            | SolveError::WrongSnapshot
            | SolveError::NoSolution => 6,
        }
    }

    /// The kind of this error: its code, name and description.
    pub fn kind(&self) -> &'static FailureKind {
        &FAILURES[self.code() as usize]
    }

    /// Whether the inputs are physically out of reach or the solver could
    /// not follow them (codes 1 to 5), rather than invalid (code 6). A
    /// caller keeps its last good solution after such a failure.
    pub fn is_convergence_failure(&self) -> bool {
        self.code() != 6
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_index_the_failure_table() {
        for (i, f) in FAILURES.iter().enumerate() {
            assert_eq!(f.code as usize, i);
        }
        let e = SolveError::Fold { fraction: 0.5 };
        assert_eq!(e.kind().name, "fold");
        assert!(!SolveError::NoSolution.is_convergence_failure());
        assert!(SolveError::Unstable { margin: -1.0 }.is_convergence_failure());
    }
}
