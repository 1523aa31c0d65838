//! Bad input never panics and always gives the typed error naming what is
//! wrong: invalid robot parameters → `ParamError` naming the field;
//! non-finite pose, motor angles or wrench → `SolveError::NonFiniteInput`
//! naming the input (FMU-style names); unreachable targets → an error with
//! the last good solution untouched; random garbage parameters → `Ok` or a
//! `ParamError`, and a solve with them → `Ok` or an error, never a panic.

mod common;

use common::test_poses;
use nalgebra::Vector3;
use pcr_fmu::model::ParamError;
use pcr_fmu::rigid::RigidRobot;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, SolveError, Wrench};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    NotPositive,
    Negative,
    NotFinite,
    OutOfRange,
    Conflict,
}

fn kind_and_name(e: &ParamError) -> (Kind, &'static str) {
    match *e {
        ParamError::NotPositive { name, .. } => (Kind::NotPositive, name),
        ParamError::Negative { name, .. } => (Kind::Negative, name),
        ParamError::NotFinite { name, .. } => (Kind::NotFinite, name),
        ParamError::OutOfRange { name, .. } => (Kind::OutOfRange, name),
        ParamError::Conflict { name, .. } => (Kind::Conflict, name),
    }
}

type Edit = fn(&mut RobotParams);

/// One bad parameter set per row: what is changed, the expected error kind
/// and the field it must name.
fn bad_parameter_table() -> Vec<(&'static str, Edit, Kind, &'static str)> {
    use Kind::*;
    vec![
        ("b = 0", |p| p.base_edge = 0.0, NotPositive, "b"),
        ("b < 0", |p| p.base_edge = -0.2, NotPositive, "b"),
        ("b = NaN", |p| p.base_edge = f64::NAN, NotPositive, "b"),
        ("t = 0", |p| p.platform_edge = 0.0, NotPositive, "t"),
        (
            "t = inf",
            |p| p.platform_edge = f64::INFINITY,
            NotPositive,
            "t",
        ),
        ("l1 < 0", |p| p.crank_length = -0.1, NotPositive, "l1"),
        ("L = 0", |p| p.rod_length = 0.0, NotPositive, "L"),
        ("L = NaN", |p| p.rod_length = f64::NAN, NotPositive, "L"),
        ("r = 0", |p| p.rod_radius = 0.0, NotPositive, "r"),
        ("r < 0", |p| p.rod_radius = -0.002, NotPositive, "r"),
        ("E = 0", |p| p.youngs_modulus = 0.0, NotPositive, "E"),
        ("E < 0", |p| p.youngs_modulus = -1e9, NotPositive, "E"),
        ("E = NaN", |p| p.youngs_modulus = f64::NAN, NotPositive, "E"),
        ("rho = 0", |p| p.density = 0.0, NotPositive, "rho"),
        (
            "tolerance = 0",
            |p| p.tolerance = 0.0,
            NotPositive,
            "tolerance",
        ),
        (
            "tolerance < 0",
            |p| p.tolerance = -1e-10,
            NotPositive,
            "tolerance",
        ),
        (
            "tolerance NaN",
            |p| p.tolerance = f64::NAN,
            NotPositive,
            "tolerance",
        ),
        ("D < 0", |p| p.motor_half_spacing = -0.01, Negative, "D"),
        (
            "D = NaN",
            |p| p.motor_half_spacing = f64::NAN,
            Negative,
            "D",
        ),
        ("d < 0", |p| p.joint_half_spacing = -0.01, Negative, "d"),
        ("kappa < 0", |p| p.precurvature = -1.0, Negative, "kappa"),
        (
            "kappa = inf",
            |p| p.precurvature = f64::INFINITY,
            Negative,
            "kappa",
        ),
        (
            "m_e < 0",
            |p| p.platform_mass = -0.5,
            Negative,
            "m_platform",
        ),
        (
            "m_e = NaN",
            |p| p.platform_mass = f64::NAN,
            Negative,
            "m_platform",
        ),
        (
            "g_x NaN",
            |p| p.gravity[0] = f64::NAN,
            NotFinite,
            "gravity[1]",
        ),
        (
            "g_z -inf",
            |p| p.gravity[2] = f64::NEG_INFINITY,
            NotFinite,
            "gravity[3]",
        ),
        ("nu = 0.5", |p| p.poisson_ratio = 0.5, OutOfRange, "nu"),
        ("nu = 0.7", |p| p.poisson_ratio = 0.7, OutOfRange, "nu"),
        ("nu = -1", |p| p.poisson_ratio = -1.0, OutOfRange, "nu"),
        ("nu = NaN", |p| p.poisson_ratio = f64::NAN, OutOfRange, "nu"),
        ("D >= b", |p| p.motor_half_spacing = 0.3, OutOfRange, "D"),
        ("d >= t", |p| p.joint_half_spacing = 0.3, OutOfRange, "d"),
        (
            "kappa L >= 2 pi",
            |p| p.precurvature = 12.0,
            OutOfRange,
            "kappa",
        ),
        ("r > L / 10", |p| p.rod_radius = 0.06, OutOfRange, "r"),
        (
            "absurdly long straight rod",
            |p| {
                p.precurvature = 0.0;
                p.rod_length = 100.0;
            },
            OutOfRange,
            "L",
        ),
        (
            "tolerance tiny",
            |p| p.tolerance = 1e-20,
            OutOfRange,
            "tolerance",
        ),
        (
            "tolerance huge",
            |p| p.tolerance = 0.5,
            OutOfRange,
            "tolerance",
        ),
        (
            "max_iterations = 0",
            |p| p.max_iterations = 0,
            OutOfRange,
            "max_iterations",
        ),
        (
            "rod_steps above 100000",
            |p| p.rod_steps = 100_001,
            OutOfRange,
            "rod_steps",
        ),
        (
            "rod_steps huge",
            |p| p.rod_steps = u32::MAX,
            OutOfRange,
            "rod_steps",
        ),
        (
            "accuracy < 0",
            |p| p.accuracy = -1e-11,
            OutOfRange,
            "accuracy",
        ),
        (
            "accuracy NaN",
            |p| p.accuracy = f64::NAN,
            OutOfRange,
            "accuracy",
        ),
        (
            "accuracy below rounding",
            |p| p.accuracy = 1e-15,
            OutOfRange,
            "accuracy",
        ),
        (
            "accuracy huge",
            |p| p.accuracy = 0.1,
            OutOfRange,
            "accuracy",
        ),
        (
            "accuracy on a fixed grid",
            |p| {
                p.accuracy = 1e-11;
                p.rod_steps = 8;
            },
            Conflict,
            "accuracy",
        ),
    ]
}

