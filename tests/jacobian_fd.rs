//! The structured Jacobian of the shooting residual and the output Jacobian
//! against central finite differences.
//!
//! Why a relative bound of ~1e-5 and not tighter: the structured Jacobian
//! integrates the variational (tangent) equations of the *continuous* rod
//! with the same stages, which is not exactly the derivative of the
//! *discrete* map that the finite differences see (the quaternion stages
//! are renormalised and parametrised differently from the tangent θ). The
//! two differ by the discretisation error, O((κ h)^p) relative (measured
//! 5e-8 at 32 RK4 steps, 2e-10 at 128; 3.4e-10 at 4 Dormand-Prince 8 steps,
//! where the FD error floor of ~2e-10 dominates). The central differences themselves
//! are accurate to (h/scale)² + ε|r|/h ≈ 1e-8 with the steps chosen below.
//! The bound 1e-5 leaves room for another integrator whose tangents are
//! not the exact discrete derivative, and still catches any wrong or missing
//! term (those are O(1) relative). A finer rod must shrink the mismatch by
//! about 16 per halving of the step (checked).

mod common;

use common::{preset_with, robot_with, rot, test_poses, test_wrenches};
use nalgebra::Vector3;
use pcr_fmu::model::rotation::exp_so3;
use pcr_fmu::model::{BaseKind, TipKind};
use pcr_fmu::solver::{
    OutputJacobian, Unknowns, DIM, INPUTS, IN_F, IN_M, IN_POSE_OR_Q, IN_RPY, MOTION_LEN, OUT_F_LEG,
    OUT_P, OUT_Q, OUT_QUAT, OUT_Q_U, OUT_RPY, OUT_TAU,
};
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, Solution, Wrench, LEGS};

/// Finite-difference step of each kind of unknown: forces (N), moment
/// magnitude (N·m), angles (rad), position (m). The residual is smooth on
/// scales EI/L² ≈ 5 N, EI/L ≈ 2.6 N·m, 1 rad, 0.1 m, so the truncation
/// error (h/scale)² is ≤ 1e-8.
const H_FORCE: f64 = 1e-3;
const H_MOMENT: f64 = 1e-4;
const H_ANGLE: f64 = 1e-5;
const H_POS: f64 = 1e-5;

/// The scales of a robot's rod loads, as factors of PACOMA's (whose rods
/// have `EI/L² ≈ 5 N`, `EI/L ≈ 2.6 N·m`): the finite-difference steps and
/// the moves off a solution of forces and moments are multiplied by them.
#[derive(Clone, Copy)]
struct Scales {
    /// Factor on forces.
    force: f64,
    /// Factor on moments.
    moment: f64,
    /// Factor on the steps of positions and angles of the output
    /// Jacobians' re-solves (their truncation error grows with the loads'
    /// nonlinearity).
    motion: f64,
}

/// PACOMA's scales.
const PACOMA: Scales = Scales {
    force: 1.0,
    moment: 1.0,
    motion: 1.0,
};

/// The continuum Stewart–Gough robots' scales: rods of 0.65–1 mm radius,
/// `EI/L² ≈ 0.1–0.6 N`.
const CSG: Scales = Scales {
    force: 0.02,
    moment: 0.02,
    motion: 0.1,
};

/// A non-solution point: a converged configuration with every leg's
/// unknowns moved (at PACOMA's scales forces by ~0.5 N, moments by
/// 0.01 N·m, angles by ~0.02 rad) and, for FK, the pose moved and turned.
/// What `mz`, `q2` and `q3` mean follows from the base joint (moments of a
/// prismatic base: then `q2` moves by a moment).
fn off_solution(robot: &Robot, sol: &Solution, forward: bool, k: Scales) -> Unknowns {
    let mut x = sol.unknowns;
    for (i, lv) in x.legs.iter_mut().enumerate() {
        let s = i as f64;
        let revolute = robot.leg(i).is_revolute();
        let angle_or_moment = if revolute { 1.0 } else { k.moment };
        lv.n0 += Vector3::new(0.3 - 0.1 * s, -0.2 + 0.05 * s, 0.5) * k.force;
        lv.mz += 0.01 * (s - 2.5) * k.moment;
        lv.q2 += 0.01 * (1.0 - 0.3 * s) * angle_or_moment;
        lv.q3 += 0.015 * angle_or_moment;
        if !forward {
            lv.q1 += 0.02 - 0.005 * s;
        }
    }
    if forward {
        x.pose.position += Vector3::new(0.004, -0.003, 0.002);
        x.pose.rotation = rot(0.01, -0.02, 0.015) * x.pose.rotation;
    }
    x
}

