//! Batch mode on several threads (`--jobs N`) with the serial run's
//! results: the same branch in every row and every output within 1e-9.
//!
//! The serial run (`batch::run`) solves each row warm from the last
//! converged one, so a row's answer depends on the path that led to it (the
//! branch, the automatic grid, the reused Newton matrix). Here the rows are
//! split into contiguous chunks ([`chunks`]: [`CHUNKS_PER_JOB`] per thread,
//! so that a thread slowed down by other load does not hold up the rest),
//! and N worker threads take them in order:
//!
//! 1. **Workers.** For chunk j > 0 a worker starts a fresh solver
//!    ([`Track`]) cold [`WARMUP`] rows before the chunk and solves those rows
//!    only to pick up the warm path (their outputs are dropped), then solves
//!    the chunk in order, warm from its own previous row, and formats each
//!    CSV line. Chunk 0 is the serial run's own start.
//! 2. **Seams, in order (main thread, while the workers go on).** The track
//!    that ends chunk j−1 on the serial path goes on into chunk j, row by
//!    row, and each of its rows replaces the worker's. It stops once
//!    [`SYNC_ROWS`] rows in a row agree with the worker's: both converged,
//!    the same grid before and after, the same flags (`stable`,
//!    `branch_changed`), and every output within [`SYNC_TOLERANCE`]
//!    (relative, absolute below 1; the stiffness `K` and the stability
//!    margin relative to the largest entry of `K`; `iterations` and
//!    `residual_norm` describe the Newton path and are not compared). From
//!    there on the worker's rows are kept and its track continues the
//!    serial path on the same branch and grid (the two differ only by what
//!    the solver tolerance leaves open). If no such
//!    rows come (a cold start lands on another branch than the serial path,
//!    or on another grid), the continuation solves the whole chunk j
//!    serially and carries on into chunk j+1 itself. A chunk is written to
//!    stdout as soon as its seam is done.
//!
//! Rows that fail are written and reported exactly as in the serial run:
//! the last good values of the serial path, `converged = 0`, their reason on
//! stderr in row order, exit code 1. Costs: about [`WARMUP`] extra solves
//! per chunk in parallel and [`SYNC_ROWS`] in series; the worst case (no
//! chunk ever agrees) is the serial time plus the parallel phase.

use std::io::Write;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::thread;

use crate::batch::{csv_header_line, Row, Solved, Track};
use crate::output::{Columns, Outputs};
use crate::problem::{Failure, Solver};
use crate::progress::Progress;

/// Rows a worker solves before its chunk to pick up the warm path.
pub const WARMUP: usize = 8;
/// Consecutive agreeing rows after which a worker's chunk is kept.
pub const SYNC_ROWS: usize = 4;
/// Agreement of two rows: `|a − b| ≤ SYNC_TOLERANCE · max(1, |a|, |b|)`
/// for every output (`K` and the stability margin relative to the largest
/// entry of `K`). Two warm tracks on the same branch and grid differ by
/// what the Newton tolerance leaves open: at the default 1e-10 up to about
/// 8e-10 along the paper's helix, and 1.1e-9 in `f_leg` where one track
/// reuses its Newton matrix while its residual creeps up to the tolerance;
/// that does not grow from row to row, since every solve converges on its
/// own. Rows that differ more are not taken as agreeing, and the serial
/// path goes on.
pub const SYNC_TOLERANCE: f64 = 1e-9;
/// Chunks per thread.
pub const CHUNKS_PER_JOB: usize = 8;
/// No chunk is shorter than this: a smaller batch has fewer chunks.
pub const MIN_CHUNK: usize = 2 * (WARMUP + SYNC_ROWS);

/// Number of chunks for `rows` rows on `jobs` threads: [`CHUNKS_PER_JOB`]
/// per thread, each at least [`MIN_CHUNK`] rows; 1 (the serial run) for
/// one job or a small batch.
pub fn chunks(rows: usize, jobs: usize) -> usize {
    if jobs <= 1 {
        return 1;
    }
    (jobs * CHUNKS_PER_JOB).min(rows / MIN_CHUNK).max(1)
}

/// A row with its CSV line, ready to be written.
struct Done {
    solved: Solved,
    line: Vec<u8>,
}

impl Done {
    fn of(solved: Solved, columns: &Columns) -> Result<Self, Failure> {
        let mut line = Vec::with_capacity(4096);
        solved.outputs.write_csv(columns, &mut line)?;
        Ok(Self { solved, line })
    }
}

