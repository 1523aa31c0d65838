//! The FMI 2.0 C ABI: Co-Simulation and Model Exchange from one binary
//! (`fmuType` of `fmi2Instantiate` picks the interface). Every exported
//! function is the same shell (`crate::fmi::shell`) around one call into
//! the shared instance; the state masks are listed at the top of each file.
//!
//! - [`types`]: the C types of the standard headers;
//! - [`common`]: the functions of both interfaces;
//! - [`cs`]: Co-Simulation (`fmi2DoStep`, status queries);
//! - [`me`]: Model Exchange (modes, time, zero states and event indicators).

pub mod common;
pub mod cs;
pub mod me;
pub mod types;

use std::ffi::{c_void, CStr, CString};

use super::instance::Instance;
use super::logging::{to_cstring, Level, LogCallback};
use super::status::FmiResult;
use types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};

/// The FMI 2.0 shell: [`super::shell::shell`] with an `fmi2Status`.
fn shell(
    c: *mut c_void,
    function: &'static str,
    mask: u16,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    super::shell::shell(c, function, mask, body).into()
}

/// The importer's `fmi2CallbackLogger` (may be NULL) with its environment
/// and the instance name. A message is handed over as the format string
/// with every `%` doubled, so that a `printf`-style logger prints it
/// verbatim.
struct Fmi2Logger {
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

impl LogCallback for Fmi2Logger {
    fn is_set(&self) -> bool {
        self.logger.is_some()
    }

    fn call(&self, level: Level, category: &CStr, message: &str) {
        let Some(logger) = self.logger else { return };
        let format = to_cstring(&message.replace('%', "%%"));
        // SAFETY: `logger` is the importer's logger from fmi2Instantiate,
        // called with its own environment pointer and NUL-terminated strings
        // that live until it returns; the format string has no conversions.
        unsafe {
            logger(
                self.environment,
                self.instance_name.as_ptr(),
                level.into(),
                category.as_ptr(),
                format.as_ptr(),
            )
        }
    }
}