#[test]
fn every_bad_parameter_gives_typed_error_naming_the_field() {
    assert!(Robot::new(RobotParams::default()).is_ok());
    for (what, edit, kind, name) in bad_parameter_table() {
        let mut p = RobotParams::default();
        edit(&mut p);
        let err = Robot::new(p).expect_err(what);
        let again = p.validate().expect_err(what);
        assert_eq!(
            kind_and_name(&again),
            kind_and_name(&err),
            "{what}: validate() and Robot::new agree"
        );
        assert_eq!(kind_and_name(&err), (kind, name), "{what}: got {err:?}");
        let msg = err.to_string();
        assert!(msg.contains(&format!("`{name}`")), "{what}: message {msg}");
    }
}

/// An absurdly long rod with the default precurvature is refused too (the
/// check that fires first is the one on kappa L, a closed arc).
#[test]
fn absurdly_long_precurved_rod_is_refused() {
    let p = RobotParams {
        rod_length: 100.0,
        ..RobotParams::default()
    };
    let err = Robot::new(p).unwrap_err();
    let (kind, name) = kind_and_name(&err);
    assert_eq!(kind, Kind::OutOfRange);
    assert!(name == "L" || name == "kappa", "{err:?}");
}

/// Parameters that pass validation must give finite rod constants and a
/// finite platform weight. A radius so small that `r⁴` underflows (or a
/// modulus so small that `E I` does) gives an infinite compliance, and a
/// platform mass so large that `m_e g` overflows an infinite load; each
/// should be refused as a typed error naming the field, not accepted.
#[test]
fn accepted_parameters_have_finite_rod_constants() {
    let cases: [(&str, Edit); 4] = [
        ("r = 1e-90", |p| p.rod_radius = 1e-90),
        ("E = 1e-300", |p| p.youngs_modulus = 1e-300),
        ("rho = 1e308", |p| p.density = 1e308),
        ("m_e = 1e308", |p| p.platform_mass = 1e308),
    ];
    let mut accepted = Vec::new();
    for (what, edit) in cases {
        let mut p = RobotParams::default();
        edit(&mut p);
        if let Ok(robot) = Robot::new(p) {
            let w = robot.total_force(&Wrench::default());
            let finite = robot.leg(0).kse_inv.iter().all(|v| v.is_finite())
                && robot.leg(0).kbt_inv.iter().all(|v| v.is_finite())
                && robot.leg(0).rod_weight.iter().all(|v| v.is_finite())
                && w.iter().all(|v| v.is_finite());
            if !finite {
                accepted.push(format!(
                    "{what}: kse_inv {:?}, kbt_inv {:?}, rod weight {:?}, W {:?}",
                    robot.leg(0).kse_inv.as_slice(),
                    robot.leg(0).kbt_inv.as_slice(),
                    robot.leg(0).rod_weight.as_slice(),
                    w.as_slice()
                ));
            }
        }
    }
    assert!(
        accepted.is_empty(),
        "accepted with non-finite constants:\n{}",
        accepted.join("\n")
    );
}

