//! Exported life-cycle functions: version queries, instantiate/free,
//! debug logging, setup, initialization, terminate, reset.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::api_common::{shell, slice};
use super::ffi_types::*;
use super::instance::Instance;
use super::logging::{Category, Logger};
use super::model_description::model_by_guid;
use super::resource::resource_path;
use super::state::Function;
use super::status::{FmiError, Outcome};

/// A C string as `&str` (None for NULL; invalid UTF-8 is replaced).
///
/// # Safety
/// A non-null `s` must be NUL-terminated and valid for the call.
pub(crate) unsafe fn text(s: *const c_char) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated (the caller's guarantee).
    Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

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

/// `fmi2Instantiate`: an instance of the model whose GUID is `fmuGUID`;
/// NULL (and a logged reason) for an unknown GUID or Model Exchange.
/// `functions`, its logger, `instanceName` and `fmuResourceLocation` may
/// be NULL.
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
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the importer hands a valid callbacks struct or NULL.
        let cb = unsafe { functions.as_ref() }.copied();
        // SAFETY: NUL-terminated strings or NULL (the importer's duty).
        let (name, guid, resources) =
            unsafe { (text(instanceName), text(fmuGUID), text(fmuResourceLocation)) };
        let name = name.unwrap_or_default();
        let log = Logger::new(
            cb.and_then(|c| c.logger),
            cb.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
            &name,
            loggingOn != FMI2_FALSE,
        );
        let refuse = |why: String| {
            log.log(
                fmi2Status::fmi2Error,
                Category::StatusError,
                &format!("fmi2Instantiate: {why}"),
            );
            std::ptr::null_mut()
        };
        if fmi2Type::from_raw(fmuType) != Some(fmi2Type::fmi2CoSimulation) {
            return refuse(format!(
                "fmuType = {fmuType}: only fmi2CoSimulation (1) is provided"
            ));
        }
        let Some(model) = guid.as_deref().and_then(model_by_guid) else {
            return refuse(match guid.as_deref() {
                Some(g) => format!("unknown GUID {g:?}"),
                None => "no GUID given (NULL)".to_string(),
            });
        };
        let inst = Instance::new(model, &name, log);
        if inst.log.enabled(Category::Calls) {
            let msg = format!(
                "fmi2Instantiate: {} resources {:?}",
                model.identifier(),
                resources.as_deref().and_then(resource_path)
            );
            inst.log.log(fmi2Status::fmi2OK, Category::Calls, &msg);
        }
        Box::into_raw(Box::new(inst)).cast()
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: free `c` (NULL is ignored).
///
/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let mut owned = false;
    shell(c, Function::FreeInstance, |_| {
        owned = true;
        Ok(Outcome::Ok)
    });
    if owned {
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate (the shell
        // checked it) and the importer no longer uses it.
        drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
    }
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
    categories: *const fmi2String,
) -> fmi2Status {
    shell(c, Function::SetDebugLogging, |inst| {
        // SAFETY: `categories` holds `nCategories` pointers (importer's duty).
        let raw = unsafe { slice(categories, nCategories, "categories") }?;
        let mut names = Vec::with_capacity(raw.len());
        for &p in raw {
            // SAFETY: each entry is a NUL-terminated string or NULL.
            names.push(unsafe { text(p) }.ok_or(FmiError::Null("categories[i]"))?);
        }
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.log
            .set(loggingOn != FMI2_FALSE, &refs)
            .map_err(|n| FmiError::Invalid(format!("unknown log category `{n}`")))?;
        Ok(Outcome::Ok)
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
    shell(c, Function::SetupExperiment, |inst| {
        let stop = (stopTimeDefined != FMI2_FALSE).then_some(stopTime);
        inst.setup_experiment(startTime, stop)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    shell(c, Function::EnterInitializationMode, |inst| {
        inst.enter_initialization()
    })
}

/// `fmi2ExitInitializationMode`: builds the robot from the parameters
/// (`fmi2Error` naming a bad one) and solves at the start inputs.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    shell(c, Function::ExitInitializationMode, |inst| {
        inst.exit_initialization()
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    shell(c, Function::Terminate, |inst| inst.terminate())
}

/// `fmi2Reset`: back to state instantiated with the start values.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    shell(c, Function::Reset, |inst| inst.reset())
}
