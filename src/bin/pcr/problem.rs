//! The robot, the wrench and the solver of one `pcr` run, built from the
//! common options; errors mapped to the exit codes.

use std::fmt;
use std::path::Path;
use std::process::ExitCode;

use nalgebra::Vector3;
use pcr_fmu::{
    ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Solution, SolveError, Wrench,
};

use crate::args::Common;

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

/// Robot parameters from `--robot` (or the PACOMA defaults), with
/// `--platform-mass` and `--legacy-bcs` applied, validated.
pub fn robot(common: &Common) -> Result<Robot, Failure> {
    robot_from(
        common.robot.as_deref(),
        common.platform_mass,
        common.legacy_bcs,
    )
}

/// Robot parameters from the file `path` (or the PACOMA defaults), with the
/// platform mass and `legacy_bcs` overrides applied, validated.
pub fn robot_from(
    path: Option<&Path>,
    platform_mass: Option<f64>,
    legacy_bcs: bool,
) -> Result<Robot, Failure> {
    let mut params = match path {
        Some(path) => read_params(path)?,
        None => RobotParams::default(),
    };
    if let Some(m) = platform_mass {
        params.platform_mass = m;
    }
    if legacy_bcs {
        params.legacy_bcs = true;
    }
    Robot::new(params).map_err(|e| Failure::Usage(format!("invalid robot parameters: {e}")))
}

fn read_params(path: &Path) -> Result<RobotParams, Failure> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::Usage(format!("cannot read --robot {shown}: {e}")))?;
    serde_json::from_str(&text).map_err(|e| Failure::Usage(format!("--robot {shown}: {e}")))
}

/// The wrench of `--force` and `--moment` (N, N·m, world), zero if absent.
pub fn wrench(common: &Common) -> Wrench {
    let v = |a: Option<[f64; 3]>| Vector3::from(a.unwrap_or([0.0; 3]));
    Wrench::new(v(common.force), v(common.moment))
}

/// Which problem, with its stateful solver.
#[derive(Clone)]
pub enum Solver {
    /// Inputs: `x, y, z` (m), `roll, pitch, yaw` (rad, ZYX).
    Inverse(InverseSolver),
    /// Inputs: motor angles `q1..q6` (rad).
    Forward(ForwardSolver),
}

impl Solver {
    /// Short name for messages: `ik` or `fk`.
    pub fn name(&self) -> &'static str {
        match self {
            Solver::Inverse(_) => "ik",
            Solver::Forward(_) => "fk",
        }
    }

    /// The robot being solved.
    pub fn robot(&self) -> &Robot {
        match self {
            Solver::Inverse(s) => s.robot(),
            Solver::Forward(s) => s.robot(),
        }
    }

    /// Runge-Kutta steps per rod the next solve starts on (an automatic
    /// grid refines and coarsens from solve to solve).
    pub fn rod_steps(&self) -> u32 {
        match self {
            Solver::Inverse(s) => s.rod_steps(),
            Solver::Forward(s) => s.rod_steps(),
        }
    }

    /// Solve for the six inputs under `wrench`: warm from the last converged
    /// solve, or cold (rigid-model guess) if `cold`.
    pub fn solve(
        &mut self,
        input: &[f64; 6],
        wrench: &Wrench,
        cold: bool,
    ) -> Result<&Solution, SolveError> {
        match self {
            Solver::Inverse(s) => {
                let pose = Pose::from_rpy(
                    Vector3::new(input[0], input[1], input[2]),
                    Vector3::new(input[3], input[4], input[5]),
                );
                if cold {
                    s.solve_cold(&pose, wrench)
                } else {
                    s.solve(&pose, wrench)
                }
            }
            Solver::Forward(s) => {
                if cold {
                    s.solve_cold(input, wrench)
                } else {
                    s.solve(input, wrench)
                }
            }
        }
    }
}
