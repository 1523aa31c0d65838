//! The C types of the FMI 3.0 standard headers (`fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`), laid out for the C ABI.
//!
//! `fmi3Boolean` is a C `bool`; it is taken as a byte (`u8`, any non-zero
//! value is true) so that a bad byte from an importer is no undefined
//! behaviour.

#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_void};

/// `fmi3Instance`: opaque pointer to an FMU instance (owned by the FMU).
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: opaque pointer of the importer.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: opaque pointer to a saved FMU state (owned by the FMU).
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3Boolean` (C `bool`, taken as a byte).
pub type fmi3Boolean = u8;
/// `fmi3String`.
pub type fmi3String = *const c_char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`.
pub type fmi3Binary = *const u8;
/// `fmi3Clock` (C `bool`, taken as a byte).
pub type fmi3Clock = u8;

/// `fmi3True`.
pub const FMI3_TRUE: fmi3Boolean = 1;
/// `fmi3False`.
pub const FMI3_FALSE: fmi3Boolean = 0;

/// `fmi3Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi3Status {
    /// All well.
    fmi3OK = 0,
    /// Something is not right; see the log.
    fmi3Warning = 1,
    /// The step (or solve) could not be done; outputs keep their last good values.
    fmi3Discard = 2,
    /// The call failed.
    fmi3Error = 3,
    /// The FMU is broken for all instances (never returned by this FMU).
    fmi3Fatal = 4,
}

/// `fmi3DependencyKind`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum fmi3DependencyKind {
    /// Independent.
    fmi3Independent = 0,
    /// Constant factor.
    fmi3Constant = 1,
    /// Fixed factor.
    fmi3Fixed = 2,
    /// Tunable factor.
    fmi3Tunable = 3,
    /// Discrete factor.
    fmi3Discrete = 4,
    /// Any dependency.
    fmi3Dependent = 5,
}

/// `fmi3LogMessageCallback` `(env, status, category, message)`.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;

/// `fmi3IntermediateUpdateCallback`: never called (no intermediate updates).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;

/// `fmi3ClockUpdateCallback`: never called.
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback`: never called.
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback`: never called.
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

impl From<crate::fmi::logging::Level> for fmi3Status {
    fn from(l: crate::fmi::logging::Level) -> Self {
        use crate::fmi::logging::Level;
        match l {
            Level::Ok => fmi3Status::fmi3OK,
            Level::Warning => fmi3Status::fmi3Warning,
            Level::Discard => fmi3Status::fmi3Discard,
            Level::Error => fmi3Status::fmi3Error,
        }
    }
}
