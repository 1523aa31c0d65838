//! The continuum Stewart–Gough presets against the independent reference
//! of `common/csg_reference.rs` (RK4 with Richardson extrapolation and a
//! finite-difference Newton, sharing no code with the library): inserted
//! lengths, base loads and the forward problem, for the twist-free joints
//! of the presets and for every joint clamped (42 unknowns).
//!
//! Bound: the library solves to a residual max-norm of 1e-10 with an
//! estimated discretisation error under 1e-9; the reference is converged to
//! about 1e-13 m. Lengths must agree within 1e-9 m.

mod common;
#[path = "common/csg_reference.rs"]
mod csg_reference;

use common::preset_with;
use csg_reference as reference;
use nalgebra::{Matrix3, Vector3};
use pcr_fmu::model::{BaseKind, RobotDescription, TipKind};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, Solution, Wrench};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Largest allowed difference of a length from the reference, m.
const LENGTH_BOUND: f64 = 1e-9;

/// One case: a preset, its reference robot, a pose and a wrench.
struct Case {
    name: &'static str,
    clamped: bool,
    pose: Pose,
    wrench: Wrench,
}

impl Case {
    fn robot(&self) -> Robot {
        preset_with(self.name, |d| {
            if self.clamped {
                clamp(d)
            }
        })
    }

    fn reference(&self) -> reference::Solution {
        let robot = match self.name {
            "csg_benchmark" => reference::CsgRobot::benchmark(),
            _ => reference::CsgRobot::ik_example(),
        };
        let robot = if self.clamped {
            robot.all_clamped()
        } else {
            robot
        };
        let pose = reference::Pose::new(self.pose.position, self.pose.rotation);
        let wrench = reference::Wrench {
            force: self.wrench.force,
            moment: self.wrench.moment,
        };
        let s = reference::inverse(&robot, &pose, &wrench).expect("the reference converges");
        assert!(s.residual < 1e-12, "reference residual {:e}", s.residual);
        s
    }
}

/// Every joint of `d` clamped: `prismatic` bases, `clamped` tips.
fn clamp(d: &mut RobotDescription) {
    for leg in &mut d.legs {
        leg.base.joint = BaseKind::Prismatic;
        leg.tip.joint = TipKind::Clamped;
    }
}

fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    pcr_fmu::model::rotation::rpy_to_matrix(&Vector3::new(roll, pitch, yaw))
}

/// The cases: the benchmark's start, Till's IK example pose, and a pose and
/// load off every symmetry, each free to twist and clamped.
fn cases() -> Vec<Case> {
    let generic = Pose {
        position: Vector3::new(0.012, -0.021, 0.46),
        rotation: rpy(6.0 * DEG, -4.0 * DEG, 7.0 * DEG),
    };
    let load = Wrench::new(
        Vector3::new(0.4, -0.3, -1.5),
        Vector3::new(0.02, -0.015, 0.01),
    );
    let mut out = Vec::new();
    for clamped in [false, true] {
        out.push(Case {
            name: "csg_benchmark",
            clamped,
            pose: Pose {
                position: Vector3::new(0.0, 0.02, 0.48),
                rotation: Matrix3::identity(),
            },
            wrench: Wrench::default(),
        });
        out.push(Case {
            name: "csg_ik",
            clamped,
            pose: Pose {
                position: Vector3::new(0.0, 0.0, 0.4),
                rotation: rpy(0.0, 10.0 * DEG, 0.0),
            },
            wrench: Wrench::default(),
        });
        out.push(Case {
            name: "csg_ik",
            clamped,
            pose: generic,
            wrench: load,
        });
    }
    out
}

fn label(c: &Case) -> String {
    format!(
        "{}{} at {:?}",
        c.name,
        if c.clamped { " (clamped)" } else { "" },
        c.pose.position.as_slice()
    )
}

fn inverse(c: &Case) -> Solution {
    let mut ik = InverseSolver::new(c.robot());
    let sol = *ik
        .solve(&c.pose, &c.wrench)
        .unwrap_or_else(|e| panic!("{}: {e}", label(c)));
    assert_eq!(sol.stable(), Some(true), "{}", label(c));
    sol
}