fn default_robot() -> Robot {
    Robot::new(RobotParams::default()).unwrap()
}

fn non_finite_values() -> [f64; 3] {
    [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
}

fn assert_non_finite(r: Result<&pcr_fmu::Solution, SolveError>, name: &str, what: &str) {
    match r {
        Err(SolveError::NonFiniteInput { name: got, value }) => {
            assert_eq!(got, name, "{what}");
            assert!(!value.is_finite(), "{what}: value {value}");
        }
        other => panic!("{what}: expected NonFiniteInput {{ {name} }}, got {other:?}"),
    }
}

#[test]
fn non_finite_inverse_inputs_are_named_and_keep_last_solution() {
    let mut ik = InverseSolver::new(default_robot());
    // Without a solution, and after one (then last() must not change).
    for warm in [false, true] {
        if warm {
            ik.solve(&Pose::home(), &Wrench::default()).unwrap();
        }
        let before = ik.last().copied();
        for bad in non_finite_values() {
            for k in 0..3 {
                let mut pose = test_poses()[1];
                pose.position[k] = bad;
                let name = ["p[1]", "p[2]", "p[3]"][k];
                assert_non_finite(ik.solve(&pose, &Wrench::default()), name, "IK p");
                assert_non_finite(ik.solve_cold(&pose, &Wrench::default()), name, "IK p cold");
                let mut w = Wrench::default();
                w.force[k] = bad;
                let name = ["F[1]", "F[2]", "F[3]"][k];
                assert_non_finite(ik.solve(&Pose::home(), &w), name, "IK F");
                let mut w = Wrench::default();
                w.moment[k] = bad;
                let name = ["M[1]", "M[2]", "M[3]"][k];
                assert_non_finite(ik.solve_cold(&Pose::home(), &w), name, "IK M");
            }
            // Rotation matrix entries, named R[row,col] (1-based).
            for (row, col) in [(0, 0), (1, 0), (2, 1), (0, 2), (2, 2)] {
                let mut pose = Pose::home();
                pose.rotation[(row, col)] = bad;
                let name = format!("R[{},{}]", row + 1, col + 1);
                assert_non_finite(ik.solve(&pose, &Wrench::default()), &name, "IK R");
            }
        }
        assert_eq!(ik.last().copied(), before, "last() changed (warm={warm})");
    }
}

#[test]
fn non_finite_forward_inputs_are_named_and_keep_last_solution() {
    let mut fk = ForwardSolver::new(default_robot());
    let q0 = [0.4; 6];
    for warm in [false, true] {
        if warm {
            fk.solve(&q0, &Wrench::default()).unwrap();
        }
        let before = fk.last().copied();
        for bad in non_finite_values() {
            for k in 0..6 {
                let mut q = q0;
                q[k] = bad;
                let name = format!("q[{}]", k + 1);
                assert_non_finite(fk.solve(&q, &Wrench::default()), &name, "FK q");
                assert_non_finite(fk.solve_cold(&q, &Wrench::default()), &name, "FK q cold");
            }
            for k in 0..3 {
                let mut w = Wrench::default();
                w.force[k] = bad;
                let name = ["F[1]", "F[2]", "F[3]"][k];
                assert_non_finite(fk.solve(&q0, &w), name, "FK F");
                let mut w = Wrench::default();
                w.moment[k] = bad;
                let name = ["M[1]", "M[2]", "M[3]"][k];
                assert_non_finite(fk.solve(&q0, &w), name, "FK M");
            }
        }
        assert_eq!(fk.last().copied(), before, "last() changed (warm={warm})");
    }
}

/// An unreachable pose (platform 2 m above a robot with 0.53 m rods) is an
/// error that names the leg and the distance, warm or cold, before any
/// solve; the last good solution stays as it was; the next reachable solve
/// still works from it.
#[test]
fn unreachable_pose_is_an_error_and_keeps_last_solution() {
    let mut ik = InverseSolver::new(default_robot());
    let good = *ik.solve(&test_poses()[3], &Wrench::default()).unwrap();
    let far = Pose::from_rpy(Vector3::new(0.0, 0.0, 2.0), Vector3::zeros());
    let reach = default_robot()
        .params()
        .expect("PACOMA parameters")
        .rod_length
        * 1.01;
    for err in [
        ik.solve(&far, &Wrench::default()).unwrap_err(),
        ik.solve_cold(&far, &Wrench::default()).unwrap_err(),
    ] {
        match err {
            SolveError::OutOfReach {
                leg,
                distance,
                reach: r,
            } => {
                assert!((1..=6).contains(&leg), "{err:?}");
                assert!(distance > 1.0 && (r - reach).abs() < 1e-12, "{err:?}");
                assert!(err.to_string().contains("unreachable"), "{err}");
            }
            other => panic!("expected OutOfReach, got {other:?}"),
        }
        assert_eq!(ik.last(), Some(&good));
    }
    let next = ik.solve(&test_poses()[4], &Wrench::default()).unwrap();
    assert!(next.residual_norm <= 1e-10);
}

/// A pose within the rods' reach but beyond the workspace boundary fails
/// with a fold of the solution branch, and the fold is real: the branch
/// reaches 98 % of the fraction reported, and a point beyond the fold is
/// not reachable either. The last solution is kept.
#[test]
fn a_pose_beyond_the_boundary_fails_on_a_fold_of_the_branch() {
    let robot = default_robot();
    let mut ik = InverseSolver::new(robot);
    let home = *ik.solve(&Pose::home(), &Wrench::default()).unwrap();
    let start = home.pose.position;
    let target = Vector3::new(0.1, 0.0, 0.72);
    let at = |t: f64| Pose::from_rpy(start + (target - start) * t, Vector3::zeros());
    let fraction = match ik.solve(&at(1.0), &Wrench::default()) {
        Err(SolveError::Fold { fraction }) => fraction,
        other => panic!("expected a fold, got {other:?}"),
    };
    assert!(fraction > 0.1 && fraction < 1.0, "{fraction}");
    assert_eq!(ik.last(), Some(&home));
    let mut before = ik.clone();
    let near = before
        .solve(&at(0.98 * fraction), &Wrench::default())
        .expect("the branch reaches 98 % of the fold fraction");
    assert!(near.residual_norm <= 1e-10);
    let mut beyond = ik.clone();
    let past = 0.5 * (fraction + 1.0);
    assert!(beyond.solve(&at(past), &Wrench::default()).is_err());
    assert_eq!(beyond.last(), Some(&home));
}

/// FK: a load far beyond the rods' buckling load (≈ 50 N per rod) and an
/// absurd moment are errors that keep the last solution; the next sensible
/// solve still works.
#[test]
fn impossible_forward_targets_are_errors_and_keep_last_solution() {
    let mut fk = ForwardSolver::new(default_robot());
    let q0 = [0.4; 6];
    let good = *fk.solve(&q0, &Wrench::default()).unwrap();
    let crushing = Wrench::new(Vector3::new(0.0, 0.0, -1e5), Vector3::zeros());
    assert!(fk.solve(&q0, &crushing).is_err(), "1e5 N load converged");
    assert_eq!(fk.last(), Some(&good));
    assert!(
        fk.solve_cold(&q0, &crushing).is_err(),
        "1e5 N load converged"
    );
    assert_eq!(fk.last(), Some(&good));
    let twisting = Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 1e4));
    assert!(
        fk.solve(&q0, &twisting).is_err(),
        "1e4 N·m moment converged"
    );
    assert_eq!(fk.last(), Some(&good));
    let next = fk.solve(&[0.42; 6], &Wrench::default()).unwrap();
    assert!(next.residual_norm <= 1e-10);
}

