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

use std::ffi::c_void;

use super::logging::Level;
use super::status::FmiResult;
use types::fmi2Status;

/// The FMI 2.0 shell: [`super::shell::shell`] with an `fmi2Status`.
fn shell(
    c: *mut c_void,
    function: &'static str,
    mask: u16,
    body: impl FnOnce(&mut super::instance::Instance) -> FmiResult,
) -> fmi2Status {
    let level: Level = super::shell::shell(c, function, mask, body);
    level.into()
}