/// A worker's chunk: its rows, and its track after the last of them.
struct Chunk {
    rows: Vec<Done>,
    track: Track,
}

/// What the workers share.
struct Work<'a> {
    solver: &'a Solver,
    rows: &'a [Row],
    cold: bool,
    /// The outputs written.
    columns: &'a Columns,
    /// Start row of each chunk, then the number of rows.
    bounds: Vec<usize>,
    /// The next chunk to take.
    next: AtomicUsize,
    /// Set when the output failed: the workers stop.
    stop: AtomicBool,
    progress: &'a Progress,
}

/// Solve `rows` on `jobs` threads (see the module docs; [`chunks`] must be
/// at least 2) and write the CSV of `columns` to `out`. Returns the number of rows that
/// did not converge; their reasons go to stderr.
pub fn run(
    solver: &Solver,
    rows: &[Row],
    cold: bool,
    jobs: usize,
    columns: &Columns,
    out: impl Write,
    progress: &Progress,
) -> Result<usize, Failure> {
    let n = chunks(rows.len(), jobs);
    let work = Work {
        solver,
        rows,
        cold,
        columns,
        bounds: (0..=n).map(|j| j * rows.len() / n).collect(),
        next: AtomicUsize::new(0),
        stop: AtomicBool::new(false),
        progress,
    };
    let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
    out.write_all(&csv_header_line(columns)?)?;
    let mut seams = Seams {
        track: None,
        failed: 0,
        columns: column_kinds(),
    };
    thread::scope(|s| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..jobs.min(n) {
            let tx = tx.clone();
            let work = &work;
            s.spawn(move || work.take_chunks(&tx));
        }
        drop(tx);
        let written = seams.write_in_order(&work, rx, &mut out);
        if written.is_err() {
            work.stop.store(true, Ordering::Relaxed);
        }
        written
    })?;
    out.flush()?;
    Ok(seams.failed)
}

impl Work<'_> {
    /// A worker: take the next chunk until none are left, send each solved
    /// chunk with its index.
    fn take_chunks(&self, tx: &mpsc::Sender<(usize, Result<Chunk, Failure>)>) {
        while !self.stop.load(Ordering::Relaxed) {
            let j = self.next.fetch_add(1, Ordering::Relaxed);
            if j + 1 >= self.bounds.len() {
                return;
            }
            if tx.send((j, self.solve_chunk(j))).is_err() {
                return;
            }
        }
    }

    /// Warm up on the [`WARMUP`] rows before chunk `j` (from a cold start),
    /// then solve the chunk's rows in order.
    fn solve_chunk(&self, j: usize) -> Result<Chunk, Failure> {
        let (start, end) = (self.bounds[j], self.bounds[j + 1]);
        let mut track = Track::new(self.solver.clone());
        for k in start.saturating_sub(WARMUP)..start {
            track.step(k, &self.rows[k], self.cold);
        }
        let mut rows = Vec::with_capacity(end - start);
        for k in start..end {
            if self.stop.load(Ordering::Relaxed) {
                return Err(Failure::Closed);
            }
            rows.push(Done::of(
                track.step(k, &self.rows[k], self.cold),
                self.columns,
            )?);
            self.progress.inc();
        }
        Ok(Chunk { rows, track })
    }
}

/// The main thread's part: the seams and the output, chunk by chunk.
struct Seams {
    /// The serial path's track at the end of the last written chunk.
    track: Option<Track>,
    /// Rows written that did not converge.
    failed: usize,
    /// How the columns are compared.
    columns: Vec<Column>,
}

impl Seams {
    /// Receive the solved chunks and write them in order, each once its
    /// seam with the one before is done.
    fn write_in_order(
        &mut self,
        work: &Work,
        rx: mpsc::Receiver<(usize, Result<Chunk, Failure>)>,
        out: &mut impl Write,
    ) -> Result<(), Failure> {
        let n = work.bounds.len() - 1;
        let mut pending: Vec<Option<Chunk>> = (0..n).map(|_| None).collect();
        let mut written = 0;
        for (j, chunk) in rx {
            pending[j] = Some(chunk?);
            while let Some(chunk) = pending.get_mut(written).and_then(Option::take) {
                self.write_chunk(work, written, chunk, out)?;
                written += 1;
            }
        }
        Ok(())
    }

