//! Exported Co-Simulation stepping and status functions.

use std::ffi::c_int;

use super::api_common::{out, shell};
use super::ffi_types::*;
use super::state::Function;

/// `fmi2DoStep`: advance from `currentCommunicationPoint` (must equal the
/// FMU time) by `communicationStepSize > 0` (s); `fmi2Discard` if the
/// inputs cannot be solved (see the crate docs).
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    shell(c, Function::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// `fmi2CancelStep`: steps are never asynchronous, so never allowed.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    shell(c, Function::CancelStep, |_| {
        unreachable!("fmi2CancelStep is allowed in no state of this FMU")
    })
}

/// `fmi2GetStatus`: `fmi2Discard` (no kind is provided).
///
/// # Safety
/// `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Status,
) -> fmi2Status {
    shell(c, Function::GetStatus, |inst| {
        // SAFETY: `value` is writable (importer's duty).
        unsafe { out(value, "value") }?;
        inst.status_kind(fmi2StatusKind::from_raw(s))
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (s); `fmi2Discard` for
/// other kinds.
///
/// # Safety
/// `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    shell(c, Function::GetRealStatus, |inst| {
        // SAFETY: `value` is writable (importer's duty).
        let v = unsafe { out(value, "value") }?;
        inst.real_status(fmi2StatusKind::from_raw(s), v)
    })
}

/// `fmi2GetIntegerStatus`: `fmi2Discard` (no kind is provided).
///
/// # Safety
/// `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    shell(c, Function::GetIntegerStatus, |inst| {
        // SAFETY: `value` is writable (importer's duty).
        unsafe { out(value, "value") }?;
        inst.integer_status(fmi2StatusKind::from_raw(s))
    })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`; `fmi2Discard` for other kinds.
///
/// # Safety
/// `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    shell(c, Function::GetBooleanStatus, |inst| {
        // SAFETY: `value` is writable (importer's duty).
        let v = unsafe { out(value, "value") }?;
        inst.boolean_status(fmi2StatusKind::from_raw(s), v)
    })
}

/// `fmi2GetStringStatus`: `fmi2Discard` (no kind is provided).
///
/// # Safety
/// `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    shell(c, Function::GetStringStatus, |inst| {
        // SAFETY: `value` is writable (importer's duty).
        unsafe { out(value, "value") }?;
        inst.string_status(fmi2StatusKind::from_raw(s))
    })
}