/// Robots that validation accepts although their constants are absurd
/// (see the test above) still give errors from the solvers, not panics.
#[test]
fn absurd_accepted_parameters_give_solve_errors_not_panics() {
    let cases: [(&str, Edit); 3] = [
        ("r = 1e-90", |p| p.rod_radius = 1e-90),
        ("E = 1e-300", |p| p.youngs_modulus = 1e-300),
        ("m_e = 1e308", |p| p.platform_mass = 1e308),
    ];
    for (what, edit) in cases {
        let mut p = RobotParams::default();
        edit(&mut p);
        let Ok(robot) = Robot::new(p) else { continue };
        let mut ik = InverseSolver::new(robot.clone());
        assert!(
            ik.solve(&Pose::home(), &Wrench::default()).is_err(),
            "{what}: IK"
        );
        assert!(ik.last().is_none());
        let mut fk = ForwardSolver::new(robot);
        assert!(
            fk.solve(&[0.4; 6], &Wrench::default()).is_err(),
            "{what}: FK"
        );
        assert!(fk.last().is_none());
    }
}

/// Run `f` on its own thread and wait at most `secs` seconds for it: `None`
/// means it did not return (a hang; the thread is left running and ends
/// with the test binary).
fn finishes_within<T: Send + 'static>(
    secs: u64,
    f: impl FnOnce() -> T + Send + 'static,
) -> Option<T> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(secs)).ok()
}

