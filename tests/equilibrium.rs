//! Equilibrium invariants on every solution (IK and FK; several poses,
//! loads and platform masses; both `legacy_bcs` values):
//! `Σ f_leg + W = 0`, the platform moment balance, `m_i(L) = 0`,
//! `p_i(L) = p_e + R_e C_i`, the U-joint carries no moment about its axes,
//! and the motor torque is the crank balance of `model.md`.
//!
//! Bound 1e-9 (N, N·m, m): the solver accepts a residual max-norm ≤ 1e-10,
//! and the invariants are sums of at most six residual-sized terms plus
//! rounding (forces ~10 N × 1e-16), so 1e-9 holds with margin and a missing
//! term (e.g. `p_e × W` ≈ 1e-1 N·m, or the U-joint error ≈ 4e-4 N·m) fails.

mod common;

use common::{robot_with, test_poses, test_wrenches};
use nalgebra::Vector3;
use pcr_fmu::model::rotation::ry;
use pcr_fmu::rod::Rod;
use pcr_fmu::solver::equilibrium_error;
use pcr_fmu::{ForwardSolver, InverseSolver, Robot, Solution, Wrench, LEGS};

const TOL: f64 = 1e-9;

/// Every invariant of one solution of `robot` under `wrench`.
fn check(robot: &Robot, sol: &Solution, wrench: &Wrench, residual: &[f64; 42], what: &str) {
    let legacy = robot.params().expect("PACOMA parameters").legacy_bcs;
    let w = robot.total_force(wrench);

    // The solver's own residual at the solution is within tolerance.
    let rmax = residual.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    assert!(
        rmax <= robot.params().expect("PACOMA parameters").tolerance,
        "{what}: residual {rmax:e} above tolerance"
    );
    // m_i(L) = 0 and tip on its joint, from the solver's rod tips.
    for i in 0..LEGS {
        for k in 0..6 {
            assert!(
                residual[6 * i + k].abs() < TOL,
                "{what}: leg {i} row {k} (p(L) - s or m(L)) = {:e}",
                residual[6 * i + k]
            );
        }
    }

    // Σ f_leg + W = 0 and the moment balance, by the crate's checker.
    let (ef, em) = equilibrium_error(robot, sol, wrench);
    assert!(ef < TOL, "{what}: force balance {ef:e} N");
    // Own moment balance, with the legacy choice about p_e × W.
    let mut moment = wrench.moment;
    if !legacy {
        moment += sol.pose.position.cross(&w);
    }
    let mut force = w;
    for i in 0..LEGS {
        let s = robot.joint_world(i, &sol.pose);
        moment += s.cross(&sol.f_leg[i]);
        force += sol.f_leg[i];
    }
    assert!(force.amax() < TOL, "{what}: Σ f_leg + W = {force:?}");
    assert!(moment.amax() < TOL, "{what}: moment balance {moment:?}");
    if legacy {
        // The legacy model leaves out p_e × W, so the corrected balance (the
        // crate's checker) is off by exactly that.
        let miss = sol.pose.position.cross(&w).amax();
        assert!(
            (em - miss).abs() < TOL,
            "{what}: legacy moment error {em:e} vs |p_e × W| {miss:e}"
        );
    } else {
        assert!(em < TOL, "{what}: moment balance {em:e} N·m");
    }

    // Independent integration of each rod from the reported base state.
    for (i, lv) in sol.legs().iter().enumerate() {
        let rod = Rod::of_leg(robot, i)
            .with_steps(sol.quality.rod_steps)
            .with_length(lv.rod_length(robot, i));
        let base = lv.base_state(robot, i);
        assert_eq!(base.n, sol.base_force[i]);
        assert!((base.m - sol.base_moment[i]).amax() < 1e-15);
        let tip = rod.integrate(&base);
        let gap = (tip.p - robot.joint_world(i, &sol.pose)).amax();
        assert!(gap < TOL, "{what}: leg {i} tip off its joint by {gap:e} m");
        assert!(tip.m.amax() < TOL, "{what}: leg {i} m(L) = {:?}", tip.m);
        let df = (-tip.n - sol.f_leg[i]).amax();
        assert!(df < 1e-12, "{what}: leg {i} f_leg ≠ -n(L) by {df:e} N");

        // U-joint: no moment about a1 = Rm e_y and a2 = Rm Ry(q2) e_x
        // (exact model); legacy: the moment is (0, 0, mz).
        let m0 = sol.base_moment[i];
        let rm = robot.motor_rot[i];
        if legacy {
            assert!(m0.x.abs() < 1e-15 && m0.y.abs() < 1e-15, "{what}: {m0:?}");
        } else {
            let a1 = rm * Vector3::y();
            let a2 = rm * ry(sol.q_u[i][0]) * Vector3::x();
            assert!(m0.dot(&a1).abs() < 1e-15, "{what}: leg {i} m0·a1");
            assert!(m0.dot(&a2).abs() < 1e-15, "{what}: leg {i} m0·a2");
        }

        // Motor torque = crank balance about the motor axis.
        let arm = robot.crank_tip(i, sol.q[i]) - robot.motor_pos[i];
        let tau = -robot
            .motor_axis(i)
            .dot(&(arm.cross(&sol.base_force[i]) + m0));
        assert!((tau - sol.tau[i]).abs() < 1e-12, "{what}: leg {i} tau");
    }
}

#[test]
fn equilibrium_holds_on_every_solution() {
    let mut count = 0;
    for legacy in [false, true] {
        for mass in [0.0, 0.5] {
            let robot = robot_with(|p| {
                p.legacy_bcs = legacy;
                p.platform_mass = mass;
            });
            let mut ik = InverseSolver::new(robot.clone());
            let mut fk = ForwardSolver::new(robot.clone());
            for wrench in test_wrenches() {
                for (k, pose) in test_poses().iter().enumerate() {
                    let what = format!("legacy={legacy}, m_e={mass}, pose {k}, {wrench:?}");
                    let s = *ik.solve(pose, &wrench).expect("IK converges");
                    let r = ik.residual(&s.unknowns, &wrench);
                    check(&robot, &s, &wrench, &r, &format!("IK {what}"));
                    let f = *fk.solve(&s.q, &wrench).expect("FK converges");
                    let r = fk.residual(&f.unknowns, &wrench);
                    check(&robot, &f, &wrench, &r, &format!("FK {what}"));
                    count += 2;
                }
            }
        }
    }
    assert_eq!(count, 2 * 2 * 2 * 4 * 5);
}

/// The legacy switch changes the answer by the documented amount (model.md:
/// "q1 by about 2e-5 rad" at the check pose): the invariants above are not
/// satisfied trivially by one model for both settings.
#[test]
fn legacy_and_exact_boundary_conditions_differ() {
    let pose = test_poses()[2];
    let wrench = Wrench::default();
    let q = |legacy: bool| {
        let robot = robot_with(|p| p.legacy_bcs = legacy);
        InverseSolver::new(robot).solve(&pose, &wrench).unwrap().q
    };
    let (a, b) = (q(false), q(true));
    let d = common::max_abs_diff(&a, &b);
    assert!(d > 5e-6 && d < 1e-4, "max |dq| = {d:e}");
}
