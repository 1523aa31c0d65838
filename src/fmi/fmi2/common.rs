//! Exported FMI 2.0 functions of both interfaces: version queries,
//! instantiate/free, debug logging, setup, initialization, terminate,
//! reset, getters and setters, FMU states, directional derivatives.
//! NULL arrays are allowed with `n = 0`.

use std::ffi::{c_char, c_int};

use super::types::*;
use super::{shell, Fmi2Logger};
use crate::fmi::derivatives::Product;
use crate::fmi::exports::{
    fmu_state_functions, instance_calls, logging_and_free_functions, new_instance,
};
use crate::fmi::instance::Interface;
use crate::fmi::logging::{to_cstring, Logger};
use crate::fmi::shell::{instantiate, slice, slice_mut, text};
use crate::fmi::state::mask::*;
use crate::fmi::table::VarType;
use crate::fmi::values::{Accessor, Addressing};

// The states each function is allowed in (FMI 2.0, tables 3.2.3 and 4.2.4).
const MASK_SET_DEBUG_LOGGING: u16 = ANY;
const MASK_SETUP_EXPERIMENT: u16 = INST;
const MASK_ENTER_INITIALIZATION_MODE: u16 = INST;
const MASK_EXIT_INITIALIZATION_MODE: u16 = INIT;
const MASK_TERMINATE: u16 = STEP | FAIL | EVENT | CONT;
const MASK_RESET: u16 = ANY;
const MASK_GET: u16 = READ;
const MASK_SET: u16 = WRITE;
const MASK_FMU_STATE: u16 = ANY;
const MASK_GET_DIRECTIONAL_DERIVATIVE: u16 = READ;

/// An FMI 2.0 accessor: every value reference is one scalar element.
const fn accessor<T>(
    c_type: &'static str,
    types: &'static [VarType],
    to_c: fn(f64) -> T,
    from_c: fn(T) -> f64,
) -> Accessor<T> {
    Accessor::new(Addressing::Elements, c_type, types, to_c, from_c)
}

/// Real variables.
const REAL: Accessor<fmi2Real> = accessor("fmi2Real", &[VarType::Real], |x| x, |x| x);
/// Integer variables, and the Enumerations (read as Integers).
const INTEGER: Accessor<fmi2Integer> = accessor(
    "fmi2Integer",
    &[VarType::Integer, VarType::Enumeration],
    |x| x as fmi2Integer,
    f64::from,
);
/// Boolean variables (`fmi2True` = 1, `fmi2False` = 0; any non-zero value
/// set is true).
const BOOLEAN: Accessor<fmi2Boolean> = accessor(
    "fmi2Boolean",
    &[VarType::Boolean],
    |x| fmi2Boolean::from(x != 0.0),
    |x| f64::from(u8::from(x != 0)),
);
/// There are no String variables.
const STRING: Accessor<fmi2String> = accessor("fmi2String", &[], |_| std::ptr::null(), |_| 0.0);

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: an instance of the model whose GUID is `fmuGUID`, for
/// Co-Simulation or Model Exchange (`fmuType`); NULL (and a logged reason)
/// for an unknown GUID or type. `functions`, its logger, `instanceName`
/// and `fmuResourceLocation` may be NULL.
///
/// # Safety
/// Non-null strings must be NUL-terminated; a non-null `functions` must
/// point to an `fmi2CallbackFunctions`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: c_int,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    instantiate(|| {
        // SAFETY: the importer hands a valid callbacks struct or NULL.
        let callbacks = unsafe { functions.as_ref() }.copied();
        // SAFETY: NUL-terminated strings or NULL (the importer's duty).
        let (name, guid, resources) =
            unsafe { (text(instanceName), text(fmuGUID), text(fmuResourceLocation)) };
        let logger = Fmi2Logger {
            logger: callbacks.and_then(|c| c.logger),
            environment: callbacks.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
            instance_name: to_cstring(&name.unwrap_or_default()),
        };
        let log = Logger::new(Box::new(logger), loggingOn != FMI2_FALSE);
        let interface = match fmi2Type::from_raw(fmuType) {
            Some(fmi2Type::fmi2CoSimulation) => Ok(Interface::Fmi2Cs),
            Some(fmi2Type::fmi2ModelExchange) => Ok(Interface::Fmi2Me),
            None => Err(format!("fmuType = {fmuType} is no fmi2Type")),
        };
        new_instance(
            "fmi2Instantiate",
            interface,
            log,
            guid.as_deref(),
            resources.as_deref(),
        )
    })
}

