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
}
