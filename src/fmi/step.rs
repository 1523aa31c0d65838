//! Time and modes of an instance: the Co-Simulation step (FMI 2.0 and 3.0)
//! and the Model Exchange mode changes, time and (empty) continuous states
//! and event indicators.

use super::instance::Instance;
use super::logging::{Category, Level};
use super::state::FmiState;
use super::status::{self, FmiError, FmiResult, Outcome, SolveContext};
use crate::solver::SolveError;

/// Relative tolerance on `currentCommunicationPoint` and the stop time.
pub(crate) const TIME_RTOL: f64 = 1e-9;

/// What the event handling of Model Exchange reports: nothing ever happens
/// (no states, no event indicators, no time events).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct EventReport {
    /// Another event iteration is needed (never).
    pub(crate) discrete_states_need_update: bool,
    /// The FMU asks to end the simulation.
    pub(crate) terminate_simulation: bool,
}

impl Instance {
    /// A Co-Simulation step `(t, h)` (`fmi2DoStep`, `fmi3DoStep`): `t` must
    /// equal the FMU time (relative tolerance [`TIME_RTOL`]), `h > 0`,
    /// `t + h` not past the stop time. Solves if inputs changed; on failure
    /// discard (FMI 2.0: state stepFailed; `terminated` true, time stays
    /// `t`) or, with `continue_on_failure`, a warning holding the last
    /// converged outputs.
    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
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
        if self.data.converged() {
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
            if self.interface.has_step_failed() {
                self.data.state = FmiState::StepFailed;
            }
            self.data.terminated = true;
            self.data.last_successful_time = t;
            self.log.log(
                Level::Discard,
                Category::StatusDiscard,
                &format!("step discarded at t = {t}; the simulation should terminate"),
            );
        } else {
            self.data.time = end;
            self.data.last_successful_time = end;
        }
        Ok(outcome)
    }

    /// Model Exchange: enter event mode.
    pub(crate) fn enter_event_mode(&mut self) -> FmiResult {
        self.data.state = FmiState::EventMode;
        Ok(Outcome::Ok)
    }

    /// Model Exchange: one event iteration; there are no discrete states,
    /// so nothing changes and no further iteration is needed.
    pub(crate) fn new_discrete_states(&mut self, report: &mut EventReport) -> FmiResult {
        *report = EventReport {
            discrete_states_need_update: false,
            terminate_simulation: self.data.terminated,
        };
        Ok(Outcome::Ok)
    }

    /// Model Exchange: enter continuous-time mode.
    pub(crate) fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.data.state = FmiState::ContinuousTimeMode;
        Ok(Outcome::Ok)
    }

    /// Model Exchange: an integrator step ended; no event is ever needed.
    /// Returns (enterEventMode, terminateSimulation).
    pub(crate) fn completed_integrator_step(&mut self) -> Result<(bool, bool), FmiError> {
        self.data.last_successful_time = self.data.time;
        Ok((false, self.data.terminated))
    }

    /// Model Exchange: the independent variable time, s (finite).
    pub(crate) fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(FmiError::Invalid(format!("time = {t} is not finite")));
        }
        self.data.time = t;
        Ok(Outcome::Ok)
    }

    /// Model Exchange: the model has no continuous states and no event
    /// indicators, so every such array must be empty.
    pub(crate) fn no_states(&self, n: usize, what: &str) -> FmiResult {
        if n == 0 {
            return Ok(Outcome::Ok);
        }
        Err(FmiError::Invalid(format!(
            "{what}: n = {n}, the model has 0 continuous states and 0 event indicators"
        )))
    }
}
