//! Batch mode on several threads (`--jobs N`) with the serial run's
//! results: the same branch in every row and every output within 1e-9.
//!
//! The serial run (`batch::run`) solves each row warm from the last
//! converged one, so a row's answer depends on the path that led to it (the
//! branch, the automatic grid, the reused Newton matrix). The rows are split
//! into N contiguous chunks, one thread and one solver ([`Track`]) per
//! chunk:
//!
//! 1. **In parallel.** Worker j > 0 starts cold [`WARMUP`] rows before its
//!    chunk and solves those rows only to pick up the path (their outputs
//!    are dropped), then solves its chunk in order, warm from its own
//!    previous row, and formats each CSV line. Worker 0 is the serial run
//!    of chunk 0.
//! 2. **In order, j = 1 … N−1: the seams.** The track that ends chunk j−1
//!    on the serial path (worker j−1's, or the continuation below) goes on
//!    into chunk j, row by row, and each of its rows replaces worker j's.
//!    It stops once [`SYNC_ROWS`] rows in a row agree with worker j's:
//!    both converged, the same grid before and after, the same iterations
//!    and flags (`stable`, `branch_changed`), and every other output within
//!    [`SYNC_TOLERANCE`] (relative, absolute below 1). From there on worker
//!    j's rows are kept and worker j's track is the serial path's (they only
//!    differ in roundoff below the solver tolerance). If no such rows come
//!    (a cold start lands on another branch than the serial path, or the
//!    grid differs), the continuation solves the whole chunk j serially and
//!    goes on into chunk j+1 itself.
//!
//! Rows that fail are written and reported exactly as in the serial run:
//! the last good values of the serial path, `converged = 0`, their reason on
//! stderr (all stderr lines in row order, after the solve), exit code 1.
//! Costs: about (N−1)·([`WARMUP`] + [`SYNC_ROWS`]) extra solves; the worst
//! case (no chunk ever agrees) is the serial time plus the parallel phase.

use std::io::Write;
use std::thread;

use crate::batch::{csv_header_line, csv_line, Row, Solved, Track};
use crate::problem::{Failure, Solver};
use crate::progress::Progress;

/// Rows a worker solves before its chunk to pick up the warm path.
pub const WARMUP: usize = 8;
/// Consecutive agreeing rows after which a worker's chunk is kept.
pub const SYNC_ROWS: usize = 4;
/// Agreement of two rows: `|a − b| ≤ SYNC_TOLERANCE · max(1, |a|, |b|)`
/// for every output; ten times tighter than the promised 1e-9 so that the
/// small differences of two tracks in step stay below it.
pub const SYNC_TOLERANCE: f64 = 1e-10;
/// No chunk is shorter than this: a smaller batch runs on fewer threads.
pub const MIN_CHUNK: usize = 4 * (WARMUP + SYNC_ROWS);

/// Number of chunks (threads) for `rows` rows and `jobs` requested.
pub fn chunks(rows: usize, jobs: usize) -> usize {
    jobs.min(rows / MIN_CHUNK).max(1)
}

/// A row with its CSV line, ready to be written.
struct Done {
    solved: Solved,
    line: Vec<u8>,
}

impl Done {
    fn of(solved: Solved) -> Result<Self, Failure> {
        let line = csv_line(&solved.outputs.csv_record())?;
        Ok(Self { solved, line })
    }
}

/// A worker's chunk: its rows, and its track after the last of them.
struct Chunk {
    rows: Vec<Done>,
    track: Track,
}

/// Solve `rows` on `jobs` threads (see the module docs; `jobs` ≥ 2 and
/// [`chunks`] ≥ 2 for any parallelism) and write the CSV to `out`. Returns
/// the number of rows that did not converge; their reasons go to stderr.
pub fn run(
    solver: &Solver,
    rows: &[Row],
    cold: bool,
    jobs: usize,
    out: impl Write,
    progress: &Progress,
) -> Result<usize, Failure> {
    let n = chunks(rows.len(), jobs);
    let bounds: Vec<usize> = (0..=n).map(|j| j * rows.len() / n).collect();
    let mut parts = thread::scope(|s| {
        let workers: Vec<_> = (0..n)
            .map(|j| {
                let (start, end) = (bounds[j], bounds[j + 1]);
                s.spawn(move || solve_chunk(solver.clone(), rows, start, end, cold, progress))
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect::<Result<Vec<Chunk>, Failure>>()
    })?;

    // The seams, in order: `track` is on the serial path at row `bounds[j]`.
    let mut track = parts[0].track.clone();
    for j in 1..n {
        let (start, end) = (bounds[j], bounds[j + 1]);
        let mut agreed = 0;
        let mut k = start;
        while k < end && agreed < SYNC_ROWS {
            let serial = track.step(k, &rows[k], cold);
            let slot = &mut parts[j].rows[k - start];
            agreed = if agree(&serial, &slot.solved) {
                agreed + 1
            } else {
                0
            };
            *slot = Done::of(serial)?;
            k += 1;
            if k - start == SYNC_ROWS + 1 && agreed == 0 {
                progress.set_message(format!("(re-solving chunk {} of {n} in order)", j + 1));
            }
        }
        if agreed >= SYNC_ROWS {
            track = parts[j].track.clone();
        }
    }

    let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
    out.write_all(&csv_header_line()?)?;
    let mut failed = 0;
    for done in parts.iter().flat_map(|c| &c.rows) {
        for m in &done.solved.messages {
            progress.eprintln(m);
        }
        failed += usize::from(done.solved.failed);
        out.write_all(&done.line)?;
    }
    out.flush()?;
    Ok(failed)
}

/// Phase 1 of one worker: warm up on the [`WARMUP`] rows before `start`
/// (from a cold start), then solve `rows[start..end]` in order.
fn solve_chunk(
    solver: Solver,
    rows: &[Row],
    start: usize,
    end: usize,
    cold: bool,
    progress: &Progress,
) -> Result<Chunk, Failure> {
    let mut track = Track::new(solver);
    for (k, row) in rows
        .iter()
        .enumerate()
        .take(start)
        .skip(start.saturating_sub(WARMUP))
    {
        track.step(k, row, cold);
    }
    let mut done = Vec::with_capacity(end - start);
    for (k, row) in rows.iter().enumerate().take(end).skip(start) {
        done.push(Done::of(track.step(k, row, cold))?);
        progress.inc();
    }
    Ok(Chunk { rows: done, track })
}

/// Two solves of the same row agree: both converged on the same grid,
/// and every output (flags and iterations included) within
/// [`SYNC_TOLERANCE`].
fn agree(a: &Solved, b: &Solved) -> bool {
    !a.failed
        && !b.failed
        && a.grid == b.grid
        && a.outputs
            .values()
            .iter()
            .zip(b.outputs.values())
            .all(|(x, y)| close(*x, y, SYNC_TOLERANCE))
}

/// `|a − b| ≤ tol · max(1, |a|, |b|)`; two NaNs are equal.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_batches_use_fewer_chunks() {
        assert_eq!(chunks(0, 4), 1);
        assert_eq!(chunks(MIN_CHUNK - 1, 4), 1);
        assert_eq!(chunks(2 * MIN_CHUNK, 4), 2);
        assert_eq!(chunks(100 * MIN_CHUNK, 3), 3);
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
