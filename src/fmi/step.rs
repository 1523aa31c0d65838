//! `fmi2DoStep` and the `fmi2Get*Status` queries of an instance.

use super::ffi_types::{fmi2Status, fmi2StatusKind};
use super::instance::Instance;
use super::logging::Category;
use super::state::FmiState;
use super::status::{self, FmiError, FmiResult, Outcome, SolveContext};
use crate::solver::SolveError;

/// Relative tolerance on `currentCommunicationPoint` and the stop time.
pub const TIME_RTOL: f64 = 1e-9;

impl Instance {
    /// `fmi2DoStep(t, h)`: `t` must equal the FMU time (relative tolerance
    /// [`TIME_RTOL`]), `h > 0`, `t + h` not past the stop time. Solves if
    /// inputs changed; on failure `fmi2Discard` (state stepFailed,
    /// `fmi2Terminated` true, time stays `t`) or, with `continue_on_failure`,
    /// `fmi2Warning` holding the last converged outputs.
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        let now = self.data.time;
        if !t.is_finite() || !h.is_finite() || h <= 0.0 {
            return Err(FmiError::Invalid(format!(
                "communicationStepSize = {h} at currentCommunicationPoint = {t}: need finite t and h > 0"
            )));
        }
        let tol = TIME_RTOL * now.abs().max(t.abs()).max(h);
        if (t - now).abs() > tol {
            return Err(FmiError::Invalid(format!(
                "currentCommunicationPoint = {t} differs from the FMU time {now}"
            )));
        }
        let mut end = t + h;
        if !end.is_finite() {
            return Err(FmiError::Invalid(format!(
                "currentCommunicationPoint + communicationStepSize = {t} + {h} is not finite"
            )));
        }
        if let Some(stop) = self.data.stop_time {
            let stol = TIME_RTOL * stop.abs().max(h);
            if end > stop + stol {
                return Err(FmiError::Invalid(format!(
                    "step to {end} goes past the stop time {stop}"
                )));
            }
            if (end - stop).abs() <= stol {
                end = stop;
            }
        }
        let ctx = SolveContext::DoStep {
            continue_on_failure: self.data.continue_on_failure,
        };
        let attempted = self.data.dirty;
        let solved = self.ensure_solved(ctx)?;
        if self.data.converged {
            self.data.time = end;
            self.data.last_successful_time = end;
            return Ok(solved);
        }
        let e = self.data.last_error.unwrap_or(SolveError::NoSolution);
        let outcome = status::solve_failure(ctx, &e)?;
        if !attempted {
            self.log_failure(outcome, &e);
        }
        if outcome == Outcome::Discard {
            self.data.state = FmiState::StepFailed;
            self.data.terminated = true;
            self.data.last_successful_time = t;
            self.log.log(
                fmi2Status::fmi2Discard,
                Category::StatusDiscard,
                &format!("fmi2DoStep discarded at t = {t}; fmi2Terminated = true"),
            );
        } else {
            self.data.time = end;
            self.data.last_successful_time = end;
        }
        Ok(outcome)
    }

    /// `fmi2GetStatus`: no asynchronous steps, so every kind is unsupported.
    pub fn status_kind(&self, kind: Option<fmi2StatusKind>) -> FmiResult {
        self.unsupported_kind("fmi2GetStatus", kind)
    }

    fn unsupported_kind(&self, f: &str, kind: Option<fmi2StatusKind>) -> FmiResult {
        self.log.log(
            fmi2Status::fmi2Discard,
            Category::StatusDiscard,
            &format!("{f}: status kind {kind:?} is not provided"),
        );
        Ok(Outcome::Discard)
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (s).
    pub fn real_status(&self, kind: Option<fmi2StatusKind>, value: &mut f64) -> FmiResult {
        match kind {
            Some(fmi2StatusKind::fmi2LastSuccessfulTime) => {
                *value = self.data.last_successful_time;
                Ok(Outcome::Ok)
            }
            _ => self.unsupported_kind("fmi2GetRealStatus", kind),
        }
    }

    /// `fmi2GetIntegerStatus`: no kind is provided.
    pub fn integer_status(&self, kind: Option<fmi2StatusKind>) -> FmiResult {
        self.unsupported_kind("fmi2GetIntegerStatus", kind)
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated`.
    pub fn boolean_status(&self, kind: Option<fmi2StatusKind>, value: &mut i32) -> FmiResult {
        match kind {
            Some(fmi2StatusKind::fmi2Terminated) => {
                *value = i32::from(self.data.terminated);
                Ok(Outcome::Ok)
            }
            _ => self.unsupported_kind("fmi2GetBooleanStatus", kind),
        }
    }

    /// `fmi2GetStringStatus`: no kind is provided.
    pub fn string_status(&self, kind: Option<fmi2StatusKind>) -> FmiResult {
        self.unsupported_kind("fmi2GetStringStatus", kind)
    }
}
