//! `pcr calibrate`: fit model parameters to measured samples
//! ([`pcr_fmu::estimation::calibration`]), or write synthetic samples with
//! `--synthesize N`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use nalgebra::Vector3;
use pcr_fmu::estimation::calibration::{
    calibrate, synthesize, Calibration, CalibrationError, ErrorSummary, Group, Model, Options,
    PoseError, Sample, Synthesis, Weights,
};
use pcr_fmu::{Pose, Wrench};
use serde_json::json;

use crate::args::{parse_number, parse_vec};
use crate::batch::{POSE_COLUMNS, Q_COLUMNS, WRENCH_COLUMNS};
use crate::output::print_json;
use crate::problem::{robot_from, Failure};

/// Long help of `pcr calibrate`.
pub const CALIBRATE_HELP: &str = "\
Fits parameters of the --robot model to measured samples by weighted
Levenberg-Marquardt on the forward statics (docs/estimation.md).

Input (--data FILE.csv), one row per sample, header
  q1,q2,q3,q4,q5,q6,x,y,z,roll,pitch,yaw[,fx,fy,fz,mx,my,mz]
  q1..q6            actuators as read: crank angles (rad) or inserted lengths (m)
  x,y,z             measured platform origin, world frame, m
  roll,pitch,yaw    measured platform orientation, ZYX, rad
  fx,fy,fz          (optional) applied force at the platform origin, world, N
  mx,my,mz          (optional) applied moment, world, N.m
The platform's own weight is the model's (platform_mass * gravity); without
the wrench columns no other load is applied.

Parameters (--fit, comma-separated groups):
  E             Young's modulus of all rods, Pa (G follows E where the rod gives nu)
  precurvature  x component of all rods' precurvature u*, 1/m
  lengths       stress-free length L[i] of each fixed-length rod, m (6 values;
                revolute legs only: a prismatic leg's length offset is its offset)
  mass          platform mass, kg
  offsets       actuator zero offsets offset[i] (6 values; rad or m):
                q_model = q_measured + offset
Residual of a sample: measured - model position (m) and the rotation vector
log(R_measured R_model^T) (rad, world), divided by --std. The Jacobian columns
of the offsets come from the solver's sensitivities dpose/dq, the others from
central finite differences (step 1e-4 of the value); the output says which.

Output (stdout, JSON): parameters (name, unit, jacobian, initial, value,
std_error), correlation (matrix in the order of parameters), before/after
(RMS and largest position error in m, orientation error in rad), cost_before,
cost_after (1/2 sum of squared weighted residuals), residual_variance
(s^2 = sum r^2 / dof; about 1 where --std are the true deviations), dof,
min_relative_eigenvalue, iterations, converged. The standard errors are
sqrt(diag(s^2 (J^T J)^-1)). --out FILE.json writes the fitted robot
description (`--robot FILE.json` reads it; the offsets are not part of a
description: add them to the encoder readings). --residuals FILE.csv writes
each sample's errors before and after (columns sample, before_dx, before_dy,
before_dz, before_rx, before_ry, before_rz, after_dx, ..., after_rz; m, rad).

Parameters that the data cannot identify (a relative eigenvalue of the
column-normalised information matrix below --identifiability, default 1e-8)
are named on stderr and nothing is fitted (exit code 1).

Synthetic data (--synthesize N): N samples of the --robot robot taken as the
truth, written as the CSV above to stdout: poses uniform within --spread of
its home pose, the actuators of its inverse solution minus --offsets (an
encoder whose zero is off), loads uniform within --load, the pose with
Gaussian noise --noise. Example:
  pcr robot show pacoma > truth.json   # edit E, kappa, lengths, ...
  pcr calibrate --robot truth.json --synthesize 40 --load 2,0.1 > samples.csv
  pcr calibrate --robot pacoma --data samples.csv --fit E,precurvature,lengths,mass,offsets \\
      --out fitted.json --residuals residuals.csv --pretty

Exit codes: 0 fitted; 1 a solve failed, the data cannot identify a parameter,
or no convergence; 2 bad arguments, robot or data file.";