    /// Continue the serial path into chunk `j` until it agrees with the
    /// worker's rows (see the module docs), then write the chunk.
    fn write_chunk(
        &mut self,
        work: &Work,
        j: usize,
        chunk: Chunk,
        out: &mut impl Write,
    ) -> Result<(), Failure> {
        let Chunk { mut rows, track } = chunk;
        let start = work.bounds[j];
        match self.track.as_mut() {
            None => self.track = Some(track),
            Some(serial) => {
                let mut agreed = 0;
                for (i, slot) in rows.iter_mut().enumerate() {
                    if agreed == SYNC_ROWS {
                        break;
                    }
                    if i == SYNC_ROWS + 1 && agreed == 0 {
                        work.progress
                            .set_message(format!("(continuing chunk {} in order)", j + 1));
                    }
                    let k = start + i;
                    let solved = serial.step(k, &work.rows[k], work.cold);
                    agreed = if agree(&self.columns, &solved, &slot.solved) {
                        agreed + 1
                    } else {
                        0
                    };
                    *slot = Done::of(solved, work.columns)?;
                }
                if agreed == SYNC_ROWS {
                    self.track = Some(track);
                }
                work.progress.set_message(String::new());
            }
        }
        for done in &rows {
            for m in &done.solved.messages {
                work.progress.eprintln(m);
            }
            self.failed += usize::from(done.solved.failed);
            out.write_all(&done.line)?;
        }
        Ok(())
    }
}

/// How a column counts when two solves of a row are compared.
#[derive(Clone, Copy, PartialEq)]
enum Column {
    /// `iterations`, `residual_norm`: the Newton path, not the answer.
    Path,
    /// An entry of the stiffness `K`, or the stability margin (an
    /// eigenvalue of it): relative to the row's largest entry of `K`.
    Stiffness,
    /// Any other output (flags included): relative, absolute below 1.
    Answer,
}

/// The [`Column`] kinds of the CSV columns, in order.
fn column_kinds() -> Vec<Column> {
    Outputs::csv_header(&Columns::all())
        .iter()
        .map(|name| match name.as_str() {
            "iterations" | "residual_norm" => Column::Path,
            n if n.starts_with("K[") || n == "stability_margin" => Column::Stiffness,
            _ => Column::Answer,
        })
        .collect()
}

/// Two solves of the same row agree: both converged, on the same grid
/// before and after, and every output but the Newton path's within
/// [`SYNC_TOLERANCE`] ([`Column`]; the flags must be equal).
fn agree(columns: &[Column], a: &Solved, b: &Solved) -> bool {
    if a.failed || b.failed || a.grid != b.grid {
        return false;
    }
    let (x, y) = (a.outputs.values(), b.outputs.values());
    let stiffness = columns
        .iter()
        .zip(x)
        .filter(|(c, _)| **c == Column::Stiffness)
        .fold(1f64, |m, (_, v)| m.max(v.abs()));
    columns
        .iter()
        .zip(x.iter().zip(y))
        .all(|(c, (&p, &q))| match c {
            Column::Path => true,
            Column::Stiffness => close(p / stiffness, q / stiffness, SYNC_TOLERANCE),
            Column::Answer => close(p, q, SYNC_TOLERANCE),
        })
}

/// `|a − b| ≤ tol · max(1, |a|, |b|)`; two NaNs are equal.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_are_per_job_and_not_too_short() {
        assert_eq!(chunks(100_000, 1), 1);
        assert_eq!(chunks(0, 4), 1);
        assert_eq!(chunks(2 * MIN_CHUNK - 1, 4), 1);
        assert_eq!(chunks(2 * MIN_CHUNK, 4), 2);
        assert_eq!(chunks(20_000, 2), 2 * CHUNKS_PER_JOB);
        assert_eq!(chunks(240, 2), 240 / MIN_CHUNK);
        assert_eq!(chunks(10_000, 3), 3 * CHUNKS_PER_JOB);
    }

    #[test]
    fn closeness_is_relative_above_one() {
        assert!(close(1e3, 1e3 + 5e-8, 1e-10));
        assert!(!close(1e3, 1e3 + 2e-7, 1e-10));
        assert!(close(1e-3, 1e-3 + 5e-11, 1e-10));
        assert!(!close(0.0, 2e-10, 1e-10));
        assert!(close(f64::NAN, f64::NAN, 1e-10));
        assert!(!close(f64::NAN, 0.0, 1e-10));
    }
}
