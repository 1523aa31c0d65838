//! Batch mode: read the input CSV (all of it, so that a bad file is a usage
//! error before anything is solved), solve the rows in order, write one CSV
//! row of outputs per input row. This is the serial run (`--jobs 1`);
//! `jobs.rs` splits the rows over threads with the same results.

use std::io::Write;
use std::path::Path;

use nalgebra::Vector3;
use pcr_fmu::Wrench;

use crate::args::parse_number;
use crate::output::{Columns, Outputs};
use crate::problem::{Failure, Solver};
use crate::progress::Progress;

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
    let mut table = NumberTable::open(path)?;
    let usage = |m: String| table.usage(m);
    let names: Vec<&str> = table.names.iter().map(String::as_str).collect();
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
    for (line, values) in table.rows::<12>()? {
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

/// A CSV file of numbers under a header line, fields trimmed; its
/// messages name the file.
pub(crate) struct NumberTable {
    reader: csv::Reader<std::fs::File>,
    /// The header's column names, as written.
    pub names: Vec<String>,
    shown: String,
}

impl NumberTable {
    /// Open `path` and read its header.
    pub fn open(path: &Path) -> Result<Self, Failure> {
        let shown = path.display().to_string();
        let usage = |m: String| Failure::Usage(format!("{shown}: {m}"));
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| usage(e.to_string()))?;
        let names = reader
            .headers()
            .map_err(|e| usage(e.to_string()))?
            .iter()
            .map(str::to_owned)
            .collect();
        Ok(Self {
            reader,
            names,
            shown,
        })
    }

    /// A usage failure about this file.
    pub fn usage(&self, message: String) -> Failure {
        Failure::Usage(format!("{}: {message}", self.shown))
    }

    /// Every record with its line number, its fields parsed as numbers
    /// into the first of `N` values (the rest 0); a field that is no
    /// number fails with its line and column.
    pub fn rows<const N: usize>(&mut self) -> Result<Vec<(u64, [f64; N])>, Failure> {
        let mut rows = Vec::new();
        for record in self.reader.records() {
            let record = record.map_err(|e| Failure::Usage(format!("{}: {e}", self.shown)))?;
            let line = record.position().map_or(0, |p| p.line());
            let mut values = [0.0; N];
            for (k, (slot, field)) in values.iter_mut().zip(record.iter()).enumerate() {
                *slot = parse_number(field).map_err(|e| {
                    Failure::Usage(format!(
                        "{}: line {line}, column `{}`: {e}",
                        self.shown, self.names[k]
                    ))
                })?;
            }
            rows.push((line, values));
        }
        Ok(rows)
    }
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

/// One solved row: its outputs, its lines for stderr (warnings or the
/// reason of the failure), and the automatic grid state it leaves.
pub struct Solved {
    /// The CSV outputs of the row (empty but for the failure if it failed).
    pub outputs: Outputs,
    /// Lines for stderr, without the trailing newline.
    pub messages: Vec<String>,
    /// The row did not converge.
    pub failed: bool,
    /// Rod steps of the row's solution (0 if it failed) and of the grid
    /// the next solve starts on.
    pub grid: (u32, u32),
}

/// A solver walking through rows in order, with its warm state.
#[derive(Clone)]
pub struct Track {
    solver: Solver,
}

impl Track {
    /// A track that starts cold (no warm state).
    pub fn new(solver: Solver) -> Self {
        Self { solver }
    }

    /// Solve `row`, the `k`-th (0-based) of the file: warm from the last
    /// converged row of this track, or cold if `cold`.
    pub fn step(&mut self, k: usize, row: &Row, cold: bool) -> Solved {
        let name = self.solver.name();
        let mut messages = Vec::new();
        let limits = self.solver.robot().legs().map(|l| l.limits);
        let (outputs, failed, steps) = match self.solver.solve(&row.input, &row.wrench, cold) {
            Ok(sol) => {
                for w in crate::output::warnings(&limits, sol) {
                    messages.push(format!(
                        "pcr {name}: warning: row {} (line {}): {w}",
                        k + 1,
                        row.line
                    ));
                }
                let o = Outputs::of(sol);
                (o, false, sol.quality.rod_steps)
            }
            Err(e) => {
                messages.push(format!(
                    "pcr {name}: row {} (line {}) failed: {e}",
                    k + 1,
                    row.line
                ));
                (Outputs::failed(&e), true, 0)
            }
        };
        Solved {
            outputs,
            messages,
            failed,
            grid: (steps, self.solver.rod_steps()),
        }
    }
}

/// Map a CSV writer error to a [`Failure`] (a broken pipe stays
/// [`Failure::Closed`]).
pub fn csv_failure(e: csv::Error) -> Failure {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => Failure::from(e),
        other => Failure::Run(format!("writing stdout: {other:?}")),
    }
}

/// The CSV header line (with its newline) of the batch output of `columns`.
pub fn csv_header_line(columns: &Columns) -> Result<Vec<u8>, Failure> {
    csv_line(&Outputs::csv_header(columns))
}

/// One CSV line (with its newline) of `fields`, quoted as the CSV writer
/// of [`run`] quotes it.
pub fn csv_line(fields: &[String]) -> Result<Vec<u8>, Failure> {
    let mut w = csv::WriterBuilder::new()
        .buffer_capacity(4096)
        .from_writer(Vec::with_capacity(4096));
    w.write_record(fields).map_err(csv_failure)?;
    w.into_inner()
        .map_err(|e| Failure::Run(format!("formatting a CSV row: {e}")))
}

/// Solve `rows` in order on one thread (warm, or every row cold if `cold`)
/// and write the CSV of `columns` to `out` as the rows are solved. Returns the number of
/// rows that did not converge; their reasons go to stderr (through
/// `progress`, so that a visible bar is not torn).
pub fn run(
    solver: Solver,
    rows: &[Row],
    cold: bool,
    columns: &Columns,
    out: impl Write,
    progress: &Progress,
) -> Result<usize, Failure> {
    let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
    out.write_all(&csv_header_line(columns)?)?;
    let mut track = Track::new(solver);
    let mut failed = 0;
    let mut line = Vec::with_capacity(4096);
    for (k, row) in rows.iter().enumerate() {
        let solved = track.step(k, row, cold);
        for m in &solved.messages {
            progress.eprintln(m);
        }
        failed += usize::from(solved.failed);
        line.clear();
        solved.outputs.write_csv(columns, &mut line)?;
        out.write_all(&line)?;
        progress.inc();
    }
    out.flush()?;
    Ok(failed)
}
