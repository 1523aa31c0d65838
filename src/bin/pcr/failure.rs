//! Why a run failed, with its exit code.

use std::fmt;
use std::process::ExitCode;

use pcr_fmu::SolveError;

/// Why a run failed, with its exit code.
#[derive(Debug)]
pub enum Failure {
    /// Bad arguments, robot file or input file: exit code 2.
    Usage(String),
    /// A solve failed, or stdout could not be written: exit code 1.
    Run(String),
    /// The reader closed stdout (e.g. `pcr ... | head`): exit code 1, no message.
    Closed,
}

impl Failure {
    /// Exit code: 2 for usage errors, 1 otherwise.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Usage(_) => ExitCode::from(2),
            Failure::Run(_) | Failure::Closed => ExitCode::from(1),
        }
    }

    /// A failed solve: bad inputs or parameters are usage errors, the rest
    /// (no convergence, singular Jacobian, no initial guess) run errors.
    pub fn solve(what: &str, e: SolveError) -> Self {
        match e {
            SolveError::NonFiniteInput { .. } | SolveError::Params(_) => {
                Failure::Usage(format!("{what}: {e}"))
            }
            _ => Failure::Run(format!("{what} failed: {e}")),
        }
    }
}

impl From<std::io::Error> for Failure {
    /// A failed write to stdout.
    fn from(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::Closed
        } else {
            Failure::Run(format!("writing stdout: {e}"))
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Usage(m) | Failure::Run(m) => f.write_str(m),
            Failure::Closed => f.write_str("stdout closed"),
        }
    }
}
