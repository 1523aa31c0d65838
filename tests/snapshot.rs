//! A solver snapshot (the warm state as plain data) restores bit for bit,
//! through serde, in a fresh solver.

use nalgebra::Vector3;
use pcr_fmu::solver::Snapshot;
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
    let robot = Robot::new(RobotParams::default()).unwrap();
    let w = Wrench::new(Vector3::new(0.0, 0.0, -2.0), Vector3::zeros());
    let mut a = InverseSolver::new(robot.clone());
    let mut restored_next = None;
    let mut extrapolated = 0;
    for k in 0..10 {
        let t = 0.25 * f64::from(k);
        let sa = *a.solve(&pose(t), &w).unwrap();
        if let Some(sb) = restored_next {
            assert_eq!(sa, sb, "step {k} after a restore must be bit-identical");
        }
        let json = serde_json::to_string(&a.snapshot().unwrap()).unwrap();
        extrapolated += usize::from(json.contains("\"before\":{"));
        let mut b = InverseSolver::new(robot.clone());
        b.restore(&serde_json::from_str(&json).unwrap()).unwrap();
        restored_next = Some(*b.solve(&pose(t + 0.25), &w).unwrap());
    }
    // Along a path the kept Newton matrix is the one extrapolated from the
    // last two solutions: the restore rebuilds it too.
    assert!(
        extrapolated >= 5,
        "{extrapolated} of 10 snapshots had an extrapolated matrix"
    );
}
