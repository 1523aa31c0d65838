//! The validated robot: parameters plus the derived layout (motor frames,
//! platform joints) and rod constants, and the pose/wrench value types.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::description::{BaseKind, RobotDescription, SolverSettings, TipKind, LEGS};
use super::rotation::{matrix_to_quat_wxyz, matrix_to_rpy, rpy_to_matrix, rx, ry_sin_cos};
use super::{presets, DescriptionError, ParamError, RobotParams, AUTO_START_STEPS};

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

    /// PACOMA's home pose: `p_e = (0, 0, 0.5)` m, no rotation (a robot's
    /// own is [`Robot::home`]).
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

/// One leg of a validated robot: its joint kinds, frames and rod constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// The base joint's kind.
    pub base: BaseKind,
    /// The platform joint's kind.
    pub tip: TipKind,
    /// Crank length `l1` (revolute legs; 0 otherwise), m.
    pub crank_length: f64,
    /// Actuator limits `(min, max)`: rad (crank) or m (inserted length).
    pub limits: (f64, f64),
    /// Tip frame `R_tip` in the platform frame (clamped tips).
    pub tip_rot: Matrix3<f64>,
    /// Stress-free rod length (revolute legs), m; NaN for prismatic legs,
    /// whose length is the actuator coordinate.
    pub length: f64,
    /// Inverse shear/extension stiffness `Kse⁻¹` diagonal, 1/N.
    pub kse_inv: Vector3<f64>,
    /// Inverse bending/torsion stiffness `Kbt⁻¹` diagonal, 1/(N·m²).
    pub kbt_inv: Vector3<f64>,
    /// Stress-free curvature `u*`, rod frame, 1/m.
    pub precurvature: Vector3<f64>,
    /// Rod weight per unit length `f = rho A g`, world frame, N/m.
    pub rod_weight: Vector3<f64>,
    /// Both ends leave the rod free to twist and the rod is straight: its
    /// twist about its own axis is not determined, and the solver holds it
    /// at zero (no twist unknown, no twist residual).
    pub twist_gauge: bool,
}

impl Leg {
    /// Whether the actuator is a crank (rad) rather than an insertion (m).
    pub fn is_revolute(&self) -> bool {
        self.base == BaseKind::RevoluteUniversal
    }
}

/// A validated robot with its derived constants. Construct with
/// [`Robot::new`] (PACOMA parameters) or [`Robot::from_description`].
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    description: RobotDescription,
    /// The PACOMA parameters the robot was built from, if it was.
    params: Option<RobotParams>,
    legs: [Leg; LEGS],
    /// Base joint positions, world frame, m: motor positions `M_i`
    /// (revolute legs) or hole positions (prismatic legs).
    pub motor_pos: [Vector3<f64>; LEGS],
    /// Base joint frames, world frame: motor frames `Rm_i` (motor axis =
    /// local x) or hole frames (rod along local z).
    pub motor_rot: [Matrix3<f64>; LEGS],
    /// Platform joints `C_i` (attachment points `r_i`) in the platform
    /// frame, m.
    pub joint_pos: [Vector3<f64>; LEGS],
}

impl Robot {
    /// Validate the PACOMA parameters `params` and derive the layout of
    /// `model.md`.
    /// (A home pose out of reach is then a solve's error, not the
    /// parameters'.)
    pub fn new(params: RobotParams) -> Result<Self, ParamError> {
        params.validate()?;
        let mut robot = Self::build(presets::pacoma(&params)).map_err(|e| match e {
            DescriptionError::Robot(e) | DescriptionError::Leg { source: e, .. } => e,
            _ => ParamError::Conflict {
                name: "robot",
                reason: "the PACOMA layout of these parameters is not a valid description",
            },
        })?;
        robot.params = Some(params);
        Ok(robot)
    }