/// Perturb unknown column `c` of `x` by `h` (inverse layout: 7 per leg
/// `[n0, mz, q1, q2, q3]`; forward: 6 per leg `[n0, mz, q2, q3]`, then `p_e`
/// and the world-frame rotation increment `R_e ← exp([θ]×) R_e`).
fn perturb(x: &Unknowns, c: usize, h: f64, forward: bool) -> Unknowns {
    let mut y = *x;
    let per_leg = if forward { 6 } else { 7 };
    if c < per_leg * LEGS {
        let lv = &mut y.legs[c / per_leg];
        match (c % per_leg, forward) {
            (k @ 0..=2, _) => lv.n0[k] += h,
            (3, _) => lv.mz += h,
            (4, false) => lv.q1 += h,
            (5, false) | (4, true) => lv.q2 += h,
            _ => lv.q3 += h,
        }
    } else if c < per_leg * LEGS + 3 {
        y.pose.position[c - per_leg * LEGS] += h;
    } else {
        let th = Vector3::ith(c - per_leg * LEGS - 3, h);
        y.pose.rotation = exp_so3(&th) * y.pose.rotation;
    }
    y
}

/// The finite-difference step of unknown column `c` on `robot`.
fn step_for(robot: &Robot, c: usize, forward: bool, k: Scales) -> f64 {
    let per_leg = if forward { 6 } else { 7 };
    if c >= per_leg * LEGS {
        return if c < per_leg * LEGS + 3 {
            H_POS
        } else {
            H_ANGLE
        };
    }
    let revolute = robot.leg(c / per_leg).is_revolute();
    match (c % per_leg, forward) {
        (0..=2, _) => H_FORCE * k.force,
        (3, _) => H_MOMENT * k.moment,
        (4, false) => H_ANGLE,
        _ if revolute => H_ANGLE,
        _ => H_MOMENT * k.moment,
    }
}

/// Largest column-relative error `|J_c - FD_c|∞ / |FD_c|∞` over all columns,
/// with the residual function `res` and the analytic rows `jac`.
fn worst_column_error(
    robot: &Robot,
    x: &Unknowns,
    forward: bool,
    k: Scales,
    res: impl Fn(&Unknowns) -> [f64; DIM],
    jac: &[[f64; DIM]],
) -> f64 {
    let mut worst: f64 = 0.0;
    for c in 0..DIM {
        let h = step_for(robot, c, forward, k);
        let rp = res(&perturb(x, c, h, forward));
        let rm = res(&perturb(x, c, -h, forward));
        let fd: Vec<f64> = (0..DIM).map(|i| (rp[i] - rm[i]) / (2.0 * h)).collect();
        let scale = fd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(scale > 0.0, "column {c} has no effect on the residual");
        let err = jac
            .iter()
            .zip(&fd)
            .fold(0.0f64, |a, (row, f)| a.max((row[c] - f).abs()));
        worst = worst.max(err / scale);
    }
    worst
}

fn inverse_case(robot: Robot, pose: &Pose, wrench: &Wrench, k: Scales) -> f64 {
    let mut ik = InverseSolver::new(robot.clone());
    let sol = *ik.solve(pose, wrench).unwrap();
    let x = off_solution(&robot, &sol, false, k);
    let (r, jac) = ik.residual_jacobian(&x, wrench);
    assert_eq!(r, ik.residual(&x, wrench), "same residual both ways");
    assert!(r.iter().any(|v| v.abs() > 1e-4), "not a solution point");
    worst_column_error(&robot, &x, false, k, |y| ik.residual(y, wrench), &jac)
}

