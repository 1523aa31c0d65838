//! Minimal quaternion arithmetic for the rod integrator (w, x, y, z).
//!
//! Kept separate from nalgebra's `UnitQuaternion` because the Runge-Kutta stages need
//! non-unit quaternions and the matrix formula used here is exact for any
//! non-zero scale.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Quaternion `w + x i + y j + z k`, not necessarily of unit norm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Quat {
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

    /// Rotation matrix of `q / |q|` (exact for any non-zero norm).
    #[inline]
    pub fn to_matrix(self) -> Matrix3<f64> {
        let Quat { w, x, y, z } = self;
        let s = 2.0 / (w * w + x * x + y * y + z * z);
        let (xx, yy, zz) = (x * x * s, y * y * s, z * z * s);
        let (xy, xz, yz) = (x * y * s, x * z * s, y * z * s);
        let (wx, wy, wz) = (w * x * s, w * y * s, w * z * s);
        Matrix3::new(
            1.0 - yy - zz,
            xy - wz,
            xz + wy,
            xy + wz,
            1.0 - xx - zz,
            yz - wx,
            xz - wy,
            yz + wx,
            1.0 - xx - yy,
        )
    }

    /// `dq/ds = ½ q ⊗ (0, u)` for the body-frame angular rate `u`.
    #[inline]
    pub fn derivative(self, u: &Vector3<f64>) -> Quat {
        let Quat { w, x, y, z } = self;
        Quat {
            w: -0.5 * (x * u.x + y * u.y + z * u.z),
            x: 0.5 * (w * u.x + y * u.z - z * u.y),
            y: 0.5 * (w * u.y + z * u.x - x * u.z),
            z: 0.5 * (w * u.z + x * u.y - y * u.x),
        }
    }

    /// `self + h · d`.
    #[inline]
    pub fn axpy(self, h: f64, d: Quat) -> Quat {
        Quat {
            w: self.w + h * d.w,
            x: self.x + h * d.x,
            y: self.y + h * d.y,
            z: self.z + h * d.z,
        }
    }

    /// `q / |q|`.
    #[inline]
    pub fn normalized(self) -> Quat {
        let n = (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt();
        Quat {
            w: self.w / n,
            x: self.x / n,
            y: self.y / n,
            z: self.z / n,
        }
    }
}
