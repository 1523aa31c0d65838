//! A thin importer over [`super::abi`]: one instance with its own log sink,
//! the usual life cycle, and reads/writes by variable name. Every status is
//! checked to be a valid `fmi2Status` before it is returned.

use std::ffi::{c_int, c_void};
use std::ptr;

use super::abi::{self, Callbacks, Comp, LogRecord, LogSink};
use super::md::{Model, Ty};

/// A valid status or a test failure.
pub fn st(s: c_int, what: &str) -> c_int {
    assert!(abi::is_status(s), "{what} returned {s}, no fmi2Status");
    s
}

/// One FMU instance owned by the test.
pub struct Fmu {
    /// The component (NULL after [`Fmu::free`]).
    pub c: Comp,
    /// Which model.
    pub model: Model,
    /// Its logger's messages. Boxed: the FMU keeps its address.
    pub sink: Box<LogSink>,
    /// The callbacks struct handed to `fmi2Instantiate` (kept alive, as
    /// some importers do; the FMU must not rely on it either way).
    pub cb: Box<Callbacks>,
    /// Communication time as the importer tracks it (s).
    pub time: f64,
}

// SAFETY: an instance is only used by one thread at a time (the standard's
// rule); moving it to another thread is allowed.
unsafe impl Send for Fmu {}

impl Fmu {
    /// `fmi2Instantiate` with the model's GUID, logging on, or None.
    pub fn try_new(model: Model, name: &str) -> Option<Fmu> {
        let sink = Box::new(LogSink::default());
        let cb = Box::new(abi::callbacks(&sink));
        let name = abi::cstr(name);
        let guid = abi::cstr(&model.md().guid);
        let res = abi::cstr("file:///tmp/pcr-robust/resources");
        // SAFETY: valid NUL-terminated strings and a callbacks struct that
        // outlive the call; the sink outlives the instance (freed in Drop).
        let c = unsafe {
            abi::fmi2Instantiate(
                name.as_ptr(),
                abi::CO_SIMULATION,
                guid.as_ptr(),
                res.as_ptr(),
                &*cb,
                0,
                1,
            )
        };
        (!c.is_null()).then_some(Fmu {
            c,
            model,
            sink,
            cb,
            time: 0.0,
        })
    }

    /// [`Fmu::try_new`] that must succeed.
    pub fn new(model: Model) -> Fmu {
        Fmu::try_new(model, "robust").expect("fmi2Instantiate returned NULL")
    }

    /// A fresh instance in step mode at t = 0 with default parameters.
    pub fn initialized(model: Model) -> Fmu {
        let mut f = Fmu::new(model);
        f.init().expect_ok("init");
        f
    }

    /// Setup, enter and exit initialization mode; the worst status.
    pub fn init(&mut self) -> Status {
        let a = self.setup(0.0);
        let b = self.enter_init();
        let c = self.exit_init();
        Status(a.0.max(b.0).max(c.0))
    }

