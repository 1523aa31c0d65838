//! Measured samples, the weights of their residuals and their pose errors.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use crate::model::rotation::matrix_to_quat_wxyz;
use crate::model::{Pose, Wrench, LEGS};

/// One measurement: the actuators as read, the measured pose, the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Actuator coordinates as measured (encoders), rad for a crank, m for
    /// an insertion; the model's are `q + offsets`.
    pub q: [f64; LEGS],
    /// Measured platform pose, world frame (m; rotation platform → world).
    pub pose: Pose,
    /// Wrench applied to the platform at its origin, world frame (N, N·m),
    /// besides the platform's weight.
    pub wrench: Wrench,
}

/// The standard deviations of a pose measurement, which weight the
/// residuals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// Of each position coordinate, m.
    pub position: f64,
    /// Of each component of the orientation's rotation vector, rad.
    pub rotation: f64,
}

impl Default for Weights {
    /// 0.1 mm and 1 mrad, a typical optical tracker.
    fn default() -> Self {
        Self {
            position: 1e-4,
            rotation: 1e-3,
        }
    }
}

/// The pose error of one sample, measured minus model, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseError {
    /// `p_measured − p_model`, m.
    pub position: [f64; 3],
    /// `log(R_measured R_modelᵀ)`, the rotation vector, rad.
    pub rotation: [f64; 3],
}

impl PoseError {
    /// `measured − model` of two poses.
    pub fn between(measured: &Pose, model: &Pose) -> Self {
        let dp = measured.position - model.position;
        Self {
            position: dp.into(),
            rotation: rotation_vector(&(measured.rotation * model.rotation.transpose())).into(),
        }
    }

    /// Length of the position error, m.
    pub fn position_norm(&self) -> f64 {
        Vector3::from(self.position).norm()
    }

    /// Angle of the orientation error, rad.
    pub fn rotation_norm(&self) -> f64 {
        Vector3::from(self.rotation).norm()
    }
}

/// Root mean square and largest of the position (m) and orientation (rad)
/// error lengths of a set of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// RMS of the position error lengths, m.
    pub position_rms: f64,
    /// Largest position error length, m.
    pub position_max: f64,
    /// RMS of the orientation error angles, rad.
    pub rotation_rms: f64,
    /// Largest orientation error angle, rad.
    pub rotation_max: f64,
}

impl ErrorSummary {
    /// The summary of `errors`.
    pub fn of(errors: &[PoseError]) -> Self {
        let n = errors.len().max(1) as f64;
        let rms = |f: &dyn Fn(&PoseError) -> f64| {
            (errors.iter().map(|e| f(e).powi(2)).sum::<f64>() / n).sqrt()
        };
        let max = |f: &dyn Fn(&PoseError) -> f64| errors.iter().map(f).fold(0.0, f64::max);
        Self {
            position_rms: rms(&PoseError::position_norm),
            position_max: max(&PoseError::position_norm),
            rotation_rms: rms(&PoseError::rotation_norm),
            rotation_max: max(&PoseError::rotation_norm),
        }
    }
}

/// The rotation vector (axis × angle, rad, angle in [0, π]) of the
/// rotation matrix `r`, from its quaternion `(w, v)` with `w ≥ 0`: angle
/// `2 atan2(|v|, w)` (accurate near the identity, where `acos` of the trace
/// is not).
pub(crate) fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    let [w, x, y, z] = matrix_to_quat_wxyz(r);
    let v = Vector3::new(x, y, z);
    let s = v.norm();
    if s < 1e-300 {
        return Vector3::zeros();
    }
    v * (2.0 * s.atan2(w) / s)
}
