//! Exported FMI 3.0 functions: Co-Simulation on the instance shared with
//! FMI 2.0. Arrays are whole variables (one value reference, all elements
//! row-major). The FMU declares `hasEventMode = false`,
//! `mightReturnEarlyFromDoStep = false`, no clocks, no structural
//! parameters and no intermediate update, so the functions of those
//! features (and all of Model Exchange and Scheduled Execution) are
//! exported, as `fmi3Functions.h` asks, but refuse.
//!
//! `eventModeUsed = true` is refused at instantiation (the standard allows
//! it only with `hasEventMode = true`); `earlyReturnAllowed` needs nothing:
//! a step never returns early.

use std::ffi::c_char;

use super::types::*;
use super::{shell, Fmi3Logger};
use crate::fmi::derivatives::Product;
use crate::fmi::exports::{
    fmu_state_functions, instance_calls, logging_and_free_functions, new_instance,
};
use crate::fmi::instance::Interface;
use crate::fmi::logging::{Category, Level, Logger};
use crate::fmi::shell::{instantiate, out, slice, slice_mut, text};
use crate::fmi::state::mask::*;
use crate::fmi::status::{FmiError, FmiResult};
use crate::fmi::table::VarType;
use crate::fmi::values::{Accessor, Addressing};

// The states each function is allowed in (FMI 3.0, section 4.3, for an
// FMU without event mode).
const MASK_SET_DEBUG_LOGGING: u16 = ANY;
const MASK_ENTER_INITIALIZATION_MODE: u16 = INST;
const MASK_EXIT_INITIALIZATION_MODE: u16 = INIT;
const MASK_TERMINATE: u16 = STEP;
const MASK_RESET: u16 = ANY;
const MASK_GET: u16 = READ;
const MASK_SET: u16 = WRITE;
const MASK_FMU_STATE: u16 = ANY;
const MASK_DERIVATIVE: u16 = READ;
const MASK_DO_STEP: u16 = STEP;
const MASK_GET_OUTPUT_DERIVATIVES: u16 = STEP | TERM | ERR;
/// Features this FMU does not have: the body explains.
const MASK_UNSUPPORTED: u16 = ANY;
/// Event mode, Model Exchange modes: never entered.
const MASK_NEVER: u16 = NONE;

fn unsupported(what: &str) -> FmiResult {
    Err(FmiError::Unsupported(what.to_string()))
}

/// An FMI 3.0 accessor: every value reference is a whole variable.
const fn accessor<T>(
    c_type: &'static str,
    types: &'static [VarType],
    to_c: fn(f64) -> T,
    from_c: fn(T) -> f64,
) -> Accessor<T> {
    Accessor::new(Addressing::Variables, c_type, types, to_c, from_c)
}

/// Real variables.
const FLOAT64: Accessor<fmi3Float64> = accessor("fmi3Float64", &[VarType::Real], |x| x, |x| x);
/// Integer variables.
const INT32: Accessor<fmi3Int32> = accessor(
    "fmi3Int32",
    &[VarType::Integer],
    |x| x as fmi3Int32,
    f64::from,
);
/// Enumeration variables.
const INT64: Accessor<fmi3Int64> = accessor(
    "fmi3Int64",
    &[VarType::Enumeration],
    |x| x as fmi3Int64,
    |x| x as f64,
);
/// Boolean variables (any non-zero byte set is true).
const BOOLEAN: Accessor<fmi3Boolean> = accessor(
    "fmi3Boolean",
    &[VarType::Boolean],
    |x| fmi3Boolean::from(x != 0.0),
    |x| f64::from(u8::from(x != 0)),
);

/// `fmi3GetVersion`: `"3.0"`.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateModelExchange`: not provided (NULL).
///
/// # Safety
/// Non-null strings must be NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    refuse_interface(instanceEnvironment, logMessage, "Model Exchange")
}

/// `fmi3InstantiateScheduledExecution`: not provided (NULL).
///
/// # Safety
/// Non-null strings must be NUL-terminated.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    refuse_interface(instanceEnvironment, logMessage, "Scheduled Execution")
}