    /// `fmi2SetupExperiment(tolerance undefined, start, no stop time)`.
    pub fn setup(&mut self, start: f64) -> Status {
        self.time = start;
        // SAFETY: live component.
        Status(st(
            unsafe { abi::fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0) },
            "fmi2SetupExperiment",
        ))
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&mut self) -> Status {
        // SAFETY: live component.
        Status(st(
            unsafe { abi::fmi2EnterInitializationMode(self.c) },
            "fmi2EnterInitializationMode",
        ))
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&mut self) -> Status {
        // SAFETY: live component.
        Status(st(
            unsafe { abi::fmi2ExitInitializationMode(self.c) },
            "fmi2ExitInitializationMode",
        ))
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Status {
        // SAFETY: live component.
        Status(st(unsafe { abi::fmi2Reset(self.c) }, "fmi2Reset"))
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        // SAFETY: live component.
        Status(st(unsafe { abi::fmi2Terminate(self.c) }, "fmi2Terminate"))
    }

    /// `fmi2DoStep(time, h)`; advances the tracked time on OK/Warning.
    pub fn step(&mut self, h: f64) -> Status {
        // SAFETY: live component.
        let s = st(
            unsafe { abi::fmi2DoStep(self.c, self.time, h, 0) },
            "fmi2DoStep",
        );
        if s <= abi::WARNING {
            self.time += h;
        }
        Status(s)
    }

    /// `fmi2SetReal` by value references.
    pub fn set_real_vr(&mut self, vr: &[u32], v: &[f64]) -> Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of vr.len() elements.
        Status(st(
            unsafe { abi::fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) },
            "fmi2SetReal",
        ))
    }

    /// `fmi2SetReal` by names.
    pub fn set_real(&mut self, names: &[&str], v: &[f64]) -> Status {
        let vr = self.model.md().vrs(names);
        self.set_real_vr(&vr, v)
    }

    /// `fmi2SetInteger` by names.
    pub fn set_int(&mut self, names: &[&str], v: &[i32]) -> Status {
        let vr = self.model.md().vrs(names);
        // SAFETY: arrays of vr.len() elements.
        Status(st(
            unsafe { abi::fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) },
            "fmi2SetInteger",
        ))
    }

    /// `fmi2SetBoolean` by names.
    pub fn set_bool(&mut self, names: &[&str], v: &[bool]) -> Status {
        let vr = self.model.md().vrs(names);
        let v: Vec<c_int> = v.iter().map(|&b| b as c_int).collect();
        // SAFETY: arrays of vr.len() elements.
        Status(st(
            unsafe { abi::fmi2SetBoolean(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) },
            "fmi2SetBoolean",
        ))
    }

    /// `fmi2GetReal` by value references.
    pub fn get_real_vr(&mut self, vr: &[u32]) -> (Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let s = unsafe { abi::fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (Status(st(s, "fmi2GetReal")), v)
    }

    /// `fmi2GetReal` by names.
    pub fn get_real(&mut self, names: &[&str]) -> (Status, Vec<f64>) {
        let vr = self.model.md().vrs(names);
        self.get_real_vr(&vr)
    }

    /// Every Real output, in model-description order.
    pub fn outputs(&mut self) -> (Status, Vec<f64>) {
        let vr = self.model.md().real_outputs();
        self.get_real_vr(&vr)
    }

    /// `fmi2GetBoolean` of `converged`, or `None` when the read is refused
    /// with `fmi2Error` (no converged solution exists to report on).
    pub fn try_converged(&mut self) -> Option<bool> {
        let vr = [self.model.md().vr("converged")];
        let mut v: c_int = -7;
        // SAFETY: one-element arrays.
        let s = unsafe { abi::fmi2GetBoolean(self.c, vr.as_ptr(), 1, &mut v) };
        if st(s, "fmi2GetBoolean") == abi::ERROR {
            return None;
        }
        assert!(v == 0 || v == 1, "converged = {v}, no fmi2Boolean");
        Some(v == 1)
    }

    /// `fmi2GetBoolean` of `converged`.
    pub fn converged(&mut self) -> bool {
        let vr = [self.model.md().vr("converged")];
        let mut v: c_int = -7;
        // SAFETY: one-element arrays.
        let s = unsafe { abi::fmi2GetBoolean(self.c, vr.as_ptr(), 1, &mut v) };
        assert!(
            st(s, "fmi2GetBoolean") <= abi::WARNING,
            "get converged: {s}"
        );
        assert!(v == 0 || v == 1, "converged = {v}, no fmi2Boolean");
        v == 1
    }

    /// `fmi2GetFMUstate`.
    pub fn get_state(&mut self) -> (Status, abi::State) {
        let mut s: abi::State = ptr::null_mut();
        // SAFETY: live component, valid out pointer.
        let r = unsafe { abi::fmi2GetFMUstate(self.c, &mut s) };
        (Status(st(r, "fmi2GetFMUstate")), s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&mut self, s: abi::State) -> Status {
        // SAFETY: live component; s came from this FMU (or is NULL).
        Status(st(
            unsafe { abi::fmi2SetFMUstate(self.c, s) },
            "fmi2SetFMUstate",
        ))
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&mut self, mut s: abi::State) -> Status {
        // SAFETY: live component; s came from this FMU.
        let r = unsafe { abi::fmi2FreeFMUstate(self.c, &mut s) };
        Status(st(r, "fmi2FreeFMUstate"))
    }

    /// Serialize the current state: get, size, serialize, free.
    pub fn serialize(&mut self) -> Vec<u8> {
        let (s, state) = self.get_state();
        s.expect_ok("fmi2GetFMUstate");
        let mut size = 0usize;
        // SAFETY: live component and state, valid out pointer.
        let r = unsafe { abi::fmi2SerializedFMUstateSize(self.c, state, &mut size) };
        Status(st(r, "fmi2SerializedFMUstateSize")).expect_ok("size");
        let mut buf = vec![0u8; size];
        // SAFETY: buffer of `size` bytes.
        let r =
            unsafe { abi::fmi2SerializeFMUstate(self.c, state, buf.as_mut_ptr() as *mut _, size) };
        Status(st(r, "fmi2SerializeFMUstate")).expect_ok("serialize");
        self.free_state(state).expect_ok("free state");
        buf
    }

    /// `fmi2DeSerializeFMUstate` of `blob`; on OK the new state.
    pub fn deserialize(&mut self, blob: &[u8]) -> (Status, abi::State) {
        let mut s: abi::State = ptr::null_mut();
        // SAFETY: a buffer of blob.len() bytes, valid out pointer.
        let r = unsafe {
            abi::fmi2DeSerializeFMUstate(self.c, blob.as_ptr() as *const _, blob.len(), &mut s)
        };
        (Status(st(r, "fmi2DeSerializeFMUstate")), s)
    }

    /// Messages logged since the last call.
    pub fn log(&self) -> Vec<LogRecord> {
        self.sink.take()
    }

    /// `fmi2FreeInstance` (idempotent).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: live component, freed once.
            unsafe { abi::fmi2FreeInstance(self.c) };
            self.c = ptr::null_mut();
        }
    }

    /// Names and values of the model's Real parameters' start values.
    pub fn parameter_names(&self) -> Vec<String> {
        self.model
            .md()
            .select("parameter", Ty::Real)
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The raw component pointer (for calls with odd arguments).
    pub fn raw(&self) -> *mut c_void {
        self.c
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        self.free();
    }
}

