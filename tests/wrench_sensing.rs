//! Wrench sensing ([`pcr_fmu::estimation::wrench`]): the wrench of an
//! inverse solve comes back from its actuator coordinates and efforts; the
//! propagated covariance matches a Monte Carlo over noisy efforts; bad
//! inputs fail with their code and leave the last estimate in place.
//!
//! Round-trip bounds: 1e-6 N and 1e-7 N·m. The inverse and the sensing
//! solves both stop at a residual max-norm of 1e-10 (m, N, N·m) and sensing
//! at an effort residual of 1e-9 (N·m or N); the wrench error is the effort
//! error times `∂W/∂tau`, of order 10 /m (PACOMA) to 1e3 /m (the thin
//! rods of the CSG benchmark), so the bounds leave a factor of 10 or more.

mod common;

use common::{robot_with, test_poses};
use nalgebra::{Matrix6, Vector3};
use pcr_fmu::estimation::wrench::{SensingError, SensingSettings, WrenchSensor};
use pcr_fmu::{InverseSolver, Pose, Robot, Wrench};
use proptest::test_runner::{RngAlgorithm, TestRng};

fn assert_round_trip(robot: Robot, poses: &[Pose], wrenches: &[Wrench], what: &str) {
    let mut ik = InverseSolver::new(robot.clone());
    let mut sensor = WrenchSensor::new(robot);
    for w in wrenches {
        for (k, pose) in poses.iter().enumerate() {
            let s = *ik.solve(pose, w).expect("IK converges");
            let est = sensor.sense(&s.q, &s.tau, None).expect("sensing converges");
            let df = (est.wrench.force - w.force).amax();
            let dm = (est.wrench.moment - w.moment).amax();
            let dp = (est.solution.pose.position - pose.position).amax();
            assert!(df < 1e-6, "{what} pose {k}, {w:?}: F off by {df:e} N");
            assert!(dm < 1e-7, "{what} pose {k}, {w:?}: M off by {dm:e} N.m");
            assert!(dp < 1e-8, "{what} pose {k}, {w:?}: p off by {dp:e} m");
            assert!(est.condition.is_finite() && est.condition >= 1.0);
            assert!(est.covariance.is_none());
        }
    }
}

fn pose(p: [f64; 3], rpy_deg: [f64; 3]) -> Pose {
    Pose::from_rpy(
        Vector3::from(p),
        Vector3::from(rpy_deg.map(f64::to_radians)),
    )
}

fn wrench(f: [f64; 3], m: [f64; 3]) -> Wrench {
    Wrench::new(Vector3::from(f), Vector3::from(m))
}

#[test]
fn pacoma_senses_the_wrench_of_an_inverse_solve() {
    let robot = robot_with(|p| p.platform_mass = 0.2);
    let wrenches = [
        Wrench::default(),
        wrench([0.0, 0.0, -5.0], [0.0; 3]),
        wrench([0.0; 3], [0.2, -0.1, 0.15]),
        wrench([1.5, -2.0, -4.0], [-0.1, 0.05, 0.1]),
    ];
    assert_round_trip(robot, &test_poses(), &wrenches, "pacoma");
}

#[test]
fn csg_benchmark_senses_the_wrench_of_an_inverse_solve() {
    let robot = Robot::preset("csg_benchmark").unwrap();
    let poses = [
        robot.home(),
        pose([0.01, 0.03, 0.47], [0.0, 0.0, 0.0]),
        pose([-0.01, 0.01, 0.49], [4.0, -3.0, 5.0]),
    ];
    let wrenches = [
        Wrench::default(),
        wrench([0.0, 0.0, -1.0], [0.0; 3]),
        wrench([0.3, -0.2, -0.5], [0.01, -0.02, 0.005]),
    ];
    assert_round_trip(robot, &poses, &wrenches, "csg_benchmark");
}

#[test]
fn csg_ik_senses_the_wrench_of_an_inverse_solve() {
    let robot = Robot::preset("csg_ik").unwrap();
    let wrenches = [wrench([0.2, 0.1, -1.0], [0.01, 0.0, -0.01])];
    assert_round_trip(robot.clone(), &[robot.home()], &wrenches, "csg_ik");
}

