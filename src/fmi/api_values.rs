//! Exported `fmi2Get*` / `fmi2Set*` for Real, Integer, Boolean and String.
//! NULL arrays are allowed with `nvr = 0`.

use super::api_common::{shell, slice, slice_mut};
use super::ffi_types::*;
use super::state::Function;

/// `fmi2GetReal`: values of `vr[0..nvr]`; outputs are solved first if
/// inputs changed (`fmi2Warning` if that solve failed).
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    shell(c, Function::GetReal, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_real(vr, value)
    })
}

/// `fmi2GetInteger`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    shell(c, Function::GetInteger, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_integer(vr, value)
    })
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    shell(c, Function::GetBoolean, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.get_boolean(vr, value)
    })
}

/// `fmi2GetString`: there are no String variables.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    shell(c, Function::GetString, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.no_strings(vr)
    })
}

/// `fmi2SetReal`: inputs and parameters, per the state table; a
/// non-finite value is an error naming the variable.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    shell(c, Function::SetReal, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_real(vr, value)
    })
}

/// `fmi2SetInteger`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    shell(c, Function::SetInteger, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_integer(vr, value)
    })
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    shell(c, Function::SetBoolean, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.set_boolean(vr, value)
    })
}

/// `fmi2SetString`: there are no String variables.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    shell(c, Function::SetString, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.no_strings(vr)
    })
}
