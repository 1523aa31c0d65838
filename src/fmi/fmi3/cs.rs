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

use super::shell;
use super::types::*;
use crate::fmi::derivatives::Product;
use crate::fmi::fmi2::common::{drop_state, put, saved, write_blob};
use crate::fmi::fmu_state::{deserialize, serialize};
use crate::fmi::instance::{Instance, Interface};
use crate::fmi::logging::{Callback, Category, Level, Logger};
use crate::fmi::resource::resource_path;
use crate::fmi::shell::{categories, instantiate, out, slice, slice_mut, text};
use crate::fmi::state::mask::*;
use crate::fmi::status::{FmiError, FmiResult, Outcome};
use crate::fmi::table::VarType;
use crate::fmi::tokens::model_by_token;
use crate::fmi::values::Refs;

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

/// `fmi3GetVersion`: `"3.0"`.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`: switch the named categories (all if none).
///
/// # Safety
/// `categories` points to `nCategories` NUL-terminated strings (or is NULL
/// with `nCategories = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories_: *const fmi3String,
) -> fmi3Status {
    shell(
        instance,
        "fmi3SetDebugLogging",
        MASK_SET_DEBUG_LOGGING,
        |inst| {
            // SAFETY: `categories_` holds `nCategories` strings (importer's duty).
            let names = unsafe { categories(categories_, nCategories) }?;
            inst.set_debug_logging(loggingOn != FMI3_FALSE, &names)
        },
    )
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
        let log = Logger::new(Callback::Fmi3(log), env, "", false);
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
        let (name, token, resources) = unsafe {
            (
                text(instanceName),
                text(instantiationToken),
                text(resourcePath),
            )
        };
        let log = Logger::new(
            Callback::Fmi3(logMessage),
            instanceEnvironment,
            &name.unwrap_or_default(),
            loggingOn != FMI3_FALSE,
        );
        let refuse = |why: String| {
            let msg = format!("fmi3InstantiateCoSimulation: {why}");
            log.log(Level::Error, Category::StatusError, &msg);
            std::ptr::null_mut()
        };
        if eventModeUsed != FMI3_FALSE {
            return refuse("eventModeUsed = true, but the FMU has hasEventMode = false".into());
        }
        if nRequiredIntermediateVariables > 0 {
            return refuse(
                "required intermediate variables given, but providesIntermediateUpdate = false"
                    .into(),
            );
        }
        let Some(model) = token
            .as_deref()
            .and_then(|t| model_by_token(Interface::Fmi3Cs, t))
        else {
            return refuse(match token.as_deref() {
                Some(t) => format!("unknown instantiation token {t:?}"),
                None => "no instantiation token given (NULL)".to_string(),
            });
        };
        let inst = Instance::new(model, Interface::Fmi3Cs, log);
        if inst.log.enabled(Category::Calls) {
            let msg = format!(
                "fmi3InstantiateCoSimulation: {}, resources {:?}",
                model.identifier(),
                resources.as_deref().and_then(resource_path)
            );
            inst.log.log(Level::Ok, Category::Calls, &msg);
        }
        Box::into_raw(Box::new(inst)).cast()
    })
}

/// `fmi3FreeInstance`: free `instance` (NULL is ignored).
///
/// # Safety
/// `instance` is NULL or an instance from `fmi3InstantiateCoSimulation`,
/// not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: forwarded from the importer's duty above.
    unsafe { crate::fmi::shell::free(instance, "fmi3FreeInstance") }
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

/// `fmi3ExitInitializationMode`: builds the robot (`fmi3Error` naming a bad
/// parameter), solves at the start inputs, enters step mode.
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    shell(
        instance,
        "fmi3ExitInitializationMode",
        MASK_EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization(),
    )
}

/// `fmi3EnterEventMode`: the FMU has no event mode.
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    shell(instance, "fmi3EnterEventMode", MASK_NEVER, |_| {
        unsupported("event mode (hasEventMode = false)")
    })
}

/// `fmi3Terminate`.
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    shell(instance, "fmi3Terminate", MASK_TERMINATE, |inst| {
        inst.terminate()
    })
}

/// `fmi3Reset`: back to state instantiated with the start values.
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    shell(instance, "fmi3Reset", MASK_RESET, |inst| inst.reset())
}

/// `fmi3GetFloat64`: the values of the variables `valueReferences`, arrays
/// row-major, `nValues` in all; outputs are solved first if inputs changed.
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3GetFloat64", MASK_GET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice_mut(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Real)?;
        inst.get(&sels, values, |x| x)
    })
}

