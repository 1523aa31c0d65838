//! The robot description: any six-legged rod robot as plain serde data.
//!
//! A robot has six legs; each leg is one Cosserat rod between a base joint
//! and a platform joint (`docs/robots.md`). The JSON form is what `pcr
//! robot show NAME` prints and `--robot FILE` reads:
//!
//! ```json
//! { "name": "csg_benchmark", "platform_mass": 0.0, "gravity": [0, 0, 0],
//!   "home": { "position": [0, 0.02, 0.48] },
//!   "legs": [ { "base": { "joint": "prismatic_free_twist", "position": [0.087, 0, 0] },
//!               "tip":  { "joint": "clamped_free_twist", "position": [0.087, 0, 0] },
//!               "rod":  { "radius": 0.00065, "E": 207e9, "nu": 0.305 } }, … ] }
//! ```
//!
//! Units SI (m, kg, Pa, rad, m/s²). Base frames are given in the world
//! frame, tip frames in the platform frame; a rotation is a 3×3 matrix
//! (rows, frame → parent) or `rpy` (roll, pitch, yaw, ZYX, rad).
//! [`RobotDescription::validate`] names the leg and the field of anything
//! that cannot be solved.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::error::{DescriptionError, ParamError};
use super::rotation::rpy_to_matrix;

/// Number of legs.
pub const LEGS: usize = 6;

/// A whole robot: six legs, the platform's mass, gravity, the home pose and
/// the solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// Name of the robot (a preset's name, or free text).
    #[serde(default)]
    pub name: String,
    /// The six legs, in the order of the actuator coordinates `q1 … q6`.
    pub legs: [LegDescription; LEGS],
    /// Platform mass acting at the platform origin, kg.
    #[serde(default)]
    pub platform_mass: f64,
    /// Gravitational acceleration, world frame, m/s².
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// The pose that cold solves of the forward problem and continuation
    /// start from (world frame).
    pub home: HomePose,
    /// Use the authors' script boundary conditions of `model.md` (base
    /// moment along `e_z`, no `p_e × W` in the moment balance). Only for
    /// `revolute_universal` legs.
    #[serde(default)]
    pub legacy_bcs: bool,
    /// The length that scales rotations in the stability margin, m
    /// (`Stability::margin`); default: the largest distance of a platform
    /// joint from the platform origin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stability_radius: Option<f64>,
    /// Newton tolerance, iteration limit, rod grid and requested accuracy.
    #[serde(default)]
    pub solver: SolverSettings,
}

/// The home pose: platform origin (world, m) and orientation (roll, pitch,
/// yaw, ZYX, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HomePose {
    /// Platform origin, world frame, m.
    pub position: [f64; 3],
    /// Roll, pitch, yaw (ZYX), rad.
    #[serde(default)]
    pub rpy: [f64; 3],
}

/// Default `rod_steps`: 0, an automatic grid. It starts at 4 steps per rod
/// (order-8 Runge-Kutta, 12 stages each), which at the PACOMA defaults is
/// within about 1e-9 of a 16× finer run (`tests/robot_convergence.rs`), and
/// refines where the error estimate of a solve exceeds 1e-9.
pub const DEFAULT_ROD_STEPS: u32 = 0;

/// Settings of the shooting solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Convergence bound on the max-norm of the residual (mixed units: m,
    /// rad, N, N·m).
    pub tolerance: f64,
    /// Iteration limit of one Newton solve.
    pub max_iterations: u32,
    /// Runge-Kutta steps along each rod: 0 (automatic grid, error
    /// estimate ≤ 1e-9) or a fixed grid.
    pub rod_steps: u32,
    /// Requested accuracy of the primary outputs, rad or m: the actuator
    /// coordinates `q` of the inverse problem (rad for a crank, m for an
    /// inserted length), the platform position (m) and roll, pitch, yaw
    /// (rad) of the forward problem, max-norm. 0 (the default): the
    /// automatic grid keeps the discretisation part of the error estimate
    /// at or below 1e-9 and Newton stops at `tolerance`. A value in
    /// [`MIN_ACCURACY`, `MAX_ACCURACY`] keeps the whole estimate of every
    /// solve at or below it: the automatic grid (which it needs,
    /// `rod_steps = 0`) refines its discretisation part to half of it, and
    /// Newton stops at a residual of at most a tenth of it and goes on
    /// where the solver's part exceeds the other half.
    pub accuracy: f64,
}

