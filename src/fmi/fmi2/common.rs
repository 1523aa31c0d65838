//! Exported FMI 2.0 functions of both interfaces: version queries,
//! instantiate/free, debug logging, setup, initialization, terminate,
//! reset, getters and setters, FMU states, directional derivatives.
//! NULL arrays are allowed with `n = 0`.

use std::ffi::c_char;

use super::shell;
use super::types::*;
use crate::fmi::derivatives::Product;
use crate::fmi::fmu_state::{deserialize, serialize, SavedState, STATE_MAGIC};
use crate::fmi::instance::{Instance, Interface};
use crate::fmi::logging::{Callback, Category, Level, Logger};
use crate::fmi::resource::resource_path;
use crate::fmi::shell::{categories, instantiate, out, slice, slice_mut, text};
use crate::fmi::state::mask::*;
use crate::fmi::status::{FmiError, Outcome};
use crate::fmi::table::VarType;
use crate::fmi::tokens::model_by_token;
use crate::fmi::values::Refs;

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
    fmuType: std::ffi::c_int,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    instantiate(|| {
        // SAFETY: the importer hands a valid callbacks struct or NULL.
        let cb = unsafe { functions.as_ref() }.copied();
        // SAFETY: NUL-terminated strings or NULL (the importer's duty).
        let (name, guid, resources) =
            unsafe { (text(instanceName), text(fmuGUID), text(fmuResourceLocation)) };
        let log = Logger::new(
            Callback::Fmi2(cb.and_then(|c| c.logger)),
            cb.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
            &name.unwrap_or_default(),
            loggingOn != FMI2_FALSE,
        );
        let refuse = |why: String| {
            let msg = format!("fmi2Instantiate: {why}");
            log.log(Level::Error, Category::StatusError, &msg);
            std::ptr::null_mut()
        };
        let interface = match fmi2Type::from_raw(fmuType) {
            Some(fmi2Type::fmi2CoSimulation) => Interface::Fmi2Cs,
            Some(fmi2Type::fmi2ModelExchange) => Interface::Fmi2Me,
            None => return refuse(format!("fmuType = {fmuType} is no fmi2Type")),
        };
        let Some(model) = guid.as_deref().and_then(|g| model_by_token(interface, g)) else {
            return refuse(match guid.as_deref() {
                Some(g) => format!("unknown GUID {g:?}"),
                None => "no GUID given (NULL)".to_string(),
            });
        };
        let inst = Instance::new(model, interface, log);
        if inst.log.enabled(Category::Calls) {
            let msg = format!(
                "fmi2Instantiate: {} ({interface:?}), resources {:?}",
                model.identifier(),
                resources.as_deref().and_then(resource_path)
            );
            inst.log.log(Level::Ok, Category::Calls, &msg);
        }
        Box::into_raw(Box::new(inst)).cast()
    })
}

/// `fmi2FreeInstance`: free `c` (NULL is ignored).
///
/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: forwarded from the importer's duty above.
    unsafe { crate::fmi::shell::free(c, "fmi2FreeInstance") }
}

/// `fmi2SetDebugLogging`: switch the named categories (all if none).
///
/// # Safety
/// `categories` points to `nCategories` NUL-terminated strings (or is NULL
/// with `nCategories = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories_: *const fmi2String,
) -> fmi2Status {
    shell(c, "fmi2SetDebugLogging", MASK_SET_DEBUG_LOGGING, |inst| {
        // SAFETY: `categories_` holds `nCategories` strings (importer's duty).
        let names = unsafe { categories(categories_, nCategories) }?;
        inst.set_debug_logging(loggingOn != FMI2_FALSE, &names)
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

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    shell(
        c,
        "fmi2EnterInitializationMode",
        MASK_ENTER_INITIALIZATION_MODE,
        |inst| inst.enter_initialization(),
    )
}

/// `fmi2ExitInitializationMode`: builds the robot from the parameters
/// (`fmi2Error` naming a bad one) and solves at the start inputs;
/// Co-Simulation then is in step mode, Model Exchange in event mode.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    shell(
        c,
        "fmi2ExitInitializationMode",
        MASK_EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization(),
    )
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    shell(c, "fmi2Terminate", MASK_TERMINATE, |inst| inst.terminate())
}

