//! Exported derivative functions: directional derivatives, input and
//! output derivatives.

use super::api_common::{shell, slice, slice_mut};
use super::ffi_types::*;
use super::state::Function;

/// `fmi2GetDirectionalDerivative`: `dvUnknown = J · dvKnown` with `J` the
/// exact `∂outputs/∂inputs` at the converged solution.
///
/// # Safety
/// The arrays hold `nUnknown` resp. `nKnown` elements (NULL if zero).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    shell(c, Function::GetDirectionalDerivative, |inst| {
        // SAFETY: each array holds its stated number of elements (importer's duty).
        let (unknown, known, dv_known, dv_unknown) = unsafe {
            (
                slice(vUnknown_ref, nUnknown, "vUnknown_ref")?,
                slice(vKnown_ref, nKnown, "vKnown_ref")?,
                slice(dvKnown, nKnown, "dvKnown")?,
                slice_mut(dvUnknown, nUnknown, "dvUnknown")?,
            )
        };
        inst.directional_derivative(unknown, known, dv_known, dv_unknown)
    })
}

/// `fmi2SetRealInputDerivatives`: not provided (`canInterpolateInputs =
/// false`); only `nvr = 0` succeeds.
///
/// # Safety
/// The arrays hold `nvr` elements (NULL if zero).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    shell(c, Function::SetRealInputDerivatives, |inst| {
        // SAFETY: each array holds `nvr` elements (importer's duty).
        let (vr, _, _) = unsafe {
            (
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice(value, nvr, "value")?,
            )
        };
        inst.set_input_derivatives(vr)
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided
/// (`maxOutputDerivativeOrder = 0`); only `nvr = 0` succeeds.
///
/// # Safety
/// The arrays hold `nvr` elements (NULL if zero).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    shell(c, Function::GetRealOutputDerivatives, |inst| {
        // SAFETY: each array holds `nvr` elements (importer's duty).
        let (vr, order, _) = unsafe {
            (
                slice(vr, nvr, "vr")?,
                slice(order, nvr, "order")?,
                slice_mut(value, nvr, "value")?,
            )
        };
        inst.get_output_derivatives(vr, order)
    })
}
