//! Test helpers: a safe owner of an FMU instance created through the
//! exported C functions (in process, through the rlib), with a capturing
//! logger.

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use pcr_fmu::fmi::fmi2::common::*;
use pcr_fmu::fmi::fmi2::cs::*;
use pcr_fmu::fmi::fmi2::types::*;
use pcr_fmu::fmi::table::{Causality, VarType};
use pcr_fmu::fmi::{guid, Model};

#[allow(unused_imports)]
pub use pcr_fmu::fmi::fmi2::types::fmi2Status::{
    fmi2Discard as DISCARD, fmi2Error as ERROR, fmi2OK as OK, fmi2Warning as WARNING,
};

/// One captured log line.
#[derive(Debug, Clone)]
pub struct Line {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// The lines logged by one instance.
pub type Log = Mutex<Vec<Line>>;

unsafe extern "C" fn capture(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: `env` is the `Log` handed to fmi2Instantiate by `Fmu::new`, the
    // strings are NUL-terminated (the FMU's contract).
    let (log, cat, msg) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    assert!(!category.is_null());
    log.lock().unwrap().push(Line {
        status,
        category: cat,
        message: msg.replace("%%", "%"),
    });
}

/// The capturing logger as the standard's variadic logger type.
pub fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    let f: Fixed = capture;
    // SAFETY: on the C ABIs this crate targets (x86_64 SysV, aarch64 Linux)
    // the fixed arguments of a variadic call are passed exactly as in a
    // non-variadic call, and `capture` reads only those five.
    Some(unsafe { std::mem::transmute::<Fixed, Variadic>(f) })
}

/// FMI 2.0 value reference of the scalar `name` (e.g. `f_leg[2,3]`) of
/// `model` (panics if absent).
pub fn vr_of(model: Model, name: &str) -> u32 {
    let (v, k) = model
        .fmi2_scalar(name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    v.vr + k as u32
}

/// An instance owned by a test; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub model: Model,
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Fmu {
    /// Instantiate `model` (logging on) or panic.
    pub fn new(model: Model) -> Self {
        Self::try_new(model, guid(model), true).expect("fmi2Instantiate returned NULL")
    }

    /// Instantiate with an explicit GUID; None if the FMU refuses.
    pub fn try_new(model: Model, guid: &str, logging_on: bool) -> Option<Self> {
        Self::try_new_at(model, guid, "file:///tmp/pcr%20fmu/resources", logging_on).ok()
    }

    /// Instantiate with an explicit GUID and resource location; the lines
    /// logged if the FMU refuses.
    pub fn try_new_at(
        model: Model,
        guid: &str,
        resources: &str,
        logging_on: bool,
    ) -> Result<Self, Vec<Line>> {
        let log: Box<Log> = Box::default();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new("test").unwrap();
        let g = CString::new(guid).unwrap();
        let res = CString::new(resources).unwrap();
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type::fmi2CoSimulation as i32,
                g.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                i32::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Self {
            c,
            model,
            log,
            _callbacks: callbacks,
        })
    }

    /// Instantiate with an explicit GUID and resource location (a `file:`
    /// URI); None if the FMU refuses.
    pub fn with_resources(
        model: Model,
        guid: &str,
        resources: &str,
        logging_on: bool,
    ) -> Option<Self> {
        Self::try_new_at(model, guid, resources, logging_on).ok()
    }

    /// Value reference of `name` (panics if absent).
    pub fn vr(&self, name: &str) -> u32 {
        vr_of(self.model, name)
    }

    /// Value references of `names`.
    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    /// Value references of all Real outputs, in table order.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.model
            .fmi2_scalars()
            .filter(|(v, _)| v.ty == VarType::Real && v.causality == Causality::Output)
            .map(|(v, k)| v.vr + k as u32)
            .collect()
    }

    /// Setup (start 0, no stop), enter and exit initialization.
    pub fn init(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            fmi2ExitInitializationMode(self.c)
        }
    }

    pub fn set_real(&self, names: &[&str], values: &[f64]) -> fmi2Status {
        let vr = self.vrs(names);
        // SAFETY: arrays of matching length.
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, names: &[&str]) -> (fmi2Status, Vec<f64>) {
        self.get_real_vr(&self.vrs(names))
    }

    pub fn get_real_vr(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vr.len()];
        // SAFETY: arrays of matching length.
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn get_int(&self, name: &str) -> (fmi2Status, i32) {
        let vr = [self.vr(name)];
        let mut v = [i32::MIN];
        // SAFETY: arrays of length 1.
        let s = unsafe { fmi2GetInteger(self.c, vr.as_ptr(), 1, v.as_mut_ptr()) };
        (s, v[0])
    }

    pub fn set_int(&self, name: &str, value: i32) -> fmi2Status {
        let vr = [self.vr(name)];
        // SAFETY: arrays of length 1.
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), 1, [value].as_ptr()) }
    }

    pub fn get_bool(&self, name: &str) -> (fmi2Status, bool) {
        let vr = [self.vr(name)];
        let mut v = [-1];
        // SAFETY: arrays of length 1.
        let s = unsafe { fmi2GetBoolean(self.c, vr.as_ptr(), 1, v.as_mut_ptr()) };
        assert!(v[0] == 0 || v[0] == 1 || s == ERROR);
        (s, v[0] == 1)
    }

    pub fn set_bool(&self, name: &str, value: bool) -> fmi2Status {
        let vr = [self.vr(name)];
        // SAFETY: arrays of length 1.
        unsafe { fmi2SetBoolean(self.c, vr.as_ptr(), 1, [i32::from(value)].as_ptr()) }
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, FMI2_TRUE) }
    }

    /// All log lines so far.
    pub fn lines(&self) -> Vec<Line> {
        self.log.lock().unwrap().clone()
    }

    /// Whether some line of `status` contains `text`.
    pub fn logged(&self, status: fmi2Status, text: &str) -> bool {
        self.lines()
            .iter()
            .any(|l| l.status == status && l.message.contains(text))
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from fmi2Instantiate and is freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// A C string pointer that lives for the program (for tests).
pub fn leak(s: &str) -> *const c_char {
    CString::new(s).unwrap().into_raw()
}