/// `fmi2Reset`: back to state instantiated with the start values.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    shell(c, "fmi2Reset", MASK_RESET, |inst| inst.reset())
}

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
    shell(c, "fmi2GetReal", MASK_GET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Real)?;
        inst.get(&sels, value, |x| x)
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
    shell(c, "fmi2GetInteger", MASK_GET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Integer)?;
        inst.get(&sels, value, |x| x as fmi2Integer)
    })
}

/// `fmi2GetBoolean` (`fmi2True` = 1, `fmi2False` = 0).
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
    shell(c, "fmi2GetBoolean", MASK_GET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Boolean)?;
        inst.get(&sels, value, |x| fmi2Boolean::from(x != 0.0))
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
    shell(c, "fmi2GetString", MASK_GET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        inst.no_variables(vr, "fmi2String")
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
    shell(c, "fmi2SetReal", MASK_SET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Real)?;
        inst.set(&sels, value)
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
    shell(c, "fmi2SetInteger", MASK_SET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Integer)?;
        let values: Vec<f64> = value.iter().map(|&x| f64::from(x)).collect();
        inst.set(&sels, &values)
    })
}

/// `fmi2SetBoolean` (any non-zero value is true).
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
    shell(c, "fmi2SetBoolean", MASK_SET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, value) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let sels = Refs::Fmi2.resolve(inst.model, vr, VarType::Boolean)?;
        let values: Vec<f64> = value.iter().map(|&x| f64::from(u8::from(x != 0))).collect();
        inst.set(&sels, &values)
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
    shell(c, "fmi2SetString", MASK_SET, |inst| {
        // SAFETY: both arrays hold `nvr` elements (importer's duty).
        let (vr, _) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        inst.no_variables(vr, "fmi2String")
    })
}

/// The saved state behind `s`, checked by its magic.
///
/// # Safety
/// A non-null `s` must be a state from this FMU that was not freed.
pub(crate) unsafe fn saved<'a>(s: *mut std::ffi::c_void) -> Result<&'a SavedState, FmiError> {
    // SAFETY: non-null states come from Box::into_raw in `put` (caller's duty).
    let st = unsafe { s.cast::<SavedState>().as_ref() }.ok_or(FmiError::Null("FMUstate"))?;
    if st.magic != STATE_MAGIC {
        return Err(FmiError::BadFmuState("not an FMU state of this FMU".into()));
    }
    Ok(st)
}

/// Store `s` in `*slot`, reusing an earlier state there.
///
/// # Safety
/// `*slot` is NULL or a live state of this FMU.
pub(crate) unsafe fn put(slot: &mut *mut std::ffi::c_void, s: SavedState) -> Result<(), FmiError> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(s)).cast();
        return Ok(());
    }
    // SAFETY: a non-null `*slot` is a live state (caller's duty).
    unsafe { saved(*slot) }?;
    // SAFETY: checked above to be one of our boxed states, so writable.
    unsafe { *slot.cast::<SavedState>() = s };
    Ok(())
}

/// Free `*slot` and set it to NULL (NULL is ignored).
///
/// # Safety
/// `*slot` is NULL or a live state of this FMU, not used afterwards.
pub(crate) unsafe fn drop_state(slot: &mut *mut std::ffi::c_void) -> Result<(), FmiError> {
    if slot.is_null() {
        return Ok(());
    }
    // SAFETY: a live state (caller's duty), checked by its magic.
    unsafe { saved(*slot) }?;
    // SAFETY: the state came from Box::into_raw and is freed only here.
    drop(unsafe { Box::from_raw(slot.cast::<SavedState>()) });
    *slot = std::ptr::null_mut();
    Ok(())
}

