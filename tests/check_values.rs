//! The public check values of `model.md` (authors' README, `legacy_bcs = true`).

mod common;

use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench};

const Q_IK: [f64; 6] = [
    0.48785652, 0.48785652, 0.42037453, 0.28121425, 0.28121425, 0.42037453,
];

fn legacy(mass: f64) -> Robot {
    Robot::new(RobotParams {
        legacy_bcs: true,
        platform_mass: mass,
        ..RobotParams::default()
    })
    .unwrap()
}

fn check_pose() -> Pose {
    Pose::from_rpy(
        Vector3::new(0.0, 0.0, 0.5),
        Vector3::new(10f64.to_radians(), 0.0, 0.0),
    )
}

#[test]
fn inverse_matches_published_motor_angles() {
    let mut ik = InverseSolver::new(legacy(0.0));
    let sol = ik.solve(&check_pose(), &Wrench::default()).unwrap();
    for (q, want) in sol.q.iter().zip(Q_IK) {
        assert!((q - want).abs() < 5e-7, "q = {:?}", sol.q);
    }
}

#[test]
fn forward_matches_published_pose() {
    let mut fk = ForwardSolver::new(legacy(0.5));
    let sol = fk.solve(&Q_IK, &Wrench::default()).unwrap();
    let p = sol.pose.position;
    let rpy = sol.rpy();
    assert!(p.x.abs() < 1.2e-6, "p = {p:?}");
    assert!((p.y - 7.30108e-4).abs() < 1.2e-6, "p = {p:?}");
    assert!((p.z - 0.497398602).abs() < 2e-6, "p = {p:?}");
    assert!((rpy.x - 0.177036209).abs() < 1.2e-6, "rpy = {rpy:?}");
}

#[test]
fn corrected_model_moves_by_the_documented_amount() {
    let mut ik = InverseSolver::new(Robot::new(RobotParams::default()).unwrap());
    let sol = ik.solve(&check_pose(), &Wrench::default()).unwrap();
    let max_dq = common::max_abs_diff(&sol.q, &Q_IK);
    assert!(max_dq > 2e-6 && max_dq < 2e-4, "max |dq| = {max_dq:e}");
}