#[test]
fn inverse_lengths_and_base_forces_match_the_reference() {
    for c in cases() {
        let sol = inverse(&c);
        let r = c.reference();
        for i in 0..6 {
            let dl = (sol.q[i] - r.lengths[i]).abs();
            assert!(
                dl < LENGTH_BOUND,
                "{}, leg {}: L {} vs reference {} ({dl:e} m)",
                label(&c),
                i + 1,
                sol.q[i],
                r.lengths[i]
            );
            // The base forces carry the load: within 1e-7 of the largest.
            let scale = r.base_forces.iter().map(|f| f.norm()).fold(1e-3, f64::max);
            let dn = (sol.legs()[i].n0 - r.base_forces[i]).norm();
            assert!(
                dn < 1e-7 * scale,
                "{}, leg {}: n(0) off by {dn:e} N",
                label(&c),
                i + 1
            );
        }
        // The rods bend: some length differs from its straight chord by far
        // more than the bound, so the agreement is not the rigid limit's.
        let robot = c.robot();
        let bent = (0..6)
            .map(|i| (robot.joint_world(i, &c.pose) - robot.motor_pos[i]).norm() - r.lengths[i])
            .fold(0.0, |a: f64, d| a.max(d.abs()));
        assert!(
            bent > 1e3 * LENGTH_BOUND,
            "{}: chords {bent:e} m off",
            label(&c)
        );
    }
}

#[test]
fn clamping_every_joint_gives_the_42_unknown_robot() {
    let free = inverse(&cases()[2]);
    let clamped_case = &cases()[5];
    assert!(clamped_case.clamped);
    let clamped = inverse(clamped_case);
    // The clamped rods carry twisting moments that the free ones cannot.
    let twist = |s: &Solution, i: usize| {
        let lv = s.legs()[i];
        lv.q3.abs()
    };
    let most = (0..6).map(|i| twist(&clamped, i)).fold(0.0, f64::max);
    assert!(
        most > 1e-6,
        "clamped bases hold a twisting moment ({most:e} N·m)"
    );
    assert!(
        (0..6).all(|i| twist(&free, i) < 1e-12),
        "free twist is a gauge"
    );
    // And their lengths differ, by more than the solver's accuracy.
    let moved = free
        .q
        .iter()
        .zip(&clamped.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-8, "clamping moves the lengths ({moved:e} m)");
}

#[test]
fn forward_at_the_reference_lengths_returns_the_pose() {
    for c in cases() {
        let r = c.reference();
        let mut fk = ForwardSolver::new(c.robot());
        let sol = fk
            .solve(&r.lengths, &c.wrench)
            .unwrap_or_else(|e| panic!("{}: {e}", label(&c)));
        let dp = (sol.pose.position - c.pose.position).norm();
        let turn = common::rotation_angle_between(&sol.pose.rotation, &c.pose.rotation);
        assert!(dp < 1e-8, "{}: position off by {dp:e} m", label(&c));
        assert!(
            turn < 1e-7,
            "{}: orientation off by {turn:e} rad",
            label(&c)
        );
    }
}

#[test]
fn the_cli_gives_the_benchmark_start_lengths() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args([
            "--robot",
            "csg_benchmark",
            "ik",
            "--pose",
            "0,0.02,0.48,0,0,0",
        ])
        .output()
        .expect("pcr runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
    let q: Vec<f64> = json["q"]
        .as_array()
        .expect("q")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect();
    let r = cases().remove(0).reference();
    assert_eq!(q.len(), 6);
    for (i, (q, l)) in q.iter().zip(r.lengths).enumerate() {
        assert!((q - l).abs() < LENGTH_BOUND, "leg {}: {q} vs {l}", i + 1);
    }
}

