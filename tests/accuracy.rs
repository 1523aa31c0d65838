//! Accuracy on request (`docs/model.md`, "Accuracy on request"): with
//! `accuracy = 1e-11`, every one of 16 reference cases of the PACOMA robot
//! (8 inverse and 8 forward solves: unloaded, under a vertical load up to
//! 50 N of compression, a side load, a moment, all together; poses off
//! centre and turned) reports an error estimate of at most 1e-11 and lies
//! within 1e-11 of a reference solution of the same case that owes nothing
//! to the automatic grid, the warm start or the requested accuracy: a cold
//! solve on a fixed grid of 256 steps to a residual of 1e-13, whose
//! discretisation error is 64⁸ ≈ 3e14 times smaller than that of the
//! 4-step start grid. The estimate is honest: the true error is at most 3×
//! the estimate (floored at the reference's own error, 1e-13). Without
//! `accuracy`, the same cases miss 1e-11: the parameter is what meets it.
//!
//! For described robots (`solver.accuracy`), the continuum Stewart–Gough
//! presets' inserted lengths at 1e-11 lie within 1e-11 of the independent
//! reference of `common/csg_reference.rs` (RK4 with Richardson
//! extrapolation and a finite-difference Newton, sharing no code with the
//! library, converged to about 1e-13 m), on the six cases of
//! `tests/csg.rs`, with an honest estimate (the true error at most 3× the
//! estimate, floored at the reference's 1e-13 m). By default some of them
//! miss 1e-11.

mod common;
#[path = "common/csg_reference.rs"]
mod csg_reference;

use common::{max_abs_diff, preset_with, worst};
use nalgebra::Vector3;
use pcr_fmu::model::rotation::rpy_to_matrix;
use pcr_fmu::model::{BaseKind, TipKind};
use pcr_fmu::solver::Checks;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Solution, Wrench};

/// The accuracy asked for, rad or m.
const ACCURACY: f64 = 1e-11;
/// Steps of the reference grid.
const REFERENCE_STEPS: u32 = 256;
/// Residual tolerance of the reference solves.
const REFERENCE_TOLERANCE: f64 = 1e-13;
/// Error of the reference itself (its residual through the robot's
/// compliance), rad or m: the floor of the honesty check.
const FLOOR: f64 = 1e-13;

fn robot(p: RobotParams) -> Robot {
    Robot::new(p).expect("valid parameters")
}

fn wrench(f: [f64; 3], m: [f64; 3]) -> Wrench {
    Wrench::new(Vector3::from(f), Vector3::from(m))
}

fn pose(p: [f64; 3], rpy_deg: [f64; 3]) -> Pose {
    Pose::from_rpy(
        Vector3::from(p),
        Vector3::from(rpy_deg.map(f64::to_radians)),
    )
}

/// The inverse cases: a pose and a wrench.
fn inverse_cases() -> Vec<(&'static str, Pose, Wrench)> {
    let none = Wrench::default();
    vec![
        ("home", pose([0.0, 0.0, 0.5], [0.0; 3]), none),
        ("off centre", pose([0.03, -0.02, 0.47], [0.0; 3]), none),
        ("roll 10 deg", pose([0.0, 0.0, 0.5], [10.0, 0.0, 0.0]), none),
        (
            "turned, 5 N down",
            pose([0.0, 0.0, 0.52], [0.0, -8.0, 12.0]),
            wrench([0.0, 0.0, -5.0], [0.0; 3]),
        ),
        (
            "turned, moment",
            pose([-0.04, 0.03, 0.45], [5.0, 6.0, -10.0]),
            wrench([0.0; 3], [0.2, -0.1, 0.15]),
        ),
        (
            "far off centre, force and moment",
            pose([0.1, 0.05, 0.45], [0.0; 3]),
            wrench([1.5, -2.0, -4.0], [-0.1, 0.05, 0.1]),
        ),
        (
            "side load",
            pose([0.0, 0.0, 0.5], [0.0; 3]),
            wrench([3.0, -1.0, 0.0], [0.0; 3]),
        ),
        (
            "50 N compression",
            pose([0.0, 0.0, 0.5], [0.0; 3]),
            wrench([0.0, 0.0, -50.0], [0.0; 3]),
        ),
    ]
}

/// The forward cases: motor angles (from an unloaded inverse solve of a
/// pose) and a wrench.
fn forward_cases() -> Vec<(&'static str, [f64; 6], Wrench)> {
    let q_of = |p: Pose| {
        InverseSolver::new(robot(RobotParams::default()))
            .solve(&p, &Wrench::default())
            .expect("IK of a forward case's pose")
            .q
    };
    let home = q_of(Pose::home());
    let off = q_of(pose([0.05, 0.02, 0.46], [0.0, 0.0, 8.0]));
    let none = Wrench::default();
    vec![
        ("home", home, none),
        ("home, 5 N down", home, wrench([0.0, 0.0, -5.0], [0.0; 3])),
        ("home, side load", home, wrench([3.0, 0.0, 0.0], [0.0; 3])),
        ("home, moment", home, wrench([0.0; 3], [0.1, -0.2, 0.1])),
        (
            "home, 20 N compression",
            home,
            wrench([0.0, 0.0, -20.0], [0.0; 3]),
        ),
        ("off centre", off, none),
        (
            "off centre, side load",
            off,
            wrench([-2.0, 2.5, -1.0], [0.0; 3]),
        ),
        (
            "asymmetric angles, force and moment",
            [0.3, 0.5, 0.4, 0.2, 0.6, 0.35],
            wrench([1.5, -2.0, -4.0], [-0.1, 0.05, 0.1]),
        ),
    ]
}