    /// Validate `description` (every field, and each rod's reach at the home
    /// pose) and derive the robot's constants.
    pub fn from_description(description: RobotDescription) -> Result<Self, DescriptionError> {
        let robot = Self::build(description)?;
        robot.check_reach()?;
        Ok(robot)
    }

    /// The robot of a validated `description`, its reach unchecked.
    fn build(description: RobotDescription) -> Result<Self, DescriptionError> {
        let checked = description.checked_legs()?;
        let gravity = Vector3::from(description.gravity);
        let legs = checked.map(|c| Leg {
            base: c.base,
            tip: c.tip,
            crank_length: c.crank_length,
            limits: c.limits,
            tip_rot: c.tip_rot,
            length: c.length,
            kse_inv: Vector3::new(
                1.0 / (c.shear * c.area),
                1.0 / (c.shear * c.area),
                1.0 / (c.youngs * c.area),
            ),
            kbt_inv: Vector3::new(
                1.0 / (c.youngs * c.inertia),
                1.0 / (c.youngs * c.inertia),
                1.0 / (c.shear * 2.0 * c.inertia),
            ),
            precurvature: c.precurvature,
            rod_weight: gravity * (c.density * c.area),
            twist_gauge: c.base.free_twist()
                && !c.tip.holds_twist()
                && c.precurvature == Vector3::zeros(),
        });
        let robot = Self {
            params: None,
            legs,
            motor_pos: checked.map(|c| c.base_pos),
            motor_rot: checked.map(|c| c.base_rot),
            joint_pos: checked.map(|c| c.tip_pos),
            description,
        };
        Ok(robot)
    }

    /// A robot from JSON text: a description (an object with `legs`,
    /// [`RobotDescription`]) or PACOMA parameters ([`RobotParams`]; missing
    /// fields take PACOMA's values).
    pub fn from_json(text: &str) -> Result<Self, DescriptionError> {
        let syntax = |e: serde_json::Error| DescriptionError::Syntax(e.to_string());
        let value: serde_json::Value = serde_json::from_str(text).map_err(syntax)?;
        if value.get("legs").is_some() {
            Self::from_description(serde_json::from_value(value).map_err(syntax)?)
        } else {
            Self::new(serde_json::from_value(value).map_err(syntax)?)
                .map_err(DescriptionError::Robot)
        }
    }

    /// The preset robot `name` ([`presets::PRESETS`]); `pacoma` is
    /// [`Robot::new`] of the PACOMA defaults.
    pub fn preset(name: &str) -> Result<Self, DescriptionError> {
        match name {
            "pacoma" => Self::new(RobotParams::default()).map_err(DescriptionError::Robot),
            other => Self::from_description(presets::preset(other)?),
        }
    }

    /// Every rod reaches its platform joint at the home pose: a revolute
    /// leg's rod is at least as long as the shortest distance from its
    /// crank-tip circle; a prismatic leg's joint lies ahead of its hole
    /// (along the hole's z axis) within the length limits.
    fn check_reach(&self) -> Result<(), DescriptionError> {
        let home = self.home();
        for (i, leg) in self.legs.iter().enumerate() {
            let joint = self.joint_world(i, &home);
            let unreachable = |reason: String| DescriptionError::Unreachable { leg: i + 1, reason };
            if leg.is_revolute() {
                let far = (0..64)
                    .map(|k| f64::from(k) * std::f64::consts::TAU / 64.0)
                    .map(|q| (self.crank_tip(i, q) - joint).norm())
                    .fold(f64::INFINITY, f64::min);
                if far > 1.05 * leg.length + leg.crank_length {
                    return Err(unreachable(format!(
                        "{far:.4} from the crank-tip circle, rod length {:.4}",
                        leg.length
                    )));
                }
            } else {
                let along = (joint - self.motor_pos[i]).dot(&self.motor_rot[i].column(2));
                let dist = (joint - self.motor_pos[i]).norm();
                if along <= 0.0 || dist > leg.limits.1 {
                    return Err(unreachable(format!(
                        "{dist:.4} from the hole ({along:.4} along its axis), length limit {:.4}",
                        leg.limits.1
                    )));
                }
            }
        }
        Ok(())
    }

