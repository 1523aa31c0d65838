//! A solver snapshot (the warm state as plain data) restores bit for bit,
//! through serde, in a fresh solver.

use nalgebra::{Matrix3, Vector3};
use pcr_fmu::solver::{Checks, Snapshot};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, SolveError, Wrench};

fn pose(k: f64) -> Pose {
    Pose::from_rpy(
        Vector3::new(0.02 * k, -0.01 * k, 0.5 - 0.01 * k),
        Vector3::new(0.0, 0.01 * k, 0.02 * k),
    )
}

#[test]
fn inverse_snapshot_round_trip_is_bit_identical() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let w = Wrench::new(Vector3::new(0.5, 0.0, -3.0), Vector3::new(0.0, 0.1, 0.0));
    let mut a = InverseSolver::new(robot.clone());
    for k in 0..3 {
        a.solve(&pose(f64::from(k)), &w).unwrap();
    }
    let json = serde_json::to_string(&a.snapshot().unwrap()).unwrap();
    let snap: Snapshot = serde_json::from_str(&json).unwrap();
    let mut b = InverseSolver::new(robot);
    b.restore(&snap).unwrap();
    assert_eq!(a.last(), b.last());
    let next = pose(3.5);
    let sa = *a.solve(&next, &w).unwrap();
    let sb = *b.solve(&next, &w).unwrap();
    assert_eq!(sa, sb, "the step after a restore must be bit-identical");
}

#[test]
fn forward_snapshot_round_trip_is_bit_identical_and_mode_checked() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let mut ik = InverseSolver::new(robot.clone());
    let q0 = ik.solve(&pose(0.0), &Wrench::default()).unwrap().q;
    let q1 = ik.solve(&pose(1.0), &Wrench::default()).unwrap().q;
    let w = Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros());
    let mut a = ForwardSolver::new(robot.clone());
    a.solve(&q0, &w).unwrap();
    let snap = a.snapshot().unwrap();
    let mut b = ForwardSolver::new(robot.clone());
    b.restore(&snap).unwrap();
    assert_eq!(*a.solve(&q1, &w).unwrap(), *b.solve(&q1, &w).unwrap());
    let mut wrong = InverseSolver::new(robot);
    assert_eq!(wrong.restore(&snap), Err(SolveError::WrongSnapshot));
    assert!(wrong.last().is_none());
}

#[test]
fn snapshots_along_a_path_restore_bit_for_bit_with_an_extrapolated_newton_matrix() {
    let off = Checks::NONE;
    for checks in [Checks::default(), off] {
        restore_along_a_path(checks);
    }
}

/// Snapshots after each of ten solves along a path, with `checks`: the
/// three solves after each restore bit for bit (the Newton matrix of the
/// first and the blocks that the next ones extrapolate from).
fn restore_along_a_path(checks: Checks) {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let w = Wrench::new(Vector3::new(0.0, 0.0, -2.0), Vector3::zeros());
    let t = |k: usize| 0.25 * k as f64;
    let mut a = InverseSolver::new(robot.clone());
    a.set_checks(checks);
    let mut snaps = Vec::new();
    // Compared as printed (every float's shortest round-trip digits): a
    // solve without the error estimate reports it as NaN.
    let mut solved = Vec::new();
    for k in 0..13 {
        solved.push(format!("{:?}", a.solve(&pose(t(k)), &w).unwrap()));
        snaps.push(a.snapshot().unwrap());
    }
    let (mut extrapolated, mut quadratic) = (0, 0);
    for (k, snap) in snaps.into_iter().enumerate().take(10) {
        let shown = format!("{snap:?}");
        extrapolated += usize::from(shown.contains("path: Some"));
        quadratic += usize::from(shown.contains("earlier: Some"));
        // Through JSON, which writes the error estimate of a solve without
        // it (NaN) as null.
        let snap = serde_json::from_str(&serde_json::to_string(&snap).unwrap()).unwrap();
        let mut b = InverseSolver::new(robot.clone());
        b.set_checks(checks);
        b.restore(&snap).unwrap();
        for (j, sa) in solved.iter().enumerate().skip(k + 1).take(3) {
            let sb = format!("{:?}", b.solve(&pose(t(j)), &w).unwrap());
            assert!(
                sb == *sa,
                "{checks:?}: solve {j} after a restore at {k} must be bit-identical"
            );
        }
    }
    // Along a path the kept Newton matrix is the one extrapolated from the
    // last solutions' blocks: the restore rebuilds it too. With the checks
    // off those are taken at every other solve, and the matrix is
    // extrapolated quadratically from the last three.
    assert!(
        extrapolated >= 5,
        "{checks:?}: {extrapolated} of 10 snapshots had an extrapolated matrix"
    );
    match checks.stability {
        true => assert_eq!(quadratic, 0, "{checks:?}"),
        false => assert!(quadratic >= 5, "{checks:?}: {quadratic} of 10 quadratic"),
    }
}

#[test]
fn a_snapshot_along_the_zigzag_restores_the_solutions_the_next_start_extrapolates() {
    // The continuum Stewart-Gough on 8 steps with the checks off: its warm
    // solves start from the polynomial through the last solutions, which
    // the snapshot must carry for the solves after a restore to be the
    // same bit for bit.
    let mut d = pcr_fmu::model::presets::preset("csg_benchmark").unwrap();
    d.solver.rod_steps = 8;
    let robot = Robot::from_description(d).unwrap();
    let zigzag = |k: usize| Pose {
        position: Vector3::new(0.0, 0.02 + 1e-3 * k as f64, 0.48 + 1e-3 * k as f64),
        rotation: Matrix3::identity(),
    };
    let w = Wrench::default();
    let mut a = InverseSolver::new(robot.clone());
    a.set_checks(Checks::NONE);
    let mut solved = Vec::new();
    let mut snaps = Vec::new();
    for k in 0..14 {
        solved.push(format!("{:?}", a.solve(&zigzag(k), &w).unwrap()));
        snaps.push(a.snapshot().unwrap());
    }
    for k in [3, 7, 9] {
        let snap = serde_json::to_string(&snaps[k]).unwrap();
        let mut b = InverseSolver::new(robot.clone());
        b.set_checks(Checks::NONE);
        b.restore(&serde_json::from_str(&snap).unwrap()).unwrap();
        for (j, sa) in solved.iter().enumerate().skip(k + 1) {
            let sb = format!("{:?}", b.solve(&zigzag(j), &w).unwrap());
            assert!(
                sb == *sa,
                "solve {j} after a restore at {k} must be bit-identical"
            );
        }
    }
}
