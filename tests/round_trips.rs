//! Round trips between the two problems: FK(IK(pose)) = pose and
//! IK(FK(q)) = q, cold and warm, over poses (translations off-centre,
//! rotations about every axis) and loads (force, moment, both).
//!
//! Tolerance 1e-9 m / 1e-9 rad. Both solves stop at a residual
//! max-norm ≤ 1e-10 (m, N, N·m); the robot's compliance maps a residual of
//! that size to a pose or angle error of order 1e-10 (positions enter the
//! residual directly, forces through compliances ≤ 1e-2 m/N), so 1e-9
//! leaves a factor of ~10 for the two solves together.

mod common;

use common::{max_abs_diff, robot_with, rotation_angle_between, test_poses, test_wrenches};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Solution, Wrench};

const TOL: f64 = 1e-9;

/// The default robot on the fixed 4-step grid: both problems then solve the
/// same discrete model (an automatic grid may refine one side's grid and
/// not the other's, adding up to twice the 1e-9 discretisation bound).
fn default_robot() -> Robot {
    Robot::new(RobotParams {
        rod_steps: 4,
        ..RobotParams::default()
    })
    .unwrap()
}

fn assert_same_pose(a: &Pose, b: &Pose, what: &str) {
    let dp = (a.position - b.position).amax();
    let dr = rotation_angle_between(&a.rotation, &b.rotation);
    assert!(dp < TOL, "{what}: position differs by {dp:e} m");
    assert!(dr < TOL, "{what}: orientation differs by {dr:e} rad");
}

/// The same configuration reached from both sides must agree in every
/// derived output, not only in the round-tripped one.
fn assert_same_configuration(ik: &Solution, fk: &Solution, what: &str) {
    let dq = max_abs_diff(&ik.q, &fk.q);
    let dqu = max_abs_diff(ik.q_u.as_flattened(), fk.q_u.as_flattened());
    assert!(dq < TOL, "{what}: q differs by {dq:e} rad");
    assert!(dqu < TOL, "{what}: q_u differs by {dqu:e} rad");
    // Forces: the force residual is ≤ 1e-10 N per solve; bound 1e-8 N.
    for i in 0..6 {
        let df = (ik.f_leg[i] - fk.f_leg[i]).amax();
        assert!(df < 1e-8, "{what}: f_leg[{i}] differs by {df:e} N");
    }
    let dtau = max_abs_diff(&ik.tau, &fk.tau);
    assert!(dtau < 1e-8, "{what}: tau differs by {dtau:e} N·m");
}

#[test]
fn fk_of_ik_is_identity_cold() {
    let robot = default_robot();
    let mut ik = InverseSolver::new(robot.clone());
    let mut fk = ForwardSolver::new(robot);
    for wrench in test_wrenches() {
        for (k, pose) in test_poses().iter().enumerate() {
            let what = format!("pose {k}, wrench {wrench:?}");
            let s_ik = *ik.solve_cold(pose, &wrench).expect("IK converges");
            let s_fk = *fk.solve_cold(&s_ik.q, &wrench).expect("FK converges");
            assert_same_pose(&s_fk.pose, pose, &what);
            assert_same_configuration(&s_ik, &s_fk, &what);
        }
    }
}

#[test]
fn fk_of_ik_is_identity_warm() {
    // One IK and one FK solver walk through all cases, each solve warm
    // started from the previous one (as in a co-simulation).
    let robot = robot_with(|p| {
        p.platform_mass = 0.3;
        p.rod_steps = 4;
    });
    let mut ik = InverseSolver::new(robot.clone());
    let mut fk = ForwardSolver::new(robot);
    for wrench in test_wrenches() {
        for (k, pose) in test_poses().iter().enumerate() {
            let what = format!("warm, pose {k}, wrench {wrench:?}");
            let s_ik = *ik.solve(pose, &wrench).expect("IK converges");
            let s_fk = *fk.solve(&s_ik.q, &wrench).expect("FK converges");
            assert_same_pose(&s_fk.pose, pose, &what);
            assert_same_configuration(&s_ik, &s_fk, &what);
        }
    }
}

/// Motor angles: the published check values, the home configuration and
/// asymmetric sets (which move and tilt the platform).
fn test_motor_angles(robot: &Robot) -> Vec<[f64; 6]> {
    let home = *InverseSolver::new(robot.clone())
        .solve(&Pose::home(), &Wrench::default())
        .unwrap();
    let h = home.q;
    vec![
        h,
        [
            0.48785652, 0.48785652, 0.42037453, 0.28121425, 0.28121425, 0.42037453,
        ],
        [h[0] + 0.1, h[1] - 0.05, h[2], h[3] + 0.08, h[4], h[5] - 0.1],
        [0.3, 0.5, 0.4, 0.2, 0.6, 0.35],
    ]
}

#[test]
fn ik_of_fk_is_identity_cold_and_warm() {
    let robot = default_robot();
    let qs = test_motor_angles(&robot);
    let mut ik_cold = InverseSolver::new(robot.clone());
    let mut fk_cold = ForwardSolver::new(robot.clone());
    let mut ik_warm = InverseSolver::new(robot.clone());
    let mut fk_warm = ForwardSolver::new(robot);
    for wrench in test_wrenches() {
        for (k, q) in qs.iter().enumerate() {
            let what = format!("q set {k}, wrench {wrench:?}");
            let s_fk = *fk_cold.solve_cold(q, &wrench).expect("FK converges");
            let s_ik = *ik_cold.solve_cold(&s_fk.pose, &wrench).expect("IK");
            let dq = max_abs_diff(&s_ik.q, q);
            assert!(dq < TOL, "cold {what}: q differs by {dq:e} rad");
            assert_same_configuration(&s_ik, &s_fk, &what);

            let w_fk = *fk_warm.solve(q, &wrench).expect("warm FK converges");
            let w_ik = *ik_warm.solve(&w_fk.pose, &wrench).expect("warm IK");
            let dq = max_abs_diff(&w_ik.q, q);
            assert!(dq < TOL, "warm {what}: q differs by {dq:e} rad");
            // Warm and cold land on the same branch.
            assert_same_pose(&w_fk.pose, &s_fk.pose, &format!("warm vs cold {what}"));
        }
    }
}

#[test]
fn round_trips_hold_with_legacy_bcs() {
    let robot = robot_with(|p| {
        p.legacy_bcs = true;
        p.rod_steps = 4;
    });
    let mut ik = InverseSolver::new(robot.clone());
    let mut fk = ForwardSolver::new(robot);
    let wrench = test_wrenches()[3];
    for (k, pose) in test_poses().iter().enumerate() {
        let s_ik = *ik.solve(pose, &wrench).expect("IK converges");
        let s_fk = *fk.solve(&s_ik.q, &wrench).expect("FK converges");
        assert_same_pose(&s_fk.pose, pose, &format!("legacy, pose {k}"));
        assert_same_configuration(&s_ik, &s_fk, &format!("legacy, pose {k}"));
    }
}
