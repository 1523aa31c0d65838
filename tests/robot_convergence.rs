//! Discretisation error of the robot solution: IK and FK at the default
//! `rod_steps` against runs with 16× more steps.
//!
//! The default step count keeps the discretisation error of the robot
//! solution below 1e-8 m in position and 1e-8 rad in angle. The
//! 16× finer run has an error 16⁴ ≈ 65000 times smaller (order ≥ 4), so the
//! difference is the error of the default run. The solver tolerance is set to
//! 1e-12 in both runs so that the solver's own error (≈ residual × compliance,
//! < 1e-11) cannot hide or fake a discretisation error.

mod common;

use common::{max_abs_diff, robot_with, test_poses, test_wrenches};
use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Robot, RobotParams, Wrench};

const BOUND: f64 = 1e-8;

fn robots() -> (Robot, Robot, u32) {
    let steps = RobotParams::default().initial_rod_steps();
    let coarse = robot_with(|p| {
        p.tolerance = 1e-12;
        p.rod_steps = steps;
    });
    let fine = robot_with(|p| {
        p.tolerance = 1e-12;
        p.rod_steps = 16 * steps;
    });
    (coarse, fine, steps)
}

/// Poses × loads: every test pose unloaded and under a mixed force and
/// moment, and the 10° roll pose under a larger force and moment.
fn cases() -> Vec<(pcr_fmu::Pose, Wrench)> {
    let w = test_wrenches();
    let mut out = Vec::new();
    for pose in test_poses() {
        out.push((pose, w[0]));
        out.push((pose, w[3]));
    }
    out.push((
        test_poses()[2],
        Wrench::new(Vector3::new(0.0, 3.0, -8.0), Vector3::new(0.3, 0.0, 0.0)),
    ));
    out
}

// Measured, worst of all cases, with 4 Dormand-Prince 8 steps vs 64: IK |dq|
// 1.02e-9 rad, |dq_u| 1.15e-9 rad, FK |dp| 5.49e-10 m, |drpy| 1.28e-9 rad.
#[test]
fn default_steps_within_1e_8_of_16x_finer() {
    let (coarse, fine, steps) = robots();
    let mut ik_c = InverseSolver::new(coarse.clone());
    let mut ik_f = InverseSolver::new(fine.clone());
    let mut fk_c = ForwardSolver::new(coarse);
    let mut fk_f = ForwardSolver::new(fine);
    let (mut dq, mut dqu, mut dp, mut drpy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (pose, wrench) in cases() {
        let a = *ik_c.solve_cold(&pose, &wrench).unwrap();
        let b = *ik_f.solve_cold(&pose, &wrench).unwrap();
        dq = dq.max(max_abs_diff(&a.q, &b.q));
        dqu = dqu.max(max_abs_diff(a.q_u.as_flattened(), b.q_u.as_flattened()));
        // FK of the same motor angles (those of the coarse IK) in both.
        let fa = *fk_c.solve_cold(&a.q, &wrench).unwrap();
        let fb = *fk_f.solve_cold(&a.q, &wrench).unwrap();
        dp = dp.max((fa.pose.position - fb.pose.position).amax());
        drpy = drpy.max((fa.rpy() - fb.rpy()).amax());
        dqu = dqu.max(max_abs_diff(fa.q_u.as_flattened(), fb.q_u.as_flattened()));
    }
    eprintln!(
        "{steps} vs {} steps: IK |dq| {dq:.2e} rad; IK+FK |dq_u| {dqu:.2e} rad; \
         FK |dp| {dp:.2e} m, |drpy| {drpy:.2e} rad",
        16 * steps
    );
    assert!(dq < BOUND, "IK motor angles differ by {dq:e} rad");
    assert!(dqu < BOUND, "U-joint angles differ by {dqu:e} rad");
    assert!(dp < BOUND, "FK position differs by {dp:e} m");
    assert!(drpy < BOUND, "FK roll/pitch/yaw differ by {drpy:e} rad");
}
