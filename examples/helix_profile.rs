//! Warm solves along the paper's helix (500 samples, about 3 mm apart), for
//! profilers and instruction counts:
//!
//! ```sh
//! cargo build --release --example helix_profile
//! target/release/examples/helix_profile ik checks 20     # best of 20 passes
//! valgrind --tool=callgrind target/release/examples/helix_profile ik checks 1
//! ```
//!
//! Arguments: the problem (`ik`, `fk`, `fk5` for FK under F = (0, 0, -5)
//! N, or `cold-ik`: 500 cold IK solves at the home pose from the rigid-model
//! guess), `checks` or `no-checks` (stability and error estimate on or off),
//! and the number of passes over the helix (default 20). Prints the solves,
//! the mean Newton iterations per solve, and the time per solve of the
//! fastest pass (µs, wall clock, one thread).

#[path = "../tests/common/reference.rs"]
mod reference;

use nalgebra::Vector3;
use pcr_fmu::solver::Checks;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench, LEGS};
use std::time::Instant;

/// Solves per pass.
const STEPS: usize = 500;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let problem = args.first().map_or("ik", String::as_str);
    let checks = match args.get(1).map_or("checks", String::as_str) {
        "checks" => Checks::default(),
        "no-checks" => Checks::NONE,
        other => panic!("`{other}`: expected checks or no-checks"),
    };
    let passes: usize = args.get(2).map_or(20, |p| p.parse().expect("passes"));
    let robot = Robot::new(RobotParams::default()).expect("default robot");
    let helix = reference::ReferencePath::named("helix");
    let poses: Vec<Pose> = (0..=STEPS)
        .map(|k| {
            let p = helix.at(k as f64 / STEPS as f64);
            Pose::from_rpy(Vector3::from(p), Vector3::zeros())
        })
        .collect();
    let none = Wrench::default();
    let mut ik = InverseSolver::new(robot.clone());
    let qs: Vec<[f64; LEGS]> = poses
        .iter()
        .map(|p| ik.solve(p, &none).expect("helix IK").q)
        .collect();

    // One pass: the Newton iterations of its solves.
    let mut pass: Box<dyn FnMut() -> u32> = match problem {
        "ik" => {
            let mut start = InverseSolver::new(robot);
            start.set_checks(checks);
            start.solve(&poses[0], &none).expect("IK at the start");
            Box::new(move || {
                let mut s = start.clone();
                let warm = |p: &Pose| s.solve(p, &none).expect("warm IK").iterations;
                poses[1..].iter().map(warm).sum()
            })
        }
        "fk" | "fk5" => {
            let w = match problem {
                "fk" => none,
                _ => Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros()),
            };
            let mut start = ForwardSolver::new(robot);
            start.set_checks(checks);
            start.solve(&qs[0], &w).expect("FK at the start");
            Box::new(move || {
                let mut s = start.clone();
                let warm = |q: &[f64; LEGS]| s.solve(q, &w).expect("warm FK").iterations;
                qs[1..].iter().map(warm).sum()
            })
        }
        "cold-ik" => {
            let mut s = InverseSolver::new(robot);
            s.set_checks(checks);
            let home = Pose::home();
            Box::new(move || {
                let cold = |_| s.solve_cold(&home, &none).expect("cold IK").iterations;
                (0..STEPS).map(cold).sum()
            })
        }
        other => panic!("`{other}`: expected ik, fk, fk5 or cold-ik"),
    };
    let mut best = f64::INFINITY;
    let mut iterations = 0;
    for _ in 0..passes {
        let t = Instant::now();
        iterations = pass();
        best = best.min(t.elapsed().as_secs_f64());
    }
    println!(
        "{problem}, {}: {STEPS} solves per pass, {:.2} iterations per solve, {:.2} us per solve (best of {passes} passes)",
        if checks.stability { "checks on" } else { "checks off" },
        f64::from(iterations) / STEPS as f64,
        best / STEPS as f64 * 1e6
    );
}