/// `fmi2SetupExperiment`: start time and optional stop time (s). The
/// tolerance is ignored: the solver tolerance is the parameter `tolerance`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let stop = (stopTimeDefined != FMI2_FALSE).then_some(stopTime);
    shell(c, "fmi2SetupExperiment", MASK_SETUP_EXPERIMENT, |inst| {
        inst.setup_experiment(startTime, stop)
    })
}

logging_and_free_functions! {
    shell: shell, status: fmi2Status, boolean: fmi2Boolean, string: fmi2String;
    fmi2SetDebugLogging(MASK_SET_DEBUG_LOGGING), fmi2FreeInstance,
}

instance_calls! {
    shell: shell, status: fmi2Status;
    fmi2EnterInitializationMode(MASK_ENTER_INITIALIZATION_MODE) => enter_initialization,
        "enter initialization mode.";
    fmi2ExitInitializationMode(MASK_EXIT_INITIALIZATION_MODE) => exit_initialization,
        "build the robot from the parameters (`fmi2Error` naming a bad one) and solve at the \
         start inputs; Co-Simulation then is in step mode, Model Exchange in event mode.";
    fmi2Terminate(MASK_TERMINATE) => terminate, "terminate.";
    fmi2Reset(MASK_RESET) => reset, "back to state instantiated with the start values.";
}

/// The getter and setter of one type: `vr[0..nvr]` through `$accessor`.
macro_rules! get_set {
    ($($get:ident, $set:ident, $t:ty, $accessor:ident, $get_doc:literal, $set_doc:literal;)*) => {$(
        #[doc = concat!("`", stringify!($get), "`: ", $get_doc)]
        ///
        /// # Safety
        /// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            shell(c, stringify!($get), MASK_GET, |inst| {
                // SAFETY: both arrays hold `nvr` elements (importer's duty).
                let (vr, value) =
                    unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
                inst.get_values(&$accessor, vr, value)
            })
        }

        #[doc = concat!("`", stringify!($set), "`: ", $set_doc)]
        ///
        /// # Safety
        /// `vr` and `value` point to `nvr` elements (or NULL with `nvr = 0`).
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            shell(c, stringify!($set), MASK_SET, |inst| {
                // SAFETY: both arrays hold `nvr` elements (importer's duty).
                let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
                inst.set_values(&$accessor, vr, value)
            })
        }
    )*};
}

get_set! {
    fmi2GetReal, fmi2SetReal, fmi2Real, REAL,
        "outputs are solved first if inputs changed (`fmi2Warning` if that solve failed).",
        "inputs and parameters, per the state table; a non-finite value is an error naming \
         the variable.";
    fmi2GetInteger, fmi2SetInteger, fmi2Integer, INTEGER,
        "the Integer and Enumeration (`failure`) variables.",
        "the Integer parameters.";
    fmi2GetBoolean, fmi2SetBoolean, fmi2Boolean, BOOLEAN,
        "`fmi2True` = 1, `fmi2False` = 0.",
        "any non-zero value is true.";
    fmi2GetString, fmi2SetString, fmi2String, STRING,
        "there are no String variables.",
        "there are no String variables.";
}

fmu_state_functions! {
    shell: shell, status: fmi2Status, mask: MASK_FMU_STATE, byte: fmi2Byte, arg: "FMUstate",
    get: fmi2GetFMUstate, set: fmi2SetFMUstate, free: fmi2FreeFMUstate,
    size: fmi2SerializedFMUstateSize, serialize: fmi2SerializeFMUstate,
    deserialize: fmi2DeSerializeFMUstate,
}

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
    shell(
        c,
        "fmi2GetDirectionalDerivative",
        MASK_GET_DIRECTIONAL_DERIVATIVE,
        |inst| {
            // SAFETY: each array holds its stated number of elements (importer's duty).
            let (unknown, known, seed, sensitivity) = unsafe {
                (
                    slice(vUnknown_ref, nUnknown, "vUnknown_ref")?,
                    slice(vKnown_ref, nKnown, "vKnown_ref")?,
                    slice(dvKnown, nKnown, "dvKnown")?,
                    slice_mut(dvUnknown, nUnknown, "dvUnknown")?,
                )
            };
            let refs = (unknown, known);
            inst.derivative(&REAL, Product::Directional, refs, seed, sensitivity)
        },
    )
}