/// `p` with `accuracy` asked for (0: the default).
fn with_accuracy(accuracy: f64) -> RobotParams {
    RobotParams {
        accuracy,
        ..RobotParams::default()
    }
}

/// The reference parameters: a fixed fine grid, a tight residual.
fn reference() -> RobotParams {
    RobotParams {
        rod_steps: REFERENCE_STEPS,
        tolerance: REFERENCE_TOLERANCE,
        ..RobotParams::default()
    }
}

/// The primary outputs of a forward solution: position (m), roll, pitch,
/// yaw (rad).
fn pose_of(s: &Solution) -> [f64; 6] {
    let p = s.pose.position;
    let rpy = s.rpy();
    [p.x, p.y, p.z, rpy.x, rpy.y, rpy.z]
}

/// One checked case: the estimate and true error of the solve at
/// `accuracy`, and its grid.
struct Outcome {
    what: String,
    estimate: f64,
    error: f64,
    steps: u32,
}

/// Every case solved with `accuracy` (each from the unloaded home
/// solution, as an importer starts), against its reference.
fn outcomes(accuracy: f64) -> Vec<Outcome> {
    let mut out = Vec::new();
    let none = Wrench::default();
    for (what, pose, w) in inverse_cases() {
        let mut ik = InverseSolver::new(robot(with_accuracy(accuracy)));
        ik.solve(&Pose::home(), &none).expect("IK at home");
        let s = *ik.solve(&pose, &w).expect("IK of a case");
        let exact = *InverseSolver::new(robot(reference()))
            .solve_cold(&pose, &w)
            .expect("reference IK");
        out.push(Outcome {
            what: format!("IK {what}"),
            estimate: s.quality.error_estimate,
            error: max_abs_diff(&s.q, &exact.q),
            steps: s.quality.rod_steps,
        });
    }
    for (what, q, w) in forward_cases() {
        let mut fk = ForwardSolver::new(robot(with_accuracy(accuracy)));
        fk.solve(&q, &none).expect("unloaded FK");
        let s = *fk.solve(&q, &w).expect("FK of a case");
        let exact = *ForwardSolver::new(robot(reference()))
            .solve_cold(&q, &w)
            .expect("reference FK");
        out.push(Outcome {
            what: format!("FK {what}"),
            estimate: s.quality.error_estimate,
            error: max_abs_diff(&pose_of(&s), &pose_of(&exact)),
            steps: s.quality.rod_steps,
        });
    }
    for o in &out {
        eprintln!(
            "accuracy {accuracy:e}, {}: estimate {:.2e}, error {:.2e} on {} steps",
            o.what, o.estimate, o.error, o.steps
        );
    }
    out
}

#[test]
fn accuracy_1e_11_meets_1e_11_on_the_reference_cases_with_an_honest_estimate() {
    let cases = outcomes(ACCURACY);
    assert_eq!(cases.len(), 16);
    for o in &cases {
        let Outcome {
            what,
            estimate,
            error,
            steps,
        } = o;
        assert!(
            *estimate <= ACCURACY,
            "{what}: estimate {estimate:e} on {steps} steps"
        );
        assert!(*error <= ACCURACY, "{what}: true error {error:e}");
        assert!(
            *error <= 3.0 * estimate.max(FLOOR),
            "{what}: true error {error:e} above 3x the estimate {estimate:e}"
        );
    }
    let largest = cases.iter().map(|o| o.error).fold(0.0, worst);
    eprintln!("largest true error at accuracy {ACCURACY:e}: {largest:.2e}");
}

#[test]
fn the_default_misses_1e_11_on_the_reference_cases() {
    let cases = outcomes(0.0);
    let missed = cases
        .iter()
        .filter(|o| o.error > ACCURACY && o.estimate > ACCURACY)
        .count();
    assert!(
        missed > 0,
        "every case meets 1e-11 by default: the accuracy test checks nothing"
    );
    for o in &cases {
        assert!(
            o.error <= 3.0 * o.estimate.max(FLOOR),
            "{}: true error {:e} above 3x the estimate {:e}",
            o.what,
            o.error,
            o.estimate
        );
    }
}