/// The public rigid FK with non-finite motor angles must return (an
/// error), not hang: the NaN Newton step reaches
/// `model::rotation::orthonormalize`, which must not iterate without bound
/// (an iterative matrix-to-quaternion conversion never converges on NaN).
#[test]
fn rigid_fk_with_non_finite_motor_angles_returns() {
    let robot = default_robot();
    let rigid = RigidRobot::new(&robot);
    let out = finishes_within(10, move || rigid.fk(&[f64::NAN; 6], &Pose::home()));
    let res = out.expect("RigidRobot::fk(NaN) hangs (did not return within 10 s)");
    assert!(res.is_err(), "rigid FK of NaN motor angles gave {res:?}");
}

/// `Pose::quat()` of a non-finite rotation must return (any value), not
/// hang (`matrix_to_quat_wxyz`, the same conversion as above).
#[test]
fn quaternion_of_non_finite_rotation_returns() {
    let mut pose = Pose::home();
    pose.rotation[(0, 1)] = f64::NAN;
    let out = finishes_within(10, move || pose.quat());
    assert!(out.is_some(), "Pose::quat() of a NaN rotation hangs");
}

/// An absurd crank length l1 = 1.5e224 m: validation refuses it (lengths
/// are bounded); were it accepted, the forward solve must still return an
/// error, not hang, where the cold-start guess (rigid FK) overflows to NaN
/// and reaches `orthonormalize` as above.
#[test]
fn absurd_crank_length_forward_solve_returns() {
    let p = RobotParams {
        crank_length: 1.474256217971411e224,
        max_iterations: 4,
        ..RobotParams::default()
    };
    let Ok(robot) = Robot::new(p) else { return };
    let out = finishes_within(10, move || {
        ForwardSolver::new(robot)
            .solve(&[0.4; 6], &Wrench::default())
            .map(|_| ())
    });
    let res = out.expect("ForwardSolver::solve with l1 = 1.5e224 hangs (> 10 s)");
    assert!(res.is_err(), "converged with l1 = 1.5e224 m?");
}

/// A garbage f64: any class of value (NaN, ±inf, subnormal, zero, huge,
/// negative), or the default value, or the default times a factor in [-2, 3].
fn garbage(default: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => any::<f64>(),
        1 => Just(f64::NAN),
        1 => Just(0.0),
        2 => (-2.0f64..3.0).prop_map(move |k| k * default),
        2 => Just(default),
    ]
}

/// Mutable access to f64 field `k` (order of the first 16 of [`FIELDS`]).
fn set_field(p: &mut RobotParams, k: usize) -> &mut f64 {
    match k {
        0 => &mut p.base_edge,
        1 => &mut p.motor_half_spacing,
        2 => &mut p.platform_edge,
        3 => &mut p.joint_half_spacing,
        4 => &mut p.crank_length,
        5 => &mut p.rod_length,
        6 => &mut p.rod_radius,
        7 => &mut p.youngs_modulus,
        8 => &mut p.poisson_ratio,
        9 => &mut p.density,
        10 => &mut p.precurvature,
        11 => &mut p.platform_mass,
        12..=14 => &mut p.gravity[k - 12],
        _ => &mut p.tolerance,
    }
}

