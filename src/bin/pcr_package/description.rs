//! The model description of an archive, by FMI version.

use pcr_fmu::fmi::Model;

use crate::target::Version;
use crate::{fmi2, fmi3};

/// The description of `model` for `version` and its GUID / instantiation
/// token.
pub fn description(version: Version, model: Model) -> (String, String) {
    match version {
        Version::Fmi2 => fmi2::description(model),
        Version::Fmi3 => fmi3::description(model),
    }
}
