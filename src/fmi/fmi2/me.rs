//! Exported FMI 2.0 Model Exchange functions. The model has zero
//! continuous states and zero event indicators: it is an algebraic
//! function of its inputs (like the Reference FMU `Feedthrough`), so the
//! importer's solver only sets time and inputs and reads outputs, which are
//! solved lazily on the first `fmi2GetReal` after a `fmi2SetReal`.

use super::shell;
use super::types::*;
use crate::fmi::exports::instance_calls;
use crate::fmi::shell::{out, slice_mut};
use crate::fmi::state::mask::*;
use crate::fmi::status::Outcome;
use crate::fmi::step::EventReport;

// The states each function is allowed in (FMI 2.0, table 3.2.3).
const MASK_ENTER_EVENT_MODE: u16 = EVENT | CONT;
const MASK_NEW_DISCRETE_STATES: u16 = EVENT;
const MASK_ENTER_CONTINUOUS_TIME_MODE: u16 = EVENT;
const MASK_COMPLETED_INTEGRATOR_STEP: u16 = CONT;
const MASK_SET_TIME: u16 = EVENT | CONT;
const MASK_SET_CONTINUOUS_STATES: u16 = CONT;
const MASK_GET_DERIVATIVES: u16 = INIT | EVENT | CONT | TERM | ERR;
const MASK_GET_EVENT_INDICATORS: u16 = INIT | EVENT | CONT | TERM | ERR;
const MASK_GET_CONTINUOUS_STATES: u16 = INIT | EVENT | CONT | TERM | ERR;
const MASK_GET_NOMINALS: u16 = INST | INIT | EVENT | CONT | TERM | ERR;

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}

instance_calls! {
    shell: shell, status: fmi2Status;
    fmi2EnterEventMode(MASK_ENTER_EVENT_MODE) => enter_event_mode, "enter event mode.";
    fmi2EnterContinuousTimeMode(MASK_ENTER_CONTINUOUS_TIME_MODE) => enter_continuous_time_mode,
        "enter continuous-time mode.";
}

/// `fmi2NewDiscreteStates`: no discrete states, so no further event
/// iteration, no time event, nothing changed.
///
/// # Safety
/// `fmi2eventInfo` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    shell(
        c,
        "fmi2NewDiscreteStates",
        MASK_NEW_DISCRETE_STATES,
        |inst| {
            // SAFETY: `fmi2eventInfo` is writable (importer's duty).
            let info = unsafe { out(fmi2eventInfo, "fmi2eventInfo") }?;
            let mut r = EventReport::default();
            let outcome = inst.new_discrete_states(&mut r)?;
            *info = fmi2EventInfo {
                newDiscreteStatesNeeded: boolean(r.discrete_states_need_update),
                terminateSimulation: boolean(r.terminate_simulation),
                ..fmi2EventInfo::default()
            };
            Ok(outcome)
        },
    )
}

/// `fmi2CompletedIntegratorStep`: never asks for an event.
///
/// # Safety
/// `enterEventMode` and `terminateSimulation` are writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    shell(
        c,
        "fmi2CompletedIntegratorStep",
        MASK_COMPLETED_INTEGRATOR_STEP,
        |inst| {
            // SAFETY: both are writable (importer's duty).
            let (event, term) = unsafe {
                (
                    out(enterEventMode, "enterEventMode")?,
                    out(terminateSimulation, "terminateSimulation")?,
                )
            };
            let (e, t) = inst.completed_integrator_step()?;
            (*event, *term) = (boolean(e), boolean(t));
            Ok(Outcome::Ok)
        },
    )
}

/// `fmi2SetTime`: the independent variable, s.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    shell(c, "fmi2SetTime", MASK_SET_TIME, |inst| inst.set_time(time))
}

/// `fmi2SetContinuousStates`: there are none (`nx` must be 0).
///
/// # Safety
/// `x` holds `nx` elements (NULL if zero).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    shell(
        c,
        "fmi2SetContinuousStates",
        MASK_SET_CONTINUOUS_STATES,
        |inst| inst.no_states(nx, "fmi2SetContinuousStates"),
    )
}

/// The getters of the (absent) continuous states and event indicators:
/// `name(mask, array, length);`, only the empty call succeeds.
macro_rules! no_states {
    ($($name:ident($mask:expr, $array:ident, $n:ident);)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: there are none (`", stringify!($n),
                "` must be 0).")]
            ///
            /// # Safety
            #[doc = concat!("`", stringify!($array), "` holds `", stringify!($n),
                "` elements (NULL if zero).")]
            #[no_mangle]
            pub unsafe extern "C" fn $name(
                c: fmi2Component,
                $array: *mut fmi2Real,
                $n: usize,
            ) -> fmi2Status {
                shell(c, stringify!($name), $mask, |inst| {
                    // SAFETY: `$n` writable elements (importer's duty).
                    unsafe { slice_mut($array, $n, stringify!($array)) }?;
                    inst.no_states($n, stringify!($name))
                })
            }
        )*
    };
}

no_states! {
    fmi2GetDerivatives(MASK_GET_DERIVATIVES, derivatives, nx);
    fmi2GetEventIndicators(MASK_GET_EVENT_INDICATORS, eventIndicators, ni);
    fmi2GetContinuousStates(MASK_GET_CONTINUOUS_STATES, x, nx);
    fmi2GetNominalsOfContinuousStates(MASK_GET_NOMINALS, x_nominal, nx);
}
