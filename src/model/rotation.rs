//! Rotation helpers: elementary rotations, the ZYX roll-pitch-yaw convention
//! of `model.md`, skew matrices and the SO(3) exponential.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Rotation by `a` (rad) about x.
pub fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation by `a` (rad) about y.
pub fn ry(a: f64) -> Matrix3<f64> {
    ry_sin_cos(a.sin_cos())
}

/// [`ry`] from `(sin a, cos a)`.
pub(crate) fn ry_sin_cos((s, c): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation by `a` (rad) about z.
pub fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)` from `rpy = (roll, pitch, yaw)` in rad.
pub fn rpy_to_matrix(rpy: &Vector3<f64>) -> Matrix3<f64> {
    rz(rpy.z) * ry(rpy.y) * rx(rpy.x)
}

/// Inverse of [`rpy_to_matrix`]: `(roll, pitch, yaw)` in rad with pitch in
/// [-π/2, π/2].
pub fn matrix_to_rpy(r: &Matrix3<f64>) -> Vector3<f64> {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    Vector3::new(roll, pitch, yaw)
}

/// Matrix `E(rpy)` with `ω = E · d(rpy)/dt`: maps roll-pitch-yaw rates to the
/// world-frame angular velocity of `R = Rz Ry Rx`.
pub fn rpy_rate_matrix(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = rpy.y.sin_cos();
    let (sy, cy) = rpy.z.sin_cos();
    Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0)
}

/// Skew matrix `[v]×` with `[v]× w = v × w`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// SO(3) exponential of the rotation vector `w` (rad).
pub fn exp_so3(w: &Vector3<f64>) -> Matrix3<f64> {
    UnitQuaternion::from_scaled_axis(*w)
        .to_rotation_matrix()
        .into_inner()
}

/// Unit quaternion of a (nearly) orthonormal matrix, in closed form (no
/// iteration, so a non-finite input gives a non-finite output, never a hang).
fn quat_of(r: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r))
}

/// Re-orthonormalise a nearly orthonormal rotation matrix (via its
/// quaternion).
pub fn orthonormalize(r: &Matrix3<f64>) -> Matrix3<f64> {
    quat_of(r).to_rotation_matrix().into_inner()
}

/// Unit quaternion `(w, x, y, z)` of a rotation matrix, sign chosen with w ≥ 0.
pub fn matrix_to_quat_wxyz(r: &Matrix3<f64>) -> [f64; 4] {
    let q = quat_of(r);
    let c = q.quaternion().coords; // (x, y, z, w)
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    [s * c.w, s * c.x, s * c.y, s * c.z]
}
