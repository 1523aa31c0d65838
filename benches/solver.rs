//! Solver benchmarks (criterion), one thread:
//! - warm-started IK and FK along the paper's helix: radius 0.25 m, z from
//!   0.4 to 0.55 m over one turn, zero orientation, 500 steps of about 3 mm;
//!   FK takes the IK motor angles, without load and with F = (0, 0, -5) N.
//!   One iteration is the 500 solves, so criterion's throughput
//!   (elem/s) is solves per second and time / 500 is the time per solve.
//!   Each runs with the default qualities (error estimate and stability
//!   check) and, as `*_checks_off`, without them;
//! - cold IK and cold FK at the home pose (rigid-model guess), with and
//!   without the checks;
//! - one rod integration at the default step count, without and with six
//!   tangent directions, and the six rods at once (a rod per SIMD lane);
//! - unreachable inputs until the solver reports them: a fold of the
//!   branch 5 mm beyond the workspace boundary, and a pose out of the rods'
//!   reach.
//!
//! Run with `cargo bench --bench solver`; measurement times are short so the
//! whole run takes about a minute.

#[path = "../tests/common/reference.rs"]
mod reference;
use reference::ReferencePath;
use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode, Throughput};
use nalgebra::Vector3;
use pcr_fmu::rod::{RodTangent, Rods};
use pcr_fmu::solver::{Checks, SolveError};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench, LEGS};

/// Solves per helix run.
const HELIX_STEPS: usize = 500;

fn robot() -> Robot {
    Robot::new(RobotParams::default()).expect("default robot")
}

/// The helix at `HELIX_STEPS + 1` points: point 0 is the warm start, the
/// benchmark solves points 1..=HELIX_STEPS.
fn helix() -> Vec<Pose> {
    let helix = ReferencePath::named("helix");
    (0..=HELIX_STEPS)
        .map(|k| {
            let p = helix.at(k as f64 / HELIX_STEPS as f64);
            Pose::from_rpy(Vector3::from(p), Vector3::zeros())
        })
        .collect()
}

/// IK motor angles along the helix (unloaded), rad.
fn helix_motor_angles(poses: &[Pose]) -> Vec<[f64; LEGS]> {
    let mut ik = InverseSolver::new(robot());
    poses
        .iter()
        .map(|p| ik.solve(p, &Wrench::default()).expect("helix IK").q)
        .collect()
}

fn helix_benches(c: &mut Criterion) {
    let poses = helix();
    let qs = helix_motor_angles(&poses);
    let none = Wrench::default();
    let load = Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros());

    let mut g = c.benchmark_group("helix_warm");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(HELIX_STEPS as u64));

    let off = Checks::NONE;
    for (suffix, checks) in [("", Checks::default()), ("_checks_off", off)] {
        let mut ik0 = InverseSolver::new(robot());
        ik0.set_checks(checks);
        ik0.solve(&poses[0], &none).expect("IK at the helix start");
        g.bench_function(format!("ik_500{suffix}"), |b| {
            b.iter_batched(
                || ik0.clone(),
                |mut ik| {
                    for p in &poses[1..] {
                        black_box(ik.solve(p, &none).expect("warm IK").q);
                    }
                    ik
                },
                BatchSize::PerIteration,
            )
        });

        for (name, wrench) in [("fk_500", none), ("fk_500_load_5N", load)] {
            let mut fk0 = ForwardSolver::new(robot());
            fk0.set_checks(checks);
            fk0.solve(&qs[0], &wrench).expect("FK at the helix start");
            g.bench_function(format!("{name}{suffix}"), |b| {
                b.iter_batched(
                    || fk0.clone(),
                    |mut fk| {
                        for q in &qs[1..] {
                            black_box(fk.solve(q, &wrench).expect("warm FK").pose);
                        }
                        fk
                    },
                    BatchSize::PerIteration,
                )
            });
        }
    }
    g.finish();
}

