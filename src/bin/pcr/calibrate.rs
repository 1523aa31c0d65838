//! `pcr calibrate`: fit model parameters to measured samples
//! ([`pcr_fmu::estimation::calibration`]), or write synthetic samples with
//! `--synthesize N`.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use nalgebra::Vector3;
use pcr_fmu::estimation::calibration::{
    calibrate, synthesize, Calibration, CalibrationError, ErrorSummary, Group, Model, Options,
    PoseError, Sample, Synthesis, Weights,
};
use pcr_fmu::{Pose, Wrench};
use serde_json::json;

use crate::args::CalibrateArgs;
use crate::batch::{NumberTable, POSE_COLUMNS, Q_COLUMNS, WRENCH_COLUMNS};
use crate::output::print_json;
use crate::problem::{robot_from, Failure};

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
    let mut table = NumberTable::open(path)?;
    let names = table.names.clone();
    let same = |h: &[&str]| {
        h.len() == names.len() && h.iter().zip(&names).all(|(a, b)| a.eq_ignore_ascii_case(b))
    };
    let with_wrench = if same(&header(false)) {
        false
    } else if same(&header(true)) {
        true
    } else {
        return Err(table.usage(format!(
            "header must be `{}` optionally followed by `{}`, found `{}`",
            header(false).join(","),
            WRENCH_COLUMNS.join(","),
            names.join(",")
        )));
    };
    let mut samples = Vec::new();
    for (_, v) in table.rows::<18>()? {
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
        return Err(table.usage("no samples".into()));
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