fn forward_case(robot: Robot, q: &[f64; LEGS], wrench: &Wrench, k: Scales) -> f64 {
    let mut fk = ForwardSolver::new(robot.clone());
    let sol = *fk.solve(q, wrench).unwrap();
    let x = off_solution(&robot, &sol, true, k);
    let (r, jac) = fk.residual_jacobian(&x, wrench);
    assert_eq!(r, fk.residual(&x, wrench), "same residual both ways");
    assert!(r.iter().any(|v| v.abs() > 1e-4), "not a solution point");
    worst_column_error(&robot, &x, true, k, |y| fk.residual(y, wrench), &jac)
}

#[test]
fn inverse_residual_jacobian_matches_central_differences() {
    let wrench = test_wrenches()[3];
    let mut worst: f64 = 0.0;
    for legacy in [false, true] {
        for pose in [test_poses()[0], test_poses()[4]] {
            let robot = robot_with(|p| {
                p.legacy_bcs = legacy;
                p.platform_mass = 0.2;
            });
            worst = worst.max(inverse_case(robot, &pose, &wrench, PACOMA));
        }
    }
    eprintln!("IK Jacobian vs FD: worst column-relative error {worst:.2e}");
    assert!(worst < 1e-5, "worst column-relative error {worst:e}");
}

#[test]
fn forward_residual_jacobian_matches_central_differences() {
    let wrench = test_wrenches()[3];
    let q = [0.3, 0.5, 0.4, 0.2, 0.6, 0.35];
    let mut worst: f64 = 0.0;
    for legacy in [false, true] {
        let robot = robot_with(|p| {
            p.legacy_bcs = legacy;
            p.platform_mass = 0.2;
        });
        worst = worst.max(forward_case(robot, &q, &wrench, PACOMA));
    }
    eprintln!("FK Jacobian vs FD: worst column-relative error {worst:.2e}");
    assert!(worst < 1e-5, "worst column-relative error {worst:e}");
}

/// The mismatch is discretisation, not a wrong derivative: at 4× the steps
/// it is at least 30× smaller (4⁴ = 256 for order 4, less FD noise), or
/// already at the FD floor (< 1e-7).
#[test]
fn jacobian_mismatch_shrinks_with_rod_steps() {
    let wrench = test_wrenches()[3];
    let pose = test_poses()[4];
    let steps = pcr_fmu::RobotParams::default().initial_rod_steps();
    let coarse = inverse_case(robot_with(|_| {}), &pose, &wrench, PACOMA);
    let fine = inverse_case(
        robot_with(|p| p.rod_steps = 4 * steps),
        &pose,
        &wrench,
        PACOMA,
    );
    eprintln!(
        "IK Jacobian mismatch: {steps} steps {coarse:.2e}, {} steps {fine:.2e}",
        4 * steps
    );
    assert!(
        fine < 1e-7 || coarse / fine > 30.0,
        "{coarse:e} -> {fine:e}"
    );
}

/// The outputs of a solution as the vector laid out by `OUT_*`.
fn outputs(sol: &Solution) -> [f64; MOTION_LEN] {
    let mut y = [0.0; MOTION_LEN];
    let rpy = sol.rpy();
    let quat = sol.quat();
    for k in 0..3 {
        y[OUT_P + k] = sol.pose.position[k];
        y[OUT_RPY + k] = rpy[k];
    }
    y[OUT_QUAT..OUT_QUAT + 4].copy_from_slice(&quat);
    for i in 0..LEGS {
        y[OUT_Q + i] = sol.q[i];
        y[OUT_TAU + i] = sol.tau[i];
        for k in 0..3 {
            y[OUT_F_LEG + 3 * i + k] = sol.f_leg[i][k];
        }
        y[OUT_Q_U + 2 * i] = sol.q_u[i][0];
        y[OUT_Q_U + 2 * i + 1] = sol.q_u[i][1];
    }
    y
}