/// `fmi3GetInt32`.
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3GetInt32", MASK_GET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice_mut(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Integer)?;
        inst.get(&sels, values, |x| x as fmi3Int32)
    })
}

/// `fmi3GetInt64`: the Enumeration variables (`failure`).
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3GetInt64", MASK_GET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice_mut(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Enumeration)?;
        inst.get(&sels, values, |x| x as fmi3Int64)
    })
}

/// `fmi3GetBoolean`.
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3GetBoolean", MASK_GET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice_mut(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Boolean)?;
        inst.get(&sels, values, |x| u8::from(x != 0.0))
    })
}

/// `fmi3SetFloat64`: inputs and parameters, per the state table; a
/// non-finite value is an error naming the variable.
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3SetFloat64", MASK_SET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Real)?;
        inst.set(&sels, values)
    })
}

/// `fmi3SetInt32`.
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3SetInt32", MASK_SET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Integer)?;
        let values: Vec<f64> = values.iter().map(|&x| f64::from(x)).collect();
        inst.set(&sels, &values)
    })
}

/// `fmi3SetInt64`: the Enumeration variables, all outputs (an error).
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3SetInt64", MASK_SET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Enumeration)?;
        let values: Vec<f64> = values.iter().map(|&x| x as f64).collect();
        inst.set(&sels, &values)
    })
}

/// `fmi3SetBoolean` (any non-zero byte is true).
///
/// # Safety
/// `valueReferences` holds `nValueReferences`, `values` `nValues` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3SetBoolean", MASK_SET, |inst| {
        // SAFETY: the arrays hold their stated lengths (importer's duty).
        let (vr, values) = unsafe {
            (
                slice(valueReferences, nValueReferences, "valueReferences")?,
                slice(values, nValues, "values")?,
            )
        };
        let sels = Refs::Fmi3.resolve(inst.model, vr, VarType::Boolean)?;
        let values: Vec<f64> = values
            .iter()
            .map(|&x| f64::from(u8::from(x != 0)))
            .collect();
        inst.set(&sels, &values)
    })
}

/// Getters and setters of the types without variables: only the empty
/// call succeeds.
macro_rules! no_variables_of_type {
    ($get:ident, $set:ident, $t:ty) => {
        #[doc = concat!("`", stringify!($get), "`: there are no variables of this type.")]
        ///
        /// # Safety
        /// `valueReferences` holds `nValueReferences` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $t,
            _nValues: usize,
        ) -> fmi3Status {
            shell(instance, stringify!($get), MASK_GET, |inst| {
                // SAFETY: the array holds its stated length (importer's duty).
                let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                inst.no_variables(vr, stringify!($t))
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
            _values: *const $t,
            _nValues: usize,
        ) -> fmi3Status {
            shell(instance, stringify!($set), MASK_SET, |inst| {
                // SAFETY: the array holds its stated length (importer's duty).
                let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                inst.no_variables(vr, stringify!($t))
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

/// `fmi3GetBinary`: there are no Binary variables.
///
/// # Safety
/// `valueReferences` holds `nValueReferences` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3GetBinary", MASK_GET, |inst| {
        // SAFETY: the array holds its stated length (importer's duty).
        let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        inst.no_variables(vr, "fmi3Binary")
    })
}

/// `fmi3SetBinary`: there are no Binary variables.
///
/// # Safety
/// `valueReferences` holds `nValueReferences` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    shell(instance, "fmi3SetBinary", MASK_SET, |inst| {
        // SAFETY: the array holds its stated length (importer's duty).
        let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        inst.no_variables(vr, "fmi3Binary")
    })
}

/// `fmi3GetClock`: there are no clocks.
///
/// # Safety
/// `valueReferences` holds `nValueReferences` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    shell(instance, "fmi3GetClock", MASK_GET, |inst| {
        // SAFETY: the array holds its stated length (importer's duty).
        let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        inst.no_variables(vr, "fmi3Clock")
    })
}

/// `fmi3SetClock`: there are no clocks.
///
/// # Safety
/// `valueReferences` holds `nValueReferences` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    shell(instance, "fmi3SetClock", MASK_SET, |inst| {
        // SAFETY: the array holds its stated length (importer's duty).
        let vr = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        inst.no_variables(vr, "fmi3Clock")
    })
}

/// `fmi3GetNumberOfVariableDependencies`: not provided
/// (`providesPerElementDependencies = false`; the dependencies are in the
/// model description's `ModelStructure`).
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    shell(
        instance,
        "fmi3GetNumberOfVariableDependencies",
        MASK_UNSUPPORTED,
        |_| unsupported("per-element dependencies (providesPerElementDependencies = false)"),
    )
}