/// Smallest requested `accuracy` (rad or m): the solver's part of the
/// estimate reaches rounding (about 1e-14) below it.
pub const MIN_ACCURACY: f64 = 1e-12;
/// Largest requested `accuracy` (rad or m).
pub const MAX_ACCURACY: f64 = 1e-3;

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 50,
            rod_steps: DEFAULT_ROD_STEPS,
            accuracy: 0.0,
        }
    }
}

impl SolverSettings {
    /// `accuracy`, reported as the field `name`: 0, or within
    /// [`MIN_ACCURACY`, `MAX_ACCURACY`] on the automatic grid.
    pub(crate) fn check_accuracy(&self, name: &'static str) -> Result<(), ParamError> {
        let a = self.accuracy;
        if a == 0.0 {
            return Ok(());
        }
        if !(MIN_ACCURACY..=MAX_ACCURACY).contains(&a) {
            return Err(ParamError::OutOfRange {
                name,
                value: a,
                min: MIN_ACCURACY,
                max: MAX_ACCURACY,
            });
        }
        if self.rod_steps != 0 {
            return Err(ParamError::Conflict {
                name,
                reason: "needs the automatic grid, rod_steps = 0",
            });
        }
        Ok(())
    }
}

/// One leg: its base joint, its platform joint and its rod.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegDescription {
    /// The joint at the rod's base (the actuated side).
    pub base: BaseJoint,
    /// The joint at the rod's tip, on the platform.
    pub tip: TipJoint,
    /// The rod.
    pub rod: RodDescription,
}

/// The base joint of a leg, with its frame in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseJoint {
    /// The kind of joint: `revolute_universal`, `prismatic` or
    /// `prismatic_free_twist` ([`BaseKind`]).
    pub joint: BaseKind,
    /// Motor position `M_i` (revolute) or hole position (prismatic), world
    /// frame, m.
    pub position: [f64; 3],
    /// The joint's frame (world frame): the motor frame `Rm_i` with the
    /// motor axis along its x axis, or the hole frame with the rod leaving
    /// along its z axis. Row by row; or give `rpy`; neither: identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[[f64; 3]; 3]>,
    /// The joint's frame as roll, pitch, yaw (ZYX), rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpy: Option<[f64; 3]>,
    /// Crank length `l1`, m (`revolute_universal` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crank_length: Option<f64>,
    /// Actuator limits `[min, max]`: crank angle (rad) or inserted length (m).
    pub limits: [f64; 2],
}

/// The platform joint of a leg, with its frame in the platform frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipJoint {
    /// The kind of joint: `spherical`, `clamped` or `clamped_free_twist`
    /// ([`TipKind`]).
    pub joint: TipKind,
    /// Attachment point `r_i`, platform frame, m.
    pub position: [f64; 3],
    /// Tip frame `R_tip` in the platform frame (the rod's tangent along its
    /// z axis), row by row; or give `rpy`; neither: identity. Not used by
    /// a `spherical` joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[[f64; 3]; 3]>,
    /// The tip frame as roll, pitch, yaw (ZYX), rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpy: Option<[f64; 3]>,
}

/// The rod of a leg: a tube or solid circular section of one material with
/// a constant precurvature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodDescription {
    /// Stress-free length, m: required for `revolute_universal` legs (for
    /// prismatic legs the length is the actuator coordinate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Outer radius, m.
    pub radius: f64,
    /// Inner radius (0 for a solid rod), m.
    #[serde(default)]
    pub inner_radius: f64,
    /// Young's modulus, Pa.
    #[serde(rename = "E")]
    pub youngs_modulus: f64,
    /// Poisson's ratio; `G = E / (2 (1 + nu))`. One of `nu` and `G`.
    #[serde(rename = "nu", default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// Shear modulus, Pa. One of `nu` and `G`.
    #[serde(rename = "G", default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Density, kg/m³.
    #[serde(default)]
    pub density: f64,
    /// Stress-free curvature `u*` in the rod frame (x, y: bending, z:
    /// twist), 1/m.
    #[serde(default)]
    pub precurvature: [f64; 3],
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

