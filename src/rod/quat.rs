//! Minimal quaternion arithmetic for the rod integrator (w, x, y, z),
//! generic over the scalar [`Real`] (one rod, or one rod per SIMD lane).
//!
//! Kept separate from nalgebra's `UnitQuaternion` because the Runge-Kutta stages need
//! non-unit quaternions and the matrix formula used here is exact for any
//! non-zero scale.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::scalar::{splat, Real};

/// Quaternion `w + x i + y j + z k`, not necessarily of unit norm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat<T = f64> {
    pub w: T,
    pub x: T,
    pub y: T,
    pub z: T,
}

impl Quat<f64> {
    /// Unit quaternion of a rotation matrix.
    pub fn from_matrix(r: &Matrix3<f64>) -> Self {
        let rot = Rotation3::from_matrix_unchecked(*r);
        let c = UnitQuaternion::from_rotation_matrix(&rot)
            .into_inner()
            .coords;
        Quat {
            w: c.w,
            x: c.x,
            y: c.y,
            z: c.z,
        }
    }
}

impl<T: Real> Quat<T> {
    /// Rotation matrix of `q / |q|` (exact for any non-zero norm).
    #[inline(always)]
    pub fn to_matrix(self) -> Matrix3<T> {
        let Quat { w, x, y, z } = self;
        let one: T = splat(1.0);
        let s = splat::<T>(2.0) / (w * w + x * x + y * y + z * z);
        let (xx, yy, zz) = (x * x * s, y * y * s, z * z * s);
        let (xy, xz, yz) = (x * y * s, x * z * s, y * z * s);
        let (wx, wy, wz) = (w * x * s, w * y * s, w * z * s);
        Matrix3::new(
            one - yy - zz,
            xy - wz,
            xz + wy,
            xy + wz,
            one - xx - zz,
            yz - wx,
            xz - wy,
            yz + wx,
            one - xx - yy,
        )
    }

    /// `dq/ds = ½ q ⊗ (0, u)` for the body-frame angular rate `u`.
    #[inline(always)]
    pub fn derivative(self, u: &Vector3<T>) -> Quat<T> {
        let Quat { w, x, y, z } = self;
        let half: T = splat(0.5);
        let neg_half: T = splat(-0.5);
        Quat {
            w: neg_half * (x * u.x + y * u.y + z * u.z),
            x: half * (w * u.x + y * u.z - z * u.y),
            y: half * (w * u.y + z * u.x - x * u.z),
            z: half * (w * u.z + x * u.y - y * u.x),
        }
    }

    /// `self + h · d`.
    #[inline(always)]
    pub fn axpy(self, h: T, d: Quat<T>) -> Quat<T> {
        Quat {
            w: self.w + h * d.w,
            x: self.x + h * d.x,
            y: self.y + h * d.y,
            z: self.z + h * d.z,
        }
    }

    /// `q / |q|`.
    #[inline(always)]
    pub fn normalized(self) -> Quat<T> {
        let n = (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).simd_sqrt();
        Quat {
            w: self.w / n,
            x: self.x / n,
            y: self.y / n,
            z: self.z / n,
        }
    }
}