/// A checked `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Status(pub c_int);

impl Status {
    /// Panics unless `fmi2OK`.
    #[track_caller]
    pub fn expect_ok(self, what: &str) {
        assert_eq!(
            self.0,
            abi::OK,
            "{what}: expected fmi2OK, got {}",
            name(self.0)
        );
    }

    /// Panics unless `fmi2Error`.
    #[track_caller]
    pub fn expect_error(self, what: &str) {
        assert_eq!(
            self.0,
            abi::ERROR,
            "{what}: expected fmi2Error, got {}",
            name(self.0)
        );
    }

    /// OK or Warning.
    pub fn ok_or_warning(self) -> bool {
        self.0 <= abi::WARNING
    }
}

/// Name of a status.
pub fn name(s: c_int) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "<invalid>",
    }
}

/// Names of the pose-or-motor inputs of `model` (PcrInverse `p[1..3]`,
/// `rpy[1..3]`; PcrForward `q[1..6]`), in model-description order.
pub fn motion_inputs(model: Model) -> Vec<String> {
    model
        .md()
        .input_starts()
        .into_iter()
        .map(|(n, _)| n)
        .filter(|n| !n.starts_with('F') && !n.starts_with('M'))
        .collect()
}

/// Start values of [`motion_inputs`].
pub fn motion_starts(model: Model) -> Vec<f64> {
    model
        .md()
        .input_starts()
        .into_iter()
        .filter(|(n, _)| !n.starts_with('F') && !n.starts_with('M'))
        .map(|(_, s)| s)
        .collect()
}

/// A smooth closed trajectory of the motion inputs through the start values:
/// step `k` of a path with period `period` steps and amplitude `amp`
/// (m and rad for PcrInverse, rad for PcrForward), phase-shifted by `phase`.
pub fn trajectory(model: Model, k: usize, period: usize, amp: f64, phase: f64) -> Vec<f64> {
    let s = std::f64::consts::TAU * k as f64 / period as f64 + phase;
    motion_starts(model)
        .iter()
        .enumerate()
        .map(|(j, x0)| {
            let w = 1.0 + j as f64 * 0.37;
            let a = match model {
                // positions (m) move less than angles (rad)
                Model::Inverse if j < 3 => 0.4 * amp,
                _ => amp,
            };
            x0 + a * (w * s).sin() * (0.5 + 0.5 * (s + j as f64).cos())
        })
        .collect()
}

impl Fmu {
    /// Set the motion inputs.
    pub fn set_motion(&mut self, v: &[f64]) -> Status {
        let names = motion_inputs(self.model);
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        self.set_real(&names, v)
    }

    /// `residual_norm` and the parameter `tolerance`.
    pub fn residual_and_tolerance(&mut self) -> (f64, f64) {
        let (s, v) = self.get_real(&["residual_norm", "tolerance"]);
        assert!(s.ok_or_warning());
        (v[0], v[1])
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated_status(&mut self) -> (Status, bool) {
        let mut v: c_int = -1;
        // SAFETY: live component, valid out pointer.
        let s = unsafe { abi::fmi2GetBooleanStatus(self.c, abi::TERMINATED, &mut v) };
        (Status(st(s, "fmi2GetBooleanStatus")), v == 1)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> (Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: live component, valid out pointer.
        let s = unsafe { abi::fmi2GetRealStatus(self.c, abi::LAST_SUCCESSFUL_TIME, &mut v) };
        (Status(st(s, "fmi2GetRealStatus")), v)
    }

    /// Messages of status Error/Warning/Discard logged since the last call.
    pub fn messages(&self) -> Vec<String> {
        self.log()
            .into_iter()
            .filter(|r| r.status != abi::OK)
            .map(|r| format!("[{}] {}", r.category, r.message))
            .collect()
    }
}

/// Bits of a vector of reals, for exact comparisons.
pub fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Largest |a - b| / (1 + |b|) (NaN if any is).
pub fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0, crate::common::worst)
}