/// The three kinds of base joint (`docs/robots.md`: their unknowns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseKind {
    /// A motor turns a rigid crank (actuator: the crank angle, rad); a
    /// universal joint at the crank tip holds the rod base.
    RevoluteUniversal,
    /// The rod slides through a fixed hole that clamps it (actuator: the
    /// inserted length from the hole to the platform, m).
    Prismatic,
    /// As [`BaseKind::Prismatic`], the rod free to turn about its own axis
    /// in the hole.
    PrismaticFreeTwist,
}

/// The three kinds of platform joint (`docs/robots.md`: their residuals).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TipKind {
    /// The rod tip is a point of the platform; no moment.
    Spherical,
    /// The tip frame is fixed to the platform.
    Clamped,
    /// The tip position and tangent are fixed to the platform; turning
    /// about the tangent is free.
    ClampedFreeTwist,
}

impl BaseKind {
    /// The joint's name in a description: `revolute_universal`,
    /// `prismatic` or `prismatic_free_twist`.
    pub fn name(self) -> &'static str {
        match self {
            Self::RevoluteUniversal => "revolute_universal",
            Self::Prismatic => "prismatic",
            Self::PrismaticFreeTwist => "prismatic_free_twist",
        }
    }

    /// The unit of the actuator coordinate: `rad` (crank) or `m`
    /// (inserted length).
    pub fn actuator_unit(self) -> &'static str {
        match self {
            Self::RevoluteUniversal => "rad",
            Self::Prismatic | Self::PrismaticFreeTwist => "m",
        }
    }

    /// The unit of the actuator effort: `N.m` (motor torque) or `N`
    /// (insertion force).
    pub fn effort_unit(self) -> &'static str {
        match self {
            Self::RevoluteUniversal => "N.m",
            Self::Prismatic | Self::PrismaticFreeTwist => "N",
        }
    }

    /// Whether the rod turns freely about its axis at the base.
    pub fn free_twist(self) -> bool {
        self == Self::PrismaticFreeTwist
    }
}

impl TipKind {
    /// Whether the tip holds the rod's twist (a `clamped` tip does; a
    /// `spherical` or `clamped_free_twist` one leaves it free).
    pub fn holds_twist(self) -> bool {
        self == Self::Clamped
    }
}

/// A rotation matrix from `rotation` (rows) or `rpy` (ZYX, rad), the
/// identity if neither; `field` names the frame in errors.
fn frame(
    field: &'static str,
    rotation: Option<[[f64; 3]; 3]>,
    rpy: Option<[f64; 3]>,
) -> Result<Matrix3<f64>, ParamError> {
    match (rotation, rpy) {
        (Some(_), Some(_)) => Err(ParamError::Conflict {
            name: field,
            reason: "give either `rotation` or `rpy`, not both",
        }),
        (Some(rows), None) => {
            let r = Matrix3::from_fn(|i, j| rows[i][j]);
            finite(field, r.iter().copied())?;
            let defect = (r.transpose() * r - Matrix3::identity()).amax();
            if defect > 1e-9 || r.determinant() <= 0.0 {
                return Err(ParamError::Conflict {
                    name: field,
                    reason: "not a rotation matrix (orthonormal, det +1)",
                });
            }
            Ok(r)
        }
        (None, Some(rpy)) => {
            finite(field, rpy)?;
            Ok(rpy_to_matrix(&Vector3::from(rpy)))
        }
        (None, None) => Ok(Matrix3::identity()),
    }
}

/// A rotation matrix as rows, for [`BaseJoint::rotation`] and
/// [`TipJoint::rotation`].
pub fn rows(r: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]))
}

fn finite(name: &'static str, values: impl IntoIterator<Item = f64>) -> Result<(), ParamError> {
    for value in values {
        if !value.is_finite() {
            return Err(ParamError::NotFinite { name, value });
        }
    }
    Ok(())
}

fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::NotPositive { name, value })
    }
}

fn within(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}