#[test]
fn a_warm_zigzag_walk_keeps_its_branch_and_quality_and_ends_on_the_reference() {
    // The first steps of Till's benchmark path: y and z up 1 mm a step.
    let mut ik = InverseSolver::new(Robot::preset("csg_benchmark").expect("a preset"));
    let mut pose = Pose {
        position: Vector3::new(0.0, 0.02, 0.48),
        rotation: Matrix3::identity(),
    };
    for _ in 0..20 {
        pose.position += Vector3::new(0.0, 1e-3, 1e-3);
        let s = ik.solve(&pose, &Wrench::default()).expect("a warm solve");
        assert_eq!(s.stable(), Some(true));
        assert!(!s.quality.branch_changed);
        assert!(
            s.quality.error_estimate < 1e-9,
            "{:e}",
            s.quality.error_estimate
        );
        assert!(s.quality.stability.is_some_and(|st| st.margin > 0.0));
    }
    let last = ik.last().expect("a solution").q;
    let case = Case {
        name: "csg_benchmark",
        clamped: false,
        pose,
        wrench: Wrench::default(),
    };
    let r = case.reference();
    for (i, (q, l)) in last.iter().zip(r.lengths).enumerate() {
        assert!((q - l).abs() < LENGTH_BOUND, "leg {}: {q} vs {l}", i + 1);
    }
}

/// The poses of Till's zigzag from its start up to the top of its first
/// leg, `p = (0, 0.02 + k mm, 0.48 + k mm)` for `k = 0 ..= 100`, every
/// `every`th.
fn zigzag_up(every: usize) -> Vec<(usize, Pose)> {
    (0..=100)
        .map(|k| {
            let d = 1e-3 * k as f64;
            let pose = Pose {
                position: Vector3::new(0.0, 0.02 + d, 0.48 + d),
                rotation: Matrix3::identity(),
            };
            (k, pose)
        })
        .filter(|(k, _)| k % every == 0)
        .collect()
}

/// The inserted lengths of the reference at `pose`, unloaded.
fn reference_lengths(pose: &Pose) -> [f64; 6] {
    let case = Case {
        name: "csg_benchmark",
        clamped: false,
        pose: *pose,
        wrench: Wrench::default(),
    };
    case.reference().lengths
}

#[test]
fn the_error_estimate_along_the_zigzag_bounds_the_true_error() {
    // Warm solves on the preset's automatic grid, checked at every fourth
    // row against the reference: the rods are long and loaded, so that
    // the estimate compares with twice the grid where half of it does
    // not resolve them.
    let mut ik = InverseSolver::new(Robot::preset("csg_benchmark").expect("a preset"));
    let checked: Vec<usize> = zigzag_up(4).into_iter().map(|(k, _)| k).collect();
    for (k, pose) in zigzag_up(1) {
        let s = ik.solve(&pose, &Wrench::default()).expect("a warm solve");
        let est = s.quality.error_estimate;
        assert!(est <= 1e-9, "row {k}: estimate {est:e}");
        if !checked.contains(&k) {
            continue;
        }
        let q = s.q;
        let truth = reference_lengths(&pose);
        let err = q
            .iter()
            .zip(truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= 3.0 * est.max(1e-12),
            "row {k}: true error {err:e} against the estimate {est:e} on {} steps",
            ik.rod_steps()
        );
    }
}

#[test]
fn the_platform_stiffness_where_half_the_grid_does_not_resolve_the_rods_is_that_of_a_finer_grid() {
    // On 8 steps, from 12 mm up the zigzag's first rise on, half the grid
    // does not resolve these rods (a step of it spans more than 2.5 rad of
    // bending), so the stability test runs on the grid itself: there its K
    // is that of a grid four times as fine to 1e-6 of its largest entry
    // (on a quarter of the grid, 2 steps, it is 5e-3 off at the top).
    // Below 12 mm the test runs on the quarter grid, within 1e-4.
    let stiffness = |steps: u32| -> Vec<nalgebra::Matrix6<f64>> {
        let robot = preset_with("csg_benchmark", |d| d.solver.rod_steps = steps);
        let mut ik = InverseSolver::new(robot);
        zigzag_up(4)
            .into_iter()
            .map(|(k, pose)| {
                let s = ik.solve(&pose, &Wrench::default()).expect("a warm solve");
                let st = s.quality.stability.expect("the stability test ran");
                assert!(st.stable, "row {k}: unstable");
                st.stiffness
            })
            .collect()
    };
    let (grid, fine) = (stiffness(8), stiffness(32));
    for (k, (a, b)) in grid.iter().zip(&fine).enumerate() {
        let off = (a - b).amax() / b.amax();
        let row = 4 * k;
        let bound = if row >= 12 { 1e-6 } else { 1e-4 };
        assert!(off <= bound, "row {row}: K {off:e} off (relative)");
    }
}

