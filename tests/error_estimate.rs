//! The error estimate is honest (`docs/model.md`, "Error estimate"): over
//! random valid robots (thin and thick, long and short rods, strong and weak
//! precurvature, heavy loads) the true error against a 64× finer grid
//! (solved to a residual of 1e-13) is at most 3× the estimate, and the
//! estimate at most 100× the true error (both floored at 1e-12); and an
//! automatic grid keeps the estimate ≤ 1e-9, refines under a load and
//! returns to its start grid once the load is gone.

mod common;

use nalgebra::Vector3;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench};

const FLOOR: f64 = 1e-12;
/// Residual tolerance of the fine reference solves: far below the default
/// 1e-10, so that the reference's own solver error (up to the tolerance
/// times the norm of the inverse Jacobian) stays below [`FLOOR`].
const REFERENCE_TOLERANCE: f64 = 1e-13;

/// `p` with the residual tolerance of a reference solve.
fn reference(p: &RobotParams) -> RobotParams {
    RobotParams {
        tolerance: REFERENCE_TOLERANCE,
        ..*p
    }
}

/// A small deterministic generator (64-bit LCG), uniform in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

struct Case {
    params: RobotParams,
    wrench: Wrench,
    yaw: f64,
}

fn cases(n: usize) -> Vec<Case> {
    let mut g = Lcg(0x5eed_cafe);
    (0..n)
        .map(|i| {
            // alternate the extremes so that every kind is covered
            let rod_radius = if i % 2 == 0 {
                g.range(0.0008, 0.0014)
            } else {
                g.range(0.002, 0.003)
            };
            let rod_length = if i % 3 == 0 {
                g.range(0.42, 0.48)
            } else {
                g.range(0.53, 0.62)
            };
            let precurvature = if i % 4 < 2 {
                g.range(0.5, 1.5)
            } else {
                g.range(3.0, 4.5)
            };
            let p = RobotParams {
                rod_radius,
                rod_length,
                precurvature,
                ..RobotParams::default()
            };
            let ei_scale = (p.rod_radius / 0.002).powi(4);
            let heavy = i % 5 == 0;
            let fz = if heavy { -25.0 } else { -g.range(0.0, 8.0) } * ei_scale;
            let wrench = Wrench::new(
                Vector3::new(
                    g.range(-1.0, 1.0) * ei_scale,
                    g.range(-1.0, 1.0) * ei_scale,
                    fz,
                ),
                Vector3::new(0.0, 0.0, g.range(-0.05, 0.05) * ei_scale),
            );
            Case {
                params: p,
                wrench,
                yaw: g.range(-0.3, 0.3),
            }
        })
        .collect()
}

fn honest(estimate: f64, truth: f64) -> bool {
    truth <= 3.0 * estimate.max(FLOOR) && estimate <= 100.0 * truth.max(FLOOR)
}

/// IK on `steps` (0: automatic) walked from the unloaded home pose.
fn inverse(p: &RobotParams, steps: u32, c: &Case) -> Option<pcr_fmu::Solution> {
    let robot = Robot::new(RobotParams {
        rod_steps: steps,
        ..*p
    })
    .ok()?;
    let mut ik = InverseSolver::new(robot);
    let pose = Pose::from_rpy(Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, 0.0, c.yaw));
    ik.solve(&Pose::home(), &Wrench::default()).ok()?;
    ik.solve(&pose, &c.wrench).ok().copied()
}

#[test]
fn inverse_estimate_is_within_3x_below_and_100x_above_the_true_error() {
    let mut checked = 0;
    let mut report = Vec::new();
    for (i, c) in cases(24).iter().enumerate() {
        let Some(coarse) = inverse(&c.params, 4, c) else {
            continue;
        };
        let Some(fine) = inverse(&reference(&c.params), 256, c) else {
            continue;
        };
        let truth = common::max_abs_diff(&coarse.q, &fine.q);
        let est = coarse.quality.error_estimate;
        report.push(format!(
            "case {i}: r = {:.4}, L = {:.3}, kappa = {:.2}: estimate {est:.2e}, true {truth:.2e}",
            c.params.rod_radius, c.params.rod_length, c.params.precurvature
        ));
        eprintln!("{}", report.last().unwrap());
        assert!(honest(est, truth), "{}", report.last().unwrap());
        checked += 1;
    }
    assert!(
        checked >= 20,
        "only {checked} cases solved:\n{}",
        report.join("\n")
    );
}

