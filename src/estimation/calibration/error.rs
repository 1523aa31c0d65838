//! The errors of a calibration.

use thiserror::Error;

use crate::model::DescriptionError;
use crate::SolveError;

/// What went wrong in a calibration, with the numbers.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibrationError {
    /// A parameter group name that is not one of [`super::GROUP_NAMES`].
    #[error("no parameter group `{0}` (groups: E, precurvature, lengths, mass, offsets)")]
    UnknownGroup(String),
    /// No parameter to fit.
    #[error("no parameter to fit")]
    NoParameters,
    /// A parameter that this robot does not have or cannot fit.
    #[error("cannot fit `{parameter}`: {reason}")]
    NotApplicable {
        /// The parameter or group.
        parameter: String,
        /// Why.
        reason: String,
    },
    /// Not more residuals than parameters.
    #[error("{residuals} residuals (6 per sample) cannot fit {parameters} parameters: more samples are needed")]
    TooFewResiduals {
        /// 6 per sample.
        residuals: usize,
        /// Parameters to fit.
        parameters: usize,
    },
    /// A standard deviation that is not finite and > 0.
    #[error("the standard deviation `{name}` = {value} must be finite and > 0")]
    BadWeight {
        /// `position` (m) or `rotation` (rad).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A sample with a NaN or infinite value.
    #[error("sample {sample}: a value is not finite")]
    NonFiniteSample {
        /// The sample, 1-based.
        sample: usize,
    },
    /// The model at some parameter values is not a valid robot.
    #[error("the model at {values} is not a valid robot: {source}")]
    Description {
        /// The parameters and their values.
        values: String,
        /// Why.
        source: DescriptionError,
    },
    /// The forward solve of a sample failed.
    #[error("sample {sample}: the forward solve failed at {values}: {source}")]
    Solve {
        /// The sample, 1-based.
        sample: usize,
        /// The parameters and their values.
        values: String,
        /// The solver's error.
        source: SolveError,
    },
    /// The samples cannot tell some parameters apart: the normalised
    /// information matrix `D⁻¹JᵀJD⁻¹` (`D` the column norms of `J`) has an
    /// eigenvalue below `threshold` times its largest.
    #[error(
        "the data cannot identify {} (relative eigenvalue {ratio:.3e} of the information \
         matrix at the {at} values, threshold {threshold:.1e}): fit fewer parameters or \
         record more varied samples",
        parameters.join(", ")
    )]
    Unidentifiable {
        /// The parameters of the weakest directions (each entry of an
        /// eigenvector at or above 0.2 in magnitude), or with a zero column.
        parameters: Vec<String>,
        /// Smallest relative eigenvalue (0 for a zero column).
        ratio: f64,
        /// [`super::Options::identifiability`].
        threshold: f64,
        /// `initial` or `fitted`.
        at: &'static str,
    },
    /// Synthetic data: too many of the drawn poses had no inverse solution.
    #[error("synthesis: only {solved} of {drawn} drawn poses could be solved (wanted {wanted})")]
    Synthesis {
        /// Poses drawn.
        drawn: usize,
        /// Poses solved.
        solved: usize,
        /// Samples wanted.
        wanted: usize,
    },
}