/// Standard normal samples (Box–Muller) from a seeded generator.
fn normals(rng: &mut TestRng) -> impl FnMut() -> f64 + '_ {
    use proptest::prelude::Rng;
    move || {
        let u = |r: &mut TestRng| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let (a, b): (f64, f64) = (u(rng), u(rng));
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// The covariance against the sample covariance of the wrenches sensed
/// from 1500 noisy copies of the efforts. With 1500 samples a variance's
/// sampling error is `sqrt(2/1500)` ≈ 3.7 % (1σ), so a 10 % bound is
/// ~2.7σ; each entry is compared relative to `sqrt(C_ii C_jj)`.
#[test]
fn covariance_matches_a_monte_carlo_over_noisy_efforts() {
    let robot = robot_with(|p| {
        p.platform_mass = 0.2;
        p.rod_steps = 4;
    });
    let load = wrench([1.0, -0.5, -3.0], [0.05, 0.02, -0.03]);
    let target = pose([0.02, -0.01, 0.48], [3.0, -2.0, 5.0]);
    let s = *InverseSolver::new(robot.clone())
        .solve(&target, &load)
        .unwrap();
    let std = [0.01, 0.02, 0.01, 0.015, 0.01, 0.02];
    let mut sensor = WrenchSensor::new(robot);
    let est = *sensor.sense(&s.q, &s.tau, Some(&std)).unwrap();
    let c = est
        .covariance
        .expect("a covariance with standard deviations");
    let sd = est.std_dev().unwrap();
    assert!(sd.iter().all(|v| *v > 0.0));
    let mut rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut normal = normals(&mut rng);
    let n = 1500;
    let mut samples = Vec::with_capacity(n);
    for _ in 0..n {
        let tau: [f64; 6] = std::array::from_fn(|i| s.tau[i] + std[i] * normal());
        samples.push(sensor.sense(&s.q, &tau, None).unwrap().wrench_vector());
    }
    let mean: [f64; 6] =
        std::array::from_fn(|k| samples.iter().map(|w| w[k]).sum::<f64>() / n as f64);
    let mc = Matrix6::from_fn(|i, j| {
        samples
            .iter()
            .map(|w| (w[i] - mean[i]) * (w[j] - mean[j]))
            .sum::<f64>()
            / (n - 1) as f64
    });
    for i in 0..6 {
        for j in 0..6 {
            let scale = (c[(i, i)] * c[(j, j)]).sqrt();
            let d = (mc[(i, j)] - c[(i, j)]).abs() / scale;
            assert!(
                d < 0.1,
                "C[{i},{j}]: propagated {:e}, Monte Carlo {:e} ({d:.3} of sqrt(C_ii C_jj))",
                c[(i, j)],
                mc[(i, j)]
            );
        }
    }
    // The mean is the noise-free wrench within 4 standard errors.
    let truth = est.wrench_vector();
    for k in 0..6 {
        let se = sd[k] / (n as f64).sqrt();
        assert!((mean[k] - truth[k]).abs() < 4.0 * se, "mean of W[{k}]");
    }
}

#[test]
fn bad_inputs_fail_with_their_code_and_keep_the_last_estimate() {
    let robot = robot_with(|p| p.platform_mass = 0.2);
    let s = *InverseSolver::new(robot.clone())
        .solve(&Pose::home(), &Wrench::default())
        .unwrap();
    let mut sensor = WrenchSensor::new(robot);
    let good = *sensor.sense(&s.q, &s.tau, None).unwrap();
    let mut q = s.q;
    q[2] = f64::NAN;
    let e = sensor.sense(&q, &s.tau, None).unwrap_err();
    assert!(
        matches!(
            e,
            SensingError::NonFiniteInput {
                name: "q",
                index: 3,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.kind().name, "invalid");
    let mut tau = s.tau;
    tau[0] = f64::INFINITY;
    let e = sensor.sense(&s.q, &tau, None).unwrap_err();
    assert!(e.to_string().contains("tau[1]"), "{e}");
    let e = sensor
        .sense(&s.q, &s.tau, Some(&[0.01, -0.01, 0.0, 0.0, 0.0, 0.0]))
        .unwrap_err();
    assert!(
        matches!(e, SensingError::NegativeStd { index: 2, .. }),
        "{e}"
    );
    // Efforts no wrench explains: motor torques of a kilonewton-metre.
    let e = sensor.sense(&s.q, &[1e3; 6], None).unwrap_err();
    assert!(e.is_convergence_failure(), "{e}");
    assert!(matches!(e.code(), 1 | 2), "{e}");
    assert_eq!(sensor.last(), Some(&good), "the last estimate is kept");
    // The same inputs sense the same wrench after the failures.
    let again = sensor.sense(&s.q, &s.tau, None).unwrap();
    assert!((again.wrench.force - good.wrench.force).amax() < 1e-9);
}

#[test]
fn an_ill_conditioned_estimate_is_flagged_with_its_condition_number() {
    let robot = robot_with(|p| p.platform_mass = 0.2);
    let s = *InverseSolver::new(robot.clone())
        .solve(&Pose::home(), &Wrench::default())
        .unwrap();
    let condition = WrenchSensor::new(robot.clone())
        .sense(&s.q, &s.tau, None)
        .unwrap()
        .condition;
    let settings = SensingSettings {
        condition_limit: condition / 2.0,
        ..SensingSettings::default()
    };
    let mut strict = WrenchSensor::with_settings(robot, settings);
    match strict.sense(&s.q, &s.tau, None) {
        Err(SensingError::IllConditioned {
            condition: c,
            limit,
        }) => {
            assert!(
                (c - condition).abs() <= 1e-6 * condition,
                "{c} vs {condition}"
            );
            assert_eq!(limit, condition / 2.0);
        }
        other => panic!("expected an ill-conditioned failure, got {other:?}"),
    }
    assert!(strict.last().is_none());
}

#[test]
fn sensing_converges_quadratically_from_a_warm_start() {
    let robot = robot_with(|p| p.platform_mass = 0.2);
    let mut ik = InverseSolver::new(robot.clone());
    let mut sensor = WrenchSensor::new(robot);
    let w0 = wrench([0.0, 0.0, -2.0], [0.0; 3]);
    let s0 = *ik.solve(&Pose::home(), &w0).unwrap();
    let cold = sensor.sense(&s0.q, &s0.tau, None).unwrap().iterations;
    // A nearby load from the warm start: Newton needs few iterations.
    let w1 = wrench([0.1, 0.0, -2.1], [0.01, 0.0, 0.0]);
    let s1 = *ik.solve(&Pose::home(), &w1).unwrap();
    let warm = sensor.sense(&s1.q, &s1.tau, None).unwrap().iterations;
    assert!(cold <= 6, "cold: {cold} iterations");
    assert!(warm <= 3, "warm: {warm} iterations");
}