/// `fmi2GetFMUstate`: a copy of the whole instance state (a new one if
/// `*FMUstate` is NULL, else overwriting that one).
///
/// # Safety
/// `FMUstate` points to NULL or to a state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, "fmi2GetFMUstate", MASK_FMU_STATE, |inst| {
        // SAFETY: `FMUstate` is writable and `*FMUstate` NULL or a live
        // state (importer's duty).
        unsafe { put(out(FMUstate, "FMUstate")?, inst.save()) }?;
        Ok(Outcome::Ok)
    })
}

/// `fmi2SetFMUstate`: restore a state of the same model and interface.
///
/// # Safety
/// `FMUstate` is a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    shell(c, "fmi2SetFMUstate", MASK_FMU_STATE, |inst| {
        // SAFETY: a live state (importer's duty).
        inst.restore(unsafe { saved(FMUstate) }?)
    })
}

/// `fmi2FreeFMUstate`: free `*FMUstate` and set it to NULL (NULL is ignored).
///
/// # Safety
/// `FMUstate` points to NULL or to a live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, "fmi2FreeFMUstate", MASK_FMU_STATE, |_| {
        // SAFETY: `FMUstate` is writable, `*FMUstate` NULL or a live state.
        unsafe { drop_state(out(FMUstate, "FMUstate")?) }?;
        Ok(Outcome::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`: bytes of the serialized `FMUstate`.
///
/// # Safety
/// `FMUstate` is a live state; `size` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    shell(c, "fmi2SerializedFMUstateSize", MASK_FMU_STATE, |_| {
        // SAFETY: a live state and a writable size (importer's duty).
        let (s, size) = unsafe { (saved(FMUstate)?, out(size, "size")?) };
        *size = serialize(s).len();
        Ok(Outcome::Ok)
    })
}

/// `fmi2SerializeFMUstate`: write the blob into `serializedState[0..size]`
/// (`size` must be the value from `fmi2SerializedFMUstateSize`).
///
/// # Safety
/// `FMUstate` is a live state; `serializedState` holds `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    shell(c, "fmi2SerializeFMUstate", MASK_FMU_STATE, |_| {
        // SAFETY: a live state and `size` writable bytes (importer's duty).
        let (s, buf) = unsafe {
            (
                saved(FMUstate)?,
                slice_mut(serializedState.cast::<u8>(), size, "serializedState")?,
            )
        };
        write_blob(s, buf)
    })
}

/// Copy the serialization of `s` into `buf` (which must fit exactly).
pub(crate) fn write_blob(s: &SavedState, buf: &mut [u8]) -> crate::fmi::status::FmiResult {
    let blob = serialize(s);
    if blob.len() != buf.len() {
        return Err(FmiError::Invalid(format!(
            "size = {}, the serialized state has {} bytes",
            buf.len(),
            blob.len()
        )));
    }
    buf.copy_from_slice(&blob);
    Ok(Outcome::Ok)
}

/// `fmi2DeSerializeFMUstate`: a state from a blob of the same model,
/// interface and format version (`fmi2Error` otherwise), stored in
/// `*FMUstate`.
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUstate` points to NULL or to a
/// live state from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    shell(c, "fmi2DeSerializeFMUstate", MASK_FMU_STATE, |inst| {
        // SAFETY: `size` readable bytes and a writable slot (importer's duty).
        let (bytes, slot) = unsafe {
            (
                slice(serializedState.cast::<u8>(), size, "serializedState")?,
                out(FMUstate, "FMUstate")?,
            )
        };
        let s = deserialize(inst.model, inst.interface, bytes)?;
        // SAFETY: `*slot` is NULL or a live state (importer's duty).
        unsafe { put(slot, s) }?;
        Ok(Outcome::Ok)
    })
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
            let u = Refs::Fmi2.resolve(inst.model, unknown, VarType::Real)?;
            let k = Refs::Fmi2.resolve(inst.model, known, VarType::Real)?;
            inst.derivative(Product::Directional, &u, &k, seed, sensitivity)
        },
    )
}
