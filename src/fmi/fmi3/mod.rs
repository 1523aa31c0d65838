//! The FMI 3.0 C ABI: Co-Simulation. Every exported function is the same
//! shell (`crate::fmi::shell`) around one call into the instance shared
//! with FMI 2.0; the state masks are listed at the top of [`cs`].
//!
//! - [`types`]: the C types of the standard headers;
//! - [`cs`]: every function of `fmi3Functions.h` (those of Model Exchange
//!   and Scheduled Execution refuse: this FMU declares neither).

pub mod cs;
pub mod types;

use std::ffi::c_void;

use super::logging::Level;
use super::status::FmiResult;
use types::fmi3Status;

/// The FMI 3.0 shell: [`super::shell::shell`] with an `fmi3Status`.
fn shell(
    c: *mut c_void,
    function: &'static str,
    mask: u16,
    body: impl FnOnce(&mut super::instance::Instance) -> FmiResult,
) -> fmi3Status {
    let level: Level = super::shell::shell(c, function, mask, body);
    level.into()
}