/// `fmi3GetVariableDependencies`: not provided
/// (`providesPerElementDependencies = false`).
///
/// # Safety
/// `instance` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    shell(
        instance,
        "fmi3GetVariableDependencies",
        MASK_UNSUPPORTED,
        |_| unsupported("per-element dependencies (providesPerElementDependencies = false)"),
    )
}

/// `fmi3GetFMUState`: a copy of the whole instance state (a new one if
/// `*FMUState` is NULL, else overwriting that one).
///
/// # Safety
/// `FMUState` points to NULL or to a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    shell(instance, "fmi3GetFMUState", MASK_FMU_STATE, |inst| {
        // SAFETY: `FMUState` is writable and `*FMUState` NULL or a live
        // state (importer's duty).
        unsafe { put(out(FMUState, "FMUState")?, inst.save()) }?;
        Ok(Outcome::Ok)
    })
}

/// `fmi3SetFMUState`: restore a state of the same model.
///
/// # Safety
/// `FMUState` is a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    shell(instance, "fmi3SetFMUState", MASK_FMU_STATE, |inst| {
        // SAFETY: a live state (importer's duty).
        inst.restore(unsafe { saved(FMUState) }?)
    })
}

/// `fmi3FreeFMUState`: free `*FMUState` and set it to NULL (NULL is ignored).
///
/// # Safety
/// `FMUState` points to NULL or to a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    shell(instance, "fmi3FreeFMUState", MASK_FMU_STATE, |_| {
        // SAFETY: `FMUState` is writable, `*FMUState` NULL or a live state.
        unsafe { drop_state(out(FMUState, "FMUState")?) }?;
        Ok(Outcome::Ok)
    })
}

/// `fmi3SerializedFMUStateSize`: bytes of the serialized `FMUState`.
///
/// # Safety
/// `FMUState` is a live state; `size` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    shell(
        instance,
        "fmi3SerializedFMUStateSize",
        MASK_FMU_STATE,
        |_| {
            // SAFETY: a live state and a writable size (importer's duty).
            let (s, size) = unsafe { (saved(FMUState)?, out(size, "size")?) };
            *size = serialize(s).len();
            Ok(Outcome::Ok)
        },
    )
}

/// `fmi3SerializeFMUState`: write the blob into `serializedState[0..size]`.
///
/// # Safety
/// `FMUState` is a live state; `serializedState` holds `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    shell(instance, "fmi3SerializeFMUState", MASK_FMU_STATE, |_| {
        // SAFETY: a live state and `size` writable bytes (importer's duty).
        let (s, buf) = unsafe {
            (
                saved(FMUState)?,
                slice_mut(serializedState, size, "serializedState")?,
            )
        };
        write_blob(s, buf)
    })
}