/// Every field garbage (validation only, so cheap).
fn garbage_params() -> impl Strategy<Value = RobotParams> {
    let d = RobotParams::default();
    let defaults: Vec<f64> = (0..16).map(|k| *set_field(&mut d.clone(), k)).collect();
    let values: Vec<_> = defaults.iter().map(|v| garbage(v.max(0.5))).collect();
    (values, any::<bool>(), any::<u32>(), any::<u32>()).prop_map(move |(v, legacy, it, steps)| {
        let mut p = RobotParams::default();
        for (k, x) in v.iter().enumerate() {
            *set_field(&mut p, k) = *x;
        }
        p.legacy_bcs = legacy;
        p.max_iterations = it;
        p.rod_steps = steps;
        p
    })
}

/// Near-default robots (every f64 field scaled by 0.8–1.25) with one field
/// replaced by an arbitrary f64, and capped solver effort (≤ 29
/// iterations, ≤ 79 steps; their bounds are covered by the table) so that
/// many of them reach the solvers and the run stays short.
fn near_default_with_one_garbage_field() -> impl Strategy<Value = RobotParams> {
    (
        prop::collection::vec(0.8f64..1.25, 16),
        0usize..16,
        any::<f64>(),
        any::<bool>(),
        0u32..30,
        0u32..80,
    )
        .prop_map(|(scale, k, bad, legacy, it, steps)| {
            let mut p = RobotParams::default();
            for (j, s) in scale.iter().enumerate() {
                if j != 8 && j != 15 {
                    *set_field(&mut p, j) *= s;
                }
            }
            *set_field(&mut p, k) = bad;
            p.legacy_bcs = legacy;
            p.max_iterations = it;
            p.rod_steps = steps;
            p
        })
}

const FIELDS: [&str; 18] = [
    "b",
    "D",
    "t",
    "d",
    "l1",
    "L",
    "r",
    "E",
    "nu",
    "rho",
    "kappa",
    "m_platform",
    "gravity[1]",
    "gravity[2]",
    "gravity[3]",
    "tolerance",
    "max_iterations",
    "rod_steps",
];

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x5eed_0001),
        ..ProptestConfig::default()
    })]

    /// All-garbage parameters: `Robot::new` returns a robot or a
    /// `ParamError` naming a real field; never a panic.
    #[test]
    fn garbage_parameters_never_panic_in_validation(p in garbage_params()) {
        if let Err(e) = Robot::new(p) {
            let (_, name) = kind_and_name(&e);
            prop_assert!(FIELDS.contains(&name), "unknown field {name}");
            prop_assert!(e.to_string().contains(name));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 40,
        rng_seed: RngSeed::Fixed(0x5eed_0002),
        ..ProptestConfig::default()
    })]

    /// One garbage field in a near-default robot: validation names the field
    /// or accepts; with an accepted robot IK and FK near home return `Ok`
    /// (then a finite solution within tolerance) or an error. A panic fails
    /// the property.
    #[test]
    fn garbage_parameters_never_panic_in_solves(p in near_default_with_one_garbage_field()) {
        match Robot::new(p) {
            Err(e) => {
                let (_, name) = kind_and_name(&e);
                prop_assert!(FIELDS.contains(&name), "unknown field {name}");
            }
            Ok(robot) => {
                let tol = robot.params().expect("PACOMA parameters").tolerance;
                // Each solve runs under a 20 s watchdog (it takes < 1 ms to
                // ~0.1 s), so a hang fails the property instead of CI.
                let r = robot.clone();
                let ik = finishes_within(20, move || {
                    InverseSolver::new(r)
                        .solve(&Pose::home(), &Wrench::default())
                        .map(|s| (s.residual_norm, s.q.iter().all(|q| q.is_finite())))
                });
                let Some(ik) = ik else {
                    return Err(TestCaseError::fail(format!("IK hangs with {p:?}")));
                };
                if let Ok((res, finite)) = ik {
                    prop_assert!(res <= tol && finite);
                }
                let fk = finishes_within(20, move || {
                    ForwardSolver::new(robot)
                        .solve(&[0.4; 6], &Wrench::default())
                        .map(|s| (s.residual_norm, s.pose.position.iter().all(|v| v.is_finite())))
                });
                let Some(fk) = fk else {
                    return Err(TestCaseError::fail(format!("FK hangs with {p:?}")));
                };
                if let Ok((res, finite)) = fk {
                    prop_assert!(res <= tol && finite);
                }
            }
        }
    }
}