fn refuse_interface(
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    what: &str,
) -> fmi3Instance {
    instantiate(|| {
        let logger = Fmi3Logger {
            logger: log,
            environment: env,
        };
        let log = Logger::new(Box::new(logger), false);
        let msg = format!("the FMI 3.0 FMU provides Co-Simulation only, not {what}");
        log.log(Level::Error, Category::StatusError, &msg);
        std::ptr::null_mut()
    })
}

/// `fmi3InstantiateCoSimulation`: an instance of the model whose
/// instantiation token is `instantiationToken`; NULL (and a logged reason)
/// for an unknown token, `eventModeUsed = true` (the FMU has no event
/// mode) or required intermediate variables (it provides no intermediate
/// update). `earlyReturnAllowed` is accepted either way: a step never
/// returns early.
///
/// # Safety
/// Non-null strings must be NUL-terminated;
/// `requiredIntermediateVariables` holds `nRequiredIntermediateVariables`
/// value references.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    instantiate(|| {
        // SAFETY: NUL-terminated strings or NULL (the importer's duty).
        let (_, token, resources) = unsafe {
            (
                text(instanceName),
                text(instantiationToken),
                text(resourcePath),
            )
        };
        let logger = Fmi3Logger {
            logger: logMessage,
            environment: instanceEnvironment,
        };
        let log = Logger::new(Box::new(logger), loggingOn != FMI3_FALSE);
        let interface = if eventModeUsed != FMI3_FALSE {
            Err("eventModeUsed = true, but the FMU has hasEventMode = false".into())
        } else if nRequiredIntermediateVariables > 0 {
            Err(
                "required intermediate variables given, but providesIntermediateUpdate = false"
                    .into(),
            )
        } else {
            Ok(Interface::Fmi3Cs)
        };
        let (token, resources) = (token.as_deref(), resources.as_deref());
        new_instance(
            "fmi3InstantiateCoSimulation",
            interface,
            log,
            token,
            resources,
        )
    })
}

/// `fmi3EnterInitializationMode`: start and optional stop time (s). The
/// tolerance is ignored: the solver tolerance is the parameter `tolerance`.
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let stop = (stopTimeDefined != FMI3_FALSE).then_some(stopTime);
    shell(
        instance,
        "fmi3EnterInitializationMode",
        MASK_ENTER_INITIALIZATION_MODE,
        |inst| {
            inst.setup_experiment(startTime, stop)
                .and(inst.enter_initialization())
        },
    )
}

logging_and_free_functions! {
    shell: shell, status: fmi3Status, boolean: fmi3Boolean, string: fmi3String;
    fmi3SetDebugLogging(MASK_SET_DEBUG_LOGGING), fmi3FreeInstance,
}

instance_calls! {
    shell: shell, status: fmi3Status;
    fmi3ExitInitializationMode(MASK_EXIT_INITIALIZATION_MODE) => exit_initialization,
        "build the robot (`fmi3Error` naming a bad parameter), solve at the start inputs, \
         enter step mode.";
    fmi3Terminate(MASK_TERMINATE) => terminate, "terminate.";
    fmi3Reset(MASK_RESET) => reset, "back to state instantiated with the start values.";
}

/// The getter and setter of one type: the variables `valueReferences`
/// (arrays row-major, `nValues` values in all) through `$accessor`.
macro_rules! get_set {
    ($($get:ident, $set:ident, $t:ty, $accessor:ident, $get_doc:literal, $set_doc:literal;)*) => {$(
        #[doc = concat!("`", stringify!($get), "`: ", $get_doc)]
        ///
        /// # Safety
        /// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            shell(instance, stringify!($get), MASK_GET, |inst| {
                // SAFETY: the arrays hold their stated lengths (importer's duty).
                let (vr, values) = unsafe {
                    (
                        slice(valueReferences, nValueReferences, "valueReferences")?,
                        slice_mut(values, nValues, "values")?,
                    )
                };
                inst.get_values(&$accessor, vr, values)
            })
        }

        #[doc = concat!("`", stringify!($set), "`: ", $set_doc)]
        ///
        /// # Safety
        /// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            shell(instance, stringify!($set), MASK_SET, |inst| {
                // SAFETY: the arrays hold their stated lengths (importer's duty).
                let (vr, values) = unsafe {
                    (
                        slice(valueReferences, nValueReferences, "valueReferences")?,
                        slice(values, nValues, "values")?,
                    )
                };
                inst.set_values(&$accessor, vr, values)
            })
        }
    )*};
}

