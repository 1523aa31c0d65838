//! The robot, the wrench and the solver of one `pcr` run, built from the
//! common options; errors mapped to the exit codes.

use std::path::Path;

use nalgebra::Vector3;
use pcr_fmu::{
    ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Solution, SolveError, Wrench,
};

pub use crate::failure::Failure;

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
