use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench};
use std::time::Instant;
fn main() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let mut ik = InverseSolver::new(robot.clone());
    let n = 500;
    let poses: Vec<Pose> = (0..n)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            Pose::from_rpy(
                Vector3::new(
                    0.25 * a.cos(),
                    0.25 * a.sin(),
                    0.4 + 0.15 * k as f64 / n as f64,
                ),
                Vector3::zeros(),
            )
        })
        .collect();
    let mut qs = vec![];
    ik.solve(&poses[0], &Wrench::default()).unwrap();
    for _rep in 0..3 {
        let t = Instant::now();
        qs.clear();
        for p in &poses {
            let s = ik.solve(p, &Wrench::default()).unwrap();
            qs.push(s.q);
        }
        println!("warm ik {:?}/solve", t.elapsed() / n as u32);
    }
    let mut fk = ForwardSolver::new(robot.clone());
    let w = Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros());
    fk.solve(&qs[0], &w).unwrap();
    for _rep in 0..3 {
        let t = Instant::now();
        for q in qs.iter() {
            fk.solve(q, &w).unwrap();
        }
        println!("warm fk {:?}/solve", t.elapsed() / n as u32);
    }
    let x = ik.last().unwrap().unknowns;
    let t = Instant::now();
    for _ in 0..1000 {
        std::hint::black_box(ik.residual(&std::hint::black_box(x), &Wrench::default()));
    }
    println!("residual {:?}", t.elapsed() / 1000);
    let t = Instant::now();
    for _ in 0..200 {
        std::hint::black_box(ik.residual_jacobian(&std::hint::black_box(x), &Wrench::default()));
    }
    println!("residual+fine jacobian {:?}", t.elapsed() / 200);
}
