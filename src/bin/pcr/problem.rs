//! The robot, the wrench and the solver of one `pcr` run, built from the
//! common options; errors mapped to the exit codes.

use std::path::Path;

use nalgebra::Vector3;
use pcr_fmu::model::presets::PRESETS;
use pcr_fmu::model::DescriptionError;
use pcr_fmu::solver::Checks;
use pcr_fmu::{
    ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Solution, SolveError, Wrench,
};

pub use crate::failure::Failure;

/// The robot `spec` (`--robot`: a preset name, or a JSON file with a
/// description or PACOMA parameters; default pacoma), with the platform
/// mass, `legacy_bcs` and `accuracy` overrides applied, validated.
pub fn robot_from(
    spec: Option<&str>,
    platform_mass: Option<f64>,
    legacy_bcs: bool,
    accuracy: Option<f64>,
) -> Result<Robot, Failure> {
    let spec = spec.unwrap_or("pacoma");
    let invalid = |e: DescriptionError| Failure::Usage(format!("--robot {spec}: {e}"));
    let is_preset = PRESETS.iter().any(|(name, _)| *name == spec);
    let robot = if is_preset || !Path::new(spec).exists() && !spec.ends_with(".json") {
        Robot::preset(spec).map_err(invalid)?
    } else {
        let text = std::fs::read_to_string(spec)
            .map_err(|e| Failure::Usage(format!("cannot read --robot {spec}: {e}")))?;
        Robot::from_json(&text).map_err(invalid)?
    };
    if platform_mass.is_none() && !legacy_bcs && accuracy.is_none() {
        return Ok(robot);
    }
    if let Some(&params) = robot.params() {
        let params = RobotParams {
            platform_mass: platform_mass.unwrap_or(params.platform_mass),
            legacy_bcs: params.legacy_bcs || legacy_bcs,
            accuracy: accuracy.unwrap_or(params.accuracy),
            ..params
        };
        return Robot::new(params).map_err(|e| invalid(DescriptionError::Robot(e)));
    }
    let mut d = robot.description().clone();
    if let Some(m) = platform_mass {
        d.platform_mass = m;
    }
    d.legacy_bcs |= legacy_bcs;
    if let Some(a) = accuracy {
        d.solver.accuracy = a;
    }
    Robot::from_description(d).map_err(invalid)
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

    /// Choose the qualities every solve computes (both by default).
    pub fn set_checks(&mut self, checks: Checks) {
        match self {
            Solver::Inverse(s) => s.set_checks(checks),
            Solver::Forward(s) => s.set_checks(checks),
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