/// Output groups: name, offset, length.
const GROUPS: [(&str, usize, usize); 7] = [
    ("p", OUT_P, 3),
    ("rpy", OUT_RPY, 3),
    ("quat", OUT_QUAT, 4),
    ("q", OUT_Q, 6),
    ("tau", OUT_TAU, 6),
    ("f_leg", OUT_F_LEG, 18),
    ("q_u", OUT_Q_U, 12),
];

/// Compare `jac` with central differences `fd_col(c)` of re-solved outputs,
/// per column and output group: `|J - FD| ≤ 1e-5 |FD_group|∞ + 1e-7`.
/// The re-solves use tolerance 1e-13, so their noise divided by 2h is
/// ≤ 1e-13 × cond / 2e-5 ≈ 1e-8 (the absolute floor 1e-7, in the group's
/// unit per input unit); the relative part is the 1e-5 of the module docs.
fn compare_output_jacobian(jac: &OutputJacobian, fd_col: impl Fn(usize) -> [f64; MOTION_LEN]) {
    let mut worst: f64 = 0.0;
    for c in 0..INPUTS {
        let fd = fd_col(c);
        for (name, off, len) in GROUPS {
            let scale = (off..off + len).fold(0.0f64, |a, i| a.max(fd[i].abs()));
            for i in off..off + len {
                let err = (jac[(i, c)] - fd[i]).abs();
                worst = worst.max(err / (1e-5 * scale + 1e-7));
                assert!(
                    err <= 1e-5 * scale + 1e-7,
                    "d{name}[{}]/du[{c}]: analytic {} vs FD {} (group scale {scale:e})",
                    i - off,
                    jac[(i, c)],
                    fd[i]
                );
            }
        }
    }
    eprintln!("output Jacobian: worst error / bound = {worst:.2e}");
}

/// The inverse output Jacobian of `robot` at `pose` under `wrench` against
/// central differences of re-solves (steps at the scales `k`).
fn inverse_output_case(robot: Robot, pose: &Pose, wrench: &Wrench, k: Scales) {
    let mut ik = InverseSolver::new(robot);
    ik.solve(pose, wrench).unwrap();
    let jac = ik.output_jacobian().unwrap();
    let p0 = pose.position;
    let rpy0 = pose.rpy();
    let solve_at = |c: usize, h: f64| {
        let mut s = ik.clone();
        let (mut p, mut rpy, mut w) = (p0, rpy0, *wrench);
        match c {
            _ if c < IN_RPY => p[c - IN_POSE_OR_Q] += h,
            _ if c < IN_F => rpy[c - IN_RPY] += h,
            _ if c < IN_M => w.force[c - IN_F] += h,
            _ => w.moment[c - IN_M] += h,
        }
        outputs(s.solve(&Pose::from_rpy(p, rpy), &w).unwrap())
    };
    let h_of = |c: usize| match c {
        _ if c < IN_RPY => H_POS * k.motion,
        _ if c < IN_F => H_ANGLE * k.motion,
        _ if c < IN_M => H_FORCE * k.force,
        _ => H_MOMENT * k.moment,
    };
    compare_output_jacobian(&jac, |c| {
        let h = h_of(c);
        let (a, b) = (solve_at(c, h), solve_at(c, -h));
        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
    });
}

/// The forward output Jacobian of `robot` at the actuator coordinates `q0`
/// under `wrench` against central differences of re-solves.
fn forward_output_case(robot: Robot, q0: &[f64; LEGS], wrench: &Wrench, k: Scales) {
    let mut fk = ForwardSolver::new(robot);
    fk.solve(q0, wrench).unwrap();
    let jac = fk.output_jacobian().unwrap();
    let solve_at = |c: usize, h: f64| {
        let mut s = fk.clone();
        let (mut q, mut w) = (*q0, *wrench);
        match c {
            _ if c < IN_F => q[c - IN_POSE_OR_Q] += h,
            _ if c < IN_M => w.force[c - IN_F] += h,
            _ => w.moment[c - IN_M] += h,
        }
        outputs(s.solve(&q, &w).unwrap())
    };
    let h_of = |c: usize| match c {
        _ if c < IN_F => H_ANGLE * k.motion,
        _ if c < IN_M => H_FORCE * k.force,
        _ => H_MOMENT * k.moment,
    };
    compare_output_jacobian(&jac, |c| {
        let h = h_of(c);
        let (a, b) = (solve_at(c, h), solve_at(c, -h));
        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
    });
}

