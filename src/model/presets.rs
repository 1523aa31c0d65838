//! The built-in robots: `pacoma` (the 6-RUS of `model.md`, the default),
//! `csg_benchmark` and `csg_ik` (the continuum Stewart–Gough robots of
//! J. Till's ContinuumRobotExamples, `docs/robots.md`).

use nalgebra::{Matrix3, Vector3};

use super::description::{
    rows, BaseJoint, BaseKind, HomePose, LegDescription, RobotDescription, RodDescription,
    SolverSettings, TipJoint, TipKind, LEGS,
};
use super::error::DescriptionError;
use super::params::RobotParams;
use super::rotation::rz;

/// Motor limits of `model.md`, rad: `-20° ≤ q1 ≤ 90°`.
pub const MOTOR_LIMITS: (f64, f64) = (
    -20.0 * std::f64::consts::PI / 180.0,
    std::f64::consts::FRAC_PI_2,
);

/// The layout of the 6-RUS PACOMA robot (`model.md`), world and platform
/// frames, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PacomaLayout {
    pub motor_pos: [Vector3<f64>; LEGS],
    pub motor_rot: [Matrix3<f64>; LEGS],
    pub joint_pos: [Vector3<f64>; LEGS],
}

/// Motors, motor frames and spherical joints of the PACOMA layout of `p`.
pub(crate) fn pacoma_layout(p: &RobotParams) -> PacomaLayout {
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
    PacomaLayout {
        motor_pos,
        motor_rot,
        joint_pos,
    }
}

/// The presets: name and a one-line summary.
pub const PRESETS: [(&str, &str); 3] = [
    (
        "pacoma",
        "6-RUS PACOMA: motors turn cranks, universal joints hold precurved titanium rods, \
         spherical joints on the platform (the default)",
    ),
    (
        "csg_benchmark",
        "continuum Stewart-Gough of Till's speed benchmark: six straight steel rods pushed \
         through free-twist holes, clamped free-twist to the platform, no weight",
    ),
    (
        "csg_ik",
        "continuum Stewart-Gough of Till's inverse kinematics example: rods of 1 mm radius \
         with their weight, platform mass 0.1 kg",
    ),
];

/// The preset named `name`.
pub fn preset(name: &str) -> Result<RobotDescription, DescriptionError> {
    match name {
        "pacoma" => Ok(pacoma(&RobotParams::default())),
        "csg_benchmark" => Ok(csg_benchmark()),
        "csg_ik" => Ok(csg_ik()),
        other => Err(DescriptionError::UnknownPreset(other.to_owned())),
    }
}

/// The 6-RUS PACOMA robot of `params` as a description: the layout of
/// `model.md` (motors, cranks, spherical joints), one rod for all legs,
/// precurved about its x axis.
pub fn pacoma(params: &RobotParams) -> RobotDescription {
    let p = params;
    let layout = pacoma_layout(p);
    let rod = RodDescription {
        length: Some(p.rod_length),
        radius: p.rod_radius,
        inner_radius: 0.0,
        youngs_modulus: p.youngs_modulus,
        poisson_ratio: Some(p.poisson_ratio),
        shear_modulus: None,
        density: p.density,
        precurvature: [p.precurvature, 0.0, 0.0],
    };
    let legs = std::array::from_fn(|i| LegDescription {
        base: BaseJoint {
            joint: BaseKind::RevoluteUniversal,
            position: layout.motor_pos[i].into(),
            rotation: Some(rows(&layout.motor_rot[i])),
            rpy: None,
            crank_length: Some(p.crank_length),
            limits: [MOTOR_LIMITS.0, MOTOR_LIMITS.1],
        },
        tip: TipJoint {
            joint: TipKind::Spherical,
            position: layout.joint_pos[i].into(),
            rotation: None,
            rpy: None,
        },
        rod,
    });
    RobotDescription {
        name: "pacoma".into(),
        legs,
        platform_mass: p.platform_mass,
        gravity: p.gravity,
        home: HomePose {
            position: [0.0, 0.0, 0.5],
            rpy: [0.0; 3],
        },
        legacy_bcs: p.legacy_bcs,
        stability_radius: Some(p.platform_edge / 3f64.sqrt()),
        solver: p.solver_settings(),
    }
}

