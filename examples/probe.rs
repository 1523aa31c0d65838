use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench};
use std::time::Instant;
fn main() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let mut ik = InverseSolver::new(robot.clone());
    let t = Instant::now();
    let s = ik
        .solve_cold(&Pose::home(), &Wrench::default())
        .unwrap()
        .clone();
    println!(
        "cold ik {:?} iters {} q {:?}",
        t.elapsed(),
        s.iterations,
        s.q
    );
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
    pcr_fmu::solver::RES.swap(0, std::sync::atomic::Ordering::Relaxed);
    pcr_fmu::solver::JAC.swap(0, std::sync::atomic::Ordering::Relaxed);
    let t = Instant::now();
    let mut it = 0;
    for p in &poses {
        let s = ik.solve(p, &Wrench::default()).unwrap();
        it += s.iterations;
        qs.push(s.q);
    }
    println!(
        "res {} jac {}",
        pcr_fmu::solver::RES.swap(0, std::sync::atomic::Ordering::Relaxed),
        pcr_fmu::solver::JAC.swap(0, std::sync::atomic::Ordering::Relaxed)
    );
    println!(
        "warm ik {:?}/solve, avg iters {}",
        t.elapsed() / n as u32,
        it as f64 / n as f64
    );
    let mut fk = ForwardSolver::new(robot.clone());
    let w = Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros());
    let t = Instant::now();
    let s = fk.solve_cold(&qs[0], &w).unwrap().clone();
    println!("cold fk {:?} iters {}", t.elapsed(), s.iterations);
    pcr_fmu::solver::RES.swap(0, std::sync::atomic::Ordering::Relaxed);
    pcr_fmu::solver::JAC.swap(0, std::sync::atomic::Ordering::Relaxed);
    let t = Instant::now();
    let mut it = 0;
    let mut dev: f64 = 0.0;
    for (k, q) in qs.iter().enumerate() {
        let s = fk.solve(q, &w).unwrap();
        it += s.iterations;
        dev = dev.max((s.pose.position - poses[k].position).norm());
    }
    println!(
        "res {} jac {}",
        pcr_fmu::solver::RES.swap(0, std::sync::atomic::Ordering::Relaxed),
        pcr_fmu::solver::JAC.swap(0, std::sync::atomic::Ordering::Relaxed)
    );
    println!(
        "warm fk {:?}/solve, avg iters {}, max dev {dev}",
        t.elapsed() / n as u32,
        it as f64 / n as f64
    );
    let rod = pcr_fmu::rod::Rod::of_robot(&robot);
    let base = ik.last().unwrap().legs()[0].base_state(&robot, 0);
    let t = Instant::now();
    let mut acc = 0.0;
    for _ in 0..10000 {
        acc += rod.integrate(&std::hint::black_box(base)).p.x;
    }
    println!("rod integrate {:?} ({acc})", t.elapsed() / 10000);
}
