//! `pcr`: command line of the statics of six-legged parallel continuum
//! robots (PACOMA's 6-RUS by default, any robot with `--robot`).
//!
//! `pcr ik --pose x,y,z,roll,pitch,yaw` and `pcr fk --q q1,...,q6` print the
//! solution as JSON with the FMU variable names; `--poses FILE.csv` and
//! `--qs FILE.csv` solve a CSV of rows (warm-started) and write CSV, on
//! `--jobs N` threads (default: all cores) with the serial run's results
//! (`jobs.rs`). Units SI (m, rad, N, N·m, kg), world frame; see
//! `pcr --help`. `pcr rigid-fk` is the rigid 6-RUS's forward kinematics and
//! `pcr urdf` prints its URDF (`rigid.rs`); `pcr params` prints the robot
//! parameters as JSON (`params.rs`); `pcr wrench` senses the external
//! wrench from the actuators' efforts (`sense.rs`); `pcr calibrate` fits
//! model parameters to measured samples (`calibrate.rs`). Exit codes: 0
//! success, 1 a solve failed,
//! 2 bad arguments or input.

mod args;
mod batch;
mod calibrate;
mod failure;
mod fmu;
mod jobs;
mod output;
mod params;
mod problem;
mod progress;
mod rigid;
mod sense;

use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::Parser;
use pcr_fmu::{ForwardSolver, InverseSolver};

use args::{Cli, Command, Common};
use output::Outputs;
use problem::{Failure, Solver};
use progress::Progress;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    match run(cli) {
        Ok(code) => code,
        Err(f) => {
            if !matches!(f, Failure::Closed) {
                eprintln!("error: {f}");
            }
            f.exit_code()
        }
    }
}

/// Help and version go to stdout with exit code 0; any other parse error is
/// one line on stderr with exit code 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprintln!("error: a subcommand is required: `pcr ik` or `pcr fk` (see pcr --help)");
            ExitCode::from(2)
        }
        _ => {
            eprintln!("{}", args::one_line(e));
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode, Failure> {
    let (single, batch_file, common, input_columns) = match &cli.command {
        Command::Ik(a) => (a.pose, a.poses.as_deref(), &a.common, &batch::POSE_COLUMNS),
        Command::Fk(a) => (a.q, a.qs.as_deref(), &a.common, &batch::Q_COLUMNS),
        Command::RigidFk(a) => return rigid::fk(a, cli.robot.as_deref()),
        Command::Urdf(a) => return rigid::urdf(a, cli.robot.as_deref()),
        Command::Params(a) => return params::print(a, cli.robot.as_deref()),
        Command::Robots => return params::list(),
        Command::Wrench(a) => return sense::run(a, cli.robot.as_deref()),
        Command::Calibrate(a) => return calibrate::run(a, cli.robot.as_deref()),
        Command::Fmu(a) => return fmu::make(a, cli.robot.as_deref()).map(|()| ExitCode::SUCCESS),
        Command::Robot(args::RobotCommand::Show { name }) => {
            return params::show(name.as_deref(), cli.robot.as_deref())
        }
    };
    if common.cold && batch_file.is_none() {
        return Err(Failure::Usage(
            "--cold applies to batch mode only (--poses/--qs); a single solve is always cold"
                .into(),
        ));
    }
    if common.jobs.is_some() && batch_file.is_none() {
        return Err(Failure::Usage(
            "--jobs applies to batch mode only (--poses/--qs)".into(),
        ));
    }
    if common.columns.is_some() && batch_file.is_none() {
        return Err(Failure::Usage(
            "--columns applies to batch mode only (--poses/--qs); a single solve prints every output"
                .into(),
        ));
    }
    let columns = match &common.columns {
        Some(list) => output::Columns::parse(list).map_err(Failure::Usage)?,
        None => output::Columns::all(),
    };
    let robot = common.robot(cli.robot.as_deref())?;
    let wrench = common.wrench();
    let mut solver = match &cli.command {
        Command::Ik(_) => Solver::Inverse(InverseSolver::new(robot)),
        _ => Solver::Forward(ForwardSolver::new(robot)),
    };
    solver.set_checks(common.checks());
    if let Some(path) = batch_file {
        let given = common.force.is_some() || common.moment.is_some();
        let rows = batch::read(path, input_columns, wrench, given)?;
        let name = solver.name();
        let jobs = common.jobs.unwrap_or_else(all_cores);
        let progress = Progress::new(name, rows.len());
        let stdout = std::io::stdout().lock();
        let failed = if jobs::chunks(rows.len(), jobs) > 1 {
            jobs::run(
                &solver,
                &rows,
                common.cold,
                jobs,
                &columns,
                stdout,
                &progress,
            )
        } else {
            batch::run(solver, &rows, common.cold, &columns, stdout, &progress)
        };
        progress.finish();
        let failed = failed?;
        if failed > 0 {
            eprintln!(
                "pcr {name}: {failed} of {} rows did not converge",
                rows.len()
            );
            return Ok(ExitCode::from(1));
        }
        return Ok(ExitCode::SUCCESS);
    }
    // clap's required group guarantees one of the two inputs.
    let input = single.ok_or_else(|| Failure::Usage("no input given".into()))?;
    single_solve(&mut solver, &input, &wrench, common)
}

/// Default `--jobs`: the cores this process may use (1 if unknown).
fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

fn single_solve(
    solver: &mut Solver,
    input: &[f64; 6],
    wrench: &pcr_fmu::Wrench,
    common: &Common,
) -> Result<ExitCode, Failure> {
    let name = solver.name();
    let robot = solver.robot().clone();
    let sol = match solver.solve(input, wrench, true) {
        Ok(sol) => *sol,
        Err(e) => {
            let failure = Failure::solve(name, e);
            if let Failure::Run(_) = failure {
                output::print_json(&Outputs::failed(&e).json(), common.pretty)?;
            }
            return Err(failure);
        }
    };
    for w in output::warnings(&robot.legs().map(|l| l.limits), &sol) {
        eprintln!("warning: {w}");
    }
    let mut out = Outputs::of(&sol);
    if common.centerlines {
        out = out.with_centerlines(&sol, &robot);
    }
    output::print_json(&out.json(), common.pretty)?;
    Ok(ExitCode::SUCCESS)
}