/// Largest accepted length, m.
const MAX_LENGTH: f64 = 100.0;
/// Accepted range of the moduli, Pa.
const MODULI: (f64, f64) = (1e3, 1e16);

/// A leg's validated joints and rod in matrix form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CheckedLeg {
    pub base: BaseKind,
    pub tip: TipKind,
    pub base_pos: Vector3<f64>,
    pub base_rot: Matrix3<f64>,
    pub crank_length: f64,
    pub limits: (f64, f64),
    pub tip_pos: Vector3<f64>,
    pub tip_rot: Matrix3<f64>,
    /// Stress-free length (fixed-length legs), m; NaN for prismatic legs.
    pub length: f64,
    pub area: f64,
    pub inertia: f64,
    pub youngs: f64,
    pub shear: f64,
    pub density: f64,
    pub precurvature: Vector3<f64>,
}

impl LegDescription {
    /// The kind of the base joint.
    pub fn base_kind(&self) -> BaseKind {
        self.base.joint
    }

    /// The kind of the platform joint.
    pub fn tip_kind(&self) -> TipKind {
        self.tip.joint
    }

    /// Check every field and return the leg in matrix form.
    pub(crate) fn check(&self) -> Result<CheckedLeg, ParamError> {
        let base = &self.base;
        finite("base.position", base.position)?;
        let base_rot = frame("base.rotation", base.rotation, base.rpy)?;
        let limits = base.limits;
        finite("base.limits", limits)?;
        if limits[0] >= limits[1] {
            return Err(ParamError::Conflict {
                name: "base.limits",
                reason: "the lower limit must be below the upper one",
            });
        }
        let rod = &self.rod;
        let crank_length = match (base.joint, base.crank_length) {
            (BaseKind::RevoluteUniversal, Some(l1)) => {
                positive("base.crank_length", l1)?;
                within("base.crank_length", l1, 0.0, MAX_LENGTH)?;
                l1
            }
            (BaseKind::RevoluteUniversal, None) => {
                return Err(ParamError::Conflict {
                    name: "base.crank_length",
                    reason: "a revolute_universal joint needs its crank length",
                })
            }
            (_, Some(_)) => {
                return Err(ParamError::Conflict {
                    name: "base.crank_length",
                    reason: "only a revolute_universal joint has a crank",
                })
            }
            (_, None) => {
                positive("base.limits", limits[0])?;
                within("base.limits", limits[1], 0.0, MAX_LENGTH)?;
                0.0
            }
        };
        let tip = &self.tip;
        finite("tip.position", tip.position)?;
        let tip_rot = frame("tip.rotation", tip.rotation, tip.rpy)?;
        let length =
            match (self.base_kind(), rod.length) {
                (BaseKind::RevoluteUniversal, Some(l)) => {
                    within("rod.length", l, 0.0, MAX_LENGTH)?;
                    positive("rod.length", l)?;
                    l
                }
                (BaseKind::RevoluteUniversal, None) => {
                    return Err(ParamError::Conflict {
                        name: "rod.length",
                        reason: "a revolute_universal leg needs the rod's length",
                    })
                }
                (_, Some(_)) => return Err(ParamError::Conflict {
                    name: "rod.length",
                    reason:
                        "a prismatic leg's length is its actuator coordinate: give `base.limits`",
                }),
                (_, None) => f64::NAN,
            };
        within("rod.radius", rod.radius, 1e-6, MAX_LENGTH)?;
        within("rod.inner_radius", rod.inner_radius, 0.0, rod.radius)?;
        if rod.inner_radius >= rod.radius {
            return Err(ParamError::OutOfRange {
                name: "rod.inner_radius",
                value: rod.inner_radius,
                min: 0.0,
                max: rod.radius,
            });
        }
        within("rod.E", rod.youngs_modulus, MODULI.0, MODULI.1)?;
        let shear = match (rod.poisson_ratio, rod.shear_modulus) {
            (Some(nu), None) => {
                if !(nu > -1.0 && nu < 0.5) {
                    return Err(ParamError::OutOfRange {
                        name: "rod.nu",
                        value: nu,
                        min: -1.0,
                        max: 0.5,
                    });
                }
                rod.youngs_modulus / (2.0 * (1.0 + nu))
            }
            (None, Some(g)) => {
                within("rod.G", g, MODULI.0, MODULI.1)?;
                g
            }
            _ => {
                return Err(ParamError::Conflict {
                    name: "rod.nu",
                    reason: "give exactly one of `nu` and `G`",
                })
            }
        };
        within("rod.density", rod.density, 0.0, 1e6)?;
        finite("rod.precurvature", rod.precurvature)?;
        let precurvature = Vector3::from(rod.precurvature);
        if length.is_finite() && precurvature.norm() * length >= 2.0 * std::f64::consts::PI {
            return Err(ParamError::OutOfRange {
                name: "rod.precurvature",
                value: precurvature.norm(),
                min: 0.0,
                max: 2.0 * std::f64::consts::PI / length,
            });
        }
        if base.joint.free_twist()
            && tip.joint == TipKind::Spherical
            && precurvature == Vector3::zeros()
        {
            return Err(ParamError::Conflict {
                name: "tip.joint",
                reason:
                    "a straight rod free to twist in its hole and in a spherical joint has \
                         an undetermined twist: clamp one end (`prismatic` or `clamped_free_twist`)",
            });
        }
        let (ro, ri) = (rod.radius, rod.inner_radius);
        let pi = std::f64::consts::PI;
        Ok(CheckedLeg {
            base: self.base_kind(),
            tip: self.tip_kind(),
            base_pos: Vector3::from(base.position),
            base_rot,
            crank_length,
            limits: (limits[0], limits[1]),
            tip_pos: Vector3::from(tip.position),
            tip_rot,
            length,
            area: pi * (ro * ro - ri * ri),
            inertia: pi * (ro.powi(4) - ri.powi(4)) / 4.0,
            youngs: rod.youngs_modulus,
            shear,
            density: rod.density,
            precurvature,
        })
    }
}

