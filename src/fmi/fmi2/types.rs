//! The C types of the FMI 2.0 standard headers (`fmi2TypesPlatform.h`,
//! `fmi2FunctionTypes.h`), laid out for the C ABI.
//!
//! Names follow the headers so that the exported signatures read like the
//! standard. `fmi2Real` is `f64`, `fmi2Boolean` is a C `int`, the component
//! is an opaque pointer owned by the FMU.

#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: opaque pointer to an FMU instance (owned by the FMU).
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: opaque pointer of the importer, handed back
/// to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque pointer to a saved FMU state (owned by the FMU).
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`: handle of a variable (`valueReference` attribute).
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`: a double.
pub type fmi2Real = f64;
/// `fmi2Integer`: a C `int`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`: a C `int`, [`FMI2_TRUE`] or [`FMI2_FALSE`].
pub type fmi2Boolean = c_int;
/// `fmi2Char`: a C `char`.
pub type fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated C string (UTF-8).
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`: one byte of a serialized FMU state.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// `fmi2Status`: the result of every FMI call.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    /// All well.
    fmi2OK = 0,
    /// Something is not right but the computation goes on; see the log.
    fmi2Warning = 1,
    /// The step (or solve) could not be done; outputs keep their last good values.
    fmi2Discard = 2,
    /// The call failed; the arguments or the call order were wrong.
    fmi2Error = 3,
    /// The FMU is broken for all instances (never returned by this FMU).
    fmi2Fatal = 4,
    /// An asynchronous step is running (never returned by this FMU).
    fmi2Pending = 5,
}

/// `fmi2Type`: the interface an instance is created for.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2Type {
    /// Model Exchange.
    fmi2ModelExchange = 0,
    /// Co-Simulation.
    fmi2CoSimulation = 1,
}

/// `fmi2StatusKind`: what `fmi2Get*Status` is asked about.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi2StatusKind {
    /// Status of an asynchronous `fmi2DoStep`.
    fmi2DoStepStatus = 0,
    /// Description of a pending step.
    fmi2PendingStatus = 1,
    /// Time (s) up to which the last `fmi2DoStep` succeeded.
    fmi2LastSuccessfulTime = 2,
    /// Whether the slave wants the simulation to end.
    fmi2Terminated = 3,
}

/// `fmi2CallbackLogger`: `printf`-style logger of the importer
/// `(env, instanceName, status, category, message, ...)`.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory` `(nobj, size)`: unused by this FMU.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory` `(obj)`: unused by this FMU.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished` `(env, status)`: unused (no asynchronous steps).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`: the importer's callbacks. Any of them may be
/// NULL; this FMU only ever calls `logger`
/// (`canNotUseMemoryManagementFunctions="true"`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger, may be NULL.
    pub logger: fmi2CallbackLogger,
    /// Allocator, may be NULL (unused).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Deallocator, may be NULL (unused).
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Asynchronous step callback, may be NULL (unused).
    pub stepFinished: fmi2StepFinished,
    /// Handed back as the first argument of `logger`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

impl fmi2Type {
    /// The enum of a raw C value, `None` if it is no `fmi2Type` (the raw
    /// value is taken as an `int` so that a bad one is no undefined behaviour).
    pub fn from_raw(v: c_int) -> Option<Self> {
        match v {
            0 => Some(Self::fmi2ModelExchange),
            1 => Some(Self::fmi2CoSimulation),
            _ => None,
        }
    }
}

impl fmi2StatusKind {
    /// The enum of a raw C value, `None` if it is no `fmi2StatusKind`.
    pub fn from_raw(v: c_int) -> Option<Self> {
        match v {
            0 => Some(Self::fmi2DoStepStatus),
            1 => Some(Self::fmi2PendingStatus),
            2 => Some(Self::fmi2LastSuccessfulTime),
            3 => Some(Self::fmi2Terminated),
            _ => None,
        }
    }
}

/// `fmi2EventInfo`: what `fmi2NewDiscreteStates` reports (Model Exchange).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct fmi2EventInfo {
    /// Another event iteration is needed.
    pub newDiscreteStatesNeeded: fmi2Boolean,
    /// The FMU asks to end the simulation.
    pub terminateSimulation: fmi2Boolean,
    /// The nominals of the continuous states changed.
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    /// The values of the continuous states changed.
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    /// `nextEventTime` is defined.
    pub nextEventTimeDefined: fmi2Boolean,
    /// Time of the next time event, s.
    pub nextEventTime: fmi2Real,
}

impl From<crate::fmi::logging::Level> for fmi2Status {
    fn from(l: crate::fmi::logging::Level) -> Self {
        use crate::fmi::logging::Level;
        match l {
            Level::Ok => fmi2Status::fmi2OK,
            Level::Warning => fmi2Status::fmi2Warning,
            Level::Discard => fmi2Status::fmi2Discard,
            Level::Error => fmi2Status::fmi2Error,
        }
    }
}
