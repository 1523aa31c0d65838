//! The progress bar of batch mode (indicatif) on stderr.
//!
//! It appears only when stderr is a terminal and the batch has already run
//! for [`SHOW_AFTER`]: short batches, pipes and tests never see it. It never
//! writes to stdout, so the CSV there stays clean; stderr lines printed while
//! it is visible go through [`Progress::eprintln`], which lifts the bar off
//! the line first.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A batch shorter than this shows no bar.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Rows done out of the batch; shareable between the worker threads.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    /// stderr is a terminal (the bar may be shown at all).
    terminal: bool,
    shown: AtomicBool,
}

impl Progress {
    /// Progress of `rows` rows of the `ik` or `fk` batch `name`, hidden
    /// for now.
    pub fn new(name: &str, rows: usize) -> Self {
        let bar = ProgressBar::with_draw_target(
            Some(u64::try_from(rows).unwrap_or(u64::MAX)),
            ProgressDrawTarget::hidden(),
        );
        let style = ProgressStyle::with_template(
            "pcr {prefix}: {wide_bar} {pos}/{len} rows, {eta} left {msg}",
        );
        if let Ok(style) = style {
            bar.set_style(style);
        }
        bar.set_prefix(name.to_owned());
        Self {
            bar,
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            shown: AtomicBool::new(false),
        }
    }

    /// One more row done; shows the bar once the batch has run for
    /// [`SHOW_AFTER`] (on a terminal only).
    pub fn inc(&self) {
        self.bar.inc(1);
        if self.terminal
            && !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() >= SHOW_AFTER
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    /// A note after the bar (e.g. what a slow final phase is doing).
    pub fn set_message(&self, msg: String) {
        self.bar.set_message(msg);
    }

    /// Print `line` on stderr without tearing a visible bar.
    pub fn eprintln(&self, line: &str) {
        self.bar.suspend(|| eprintln!("{line}"));
    }

    /// Remove the bar (if shown) before the final messages.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