impl RobotDescription {
    /// Check every field of every leg, the platform and the solver
    /// settings; the first offence names its leg (1-based) and field.
    pub fn validate(&self) -> Result<(), DescriptionError> {
        self.checked_legs().map(|_| ())
    }

    /// The legs in matrix form, each checked.
    pub(crate) fn checked_legs(&self) -> Result<[CheckedLeg; LEGS], DescriptionError> {
        let robot = |e: ParamError| DescriptionError::Robot(e);
        positive("platform_mass", self.platform_mass + f64::MIN_POSITIVE)
            .and_then(|()| within("platform_mass", self.platform_mass, 0.0, 1e6))
            .map_err(robot)?;
        for (k, g) in self.gravity.iter().enumerate() {
            within(GRAVITY_NAMES[k], *g, -1e3, 1e3).map_err(robot)?;
        }
        if let Some(r) = self.stability_radius {
            positive("stability_radius", r).map_err(robot)?;
        }
        finite("home.position", self.home.position).map_err(robot)?;
        finite("home.rpy", self.home.rpy).map_err(robot)?;
        let s = &self.solver;
        within("solver.tolerance", s.tolerance, 1e-14, 1e-2).map_err(robot)?;
        within(
            "solver.max_iterations",
            f64::from(s.max_iterations),
            1.0,
            10_000.0,
        )
        .map_err(robot)?;
        within("solver.rod_steps", f64::from(s.rod_steps), 0.0, 100_000.0).map_err(robot)?;
        s.check_accuracy("solver.accuracy").map_err(robot)?;
        let mut legs = Vec::with_capacity(LEGS);
        for (i, leg) in self.legs.iter().enumerate() {
            let checked = leg
                .check()
                .map_err(|source| DescriptionError::Leg { leg: i + 1, source })?;
            if self.legacy_bcs && checked.base != BaseKind::RevoluteUniversal {
                return Err(DescriptionError::Leg {
                    leg: i + 1,
                    source: ParamError::Conflict {
                        name: "base.joint",
                        reason: "`legacy_bcs` applies to revolute_universal legs only",
                    },
                });
            }
            legs.push(checked);
        }
        Ok(legs.try_into().expect("six legs"))
    }
}

const GRAVITY_NAMES: [&str; 3] = ["gravity[1]", "gravity[2]", "gravity[3]"];
