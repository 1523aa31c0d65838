//! The FMI 3.0 C ABI: Co-Simulation. Every exported function is the same
//! shell (`crate::fmi::shell`) around one call into the instance shared
//! with FMI 2.0; the state masks are listed at the top of [`cs`].
//!
//! - [`types`]: the C types of the standard headers;
//! - [`cs`]: every function of `fmi3Functions.h` (those of Model Exchange
//!   and Scheduled Execution refuse: this FMU declares neither).

pub mod cs;
pub mod types;

use std::ffi::{c_void, CStr};

use super::instance::Instance;
use super::logging::{to_cstring, Level, LogCallback};
use super::status::FmiResult;
use types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};

/// The FMI 3.0 shell: [`super::shell::shell`] with an `fmi3Status`.
fn shell(
    c: *mut c_void,
    function: &'static str,
    mask: u16,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi3Status {
    super::shell::shell(c, function, mask, body).into()
}

/// The importer's `fmi3LogMessageCallback` (may be NULL) with its
/// environment.
struct Fmi3Logger {
    logger: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

impl LogCallback for Fmi3Logger {
    fn is_set(&self) -> bool {
        self.logger.is_some()
    }

    fn call(&self, level: Level, category: &CStr, message: &str) {
        let Some(logger) = self.logger else { return };
        let message = to_cstring(message);
        // SAFETY: `logger` is the importer's logger from
        // fmi3Instantiate*, called with its own environment pointer and
        // NUL-terminated strings that live until it returns.
        unsafe {
            logger(
                self.environment,
                level.into(),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}