#[test]
fn forward_estimate_is_within_3x_below_and_100x_above_the_true_error() {
    let mut checked = 0;
    for c in cases(24).iter().step_by(2) {
        let Some(ik) = inverse(&c.params, 0, c) else {
            continue;
        };
        let fk_on = |steps: u32, p: &RobotParams| {
            let robot = Robot::new(RobotParams {
                rod_steps: steps,
                ..*p
            })
            .ok()?;
            let mut fk = ForwardSolver::new(robot);
            fk.solve(&ik.q, &Wrench::default()).ok()?;
            fk.solve(&ik.q, &c.wrench).ok().copied()
        };
        let (Some(coarse), Some(fine)) = (fk_on(4, &c.params), fk_on(256, &reference(&c.params)))
        else {
            continue;
        };
        let dp = (coarse.pose.position - fine.pose.position).amax();
        let drpy = (coarse.rpy() - fine.rpy()).amax();
        let truth = dp.max(drpy);
        let est = coarse.quality.error_estimate;
        assert!(
            honest(est, truth),
            "estimate {est:e}, true {truth:e}, {:?}",
            c.params
        );
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} cases solved");
}

#[test]
fn automatic_grid_meets_1e_9_and_refines_thin_rods() {
    let mut refined = 0;
    for c in cases(12) {
        let Some(sol) = inverse(&c.params, 0, &c) else {
            continue;
        };
        let est = sol.quality.error_estimate;
        assert!(
            est <= 1e-9,
            "automatic grid: estimate {est:e} on {} steps",
            sol.quality.rod_steps
        );
        let Some(fine) = inverse(&reference(&c.params), 64 * sol.quality.rod_steps, &c) else {
            continue;
        };
        let truth = common::max_abs_diff(&sol.q, &fine.q);
        assert!(truth <= 3e-9, "automatic grid: true error {truth:e}");
        refined += usize::from(sol.quality.rod_steps > 4);
    }
    assert!(
        refined > 0,
        "no case needed a finer grid: the test exercises nothing"
    );
}

#[test]
fn automatic_grid_follows_a_load_up_and_back_down() {
    let robot = Robot::new(RobotParams::default()).expect("default robot");
    let none = Wrench::default();
    // The start of the paper's helix, at its 0.25 m radius.
    let start = Pose::from_rpy(Vector3::new(0.25, 0.0, 0.4), Vector3::zeros());
    let q = InverseSolver::new(robot.clone())
        .solve(&start, &none)
        .expect("IK at the helix start")
        .q;
    let pose = |s: &pcr_fmu::Solution| {
        let p = s.pose.position;
        let rpy = s.rpy();
        [p.x, p.y, p.z, rpy.x, rpy.y, rpy.z]
    };
    let mut fk = ForwardSolver::new(robot.clone());
    let mut grids = Vec::new();
    for fz in [0.0, -2.5, -5.0, -7.5, -5.0, -2.5, 0.0, 0.0, 0.0] {
        let w = Wrench::new(Vector3::new(0.0, 0.0, fz), Vector3::zeros());
        let sol = *fk.solve(&q, &w).expect("FK under a vertical load");
        let (steps, est) = (sol.quality.rod_steps, sol.quality.error_estimate);
        assert!(est <= 1e-9, "{fz} N: estimate {est:e} on {steps} steps");
        if steps > 4 {
            let fine = Robot::new(RobotParams {
                rod_steps: 16 * steps,
                ..*robot.params().expect("PACOMA parameters")
            })
            .expect("fine robot");
            let exact = *ForwardSolver::new(fine)
                .solve(&q, &w)
                .expect("FK on 16x the steps");
            let truth = common::max_abs_diff(&pose(&sol), &pose(&exact));
            eprintln!("{fz} N on {steps} steps: estimate {est:.2e}, true error {truth:.2e}");
            assert!(
                truth <= 3e-9,
                "{fz} N on {steps} steps: true error {truth:e}"
            );
        }
        grids.push(steps);
    }
    eprintln!("grids: {grids:?}");
    assert_eq!(grids[0], 4, "unloaded start: {grids:?}");
    let loaded = grids[1..6].iter().copied().max().unwrap_or(0);
    assert!(loaded > 4, "no load refined the grid: {grids:?}");
    assert_eq!(
        grids[8], 4,
        "the grid does not return once the load is gone: {grids:?}"
    );
}