fn cold_benches(c: &mut Criterion) {
    let home = Pose::home();
    let none = Wrench::default();
    let q_home = InverseSolver::new(robot())
        .solve_cold(&home, &none)
        .expect("home IK")
        .q;
    let off = Checks::NONE;

    let mut g = c.benchmark_group("cold_home");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (suffix, checks) in [("", Checks::default()), ("_checks_off", off)] {
        let mut ik = InverseSolver::new(robot());
        ik.set_checks(checks);
        let mut fk = ForwardSolver::new(robot());
        fk.set_checks(checks);
        g.bench_function(format!("ik{suffix}"), |b| {
            b.iter(|| black_box(ik.solve_cold(black_box(&home), &none).expect("cold IK").q))
        });
        g.bench_function(format!("fk{suffix}"), |b| {
            b.iter(|| {
                black_box(
                    fk.solve_cold(black_box(&q_home), &none)
                        .expect("cold FK")
                        .pose,
                )
            })
        });
    }
    g.finish();
}

fn rod_benches(c: &mut Criterion) {
    let robot = robot();
    let mut ik = InverseSolver::new(robot.clone());
    let sol = ik
        .solve(&Pose::home(), &Wrench::default())
        .expect("home IK");
    let base = sol.legs()[0].base_state(&robot, 0);
    let rods = Rods::of_robot(&robot);
    let rod = rods.rod(0);
    let unit = |k: usize| Vector3::from_fn(|i, _| if i == k % 3 { 1.0 } else { 0.0 });
    let dirs: [RodTangent; 6] = std::array::from_fn(|k| RodTangent {
        dn: if k < 3 { unit(k) } else { Vector3::zeros() },
        theta: if k >= 3 { unit(k) } else { Vector3::zeros() },
        ..RodTangent::default()
    });

    let mut g = c.benchmark_group(format!("rod_{}_steps", robot.initial_rod_steps()));
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("integrate", |b| {
        b.iter(|| black_box(rod.integrate(black_box(&base))))
    });
    g.bench_function("integrate_with_6_tangents", |b| {
        b.iter(|| {
            let mut d = dirs;
            let tip = rod.integrate_with_tangents(black_box(&base), &mut d);
            black_box((tip, d))
        })
    });
    let bases: [_; LEGS] = std::array::from_fn(|i| sol.legs()[i].base_state(&robot, i));
    g.bench_function("integrate_six_rods", |b| {
        b.iter(|| black_box(rods.integrate_six(black_box(&bases))))
    });
    g.bench_function("integrate_six_rods_with_6_tangents", |b| {
        b.iter(|| {
            let mut d = [dirs; LEGS];
            let tips = rods.integrate_six_with_tangents(black_box(&bases), &mut d);
            black_box((tips, d))
        })
    });
    g.finish();
}

/// Unreachable inputs until the solver says so (what an FMU step costs
/// before `fmi2Discard`): from the converged IK at (0.1, 0, 0.665) m, 5 mm
/// up to (0.1, 0, 0.670) m, beyond the workspace boundary (a fold of the
/// branch); from home to 2 m above the base (out of the rods' reach).
fn unreachable_benches(c: &mut Criterion) {
    let none = Wrench::default();
    let at = |x: f64, z: f64| Pose::from_rpy(Vector3::new(x, 0.0, z), Vector3::zeros());
    let mut ik = InverseSolver::new(robot());
    for k in 0..=33 {
        ik.solve(&at(0.1, 0.5 + 0.005 * f64::from(k)), &none)
            .expect("walk to the boundary");
    }
    let mut home = InverseSolver::new(robot());
    home.solve(&Pose::home(), &none).expect("home IK");

    let mut g = c.benchmark_group("unreachable");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("fold_5mm_beyond_the_boundary", |b| {
        b.iter_batched(
            || ik.clone(),
            |mut s| {
                let e = s
                    .solve(&at(0.1, 0.670), &none)
                    .expect_err("beyond the boundary");
                assert!(matches!(e, SolveError::Fold { .. }), "{e:?}");
                s
            },
            BatchSize::SmallInput,
        )
    });
    g.bench_function("out_of_reach", |b| {
        b.iter_batched(
            || home.clone(),
            |mut s| {
                let e = s.solve(&at(0.0, 2.0), &none).expect_err("out of reach");
                assert!(matches!(e, SolveError::OutOfReach { .. }), "{e:?}");
                s
            },
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(
    benches,
    helix_benches,
    cold_benches,
    rod_benches,
    unreachable_benches
);
criterion_main!(benches);
