//! Exported FMI 2.0 Co-Simulation functions: the step, its status queries
//! (`fmi2Get*Status`), and the (refused) input and output derivatives.

use std::ffi::c_int;

use super::shell;
use super::types::*;
use crate::fmi::instance::Instance;
use crate::fmi::logging::{Category, Level};
use crate::fmi::shell::{out, slice, slice_mut};
use crate::fmi::state::mask::*;
use crate::fmi::status::{FmiError, FmiResult, Outcome};

// The states each function is allowed in (FMI 2.0, table 4.2.4).
const MASK_DO_STEP: u16 = STEP;
const MASK_CANCEL_STEP: u16 = NONE;
const MASK_GET_STATUS: u16 = STEP | FAIL | TERM;
const MASK_SET_REAL_INPUT_DERIVATIVES: u16 = INST | INIT | STEP;
const MASK_GET_REAL_OUTPUT_DERIVATIVES: u16 = STEP | FAIL | TERM | ERR;

/// The status queries: no asynchronous steps, so only
/// `fmi2LastSuccessfulTime` and `fmi2Terminated` are provided.
impl Instance {
    /// A kind `function` does not provide: discard.
    fn status_not_provided<T>(
        &self,
        function: &str,
        kind: Option<fmi2StatusKind>,
        _value: &mut T,
    ) -> FmiResult {
        self.log.log(
            Level::Discard,
            Category::StatusDiscard,
            &format!("{function}: status kind {kind:?} is not provided"),
        );
        Ok(Outcome::Discard)
    }

    /// `fmi2LastSuccessfulTime` (s).
    fn real_status(
        &self,
        f: &str,
        kind: Option<fmi2StatusKind>,
        value: &mut fmi2Real,
    ) -> FmiResult {
        match kind {
            Some(fmi2StatusKind::fmi2LastSuccessfulTime) => {
                *value = self.data.last_successful_time;
                Ok(Outcome::Ok)
            }
            _ => self.status_not_provided(f, kind, value),
        }
    }

    /// `fmi2Terminated`.
    fn boolean_status(
        &self,
        f: &str,
        kind: Option<fmi2StatusKind>,
        value: &mut fmi2Boolean,
    ) -> FmiResult {
        match kind {
            Some(fmi2StatusKind::fmi2Terminated) => {
                *value = fmi2Boolean::from(self.data.terminated);
                Ok(Outcome::Ok)
            }
            _ => self.status_not_provided(f, kind, value),
        }
    }
}

/// The status queries `name(value type) => method, "doc";`.
macro_rules! status_queries {
    ($($name:ident($t:ty) => $method:ident, $doc:literal;)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: ", $doc)]
            ///
            /// # Safety
            /// `value` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn $name(
                c: fmi2Component,
                s: c_int,
                value: *mut $t,
            ) -> fmi2Status {
                shell(c, stringify!($name), MASK_GET_STATUS, |inst| {
                    // SAFETY: `value` is writable (importer's duty).
                    let value = unsafe { out(value, "value") }?;
                    inst.$method(stringify!($name), fmi2StatusKind::from_raw(s), value)
                })
            }
        )*
    };
}

status_queries! {
    fmi2GetStatus(fmi2Status) => status_not_provided, "`fmi2Discard` (no kind is provided).";
    fmi2GetRealStatus(fmi2Real) => real_status,
        "`fmi2LastSuccessfulTime` (s); `fmi2Discard` for other kinds.";
    fmi2GetIntegerStatus(fmi2Integer) => status_not_provided,
        "`fmi2Discard` (no kind is provided).";
    fmi2GetBooleanStatus(fmi2Boolean) => boolean_status,
        "`fmi2Terminated`; `fmi2Discard` for other kinds.";
    fmi2GetStringStatus(fmi2String) => status_not_provided,
        "`fmi2Discard` (no kind is provided).";
}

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
    shell(c, "fmi2DoStep", MASK_DO_STEP, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// `fmi2CancelStep`: steps are never asynchronous, so never allowed.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    shell(c, "fmi2CancelStep", MASK_CANCEL_STEP, |_| {
        Err(FmiError::Unsupported("asynchronous steps".into()))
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
    shell(
        c,
        "fmi2SetRealInputDerivatives",
        MASK_SET_REAL_INPUT_DERIVATIVES,
        |inst| {
            // SAFETY: each array holds `nvr` elements (importer's duty).
            let (vr, _, _) = unsafe {
                (
                    slice(vr, nvr, "vr")?,
                    slice(order, nvr, "order")?,
                    slice(value, nvr, "value")?,
                )
            };
            inst.set_input_derivatives(vr)
        },
    )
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
    shell(
        c,
        "fmi2GetRealOutputDerivatives",
        MASK_GET_REAL_OUTPUT_DERIVATIVES,
        |inst| {
            // SAFETY: each array holds `nvr` elements (importer's duty).
            let (vr, order, _) = unsafe {
                (
                    slice(vr, nvr, "vr")?,
                    slice(order, nvr, "order")?,
                    slice_mut(value, nvr, "value")?,
                )
            };
            inst.get_output_derivatives(vr, order)
        },
    )
}