/// Arguments of `pcr calibrate`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["data", "synthesize"])))]
pub struct CalibrateArgs {
    /// The measured samples: CSV with header q1..q6,x,y,z,roll,pitch,yaw, optionally then fx,fy,fz,mx,my,mz (rad or m, m, rad, N, N.m).
    #[arg(long, value_name = "FILE.csv")]
    pub data: Option<PathBuf>,
    /// The parameters to fit: comma-separated groups of E, precurvature, lengths, mass, offsets.
    #[arg(long, value_name = "GROUPS", required_unless_present = "synthesize")]
    pub fit: Option<String>,
    /// Standard deviations of the measured position (m) and orientation (rad) [default: 1e-4,1e-3].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>)]
    pub std: Option<[f64; 2]>,
    /// Write the fitted robot description (JSON, for --robot) to this file.
    #[arg(long, value_name = "FILE.json", conflicts_with = "synthesize")]
    pub out: Option<PathBuf>,
    /// Write each sample's pose errors before and after the fit (CSV, m and rad) to this file.
    #[arg(long, value_name = "FILE.csv", conflicts_with = "synthesize")]
    pub residuals: Option<PathBuf>,
    /// Levenberg-Marquardt iteration limit.
    #[arg(long, value_name = "N", default_value_t = 50)]
    pub max_iterations: u32,
    /// Smallest accepted relative eigenvalue of the normalised information matrix.
    #[arg(long, value_name = "R", value_parser = parse_number, default_value_t = 1e-8)]
    pub identifiability: f64,
    /// Pretty-print the JSON report.
    #[arg(long)]
    pub pretty: bool,
    /// Write N synthetic samples of the --robot robot (the truth) as CSV to stdout instead of fitting.
    #[arg(long, value_name = "N", conflicts_with_all = ["data", "fit"])]
    pub synthesize: Option<usize>,
    /// Synthesis: half-widths of the uniform spread of the position (m) and of roll, pitch, yaw (rad) about home [default: 0.02,0.1].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub spread: Option<[f64; 2]>,
    /// Synthesis: half-widths of the uniform spread of each applied force (N) and moment (N.m) component [default: 0,0].
    #[arg(long, value_name = "N,NM", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub load: Option<[f64; 2]>,
    /// Synthesis: standard deviations of the noise on the position (m) and orientation (rad) [default: 1e-4,1e-3].
    #[arg(long, value_name = "M,RAD", value_parser = parse_vec::<2>, requires = "synthesize")]
    pub noise: Option<[f64; 2]>,
    /// Synthesis: the true actuator offsets (rad or m; the CSV holds q_true - offset) [default: 0].
    #[arg(long, value_name = "O1,...,O6", value_parser = parse_vec::<6>, allow_hyphen_values = true, requires = "synthesize")]
    pub offsets: Option<[f64; 6]>,
    /// Synthesis: seed of the random draws.
    #[arg(long, value_name = "S", default_value_t = 1, requires = "synthesize")]
    pub seed: u64,
}

