//! `pcr wrench`: the external wrench on the platform from the actuator
//! coordinates and the measured efforts (`pcr_fmu::estimation::wrench`),
//! one sample as JSON or a CSV of samples (warm-started) as CSV.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use pcr_fmu::estimation::wrench::{
    sensed_values, SensingError, WrenchEstimate, WrenchSensor, SENSED,
};
use pcr_fmu::solver::outputs::{self, Kind, Source, OUTPUTS};
use pcr_fmu::LEGS;
use serde_json::{Map, Value};

use crate::args::{Switch, WrenchArgs};
use crate::batch::{csv_line, NumberTable};
use crate::output::{print_json, push_number, Outputs, MESSAGE};
use crate::problem::{robot_from, Failure};

/// One sample: coordinates, efforts, standard deviations, line.
struct Sample {
    q: [f64; LEGS],
    tau: [f64; LEGS],
    tau_std: Option<[f64; LEGS]>,
    line: u64,
}

/// `pcr wrench`.
pub fn run(args: &WrenchArgs, spec: Option<&str>) -> Result<ExitCode, Failure> {
    let robot = robot_from(spec, args.platform_mass, false, args.accuracy)?;
    let mut sensor = WrenchSensor::new(robot);
    if args.checks == Switch::Off {
        sensor
            .forward_solver()
            .set_checks(pcr_fmu::solver::Checks::NONE);
    }
    if let Some(path) = &args.samples {
        let samples = read(path, args.tau_std)?;
        return batch(&mut sensor, &samples);
    }
    let (q, tau) = match (args.q, args.tau) {
        (Some(q), Some(tau)) => (q, tau),
        _ => return Err(Failure::Usage("--q needs --tau".into())),
    };
    let ending = sensor.sense(&q, &tau, args.tau_std.as_ref()).copied();
    print_json(&json(ending.as_ref()), args.pretty)?;
    match ending {
        Ok(_) => Ok(ExitCode::SUCCESS),
        Err(e) if e.is_convergence_failure() => Err(Failure::Run(format!("wrench failed: {e}"))),
        Err(e) => Err(Failure::Usage(format!("wrench: {e}"))),
    }
}

/// Whether the solver output `o` is written (the solver's own `converged`
/// and `failure` give way to those of sensing).
fn shown(o: &outputs::Output) -> bool {
    !matches!(o.source, Source::Ending(_))
}

fn scalar(kind: Kind, x: f64) -> Value {
    match kind {
        _ if x.is_nan() => Value::Null,
        Kind::Real => Value::from(x + 0.0),
        Kind::Integer | Kind::Enumeration => Value::from(x as i64),
        Kind::Boolean => Value::Bool(x != 0.0),
    }
}

fn array(kind: Kind, dims: &[usize], xs: &[f64]) -> Value {
    match dims {
        [] => scalar(kind, xs[0]),
        [_] => xs.iter().map(|&x| scalar(kind, x)).collect(),
        [_, n] => xs
            .chunks(*n)
            .map(|row| Value::Array(row.iter().map(|&x| scalar(kind, x)).collect()))
            .collect(),
        _ => unreachable!("at most two dimensions"),
    }
}

/// The JSON object of one sensing.
fn json(ending: Result<&WrenchEstimate, &SensingError>) -> Value {
    let mut m = Map::new();
    let solution = match ending {
        Ok(e) => Outputs::of(&e.solution).values().to_vec(),
        Err(_) => vec![f64::NAN; outputs::LEN],
    };
    let mut at = 0;
    for o in OUTPUTS {
        if shown(o) {
            m.insert(
                o.name.into(),
                array(o.kind, o.dims, &solution[at..at + o.len()]),
            );
        }
        at += o.len();
    }
    let sensed = sensed_values(ending);
    let mut at = 0;
    for s in SENSED {
        m.insert(
            s.name.into(),
            array(s.kind, s.dims, &sensed[at..at + s.len()]),
        );
        at += s.len();
    }
    if let Err(e) = ending {
        m.insert(MESSAGE.into(), Value::from(e.to_string()));
    }
    Value::Object(m)
}

