//! Batch mode: read the input CSV (all of it, so that a bad file is a usage
//! error before anything is solved), solve the rows in order, write one CSV
//! row of outputs per input row.

use std::io::Write;
use std::path::Path;

use nalgebra::Vector3;
use pcr_fmu::{Solution, Wrench};

use crate::args::parse_number;
use crate::output::Outputs;
use crate::problem::{failure_diagnostics, Failure, Solver};

/// Header of the pose columns of `ik --poses`.
pub const POSE_COLUMNS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
/// Header of the motor-angle columns of `fk --qs`.
pub const Q_COLUMNS: [&str; 6] = ["q1", "q2", "q3", "q4", "q5", "q6"];
/// Optional wrench columns after the six inputs: N and N·m, world frame.
pub const WRENCH_COLUMNS: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

/// One input row: the six inputs, its wrench, and its line in the file.
pub struct Row {
    /// Pose `x,y,z,roll,pitch,yaw` (m, rad) or motor angles (rad).
    pub input: [f64; 6],
    /// External wrench of this row.
    pub wrench: Wrench,
    /// 1-based line number in the input file.
    pub line: u64,
}

/// Read `path` with the header `columns` (optionally followed by the wrench
/// columns); rows without wrench columns get `default_wrench`.
/// `wrench_given` says whether `--force`/`--moment` were on the command line
/// (not allowed together with wrench columns).
pub fn read(
    path: &Path,
    columns: &[&str; 6],
    default_wrench: Wrench,
    wrench_given: bool,
) -> Result<Vec<Row>, Failure> {
    let shown = path.display();
    let usage = |m: String| Failure::Usage(format!("{shown}: {m}"));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| usage(e.to_string()))?;
    let header = reader.headers().map_err(|e| usage(e.to_string()))?.clone();
    let names: Vec<&str> = header.iter().collect();
    let with_wrench = check_header(&names, columns).ok_or_else(|| {
        usage(format!(
            "header must be `{}` optionally followed by `{}`, found `{}`",
            columns.join(","),
            WRENCH_COLUMNS.join(","),
            names.join(",")
        ))
    })?;
    if with_wrench && wrench_given {
        return Err(usage(
            "--force/--moment cannot be combined with wrench columns in the file".into(),
        ));
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| usage(e.to_string()))?;
        let line = record.position().map_or(0, |p| p.line());
        let mut values = [0.0; 12];
        for (k, (slot, field)) in values.iter_mut().zip(record.iter()).enumerate() {
            *slot = parse_number(field)
                .map_err(|e| usage(format!("line {line}, column `{}`: {e}", names[k])))?;
        }
        let wrench = if with_wrench {
            Wrench::new(
                Vector3::new(values[6], values[7], values[8]),
                Vector3::new(values[9], values[10], values[11]),
            )
        } else {
            default_wrench
        };
        let input = std::array::from_fn(|i| values[i]);
        rows.push(Row {
            input,
            wrench,
            line,
        });
    }
    Ok(rows)
}

/// `Some(with_wrench)` if `names` is `columns` or `columns` + wrench
/// columns (case-insensitive), `None` otherwise.
fn check_header(names: &[&str], columns: &[&str; 6]) -> Option<bool> {
    let same = |a: &[&str], b: &[&str]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.eq_ignore_ascii_case(y))
    };
    match names.len() {
        6 if same(names, columns) => Some(false),
        12 if same(&names[..6], columns) && same(&names[6..], &WRENCH_COLUMNS) => Some(true),
        _ => None,
    }
}

/// Solve `rows` in order (warm, or every row cold if `cold`) and write the
/// CSV to `out`. Returns the number of rows that did not converge; their
/// reasons go to stderr.
pub fn run(
    solver: &mut Solver,
    rows: &[Row],
    cold: bool,
    out: impl Write,
) -> Result<usize, Failure> {
    let io = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(e) => Failure::from(e),
        other => Failure::Run(format!("writing stdout: {other:?}")),
    };
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(Outputs::csv_header()).map_err(io)?;
    let mut last_good: Option<Solution> = None;
    let mut failed = 0;
    let name = solver.name();
    for (k, row) in rows.iter().enumerate() {
        let outputs = match solver.solve(&row.input, &row.wrench, cold) {
            Ok(sol) => {
                for w in crate::output::warnings(sol) {
                    eprintln!(
                        "pcr {name}: warning: row {} (line {}): {w}",
                        k + 1,
                        row.line
                    );
                }
                let o = Outputs::of(sol);
                last_good = Some(*sol);
                o
            }
            Err(e) => {
                failed += 1;
                eprintln!("pcr {name}: row {} (line {}) failed: {e}", k + 1, row.line);
                let (iterations, residual) = failure_diagnostics(&e);
                Outputs::failed(last_good.as_ref(), iterations, residual)
            }
        };
        writer.write_record(outputs.csv_record()).map_err(io)?;
    }
    writer.flush()?;
    Ok(failed)
}
