use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench};
fn main() {
    let pose = Pose::from_rpy(Vector3::new(0.1, -0.05, 0.45), Vector3::new(0.1, -0.1, 0.2));
    let w = Wrench::new(Vector3::new(1.0, -2.0, -5.0), Vector3::new(0.1, 0.0, 0.05));
    let solve = |n: u32| {
        let robot = Robot::new(RobotParams {
            rod_steps: n,
            ..Default::default()
        })
        .unwrap();
        let mut ik = InverseSolver::new(robot.clone());
        let q = ik.solve(&pose, &w).unwrap().q;
        let mut fk = ForwardSolver::new(robot);
        let q0 = [0.3, 0.5, 0.4, 0.2, 0.6, 0.35];
        let s = fk.solve(&q0, &w).unwrap();
        (q, s.pose.position, s.rpy())
    };
    let (qr, pr, rr) = solve(1024);
    for n in [8, 12, 16, 20, 24, 32, 48] {
        let (q, p, r) = solve(n);
        let dq = q
            .iter()
            .zip(qr)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "N={n}: ik dq {dq:.2e}  fk dp {:.2e} drpy {:.2e}",
            (p - pr).amax(),
            (r - rr).amax()
        );
    }
}
