//! The ONE place where errors of the core ([`SolveError`], [`ParamError`])
//! and of the FMI layer ([`FmiError`]) become a status ([`Level`], the
//! same codes for `fmi2Status` and `fmi3Status`).
//!
//! - bad arguments, bad call order, bad parameters, non-finite inputs:
//!   error;
//! - a solve that does not converge (or has no initial guess): discard
//!   from a step, warning from a read that triggered the solve or with
//!   `continue_on_failure`; outputs keep the last converged values. Without
//!   any converged solution yet it is an error;
//! - an unstable solution refused because of `discard_unstable`: as a solve
//!   that does not converge;
//! - an unstable solution (without `discard_unstable`) or a change of
//!   branch: a warning with the solution ([`quality_warning`]);
//! - PcrWrench: a sensing that finds no wrench (not converged, a failed
//!   forward solve, ill-conditioned) as a solve that does not converge; a
//!   non-finite input or a negative `tau_std` is an error
//!   ([`sensing_as_solve`]).

use thiserror::Error;

use super::logging::Level;
use crate::estimation::wrench::SensingError;
use crate::model::{DescriptionError, ParamError};
use crate::solver::SolveError;

/// How a call that did not fail ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Outcome {
    /// OK.
    Ok,
    /// Warning (logged where it arose).
    Warning,
    /// Discard (logged where it arose).
    Discard,
}

/// Why a call failed (error status).
#[derive(Debug, Clone, PartialEq, Error)]
pub(crate) enum FmiError {
    /// The function may not be called in the current state.
    #[error("illegal call in state {state}")]
    IllegalCall {
        /// State name.
        state: &'static str,
    },
    /// A pointer argument is NULL.
    #[error("argument `{0}` is NULL")]
    Null(&'static str),
    /// No variable of this type has the value reference.
    #[error("unknown value reference {vr} for an {ty} variable")]
    UnknownReference {
        /// The value reference.
        vr: u32,
        /// `fmi2Real`, `fmi2Integer`, ...
        ty: &'static str,
    },
    /// The variable may not be set in this state (or never: outputs).
    #[error("variable `{name}` cannot be set in state {state}")]
    NotSettable {
        /// Variable name.
        name: String,
        /// State name.
        state: &'static str,
    },
    /// A Real input or parameter set to NaN or ±inf.
    #[error("variable `{name}` = {value} is not finite")]
    NonFinite {
        /// Variable name.
        name: String,
        /// Offending value.
        value: f64,
    },
    /// An invalid parameter, found when the robot is built.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A described robot that its parameters make invalid (a leg that
    /// cannot reach its joint at home, a bad mass or gravity).
    #[error(transparent)]
    Description(#[from] DescriptionError),
    /// A solve failed where no last converged solution exists.
    #[error("solve failed with no converged solution to fall back to: {0}")]
    Solve(SolveError),
    /// The inputs at the end of initialization cannot be solved.
    #[error("the inputs at the end of initialization cannot be solved: {0}")]
    InitialSolve(SolveError),
    /// A bad argument value (time, step size, category, size ...).
    #[error("{0}")]
    Invalid(String),
    /// A serialized or saved FMU state that does not fit this instance.
    #[error("FMU state refused: {0}")]
    BadFmuState(String),
    /// A feature this FMU does not provide.
    #[error("not supported: {0}")]
    Unsupported(String),
    /// A panic inside the FMU (a bug); the instance goes to the error state.
    #[error("internal error (panic): {0}")]
    Panic(String),
}

/// Result of every instance operation behind an exported function.
pub(crate) type FmiResult = Result<Outcome, FmiError>;

/// The status of a result.
pub(crate) fn level(r: &FmiResult) -> Level {
    match r {
        Ok(Outcome::Ok) => Level::Ok,
        Ok(Outcome::Warning) => Level::Warning,
        Ok(Outcome::Discard) => Level::Discard,
        Err(_) => Level::Error,
    }
}

/// Which call triggered a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SolveContext {
    /// A step; with `continue_on_failure` a failure only warns.
    DoStep {
        /// The `continue_on_failure` parameter.
        continue_on_failure: bool,
    },
    /// A getter (or a derivative) after inputs changed.
    Read,
}

/// Outcome of a converged solve that is unstable or changed branch (and
/// was not refused): a warning; OK otherwise.
pub(crate) fn quality_warning(unstable: bool, branch_changed: bool) -> Outcome {
    if unstable || branch_changed {
        Outcome::Warning
    } else {
        Outcome::Ok
    }
}

/// The solve error a failed sensing of PcrWrench counts as in the status
/// mapping ([`solve_failure`]): the forward solve's own error; no
/// convergence as [`SolveError::NotConverged`]; an ill-conditioned
/// sensitivity as [`SolveError::Singular`] (a convergence failure: outputs
/// keep the last estimate); a non-finite input or a negative standard
/// deviation as [`SolveError::NonFiniteInput`] (an error). The sensing
/// outputs `failure` and the log say which.
pub(crate) fn sensing_as_solve(e: &SensingError) -> SolveError {
    match *e {
        SensingError::Solve { source, .. } => source,
        SensingError::NotConverged {
            iterations,
            residual,
        } => SolveError::NotConverged {
            iterations,
            residual,
        },
        SensingError::IllConditioned { .. } => SolveError::Singular { iteration: 0 },
        SensingError::NonFiniteInput { name, value, .. } => {
            SolveError::NonFiniteInput { name, value }
        }
        SensingError::NegativeStd { value, .. } => SolveError::NonFiniteInput {
            name: "tau_std",
            value,
        },
    }
}

/// Outcome of a failed solve in `ctx`, when last converged outputs exist.
pub(crate) fn solve_failure(ctx: SolveContext, e: &SolveError) -> FmiResult {
    if !e.is_convergence_failure() {
        return Err(FmiError::Solve(*e));
    }
    match ctx {
        SolveContext::DoStep {
            continue_on_failure: false,
        } => Ok(Outcome::Discard),
        SolveContext::DoStep { .. } | SolveContext::Read => Ok(Outcome::Warning),
    }
}
