//! `pcr params`: the robot parameters as JSON, the PACOMA defaults or those
//! of a `--robot` file with its missing fields filled in, validated.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use crate::output::print_json;
use crate::problem::{robot_from, Failure};

/// Help of `pcr params`.
const PARAMS_HELP: &str = "\
Prints the robot parameters (RobotParams) as one JSON object with the field
names of --robot FILE.json and of the FMU parameters: b, D, t, d, l1, L, r,
E, nu, rho, kappa, m_platform, gravity, legacy_bcs, tolerance,
max_iterations, rod_steps (SI units). Without --robot: the PACOMA defaults.";

/// Arguments of `pcr params`.
#[derive(Debug, Args)]
#[command(after_long_help = PARAMS_HELP)]
pub struct ParamsArgs {
    /// JSON output (the only format; accepted for clarity in scripts).
    #[arg(long)]
    pub json: bool,
    /// Pretty-print the JSON over several lines.
    #[arg(long)]
    pub pretty: bool,
    /// Robot parameters as JSON (field names of model.md; missing fields: PACOMA defaults).
    #[arg(long, value_name = "FILE.json")]
    pub robot: Option<PathBuf>,
}

/// `pcr params`: the validated parameters on stdout.
pub fn print(args: &ParamsArgs) -> Result<ExitCode, Failure> {
    let robot = robot_from(args.robot.as_deref(), None, false)?;
    print_json(robot.params(), args.pretty)?;
    Ok(ExitCode::SUCCESS)
}