get_set! {
    fmi3GetFloat64, fmi3SetFloat64, fmi3Float64, FLOAT64,
        "outputs are solved first if inputs changed.",
        "inputs and parameters, per the state table; a non-finite value is an error naming \
         the variable.";
    fmi3GetInt32, fmi3SetInt32, fmi3Int32, INT32,
        "the Integer variables.",
        "the Integer parameters.";
    fmi3GetInt64, fmi3SetInt64, fmi3Int64, INT64,
        "the Enumeration variables (`failure`).",
        "the Enumeration variables, all outputs (an error).";
    fmi3GetBoolean, fmi3SetBoolean, fmi3Boolean, BOOLEAN,
        "`fmi3True` = 1, `fmi3False` = 0.",
        "any non-zero byte is true.";
}

/// The getter and setter of a type without variables: only the empty call
/// succeeds. `$name` names the type in messages; the arguments after the
/// value references are the type's own.
macro_rules! no_variables_of_type {
    ($get:ident, $set:ident, $t:ty) => {
        no_variables_of_type!($get, $set, stringify!($t),
            (_values: *mut $t, _nValues: usize), (_values: *const $t, _nValues: usize));
    };
    ($get:ident, $set:ident, $name:expr, ($($ga:ident: $gt:ty),*), ($($sa:ident: $st:ty),*)) => {
        #[doc = concat!("`", stringify!($get), "`: there are no variables of this type.")]
        ///
        /// # Safety
        /// `valueReferences` holds `nValueReferences` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $($ga: $gt),*
        ) -> fmi3Status {
            shell(instance, stringify!($get), MASK_GET, |inst| {
                // SAFETY: the array holds its stated length (importer's duty).
                let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                inst.no_variables(vr, $name)
            })
        }

        #[doc = concat!("`", stringify!($set), "`: there are no variables of this type.")]
        ///
        /// # Safety
        /// `valueReferences` holds `nValueReferences` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $($sa: $st),*
        ) -> fmi3Status {
            shell(instance, stringify!($set), MASK_SET, |inst| {
                // SAFETY: the array holds its stated length (importer's duty).
                let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                inst.no_variables(vr, $name)
            })
        }
    };
}

no_variables_of_type!(fmi3GetFloat32, fmi3SetFloat32, f32);
no_variables_of_type!(fmi3GetInt8, fmi3SetInt8, i8);
no_variables_of_type!(fmi3GetUInt8, fmi3SetUInt8, u8);
no_variables_of_type!(fmi3GetInt16, fmi3SetInt16, i16);
no_variables_of_type!(fmi3GetUInt16, fmi3SetUInt16, u16);
no_variables_of_type!(fmi3GetUInt32, fmi3SetUInt32, u32);
no_variables_of_type!(fmi3GetUInt64, fmi3SetUInt64, u64);
no_variables_of_type!(fmi3GetString, fmi3SetString, fmi3String);
no_variables_of_type!(fmi3GetBinary, fmi3SetBinary, "fmi3Binary",
    (_valueSizes: *mut usize, _values: *mut fmi3Binary, _nValues: usize),
    (_valueSizes: *const usize, _values: *const fmi3Binary, _nValues: usize));
no_variables_of_type!(fmi3GetClock, fmi3SetClock, "fmi3Clock",
    (_values: *mut fmi3Clock), (_values: *const fmi3Clock));

fmu_state_functions! {
    shell: shell, status: fmi3Status, mask: MASK_FMU_STATE, byte: fmi3Byte, arg: "FMUState",
    get: fmi3GetFMUState, set: fmi3SetFMUState, free: fmi3FreeFMUState,
    size: fmi3SerializedFMUStateSize, serialize: fmi3SerializeFMUState,
    deserialize: fmi3DeserializeFMUState,
}

