//! The model description of an archive, by FMI version.

use crate::fmi::{FmuRobot, Model};

use super::target::Version;
use super::{fmi2, fmi3};

/// The description of `model` for `version` and `robot`, and its GUID /
/// instantiation token.
pub fn description(version: Version, model: Model, robot: &FmuRobot) -> (String, String) {
    match version {
        Version::Fmi2 => fmi2::description(model, robot),
        Version::Fmi3 => fmi3::description(model, robot),
    }
}
