//! The validated robot: parameters plus the derived layout (motor frames,
//! platform joints) and rod constants, and the pose/wrench value types.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::rotation::{matrix_to_quat_wxyz, matrix_to_rpy, rpy_to_matrix, rx, ry_sin_cos, rz};
use super::{ParamError, RobotParams};

/// Number of legs.
pub const LEGS: usize = 6;

/// Motor limits of `model.md`, rad: `-20° ≤ q1 ≤ 90°`.
pub const MOTOR_LIMITS: (f64, f64) = (
    -20.0 * std::f64::consts::PI / 180.0,
    std::f64::consts::FRAC_PI_2,
);

/// Platform pose: position `p_e` (world, m) and orientation `R_e`
/// (platform frame → world).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Platform origin in the world frame, m.
    pub position: Vector3<f64>,
    /// Rotation matrix platform → world.
    pub rotation: Matrix3<f64>,
}

impl Pose {
    /// Pose from position (m) and roll, pitch, yaw (rad, ZYX convention).
    pub fn from_rpy(position: Vector3<f64>, rpy: Vector3<f64>) -> Self {
        Self {
            position,
            rotation: rpy_to_matrix(&rpy),
        }
    }

    /// Roll, pitch, yaw (rad, ZYX) of the orientation.
    pub fn rpy(&self) -> Vector3<f64> {
        matrix_to_rpy(&self.rotation)
    }

    /// Orientation as a unit quaternion `(w, x, y, z)` with w ≥ 0.
    pub fn quat(&self) -> [f64; 4] {
        matrix_to_quat_wxyz(&self.rotation)
    }

    /// The home pose: `p_e = (0, 0, 0.5)` m, no rotation.
    pub fn home() -> Self {
        Self {
            position: Vector3::new(0.0, 0.0, 0.5),
            rotation: Matrix3::identity(),
        }
    }
}

/// External wrench on the platform, applied at its origin, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Moment, N·m.
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// Wrench from force (N) and moment (N·m).
    pub fn new(force: Vector3<f64>, moment: Vector3<f64>) -> Self {
        Self { force, moment }
    }
}

/// A validated robot with its derived constants. Construct with [`Robot::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    params: RobotParams,
    /// Motor positions `M_i`, world frame, m.
    pub motor_pos: [Vector3<f64>; LEGS],
    /// Motor frames `Rm_i` (motor axis = local x), world frame.
    pub motor_rot: [Matrix3<f64>; LEGS],
    /// Spherical joints `C_i` in the platform frame, m.
    pub joint_pos: [Vector3<f64>; LEGS],
    /// Inverse shear/extension stiffness `Kse⁻¹` diagonal, 1/N.
    pub kse_inv: Vector3<f64>,
    /// Inverse bending/torsion stiffness `Kbt⁻¹` diagonal, 1/(N·m²).
    pub kbt_inv: Vector3<f64>,
    /// Rod weight per unit length `f = rho A g`, world frame, N/m.
    pub rod_weight: Vector3<f64>,
}

impl Robot {
    /// Validate `params` and derive the layout of `model.md`.
    pub fn new(params: RobotParams) -> Result<Self, ParamError> {
        params.validate()?;
        let p = &params;
        let r120 = rz(2.0 * std::f64::consts::PI / 3.0);
        let r120t = r120.transpose();
        let s3 = 3f64.sqrt();

        let b = Vector3::new(0.0, p.base_edge / s3, 0.0);
        let dv = Vector3::new(p.motor_half_spacing, 0.0, 0.0);
        let m1 = b + dv;
        let m2 = b - dv;
        let motor_pos = [m1, m2, r120 * m1, r120 * m2, r120t * m1, r120t * m2];
        let id = Matrix3::identity();
        let motor_rot = [id, id, r120, r120, r120t, r120t];

        let t = Vector3::new(0.0, -p.platform_edge / s3, 0.0);
        let dj = Vector3::new(p.joint_half_spacing, 0.0, 0.0);
        let c5 = t + dj;
        let c4 = t - dj;
        let joint_pos = [r120 * c5, r120t * c4, r120t * c5, c4, c5, r120 * c4];

        let area = std::f64::consts::PI * p.rod_radius.powi(2);
        let inertia = std::f64::consts::PI * p.rod_radius.powi(4) / 4.0;
        let shear = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
        let kse_inv = Vector3::new(
            1.0 / (shear * area),
            1.0 / (shear * area),
            1.0 / (p.youngs_modulus * area),
        );
        let kbt_inv = Vector3::new(
            1.0 / (p.youngs_modulus * inertia),
            1.0 / (p.youngs_modulus * inertia),
            1.0 / (shear * 2.0 * inertia),
        );
        let rod_weight = Vector3::from(p.gravity) * (p.density * area);
        Ok(Self {
            params,
            motor_pos,
            motor_rot,
            joint_pos,
            kse_inv,
            kbt_inv,
            rod_weight,
        })
    }