/// A derivative function: `$product` of `J = ∂unknowns/∂knowns` (Real
/// outputs over Real inputs, arrays row-major).
macro_rules! derivative_function {
    ($($name:ident, $product:expr, $doc:literal;)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: ", $doc)]
        ///
        /// # Safety
        /// Each array holds its stated number of elements (NULL if zero).
        #[no_mangle]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            unknowns: *const fmi3ValueReference,
            nUnknowns: usize,
            knowns: *const fmi3ValueReference,
            nKnowns: usize,
            seed: *const fmi3Float64,
            nSeed: usize,
            sensitivity: *mut fmi3Float64,
            nSensitivity: usize,
        ) -> fmi3Status {
            shell(instance, stringify!($name), MASK_DERIVATIVE, |inst| {
                // SAFETY: each array holds its stated number of elements (importer's duty).
                let (unknowns, knowns, seed, sensitivity) = unsafe {
                    (
                        slice(unknowns, nUnknowns, "unknowns")?,
                        slice(knowns, nKnowns, "knowns")?,
                        slice(seed, nSeed, "seed")?,
                        slice_mut(sensitivity, nSensitivity, "sensitivity")?,
                    )
                };
                let refs = (unknowns, knowns);
                inst.derivative(&FLOAT64, $product, refs, seed, sensitivity)
            })
        }
    )*};
}

derivative_function! {
    fmi3GetDirectionalDerivative, Product::Directional,
        "`sensitivity = J · seed`, `J` the exact `∂unknowns/∂knowns` (Real outputs over Real \
         inputs, arrays row-major).";
    fmi3GetAdjointDerivative, Product::Adjoint,
        "`sensitivity = Jᵀ · seed` (seed over the unknowns, sensitivity over the knowns).";
}