/// Radius of the CSG's hole circles (base and platform), m.
const CSG_RADIUS: f64 = 0.087;
/// The CSG's major hole-pattern angle `α1`, rad (100°).
const CSG_ALPHA1: f64 = 100.0 * std::f64::consts::PI / 180.0;

/// Angle (rad) of hole `i` of a pattern whose pairs are `first` apart and
/// `second = 120° − first` between pairs:
/// `(−second + ((i+1) − (i+1) mod 2) second + (i − i mod 2) first) / 2`.
fn hole_angle(i: usize, first: f64, second: f64) -> f64 {
    let odd = ((i + 1) - (i + 1) % 2) as f64;
    let even = (i - i % 2) as f64;
    (-second + odd * second + even * first) / 2.0
}

/// A continuum Stewart–Gough robot: six straight rods of `rod` through
/// holes on a circle of radius 0.087 m (base frames the identity, rods
/// leaving along +z), tips on the platform's circle, with base joints
/// `base` and tips `tip`.
fn csg(name: &str, rod: RodDescription, base: BaseKind, tip: TipKind) -> RobotDescription {
    let alpha2 = 2.0 * std::f64::consts::PI / 3.0 - CSG_ALPHA1;
    let on_circle = |theta: f64| (Vector3::new(theta.cos(), theta.sin(), 0.0) * CSG_RADIUS).into();
    let legs = std::array::from_fn(|i| LegDescription {
        base: BaseJoint {
            joint: base,
            position: on_circle(hole_angle(i, CSG_ALPHA1, alpha2)),
            rotation: None,
            rpy: None,
            crank_length: None,
            limits: [0.01, 2.0],
        },
        tip: TipJoint {
            joint: tip,
            // The platform pattern swaps the two angles.
            position: on_circle(hole_angle(i, alpha2, CSG_ALPHA1)),
            rotation: None,
            rpy: None,
        },
        rod,
    });
    RobotDescription {
        name: name.into(),
        legs,
        platform_mass: 0.0,
        gravity: [0.0, 0.0, -9.81],
        home: HomePose {
            position: [0.0, 0.0, 0.4],
            rpy: [0.0; 3],
        },
        legacy_bcs: false,
        stability_radius: None,
        solver: SolverSettings::default(),
    }
}

/// Till's speed benchmark robot: E = 207 GPa, ν = 0.305, r = 0.65 mm, no
/// weight; `prismatic_free_twist` bases, `clamped_free_twist` tips. Home:
/// the benchmark's start, `p_e = (0, 0.02, 0.48)` m.
pub fn csg_benchmark() -> RobotDescription {
    let rod = RodDescription {
        length: None,
        radius: 0.65e-3,
        inner_radius: 0.0,
        youngs_modulus: 207e9,
        poisson_ratio: Some(0.305),
        shear_modulus: None,
        density: 0.0,
        precurvature: [0.0; 3],
    };
    let mut d = csg(
        "csg_benchmark",
        rod,
        BaseKind::PrismaticFreeTwist,
        TipKind::ClampedFreeTwist,
    );
    d.gravity = [0.0; 3];
    d.home.position = [0.0, 0.02, 0.48];
    d
}

/// Till's inverse-kinematics example robot: E = 200 GPa, G = 80 GPa,
/// r = 1 mm, density 8000 kg/m³, gravity, platform mass 0.1 kg. Home: the
/// example's pose, `p_e = (0, 0, 0.4)` m, `R_e = Ry(10°)`.
pub fn csg_ik() -> RobotDescription {
    let rod = RodDescription {
        length: None,
        radius: 1e-3,
        inner_radius: 0.0,
        youngs_modulus: 200e9,
        poisson_ratio: None,
        shear_modulus: Some(80e9),
        density: 8000.0,
        precurvature: [0.0; 3],
    };
    let mut d = csg(
        "csg_ik",
        rod,
        BaseKind::PrismaticFreeTwist,
        TipKind::ClampedFreeTwist,
    );
    d.platform_mass = 0.1;
    d.home.rpy = [0.0, 10f64.to_radians(), 0.0];
    d
}