#[test]
fn without_the_checks_the_automatic_grid_keeps_the_rods_resolved() {
    // The zigzag's first leg, up to where 4 steps have no solution.
    let mut ik = InverseSolver::new(Robot::preset("csg_benchmark").expect("a preset"));
    ik.set_checks(pcr_fmu::solver::Checks::NONE);
    let mut steps = Vec::new();
    for (k, pose) in zigzag_up(1) {
        let q = ik.solve(&pose, &Wrench::default()).expect("a warm solve").q;
        steps.push(ik.rod_steps());
        if k % 25 == 0 {
            let truth = reference_lengths(&pose);
            for (i, (a, b)) in q.iter().zip(truth).enumerate() {
                assert!(
                    (a - b).abs() < LENGTH_BOUND,
                    "row {k}, leg {}: {a} vs {b}",
                    i + 1
                );
            }
        }
    }
    let finest = steps.iter().max().copied().unwrap_or(0);
    assert!(finest > 4, "the grid stayed on {finest} steps");
}

#[test]
fn equally_spaced_solves_start_where_the_last_solutions_extrapolate() {
    // Checks off on a fixed grid of 8 steps, whose half grid does not
    // resolve the rods: once six solutions are known, each solve starts
    // from the polynomial through them and takes at most one chord step (a
    // solve from the last solution alone takes three or four), nine in ten
    // none at all, and the answers stay on the reference.
    let robot = preset_with("csg_benchmark", |d| d.solver.rod_steps = 8);
    let mut ik = InverseSolver::new(robot);
    ik.set_checks(pcr_fmu::solver::Checks::NONE);
    let mut at_the_start = 0;
    for (k, pose) in zigzag_up(1) {
        let s = ik.solve(&pose, &Wrench::default()).expect("a warm solve");
        assert!(
            s.residual_norm <= 1e-10,
            "row {k}: residual {:e}",
            s.residual_norm
        );
        if k >= 6 {
            assert!(s.iterations <= 1, "row {k}: {} iterations", s.iterations);
            at_the_start += usize::from(s.iterations == 0);
        }
        if k % 25 == 0 {
            let truth = reference_lengths(&pose);
            for (i, (a, b)) in s.q.iter().zip(truth).enumerate() {
                assert!(
                    (a - b).abs() < LENGTH_BOUND,
                    "row {k}, leg {}: {a} vs {b}",
                    i + 1
                );
            }
        }
    }
    // Rows 6 to 100.
    assert!(
        at_the_start >= 86,
        "{at_the_start} of 95 rows met the tolerance at the start"
    );
}

#[test]
fn an_unreachable_pose_fails_with_its_code_and_keeps_the_last_solution() {
    let mut ik = InverseSolver::new(Robot::preset("csg_benchmark").expect("a preset"));
    let start = Pose {
        position: Vector3::new(0.0, 0.02, 0.48),
        rotation: Matrix3::identity(),
    };
    let q = ik.solve(&start, &Wrench::default()).expect("solved").q;
    // Beyond the insertion limit of 2 m.
    let far = Pose {
        position: Vector3::new(0.0, 0.0, 3.0),
        rotation: Matrix3::identity(),
    };
    let e = ik.solve(&far, &Wrench::default()).unwrap_err();
    assert!(matches!(e, pcr_fmu::SolveError::OutOfReach { .. }), "{e}");
    assert_eq!(ik.last().expect("kept").q, q, "the last good state is kept");
    assert!(ik.solve(&start, &Wrench::default()).is_ok());
}
