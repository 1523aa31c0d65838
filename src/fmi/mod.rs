//! The FMI 2.0 Co-Simulation layer: one compiled library serving both FMUs,
//! `PcrForward` and `PcrInverse` (picked by the GUID at `fmi2Instantiate`).
//!
//! - [`variables`]: the one variable table of both models;
//! - [`model_description`]: `modelDescription.xml` generated from it;
//! - [`state`]: the state machine; [`status`]: errors → `fmi2Status`;
//! - [`instance`], [`access`], [`step`], [`derivatives`], [`fmu_state`]:
//!   the model instance behind an `fmi2Component`;
//! - `api_*`: the exported `fmi2*` functions, each a thin shell
//!   ([`api_common`]);
//! - [`packaging`]: writes the `.fmu` archives.
//!
//! Depends on the core ([`crate::model`], [`crate::solver`]); the core knows
//! nothing of it.

#![allow(non_snake_case)]

pub mod access;
pub mod api_common;
pub mod api_cosim;
pub mod api_derivatives;
pub mod api_lifecycle;
pub mod api_state;
pub mod api_values;
pub mod core;
pub mod derivatives;
pub mod ffi_types;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod packaging;
pub mod resource;
pub mod state;
pub mod status;
pub mod step;
pub mod variables;