/// The CSV header of a batch.
fn header() -> Vec<String> {
    let mut h: Vec<String> = OUTPUTS
        .iter()
        .filter(|o| shown(o))
        .flat_map(|o| (0..o.len()).map(|k| o.element_name(k)))
        .collect();
    h.extend(
        SENSED
            .iter()
            .flat_map(|s| (0..s.len()).map(|k| s.element_name(k))),
    );
    h.push(MESSAGE.into());
    h
}

fn push_values(out: &mut Vec<u8>, kind: Kind, xs: &[f64]) {
    for &x in xs {
        match kind {
            _ if x.is_nan() => {}
            Kind::Real => push_number(out, x),
            _ => out.extend_from_slice(itoa::Buffer::new().format(x as i64).as_bytes()),
        }
        out.push(b',');
    }
}

/// One CSV line of a sensing.
fn csv_row(ending: Result<&WrenchEstimate, &SensingError>) -> Result<Vec<u8>, Failure> {
    let mut out = Vec::with_capacity(4096);
    let solution = match ending {
        Ok(e) => Outputs::of(&e.solution).values().to_vec(),
        Err(_) => vec![f64::NAN; outputs::LEN],
    };
    let mut at = 0;
    for o in OUTPUTS {
        if shown(o) {
            push_values(&mut out, o.kind, &solution[at..at + o.len()]);
        }
        at += o.len();
    }
    let sensed = sensed_values(ending);
    let mut at = 0;
    for s in SENSED {
        push_values(&mut out, s.kind, &sensed[at..at + s.len()]);
        at += s.len();
    }
    match ending {
        Ok(_) => out.push(b'\n'),
        Err(e) => out.extend_from_slice(&csv_line(&[e.to_string()])?),
    }
    Ok(out)
}

/// Read the samples of `path`; rows without standard deviations get
/// `tau_std`.
fn read(path: &Path, tau_std: Option<[f64; LEGS]>) -> Result<Vec<Sample>, Failure> {
    let mut table = NumberTable::open(path)?;
    let written = table.names.join(",");
    let names: Vec<String> = table.names.iter().map(|n| n.to_ascii_lowercase()).collect();
    let usage = |m: String| Failure::Usage(format!("{}: {m}", path.display()));
    let expected = |stems: &[&str]| -> Vec<String> {
        stems
            .iter()
            .flat_map(|s| (1..=LEGS).map(move |i| format!("{s}{i}")))
            .collect()
    };
    let with_std = if names == expected(&["q", "tau"]) {
        false
    } else if names == expected(&["q", "tau", "tau_std"]) {
        if tau_std.is_some() {
            return Err(usage(
                "--tau-std cannot be combined with tau_std columns in the file".into(),
            ));
        }
        true
    } else {
        return Err(usage(format!(
            "header must be `q1,...,q6,tau1,...,tau6` optionally followed by \
             `tau_std1,...,tau_std6`, found `{}`",
            written
        )));
    };
    let mut rows = Vec::new();
    for (line, v) in table.rows::<{ 3 * LEGS }>()? {
        let six = |at: usize| -> [f64; LEGS] { std::array::from_fn(|i| v[at + i]) };
        rows.push(Sample {
            q: six(0),
            tau: six(LEGS),
            tau_std: if with_std {
                Some(six(2 * LEGS))
            } else {
                tau_std
            },
            line,
        });
    }
    Ok(rows)
}

/// Sense every sample in order (warm), writing CSV to stdout.
fn batch(sensor: &mut WrenchSensor, samples: &[Sample]) -> Result<ExitCode, Failure> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(&csv_line(&header())?)?;
    let mut failed = 0;
    for (k, s) in samples.iter().enumerate() {
        let ending = sensor.sense(&s.q, &s.tau, s.tau_std.as_ref()).copied();
        if let Err(e) = &ending {
            failed += 1;
            eprintln!("pcr wrench: row {} (line {}) failed: {e}", k + 1, s.line);
        }
        out.write_all(&csv_row(ending.as_ref())?)?;
    }
    out.flush()?;
    if failed > 0 {
        eprintln!(
            "pcr wrench: {failed} of {} rows did not converge",
            samples.len()
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
