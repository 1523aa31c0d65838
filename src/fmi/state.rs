//! The states of an instance, shared by the three interfaces (FMI 2.0
//! Co-Simulation and Model Exchange, FMI 3.0 Co-Simulation), as bits of a
//! mask: each exported function lists the states it is allowed in (the
//! tables at the top of `fmi2/cs.rs`, `fmi2/me.rs`, `fmi3/cs.rs`), and
//! [`settable`] says which variables may be set in which state.
//!
//! Steps are never asynchronous and never return early, so `stepInProgress`,
//! `stepCanceled` and FMI 3.0's intermediate update mode are never entered.

use serde::{Deserialize, Serialize};

use super::table::{Causality, Var, VarType, Variability};

/// State of an instance (serialized by name in an FMU state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) enum FmiState {
    /// After instantiation or reset.
    Instantiated,
    /// Between entering and exiting initialization mode.
    InitializationMode,
    /// Co-Simulation: ready for a step (FMI 2.0 stepComplete, FMI 3.0 Step Mode).
    StepMode,
    /// Co-Simulation: the last step returned discard.
    StepFailed,
    /// Model Exchange: Event Mode.
    EventMode,
    /// Model Exchange: Continuous-Time Mode.
    ContinuousTimeMode,
    /// After terminate.
    Terminated,
    /// A call failed so badly (a caught panic) that the instance data may be
    /// inconsistent; only reset, free, state restore and reads remain.
    Error,
}

impl FmiState {
    /// Bit of this state in a mask.
    pub(crate) const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// Name used in log messages.
    pub(crate) fn name(self) -> &'static str {
        match self {
            FmiState::Instantiated => "instantiated",
            FmiState::InitializationMode => "initializationMode",
            FmiState::StepMode => "stepMode",
            FmiState::StepFailed => "stepFailed",
            FmiState::EventMode => "eventMode",
            FmiState::ContinuousTimeMode => "continuousTimeMode",
            FmiState::Terminated => "terminated",
            FmiState::Error => "error",
        }
    }

    /// Whether a solve may run in this state (the outputs are defined).
    pub(crate) fn can_solve(self) -> bool {
        matches!(
            self,
            FmiState::InitializationMode
                | FmiState::StepMode
                | FmiState::EventMode
                | FmiState::ContinuousTimeMode
        )
    }
}

/// Mask bits, for the tables of the exported functions.
pub(crate) mod mask {
    use super::FmiState as S;
    /// Instantiated.
    pub(crate) const INST: u16 = S::Instantiated.bit();
    /// Initialization mode.
    pub(crate) const INIT: u16 = S::InitializationMode.bit();
    /// Step mode (Co-Simulation).
    pub(crate) const STEP: u16 = S::StepMode.bit();
    /// Step failed (Co-Simulation).
    pub(crate) const FAIL: u16 = S::StepFailed.bit();
    /// Event mode (Model Exchange).
    pub(crate) const EVENT: u16 = S::EventMode.bit();
    /// Continuous-time mode (Model Exchange).
    pub(crate) const CONT: u16 = S::ContinuousTimeMode.bit();
    /// Terminated.
    pub(crate) const TERM: u16 = S::Terminated.bit();
    /// Error.
    pub(crate) const ERR: u16 = S::Error.bit();
    /// Every state.
    pub(crate) const ANY: u16 = INST | INIT | STEP | FAIL | EVENT | CONT | TERM | ERR;
    /// Where outputs may be read.
    pub(crate) const READ: u16 = INIT | STEP | FAIL | EVENT | CONT | TERM | ERR;
    /// Where something may be set (then [`super::settable`] decides per variable).
    pub(crate) const WRITE: u16 = INST | INIT | STEP | EVENT | CONT;
    /// Never allowed.
    pub(crate) const NONE: u16 = 0;
}

/// Whether `var` may be set in `state` (the standards' tables): before and
/// during initialization every parameter and input; in step and event mode
/// inputs and tunable parameters; in continuous-time mode continuous
/// inputs. Outputs never.
pub(crate) fn settable(var: &Var, state: FmiState) -> bool {
    use FmiState as S;
    match (var.causality, state) {
        (Causality::Output | Causality::Independent, _) => false,
        (_, S::Instantiated | S::InitializationMode) => true,
        (Causality::Input, S::StepMode | S::EventMode) => true,
        (Causality::Parameter, S::StepMode | S::EventMode) => {
            var.variability == Variability::Tunable
        }
        (Causality::Input, S::ContinuousTimeMode) => var.ty == VarType::Real,
        _ => false,
    }
}