/// `fmi3DeserializeFMUState`: a state from a blob of the same model,
/// interface and format version (`fmi3Error` otherwise).
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUState` points to NULL or to a
/// live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    shell(
        instance,
        "fmi3DeserializeFMUState",
        MASK_FMU_STATE,
        |inst| {
            // SAFETY: `size` readable bytes and a writable slot (importer's duty).
            let (bytes, slot) = unsafe {
                (
                    slice(serializedState, size, "serializedState")?,
                    out(FMUState, "FMUState")?,
                )
            };
            let s = deserialize(inst.model, inst.interface, bytes)?;
            // SAFETY: `*slot` is NULL or a live state (importer's duty).
            unsafe { put(slot, s) }?;
            Ok(Outcome::Ok)
        },
    )
}

/// The shared body of the two derivative functions.
///
/// # Safety
/// Each array holds its stated number of elements.
#[allow(clippy::too_many_arguments)]
unsafe fn derivative(
    instance: fmi3Instance,
    name: &'static str,
    product: Product,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    shell(instance, name, MASK_DERIVATIVE, |inst| {
        // SAFETY: each array holds its stated number of elements (importer's duty).
        let (unknowns, knowns, seed, sensitivity) = unsafe {
            (
                slice(unknowns, nUnknowns, "unknowns")?,
                slice(knowns, nKnowns, "knowns")?,
                slice(seed, nSeed, "seed")?,
                slice_mut(sensitivity, nSensitivity, "sensitivity")?,
            )
        };
        let u = Refs::Fmi3.resolve(inst.model, unknowns, VarType::Real)?;
        let k = Refs::Fmi3.resolve(inst.model, knowns, VarType::Real)?;
        inst.derivative(product, &u, &k, seed, sensitivity)
    })
}

/// `fmi3GetDirectionalDerivative`: `sensitivity = J · seed`, `J` the exact
/// `∂unknowns/∂knowns` (Real outputs over Real inputs, arrays row-major).
///
/// # Safety
/// Each array holds its stated number of elements (NULL if zero).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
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
    // SAFETY: forwarded from the importer's duty above.
    unsafe {
        derivative(
            instance,
            "fmi3GetDirectionalDerivative",
            Product::Directional,
            unknowns,
            nUnknowns,
            knowns,
            nKnowns,
            seed,
            nSeed,
            sensitivity,
            nSensitivity,
        )
    }
}

/// `fmi3GetAdjointDerivative`: `sensitivity = Jᵀ · seed` (seed over the
/// unknowns, sensitivity over the knowns).
///
/// # Safety
/// Each array holds its stated number of elements (NULL if zero).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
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
    // SAFETY: forwarded from the importer's duty above.
    unsafe {
        derivative(
            instance,
            "fmi3GetAdjointDerivative",
            Product::Adjoint,
            unknowns,
            nUnknowns,
            knowns,
            nKnowns,
            seed,
            nSeed,
            sensitivity,
            nSensitivity,
        )
    }
}

/// Functions of features this FMU does not have (configuration mode,
/// clocks, discrete states, Model Exchange, Scheduled Execution): exported
/// as the header asks, always an error.
macro_rules! refused {
    ($name:ident, $mask:expr, $why:literal $(, $arg:ident : $t:ty)*) => {
        #[doc = concat!("`", stringify!($name), "`: not provided (", $why, ").")]
        ///
        /// # Safety
        /// `instance` is NULL or a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
            shell(instance, stringify!($name), $mask, |_| unsupported($why))
        }
    };
}

refused!(
    fmi3EnterConfigurationMode,
    MASK_UNSUPPORTED,
    "no structural parameters"
);
refused!(
    fmi3ExitConfigurationMode,
    MASK_UNSUPPORTED,
    "no structural parameters"
);
refused!(fmi3GetIntervalDecimal, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut i32);
refused!(fmi3GetIntervalFraction, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64,
    _qualifiers: *mut i32);
refused!(fmi3GetShiftDecimal, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _shifts: *mut fmi3Float64);
refused!(fmi3GetShiftFraction, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64);
refused!(fmi3SetIntervalDecimal, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _intervals: *const fmi3Float64);
refused!(fmi3SetIntervalFraction, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64);
refused!(fmi3SetShiftDecimal, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _shifts: *const fmi3Float64);
refused!(fmi3SetShiftFraction, MASK_UNSUPPORTED, "no clocks",
    _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64);
refused!(fmi3EvaluateDiscreteStates, MASK_NEVER, "no event mode");
refused!(fmi3UpdateDiscreteStates, MASK_NEVER, "no event mode",
    _discreteStatesNeedUpdate: *mut fmi3Boolean, _terminateSimulation: *mut fmi3Boolean,
    _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    _valuesOfContinuousStatesChanged: *mut fmi3Boolean, _nextEventTimeDefined: *mut fmi3Boolean,
    _nextEventTime: *mut fmi3Float64);
refused!(
    fmi3EnterContinuousTimeMode,
    MASK_NEVER,
    "Co-Simulation only"
);
refused!(fmi3CompletedIntegratorStep, MASK_NEVER, "Co-Simulation only",
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean, _enterEventMode: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean);
refused!(fmi3SetTime, MASK_NEVER, "Co-Simulation only", _time: fmi3Float64);
refused!(fmi3SetContinuousStates, MASK_NEVER, "Co-Simulation only",
    _x: *const fmi3Float64, _n: usize);
refused!(fmi3GetContinuousStateDerivatives, MASK_NEVER, "Co-Simulation only",
    _d: *mut fmi3Float64, _n: usize);
refused!(fmi3GetEventIndicators, MASK_NEVER, "Co-Simulation only",
    _z: *mut fmi3Float64, _n: usize);
refused!(fmi3GetContinuousStates, MASK_NEVER, "Co-Simulation only",
    _x: *mut fmi3Float64, _n: usize);
refused!(fmi3GetNominalsOfContinuousStates, MASK_NEVER, "Co-Simulation only",
    _x: *mut fmi3Float64, _n: usize);
refused!(fmi3GetNumberOfEventIndicators, MASK_NEVER, "Co-Simulation only", _n: *mut usize);
refused!(fmi3GetNumberOfContinuousStates, MASK_NEVER, "Co-Simulation only", _n: *mut usize);
refused!(
    fmi3EnterStepMode,
    MASK_NEVER,
    "no event mode: initialization ends in step mode"
);
refused!(fmi3ActivateModelPartition, MASK_NEVER, "Co-Simulation only",
    _clockReference: fmi3ValueReference, _activationTime: fmi3Float64);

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