/// With the error-estimate check switched off, a requested accuracy still
/// estimates, and meets, its bound.
#[test]
fn a_requested_accuracy_estimates_with_the_checks_off() {
    let (what, pose, w) = inverse_cases().swap_remove(6);
    let mut ik = InverseSolver::new(robot(with_accuracy(ACCURACY)));
    ik.set_checks(Checks::NONE);
    let s = *ik.solve(&pose, &w).expect("IK with the checks off");
    let exact = *InverseSolver::new(robot(reference()))
        .solve_cold(&pose, &w)
        .expect("reference IK");
    let (estimate, error) = (s.quality.error_estimate, max_abs_diff(&s.q, &exact.q));
    assert!(estimate <= ACCURACY, "{what}: estimate {estimate:e}");
    assert!(error <= ACCURACY, "{what}: true error {error:e}");
    let mut plain = InverseSolver::new(robot(RobotParams::default()));
    plain.set_checks(Checks::NONE);
    let s = plain
        .solve(&pose, &w)
        .expect("default IK with the checks off");
    assert!(
        s.quality.error_estimate.is_nan(),
        "the default estimates with the checks off"
    );
}

/// A CSG case: a preset, every joint clamped or not, a pose and a wrench.
struct CsgCase {
    name: &'static str,
    clamped: bool,
    pose: Pose,
    wrench: Wrench,
}

/// The cases of `tests/csg.rs`: the benchmark's start, Till's IK example
/// pose, and a pose and load off every symmetry, each free to twist and
/// clamped.
fn csg_cases() -> Vec<CsgCase> {
    let deg = f64::to_radians;
    let at = |p: [f64; 3], rpy: [f64; 3]| Pose {
        position: Vector3::from(p),
        rotation: rpy_to_matrix(&Vector3::from(rpy.map(deg))),
    };
    let load = wrench([0.4, -0.3, -1.5], [0.02, -0.015, 0.01]);
    let mut out = Vec::new();
    for clamped in [false, true] {
        out.push(CsgCase {
            name: "csg_benchmark",
            clamped,
            pose: at([0.0, 0.02, 0.48], [0.0; 3]),
            wrench: Wrench::default(),
        });
        out.push(CsgCase {
            name: "csg_ik",
            clamped,
            pose: at([0.0, 0.0, 0.4], [0.0, 10.0, 0.0]),
            wrench: Wrench::default(),
        });
        out.push(CsgCase {
            name: "csg_ik",
            clamped,
            pose: at([0.012, -0.021, 0.46], [6.0, -4.0, 7.0]),
            wrench: load,
        });
    }
    out
}

impl CsgCase {
    fn label(&self) -> String {
        let clamped = if self.clamped { " (clamped)" } else { "" };
        format!(
            "{}{clamped} at {:?}",
            self.name,
            self.pose.position.as_slice()
        )
    }

    /// The library's preset with `solver.accuracy = accuracy`.
    fn robot(&self, accuracy: f64) -> Robot {
        preset_with(self.name, |d| {
            d.solver.accuracy = accuracy;
            if self.clamped {
                for leg in &mut d.legs {
                    leg.base.joint = BaseKind::Prismatic;
                    leg.tip.joint = TipKind::Clamped;
                }
            }
        })
    }

    /// The reference's inserted lengths, m.
    fn reference(&self) -> [f64; 6] {
        let robot = match self.name {
            "csg_benchmark" => csg_reference::CsgRobot::benchmark(),
            _ => csg_reference::CsgRobot::ik_example(),
        };
        let robot = if self.clamped {
            robot.all_clamped()
        } else {
            robot
        };
        let pose = csg_reference::Pose::new(self.pose.position, self.pose.rotation);
        let wrench = csg_reference::Wrench {
            force: self.wrench.force,
            moment: self.wrench.moment,
        };
        let s = csg_reference::inverse(&robot, &pose, &wrench).expect("the reference converges");
        assert!(s.residual < 1e-12, "reference residual {:e}", s.residual);
        s.lengths
    }
}

/// Error of the CSG reference's lengths, m: the floor of the honesty check.
const CSG_FLOOR: f64 = 1e-13;

#[test]
fn csg_lengths_at_accuracy_1e_11_meet_the_independent_reference() {
    let mut default_missed = 0;
    for c in csg_cases() {
        let exact = c.reference();
        for accuracy in [ACCURACY, 0.0] {
            let s = *InverseSolver::new(c.robot(accuracy))
                .solve(&c.pose, &c.wrench)
                .unwrap_or_else(|e| panic!("{}: {e}", c.label()));
            let (estimate, error) = (s.quality.error_estimate, max_abs_diff(&s.q, &exact));
            eprintln!(
                "{}, accuracy {accuracy:e}: estimate {estimate:.2e}, error {error:.2e} on {} steps",
                c.label(),
                s.quality.rod_steps
            );
            if accuracy > 0.0 {
                assert!(estimate <= ACCURACY, "{}: estimate {estimate:e}", c.label());
                assert!(error <= ACCURACY, "{}: true error {error:e}", c.label());
                assert!(
                    error <= 3.0 * estimate.max(CSG_FLOOR),
                    "{}: true error {error:e} above 3x the estimate {estimate:e}",
                    c.label()
                );
            } else {
                default_missed += usize::from(error > ACCURACY);
            }
        }
    }
    assert!(
        default_missed > 0,
        "every CSG case meets 1e-11 by default: the test checks nothing"
    );
}
