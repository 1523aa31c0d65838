//! The FMI 2.0 Co-Simulation C ABI as a C importer sees it
//! (`fmi2Functions.h`, `fmi2FunctionTypes.h`), declared here independently
//! of the crate's own Rust types: every enum crosses as a C `int` and every
//! status comes back as a C `int`, so that the tests can pass values that
//! are no valid enumerator and check that each return value is one.
//!
//! The symbols are the `#[no_mangle]` exports of the `pcr_fmu` library,
//! linked statically into the test (or fuzz) binary.

#![allow(non_snake_case)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

/// `fmi2Component`.
pub type Comp = *mut c_void;
/// `fmi2FMUstate`.
pub type State = *mut c_void;

/// `fmi2OK` .. `fmi2Pending`.
pub const OK: c_int = 0;
/// `fmi2Warning`.
pub const WARNING: c_int = 1;
/// `fmi2Discard`.
pub const DISCARD: c_int = 2;
/// `fmi2Error`.
pub const ERROR: c_int = 3;
/// `fmi2Fatal`.
pub const FATAL: c_int = 4;
/// `fmi2Pending`.
pub const PENDING: c_int = 5;

/// `fmi2ModelExchange`.
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2CoSimulation`.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const DO_STEP_STATUS: c_int = 0;
/// `fmi2PendingStatus`.
pub const PENDING_STATUS: c_int = 1;
/// `fmi2LastSuccessfulTime`.
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
/// `fmi2Terminated`.
pub const TERMINATED: c_int = 3;

/// The importer's logger as this harness defines it: the five fixed
/// arguments of the `printf`-style `fmi2CallbackLogger`. Rust (stable) cannot
/// define a C-variadic function; on x86-64 System V (the only platform of
/// this FMU, `binaries/linux64`) a variadic call into a function with the
/// same fixed parameters passes them in the same registers, and the FMU
/// hands over messages with no conversions left (`%` doubled).
pub type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Callbacks {
    /// `logger`.
    pub logger: Option<LoggerFn>,
    /// `allocateMemory`.
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory`.
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished`.
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    /// `componentEnvironment`.
    pub env: *mut c_void,
}

extern "C" {
    pub fn fmi2GetTypesPlatform() -> *const c_char;
    pub fn fmi2GetVersion() -> *const c_char;
    pub fn fmi2SetDebugLogging(c: Comp, on: c_int, n: usize, cats: *const *const c_char) -> c_int;
    pub fn fmi2Instantiate(
        name: *const c_char,
        ty: c_int,
        guid: *const c_char,
        resources: *const c_char,
        callbacks: *const Callbacks,
        visible: c_int,
        logging_on: c_int,
    ) -> Comp;
    pub fn fmi2FreeInstance(c: Comp);
    pub fn fmi2SetupExperiment(
        c: Comp,
        tol_defined: c_int,
        tol: f64,
        start: f64,
        stop_defined: c_int,
        stop: f64,
    ) -> c_int;
    pub fn fmi2EnterInitializationMode(c: Comp) -> c_int;
    pub fn fmi2ExitInitializationMode(c: Comp) -> c_int;
    pub fn fmi2Terminate(c: Comp) -> c_int;
    pub fn fmi2Reset(c: Comp) -> c_int;
    pub fn fmi2GetReal(c: Comp, vr: *const u32, n: usize, v: *mut f64) -> c_int;
    pub fn fmi2GetInteger(c: Comp, vr: *const u32, n: usize, v: *mut c_int) -> c_int;
    pub fn fmi2GetBoolean(c: Comp, vr: *const u32, n: usize, v: *mut c_int) -> c_int;
    pub fn fmi2GetString(c: Comp, vr: *const u32, n: usize, v: *mut *const c_char) -> c_int;
    pub fn fmi2SetReal(c: Comp, vr: *const u32, n: usize, v: *const f64) -> c_int;
    pub fn fmi2SetInteger(c: Comp, vr: *const u32, n: usize, v: *const c_int) -> c_int;
    pub fn fmi2SetBoolean(c: Comp, vr: *const u32, n: usize, v: *const c_int) -> c_int;
    pub fn fmi2SetString(c: Comp, vr: *const u32, n: usize, v: *const *const c_char) -> c_int;
    pub fn fmi2GetFMUstate(c: Comp, s: *mut State) -> c_int;
    pub fn fmi2SetFMUstate(c: Comp, s: State) -> c_int;
    pub fn fmi2FreeFMUstate(c: Comp, s: *mut State) -> c_int;
    pub fn fmi2SerializedFMUstateSize(c: Comp, s: State, size: *mut usize) -> c_int;
    pub fn fmi2SerializeFMUstate(c: Comp, s: State, bytes: *mut c_char, size: usize) -> c_int;
    pub fn fmi2DeSerializeFMUstate(
        c: Comp,
        bytes: *const c_char,
        size: usize,
        s: *mut State,
    ) -> c_int;
    pub fn fmi2GetDirectionalDerivative(
        c: Comp,
        unknowns: *const u32,
        n_unknown: usize,
        knowns: *const u32,
        n_known: usize,
        dv_known: *const f64,
        dv_unknown: *mut f64,
    ) -> c_int;
    pub fn fmi2SetRealInputDerivatives(
        c: Comp,
        vr: *const u32,
        n: usize,
        order: *const c_int,
        v: *const f64,
    ) -> c_int;
    pub fn fmi2GetRealOutputDerivatives(
        c: Comp,
        vr: *const u32,
        n: usize,
        order: *const c_int,
        v: *mut f64,
    ) -> c_int;
    pub fn fmi2DoStep(c: Comp, t: f64, h: f64, no_set_prior: c_int) -> c_int;
    pub fn fmi2CancelStep(c: Comp) -> c_int;
    pub fn fmi2GetStatus(c: Comp, kind: c_int, v: *mut c_int) -> c_int;
    pub fn fmi2GetRealStatus(c: Comp, kind: c_int, v: *mut f64) -> c_int;
    pub fn fmi2GetIntegerStatus(c: Comp, kind: c_int, v: *mut c_int) -> c_int;
    pub fn fmi2GetBooleanStatus(c: Comp, kind: c_int, v: *mut c_int) -> c_int;
    pub fn fmi2GetStringStatus(c: Comp, kind: c_int, v: *mut *const c_char) -> c_int;
}

/// One logged message.
#[derive(Debug, Clone)]
pub struct LogRecord {
    /// The status the FMU passed (a C int; checked to be a valid status).
    pub status: c_int,
    /// The category (NULL is recorded as `"<NULL>"`, which the tests reject).
    pub category: String,
    /// The message, `%%` turned back into `%`.
    pub message: String,
}

/// Where a [`collecting_logger`] stores the messages of one instance: the
/// `componentEnvironment` points to it.
#[derive(Debug, Default)]
pub struct LogSink {
    /// Messages in order.
    pub records: Mutex<Vec<LogRecord>>,
}

impl LogSink {
    /// Take the messages logged so far.
    pub fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.records.lock().unwrap())
    }
}

fn lossy(p: *const c_char, null: &str) -> String {
    if p.is_null() {
        return null.to_string();
    }
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The logger: appends to the [`LogSink`] that `env` points to.
///
/// # Safety
/// `env` is NULL or points to a live `LogSink`.
pub unsafe extern "C" fn collecting_logger(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let rec = LogRecord {
        status,
        category: lossy(category, "<NULL>"),
        message: lossy(message, "<NULL>").replace("%%", "%"),
    };
    if env.is_null() {
        return;
    }
    // SAFETY: by this function's contract env points to a live LogSink.
    let sink = unsafe { &*(env as *const LogSink) };
    if let Ok(mut r) = sink.records.lock() {
        r.push(rec);
    }
}

/// Callbacks that log into `sink`.
pub fn callbacks(sink: &LogSink) -> Callbacks {
    Callbacks {
        logger: Some(collecting_logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        env: sink as *const LogSink as *mut c_void,
    }
}

/// A valid `fmi2Status`.
pub fn is_status(s: c_int) -> bool {
    (OK..=PENDING).contains(&s)
}

/// A C string (test data has no interior NUL).
pub fn cstr(s: &str) -> CString {
    CString::new(s).expect("no interior NUL")
}
