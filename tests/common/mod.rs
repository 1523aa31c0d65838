//! Helpers shared by the reference tests (rotation errors, robots, poses).
//!
//! Every integration test binary includes this module with `mod common;` and
//! uses only part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use pcr_fmu::model::rotation::rpy_to_matrix;
use pcr_fmu::model::RobotDescription;
use pcr_fmu::{Pose, Robot, RobotParams, Wrench};

/// Rotation angle (rad) of `a` relative to `b`, i.e. the angle of `bᵀ a`,
/// computed from the skew part (accurate for small angles, unlike `acos`).
pub fn rotation_angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let e = b.transpose() * a;
    let w = Vector3::new(
        e[(2, 1)] - e[(1, 2)],
        e[(0, 2)] - e[(2, 0)],
        e[(1, 0)] - e[(0, 1)],
    ) * 0.5;
    let c = 0.5 * (e.trace() - 1.0);
    w.norm().atan2(c)
}

/// Rotation from roll, pitch, yaw (rad, ZYX).
pub fn rot(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    rpy_to_matrix(&Vector3::new(roll, pitch, yaw))
}

/// The larger of `a` and `b`, NaN if either is: the step of a running
/// maximum of errors (`.fold(0.0, worst)`) that a NaN cannot drop out of,
/// as it does from `f64::max`.
pub fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Largest absolute entry-wise difference of two slices (NaN if any is).
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, worst)
}

/// The default (PACOMA) robot with some fields changed by `f`.
pub fn robot_with(f: impl FnOnce(&mut RobotParams)) -> Robot {
    let mut p = RobotParams::default();
    f(&mut p);
    Robot::new(p).expect("valid parameters")
}

/// The preset robot `name` with some fields of its description changed by
/// `f`.
pub fn preset_with(name: &str, f: impl FnOnce(&mut RobotDescription)) -> Robot {
    let mut d = pcr_fmu::model::presets::preset(name).expect("a preset");
    f(&mut d);
    Robot::from_description(d).expect("a valid description")
}

/// A set of poses around the workspace centre: home, pure translations
/// off-centre, pure and mixed rotations.
pub fn test_poses() -> Vec<Pose> {
    let deg = |a: f64| a.to_radians();
    [
        ([0.0, 0.0, 0.5], [0.0, 0.0, 0.0]),
        ([0.03, -0.02, 0.47], [0.0, 0.0, 0.0]),
        ([0.0, 0.0, 0.5], [deg(10.0), 0.0, 0.0]),
        ([0.0, 0.0, 0.52], [0.0, deg(-8.0), deg(12.0)]),
        ([-0.04, 0.03, 0.45], [deg(5.0), deg(6.0), deg(-10.0)]),
    ]
    .iter()
    .map(|(p, r)| Pose::from_rpy(Vector3::from(*p), Vector3::from(*r)))
    .collect()
}

/// A set of external wrenches: none, a force, a moment, both.
pub fn test_wrenches() -> Vec<Wrench> {
    vec![
        Wrench::default(),
        Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros()),
        Wrench::new(Vector3::zeros(), Vector3::new(0.2, -0.1, 0.15)),
        Wrench::new(Vector3::new(1.5, -2.0, -4.0), Vector3::new(-0.1, 0.05, 0.1)),
    ]
}

#[test]
fn worst_keeps_a_nan_that_f64_max_drops() {
    let errors = [1e-12, f64::NAN, 3e-12];
    assert_eq!(errors.iter().copied().fold(0.0, f64::max), 3e-12);
    assert!(errors.iter().copied().fold(0.0, worst).is_nan());
    assert!(max_abs_diff(&[0.0, f64::NAN], &[0.0, 0.0]).is_nan());
    assert_eq!(max_abs_diff(&[1.0, 2.0], &[1.5, 2.0]), 0.5);
}