    /// The description this robot was built from.
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    /// The PACOMA parameters this robot was built from ([`Robot::new`]);
    /// None for a robot from a description.
    pub fn params(&self) -> Option<&RobotParams> {
        self.params.as_ref()
    }

    /// The solver settings (tolerance, iteration limit, rod grid).
    pub fn settings(&self) -> &SolverSettings {
        &self.description.solver
    }

    /// Steps of the first solve: `rod_steps`, or [`AUTO_START_STEPS`] for
    /// an automatic grid.
    pub fn initial_rod_steps(&self) -> u32 {
        match self.settings().rod_steps {
            0 => AUTO_START_STEPS,
            n => n,
        }
    }

    /// Whether the authors' script boundary conditions apply (`model.md`).
    pub fn legacy_bcs(&self) -> bool {
        self.description.legacy_bcs
    }

    /// Leg `i` (0-based).
    pub fn leg(&self, i: usize) -> &Leg {
        &self.legs[i]
    }

    /// The six legs.
    pub fn legs(&self) -> &[Leg; LEGS] {
        &self.legs
    }

    /// Whether every leg is a 6-RUS leg (`revolute_universal` base,
    /// `spherical` tip), as PACOMA's.
    pub fn is_rus(&self) -> bool {
        self.legs
            .iter()
            .all(|l| l.is_revolute() && l.tip == TipKind::Spherical)
    }

    /// The home pose of the description.
    pub fn home(&self) -> Pose {
        let h = &self.description.home;
        Pose::from_rpy(Vector3::from(h.position), Vector3::from(h.rpy))
    }

    /// The length that scales rotations in the stability margin, m: the
    /// description's `stability_radius` (PACOMA: the circumradius `t/√3`
    /// of its platform triangle), or the largest distance of a platform
    /// joint from the platform origin.
    pub fn platform_radius(&self) -> f64 {
        self.description.stability_radius.unwrap_or_else(|| {
            self.joint_pos
                .iter()
                .map(|r| r.norm())
                .fold(0.0, f64::max)
                .max(1e-3)
        })
    }

    /// Crank tip `p_i(0) = M_i + Rm_i (0, l1 cos q1, l1 sin q1)`, world, m.
    pub fn crank_tip(&self, leg: usize, q1: f64) -> Vector3<f64> {
        let (s, c) = q1.sin_cos();
        let l1 = self.legs[leg].crank_length;
        self.motor_pos[leg] + self.motor_rot[leg] * Vector3::new(0.0, l1 * c, l1 * s)
    }

    /// Derivative of [`Robot::crank_tip`] with respect to `q1`, m/rad.
    pub fn crank_tip_dq1(&self, leg: usize, q1: f64) -> Vector3<f64> {
        let (s, c) = q1.sin_cos();
        let l1 = self.legs[leg].crank_length;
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
        if self.description.legacy_bcs {
            Vector3::z()
        } else {
            self.motor_rot[leg] * Vector3::new(s, 0.0, c)
        }
    }

    /// [`Robot::base_moment_dir_dq2`] from `(sin q2, cos q2)`.
    fn moment_dir_dq2(&self, leg: usize, (s, c): (f64, f64)) -> Vector3<f64> {
        if self.description.legacy_bcs {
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
        wrench.force + Vector3::from(self.description.gravity) * self.description.platform_mass
    }

    /// Chord length of leg `leg`'s stress-free arc (revolute legs),
    /// `2 sin(kappa L / 2) / kappa` with `kappa = |u*|`, m.
    pub fn chord_length(&self, leg: usize) -> f64 {
        let l = &self.legs[leg];
        let k = l.precurvature.norm();
        if k * l.length < 1e-8 {
            l.length
        } else {
            2.0 * (k * l.length / 2.0).sin() / k
        }
    }
}