    /// The parameters this robot was built from.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// Crank tip `p_i(0) = M_i + Rm_i (0, l1 cos q1, l1 sin q1)`, world, m.
    pub fn crank_tip(&self, leg: usize, q1: f64) -> Vector3<f64> {
        let (s, c) = q1.sin_cos();
        let l1 = self.params.crank_length;
        self.motor_pos[leg] + self.motor_rot[leg] * Vector3::new(0.0, l1 * c, l1 * s)
    }

    /// Derivative of [`Robot::crank_tip`] with respect to `q1`, m/rad.
    pub fn crank_tip_dq1(&self, leg: usize, q1: f64) -> Vector3<f64> {
        let (s, c) = q1.sin_cos();
        let l1 = self.params.crank_length;
        self.motor_rot[leg] * Vector3::new(0.0, -l1 * s, l1 * c)
    }

    /// Rod base orientation `R_i(0) = Rm_i Ry(q2) Rx(q3)`.
    pub fn base_rotation(&self, leg: usize, q2: f64, q3: f64) -> Matrix3<f64> {
        self.rotation(leg, q2.sin_cos(), q3)
    }

    /// [`Robot::base_rotation`] and [`Robot::base_moment_dir`] at once, with
    /// one `sin_cos` of `q2` (the same values bit for bit).
    pub(crate) fn base_frame(&self, leg: usize, q2: f64, q3: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let sc = q2.sin_cos();
        (self.rotation(leg, sc, q3), self.moment_dir(leg, sc))
    }

    /// [`Robot::base_rotation`] from `(sin q2, cos q2)`.
    fn rotation(&self, leg: usize, sc2: (f64, f64), q3: f64) -> Matrix3<f64> {
        self.motor_rot[leg] * ry_sin_cos(sc2) * rx(q3)
    }

    /// Unit direction of the base moment `m_i(0) = mz_i · dir`, world frame:
    /// `Rm_i Ry(q2) e_z` (exact U-joint condition) or `e_z` with `legacy_bcs`.
    pub fn base_moment_dir(&self, leg: usize, q2: f64) -> Vector3<f64> {
        self.moment_dir(leg, q2.sin_cos())
    }

    /// Derivative of [`Robot::base_moment_dir`] with respect to `q2`.
    pub fn base_moment_dir_dq2(&self, leg: usize, q2: f64) -> Vector3<f64> {
        self.moment_dir_dq2(leg, q2.sin_cos())
    }

    /// [`Robot::base_moment_dir`] and [`Robot::base_moment_dir_dq2`] at
    /// once, with one `sin_cos` of `q2`.
    pub(crate) fn base_moment_dirs(&self, leg: usize, q2: f64) -> (Vector3<f64>, Vector3<f64>) {
        let sc = q2.sin_cos();
        (self.moment_dir(leg, sc), self.moment_dir_dq2(leg, sc))
    }

    /// [`Robot::base_moment_dir`] from `(sin q2, cos q2)`.
    fn moment_dir(&self, leg: usize, (s, c): (f64, f64)) -> Vector3<f64> {
        if self.params.legacy_bcs {
            Vector3::z()
        } else {
            self.motor_rot[leg] * Vector3::new(s, 0.0, c)
        }
    }

    /// [`Robot::base_moment_dir_dq2`] from `(sin q2, cos q2)`.
    fn moment_dir_dq2(&self, leg: usize, (s, c): (f64, f64)) -> Vector3<f64> {
        if self.params.legacy_bcs {
            Vector3::zeros()
        } else {
            self.motor_rot[leg] * Vector3::new(c, 0.0, -s)
        }
    }

    /// Motor axis `a_i = Rm_i e_x`, world frame.
    pub fn motor_axis(&self, leg: usize) -> Vector3<f64> {
        self.motor_rot[leg].column(0).into_owned()
    }

    /// Spherical joint of leg `leg` in the world frame for `pose`, m.
    pub fn joint_world(&self, leg: usize, pose: &Pose) -> Vector3<f64> {
        pose.position + pose.rotation * self.joint_pos[leg]
    }

    /// External force on the platform including its weight: `W = F + m_e g`, N.
    pub fn total_force(&self, wrench: &Wrench) -> Vector3<f64> {
        wrench.force + Vector3::from(self.params.gravity) * self.params.platform_mass
    }

    /// Chord length of the stress-free arc, `2 sin(kappa L / 2) / kappa`, m.
    pub fn chord_length(&self) -> f64 {
        let k = self.params.precurvature;
        let l = self.params.rod_length;
        if k * l < 1e-8 {
            l
        } else {
            2.0 * (k * l / 2.0).sin() / k
        }
    }
}