#[test]
fn inverse_output_jacobian_matches_resolved_differences() {
    let robot = robot_with(|p| {
        p.tolerance = 1e-13;
        p.platform_mass = 0.2;
    });
    inverse_output_case(robot, &test_poses()[4], &test_wrenches()[3], PACOMA);
}

#[test]
fn forward_output_jacobian_matches_resolved_differences() {
    let robot = robot_with(|p| {
        p.tolerance = 1e-13;
        p.platform_mass = 0.2;
    });
    let q0 = [0.3, 0.5, 0.4, 0.2, 0.6, 0.35];
    forward_output_case(robot, &q0, &test_wrenches()[3], PACOMA);
}

/// A pose and load of the continuum Stewart–Gough robots off every
/// symmetry: moved, turned about three axes, a force and a moment.
fn csg_case() -> (Pose, Wrench) {
    let deg = f64::to_radians;
    (
        Pose::from_rpy(
            Vector3::new(0.012, -0.021, 0.46),
            Vector3::new(deg(6.0), deg(-4.0), deg(7.0)),
        ),
        Wrench::new(
            Vector3::new(0.04, -0.03, -0.15),
            Vector3::new(0.002, -0.0015, 0.001),
        ),
    )
}

/// The continuum Stewart–Gough robots: the twist-free preset, whose twist
/// is a gauge, and the same robot with every joint clamped.
fn csg_robots(tolerance: f64) -> [Robot; 3] {
    let clamp = |d: &mut pcr_fmu::model::RobotDescription| {
        for leg in &mut d.legs {
            leg.base.joint = BaseKind::Prismatic;
            leg.tip.joint = TipKind::Clamped;
        }
    };
    [
        preset_with("csg_ik", |d| d.solver.tolerance = tolerance),
        preset_with("csg_benchmark", |d| d.solver.tolerance = tolerance),
        preset_with("csg_ik", |d| {
            d.solver.tolerance = tolerance;
            clamp(d);
        }),
    ]
}

#[test]
fn csg_residual_jacobians_match_central_differences() {
    let (pose, wrench) = csg_case();
    let mut worst: f64 = 0.0;
    for robot in csg_robots(1e-10) {
        worst = worst.max(inverse_case(robot.clone(), &pose, &wrench, CSG));
        let q = InverseSolver::new(robot.clone())
            .solve(&pose, &wrench)
            .unwrap()
            .q;
        let q_off = std::array::from_fn(|i| q[i] + 0.002 * (i as f64 - 2.5));
        worst = worst.max(forward_case(robot, &q_off, &wrench, CSG));
    }
    eprintln!("CSG Jacobians vs FD: worst column-relative error {worst:.2e}");
    assert!(worst < 1e-5, "worst column-relative error {worst:e}");
}

#[test]
fn csg_output_jacobians_match_resolved_differences() {
    let (pose, wrench) = csg_case();
    // On a fixed grid: an automatic one may solve the perturbed inputs on
    // another grid than the centre, and its jump is not the derivative.
    for robot in csg_robots(1e-13) {
        let robot = Robot::from_description(pcr_fmu::model::RobotDescription {
            solver: pcr_fmu::model::description::SolverSettings {
                rod_steps: 8,
                ..*robot.settings()
            },
            ..robot.description().clone()
        })
        .expect("the robot on 8 steps");
        let q = InverseSolver::new(robot.clone())
            .solve(&pose, &wrench)
            .unwrap()
            .q;
        inverse_output_case(robot.clone(), &pose, &wrench, CSG);
        forward_output_case(robot, &q, &wrench, CSG);
    }
}

/// Before any solve there is no output Jacobian.
#[test]
fn output_jacobian_needs_a_solution() {
    let ik = InverseSolver::new(robot_with(|_| {}));
    assert_eq!(
        ik.output_jacobian().unwrap_err(),
        pcr_fmu::SolveError::NoSolution
    );
}
