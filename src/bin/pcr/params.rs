//! `pcr params`: the robot parameters as JSON, the PACOMA defaults or those
//! of a `--robot` file with its missing fields filled in, validated; `pcr
//! robots` and `pcr robot show`: the presets and a robot's description.

use std::process::ExitCode;

use clap::Args;

use crate::output::print_json;
use pcr_fmu::model::presets::PRESETS;

use crate::problem::{robot_from, Failure};

/// Help of `pcr params`.
const PARAMS_HELP: &str = "\
Prints the robot parameters (RobotParams) as one JSON object with the field
names of --robot FILE.json and of the FMU parameters: b, D, t, d, l1, L, r,
E, nu, rho, kappa, m_platform, gravity, legacy_bcs, tolerance,
max_iterations, rod_steps, accuracy (SI units). Without --robot: the PACOMA
defaults.";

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
}

/// `pcr params`: the validated parameters on stdout.
pub fn print(args: &ParamsArgs, robot: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(robot, None, false, None)?;
    let params = robot.params().ok_or_else(|| {
        Failure::Usage(
            "this robot is a description, not PACOMA parameters: print it with `pcr robot show`"
                .into(),
        )
    })?;
    print_json(params, args.pretty)?;
    Ok(ExitCode::SUCCESS)
}

/// `pcr robots`: the presets, a line each (name, a tab, the summary).
pub fn list() -> Result<ExitCode, Failure> {
    for (name, summary) in PRESETS {
        crate::output::print_line(&format!("{name}\t{summary}"))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `pcr robot show [NAME]`: the description of preset `name`, or of the
/// `--robot` robot, as pretty JSON.
pub fn show(name: Option<&str>, robot: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(name.or(robot), None, false, None)?;
    print_json(robot.description(), true)?;
    Ok(ExitCode::SUCCESS)
}
