//! The FMI 2.0 Co-Simulation state machine: the states of an instance, and
//! in which state each function and each kind of variable setter is allowed
//! (the standard's table in section 4.2.4).
//!
//! This FMU never returns `fmi2Pending`, so `stepInProgress` and
//! `stepCanceled` are never entered; `fmi2CancelStep` is therefore never
//! allowed.

use super::variables::{Causality, Variability, Variable};

/// State of an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiState {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep` (slave initialized, last step complete).
    StepComplete,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// A call failed so badly (a caught panic) that the instance data may be
    /// inconsistent; only reset, free, state restore and reads remain.
    Error,
}

impl FmiState {
    /// Bit of this state in a [`Function`] mask.
    const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Name used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            FmiState::Instantiated => "instantiated",
            FmiState::InitializationMode => "initializationMode",
            FmiState::StepComplete => "stepComplete",
            FmiState::StepFailed => "stepFailed",
            FmiState::Terminated => "terminated",
            FmiState::Error => "error",
        }
    }
}

const INST: u8 = FmiState::Instantiated.bit();
const INIT: u8 = FmiState::InitializationMode.bit();
const DONE: u8 = FmiState::StepComplete.bit();
const FAIL: u8 = FmiState::StepFailed.bit();
const TERM: u8 = FmiState::Terminated.bit();
const ERR: u8 = FmiState::Error.bit();
const ANY: u8 = INST | INIT | DONE | FAIL | TERM | ERR;

/// The exported functions that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// Mask of the states in which the function may be called.
    fn mask(self) -> u8 {
        use Function::*;
        match self {
            SetDebugLogging | FreeInstance | Reset => ANY,
            SetupExperiment | EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            GetReal | GetInteger | GetBoolean | GetString => INIT | DONE | FAIL | TERM | ERR,
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFMUstate | SetFMUstate | FreeFMUstate => ANY,
            SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate => ANY,
            GetDirectionalDerivative => INIT | DONE | FAIL | TERM | ERR,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | TERM | ERR,
            DoStep => DONE,
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | FAIL | TERM
            }
        }
    }

    /// The C name, e.g. `fmi2DoStep`.
    pub fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// Whether the function may be called in `state`.
    pub fn allowed_in(self, state: FmiState) -> bool {
        self.mask() & state.bit() != 0
    }
}

/// Whether `var` may be set in `state` (footnotes of the standard's table):
/// instantiated: parameters and inputs (everything with a start value);
/// initialization mode: the same; step mode: inputs and tunable parameters.
/// Outputs never.
pub fn settable(var: &Variable, state: FmiState) -> bool {
    match (var.causality, state) {
        (Causality::Output, _) => false,
        (_, FmiState::Instantiated | FmiState::InitializationMode) => true,
        (Causality::Input, FmiState::StepComplete) => true,
        (Causality::Parameter, FmiState::StepComplete) => var.variability == Variability::Tunable,
        _ => false,
    }
}