/// `pcr calibrate`.
pub fn run(args: &CalibrateArgs, robot: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(robot, None, false, None)?;
    let mut model = Model::new(robot.description().clone());
    if let Some(n) = args.synthesize {
        if let Some(o) = args.offsets {
            model.offsets = o;
        }
        return synthesize_csv(&model, n, args);
    }
    let data = args
        .data
        .as_deref()
        .ok_or_else(|| Failure::Usage("--data is required".into()))?;
    let fit = args.fit.as_deref().unwrap_or_default();
    let groups = Group::parse_list(fit).map_err(|e| Failure::Usage(format!("--fit: {e}")))?;
    let samples = read(data)?;
    let [position, rotation] = args.std.unwrap_or([1e-4, 1e-3]);
    let options = Options {
        weights: Weights { position, rotation },
        max_iterations: args.max_iterations,
        identifiability: args.identifiability,
        ..Options::default()
    };
    let fit = calibrate(&model, &groups, &samples, &options).map_err(|e| match e {
        CalibrationError::Solve { .. }
        | CalibrationError::Unidentifiable { .. }
        | CalibrationError::Synthesis { .. } => Failure::Run(format!("calibrate: {e}")),
        _ => Failure::Usage(format!("calibrate: {e}")),
    })?;
    if let Some(path) = &args.out {
        let text = serde_json::to_string_pretty(&fit.model.description)
            .map_err(|e| Failure::Run(format!("serialising the fitted robot: {e}")))?;
        std::fs::write(path, text + "\n")
            .map_err(|e| Failure::Run(format!("writing {}: {e}", path.display())))?;
    }
    if let Some(path) = &args.residuals {
        write_residuals(path, &fit)?;
    }
    print_json(&report(&fit, &samples, &options, args), args.pretty)?;
    if !fit.converged {
        eprintln!(
            "pcr calibrate: no convergence after {} iterations (the Gauss-Newton step still lowers the cost by 1e-6 or more)",
            fit.iterations
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// The JSON report of `fit`.
fn report(
    fit: &Calibration,
    samples: &[Sample],
    options: &Options,
    args: &CalibrateArgs,
) -> serde_json::Value {
    let units: Vec<&str> = fit
        .model
        .description
        .legs
        .iter()
        .map(|l| l.base.joint.actuator_unit())
        .collect();
    json!({
        "robot": fit.model.description.name,
        "samples": samples.len(),
        "std": { "position_m": options.weights.position, "rotation_rad": options.weights.rotation },
        "parameters": fit.estimates,
        "correlation": fit.correlation,
        "offsets": { "values": fit.model.offsets, "units": units },
        "before": ErrorSummary::of(&fit.before),
        "after": ErrorSummary::of(&fit.after),
        "cost_before": fit.cost_before,
        "cost_after": fit.cost_after,
        "residual_variance": fit.residual_variance,
        "dof": fit.dof,
        "min_relative_eigenvalue": fit.min_relative_eigenvalue,
        "iterations": fit.iterations,
        "converged": fit.converged,
        "fitted_robot": args.out.as_ref().map(|p| p.display().to_string()),
        "residuals_file": args.residuals.as_ref().map(|p| p.display().to_string()),
    })
}

/// The header of the samples CSV, without and with the wrench columns.
fn header(with_wrench: bool) -> Vec<&'static str> {
    let mut h: Vec<&str> = Q_COLUMNS.iter().chain(&POSE_COLUMNS).copied().collect();
    if with_wrench {
        h.extend(WRENCH_COLUMNS);
    }
    h
}

/// Read the samples of `path` (header of [`header`], case-insensitive).
fn read(path: &Path) -> Result<Vec<Sample>, Failure> {
    let shown = path.display();
    let usage = |m: String| Failure::Usage(format!("{shown}: {m}"));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| usage(e.to_string()))?;
    let names: Vec<String> = reader
        .headers()
        .map_err(|e| usage(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let same = |h: &[&str]| {
        h.len() == names.len() && h.iter().zip(&names).all(|(a, b)| a.eq_ignore_ascii_case(b))
    };
    let with_wrench = if same(&header(false)) {
        false
    } else if same(&header(true)) {
        true
    } else {
        return Err(usage(format!(
            "header must be `{}` optionally followed by `{}`, found `{}`",
            header(false).join(","),
            WRENCH_COLUMNS.join(","),
            names.join(",")
        )));
    };
    let mut samples = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| usage(e.to_string()))?;
        let line = record.position().map_or(0, |p| p.line());
        let mut v = [0.0; 18];
        for (k, (slot, field)) in v.iter_mut().zip(record.iter()).enumerate() {
            *slot = parse_number(field)
                .map_err(|e| usage(format!("line {line}, column `{}`: {e}", names[k])))?;
        }
        let vec3 = |k: usize| Vector3::new(v[k], v[k + 1], v[k + 2]);
        samples.push(Sample {
            q: std::array::from_fn(|i| v[i]),
            pose: Pose::from_rpy(vec3(6), vec3(9)),
            wrench: if with_wrench {
                Wrench::new(vec3(12), vec3(15))
            } else {
                Wrench::default()
            },
        });
    }
    if samples.is_empty() {
        return Err(usage("no samples".into()));
    }
    Ok(samples)
}

/// `--synthesize N`: the samples of `truth` as CSV on stdout.
fn synthesize_csv(truth: &Model, n: usize, args: &CalibrateArgs) -> Result<ExitCode, Failure> {
    let [position_spread, rotation_spread] = args.spread.unwrap_or([0.02, 0.1]);
    let [force_spread, moment_spread] = args.load.unwrap_or([0.0, 0.0]);
    let [position, rotation] = args.noise.unwrap_or([1e-4, 1e-3]);
    let spec = Synthesis {
        samples: n,
        position_spread,
        rotation_spread,
        force_spread,
        moment_spread,
        noise: Weights { position, rotation },
        seed: args.seed,
    };
    let samples = synthesize(truth, &spec).map_err(|e| match e {
        CalibrationError::Synthesis { .. } => Failure::Run(format!("synthesize: {e}")),
        _ => Failure::Usage(format!("synthesize: {e}")),
    })?;
    let mut out = csv::Writer::from_writer(std::io::stdout().lock());
    let csv_err = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(e) => Failure::from(e),
        other => Failure::Run(format!("writing CSV: {other:?}")),
    };
    out.write_record(header(true)).map_err(csv_err)?;
    for s in &samples {
        let rpy = s.pose.rpy();
        let row =
            s.q.iter()
                .chain(s.pose.position.iter())
                .chain(rpy.iter())
                .chain(s.wrench.force.iter())
                .chain(s.wrench.moment.iter())
                .map(|v| ryu::Buffer::new().format(*v).to_owned());
        out.write_record(row).map_err(csv_err)?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// Each sample's errors before and after, as CSV in `path`.
fn write_residuals(path: &Path, fit: &Calibration) -> Result<(), Failure> {
    let fail = |e: std::io::Error| Failure::Run(format!("writing {}: {e}", path.display()));
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(fail)?);
    let mut head = vec!["sample".to_owned()];
    for when in ["before", "after"] {
        for c in ["dx", "dy", "dz", "rx", "ry", "rz"] {
            head.push(format!("{when}_{c}"));
        }
    }
    writeln!(f, "{}", head.join(",")).map_err(fail)?;
    let cells = |e: &PoseError| {
        e.position
            .iter()
            .chain(&e.rotation)
            .map(|v| ryu::Buffer::new().format(*v).to_owned())
            .collect::<Vec<_>>()
            .join(",")
    };
    for (k, (b, a)) in fit.before.iter().zip(&fit.after).enumerate() {
        writeln!(f, "{},{},{}", k + 1, cells(b), cells(a)).map_err(fail)?;
    }
    f.flush().map_err(fail)
}
