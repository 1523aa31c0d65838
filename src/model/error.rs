//! Typed errors of the robot description.

use thiserror::Error;

/// A robot parameter that fails validation. The name is the serialised field
/// name (the symbol of `model.md`, also the FMU parameter name).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ParamError {
    /// A length, modulus, density or tolerance that must be > 0 is not.
    #[error("parameter `{name}` = {value} must be finite and > 0")]
    NotPositive {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A quantity that must be ≥ 0 is negative or not finite.
    #[error("parameter `{name}` = {value} must be finite and >= 0")]
    Negative {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("parameter `{name}` = {value} must be finite")]
    NotFinite {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A value outside its physically sensible range.
    #[error("parameter `{name}` = {value} is outside the range ({min}, {max})")]
    OutOfRange {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Lower bound (exclusive unless stated in the docs of the field).
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A field that contradicts another or that this kind of joint does
    /// not take.
    #[error("parameter `{name}`: {reason}")]
    Conflict {
        /// Field name.
        name: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
}

/// A robot description ([`crate::model::RobotDescription`]) that cannot be
/// solved: the leg (1-based) and the field.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DescriptionError {
    /// A field of the robot as a whole (platform, gravity, home, solver).
    #[error("robot: {0}")]
    Robot(ParamError),
    /// A field of one leg (`base.…`, `tip.…` or `rod.…`).
    #[error("leg {leg}: {source}")]
    Leg {
        /// The leg, 1-based.
        leg: usize,
        /// What is wrong with the field.
        source: ParamError,
    },
    /// The home pose is out of a leg's reach.
    #[error("leg {leg}: the rod cannot reach its platform joint at the home pose: {reason}")]
    Unreachable {
        /// The leg, 1-based.
        leg: usize,
        /// Distances in m.
        reason: String,
    },
    /// The text is not a robot description or a PACOMA parameter file.
    #[error("not a robot description: {0}")]
    Syntax(String),
    /// A preset name that does not exist.
    #[error("no preset robot `{0}` (presets: pacoma, csg_benchmark, csg_ik)")]
    UnknownPreset(String),
}