/// Functions of features this FMU does not have (event mode, configuration
/// mode, clocks, per-element dependencies, discrete states, Model Exchange,
/// Scheduled Execution): exported as the header asks, always an error.
/// Entries are `name(mask, why, further arguments);`.
macro_rules! refused {
    ($($name:ident($mask:expr, $why:literal $(, $arg:ident: $t:ty)*);)*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`: not provided (", $why, ").")]
            ///
            /// # Safety
            /// `instance` is NULL or a live instance.
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
                shell(instance, stringify!($name), $mask, |_| unsupported($why))
            }
        )*
    };
}

refused! {
    fmi3EnterEventMode(MASK_NEVER, "event mode (hasEventMode = false)");
    fmi3GetNumberOfVariableDependencies(MASK_UNSUPPORTED,
        "per-element dependencies (providesPerElementDependencies = false)",
        _valueReference: fmi3ValueReference, _nDependencies: *mut usize);
    fmi3GetVariableDependencies(MASK_UNSUPPORTED,
        "per-element dependencies (providesPerElementDependencies = false)",
        _dependent: fmi3ValueReference, _elementIndicesOfDependent: *mut usize,
        _independents: *mut fmi3ValueReference, _elementIndicesOfIndependents: *mut usize,
        _dependencyKinds: *mut fmi3DependencyKind, _nDependencies: usize);
    fmi3EnterConfigurationMode(MASK_UNSUPPORTED, "no structural parameters");
    fmi3ExitConfigurationMode(MASK_UNSUPPORTED, "no structural parameters");
    fmi3GetIntervalDecimal(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _intervals: *mut fmi3Float64, _qualifiers: *mut i32);
    fmi3GetIntervalFraction(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference,
        _n: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut i32);
    fmi3GetShiftDecimal(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _shifts: *mut fmi3Float64);
    fmi3GetShiftFraction(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _counters: *mut u64, _resolutions: *mut u64);
    fmi3SetIntervalDecimal(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _intervals: *const fmi3Float64);
    fmi3SetIntervalFraction(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference,
        _n: usize, _counters: *const u64, _resolutions: *const u64);
    fmi3SetShiftDecimal(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _shifts: *const fmi3Float64);
    fmi3SetShiftFraction(MASK_UNSUPPORTED, "no clocks", _vr: *const fmi3ValueReference, _n: usize,
        _counters: *const u64, _resolutions: *const u64);
    fmi3EvaluateDiscreteStates(MASK_NEVER, "no event mode");
    fmi3UpdateDiscreteStates(MASK_NEVER, "no event mode",
        _discreteStatesNeedUpdate: *mut fmi3Boolean, _terminateSimulation: *mut fmi3Boolean,
        _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
        _valuesOfContinuousStatesChanged: *mut fmi3Boolean, _nextEventTimeDefined: *mut fmi3Boolean,
        _nextEventTime: *mut fmi3Float64);
    fmi3EnterContinuousTimeMode(MASK_NEVER, "Co-Simulation only");
    fmi3CompletedIntegratorStep(MASK_NEVER, "Co-Simulation only",
        _noSetFMUStatePriorToCurrentPoint: fmi3Boolean, _enterEventMode: *mut fmi3Boolean,
        _terminateSimulation: *mut fmi3Boolean);
    fmi3SetTime(MASK_NEVER, "Co-Simulation only", _time: fmi3Float64);
    fmi3SetContinuousStates(MASK_NEVER, "Co-Simulation only", _x: *const fmi3Float64, _n: usize);
    fmi3GetContinuousStateDerivatives(MASK_NEVER, "Co-Simulation only", _d: *mut fmi3Float64,
        _n: usize);
    fmi3GetEventIndicators(MASK_NEVER, "Co-Simulation only", _z: *mut fmi3Float64, _n: usize);
    fmi3GetContinuousStates(MASK_NEVER, "Co-Simulation only", _x: *mut fmi3Float64, _n: usize);
    fmi3GetNominalsOfContinuousStates(MASK_NEVER, "Co-Simulation only", _x: *mut fmi3Float64,
        _n: usize);
    fmi3GetNumberOfEventIndicators(MASK_NEVER, "Co-Simulation only", _n: *mut usize);
    fmi3GetNumberOfContinuousStates(MASK_NEVER, "Co-Simulation only", _n: *mut usize);
    fmi3EnterStepMode(MASK_NEVER, "no event mode: initialization ends in step mode");
    fmi3ActivateModelPartition(MASK_NEVER, "Co-Simulation only",
        _clockReference: fmi3ValueReference, _activationTime: fmi3Float64);
}

/// `fmi3GetOutputDerivatives`: not provided (`maxOutputDerivativeOrder =
/// 0`); only the empty call succeeds.
///
/// # Safety
/// `valueReferences` and `orders` hold `nValueReferences` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    shell(
        instance,
        "fmi3GetOutputDerivatives",
        MASK_GET_OUTPUT_DERIVATIVES,
        |inst| {
            // SAFETY: the arrays hold `nValueReferences` elements (importer's duty).
            let (vr, orders) = unsafe {
                (
                    slice(valueReferences, nValueReferences, "valueReferences")?,
                    slice(orders, nValueReferences, "orders")?,
                )
            };
            inst.get_output_derivatives(vr, orders)
        },
    )
}

/// `fmi3DoStep`: advance from `currentCommunicationPoint` (the FMU time) by
/// `communicationStepSize > 0` (s). A failed solve gives `fmi3Discard` with
/// `terminateSimulation = true` (or `fmi3Warning` with
/// `continue_on_failure`); the step never returns early and never needs
/// event handling.
///
/// # Safety
/// The four output pointers are writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    shell(instance, "fmi3DoStep", MASK_DO_STEP, |inst| {
        // SAFETY: the outputs are writable (importer's duty).
        let (event, term, early, last) = unsafe {
            (
                out(eventHandlingNeeded, "eventHandlingNeeded")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(earlyReturn, "earlyReturn")?,
                out(lastSuccessfulTime, "lastSuccessfulTime")?,
            )
        };
        let outcome = inst.do_step(currentCommunicationPoint, communicationStepSize);
        (*event, *early) = (FMI3_FALSE, FMI3_FALSE);
        *term = u8::from(inst.data.terminated);
        *last = inst.data.last_successful_time;
        outcome
    })
}
