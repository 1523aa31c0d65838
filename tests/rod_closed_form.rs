//! Closed-form reference cases of one Cosserat rod (`pcr_fmu::rod`):
//! pure end moment (circular arc), stress-free precurved rod (arc of radius
//! 1/kappa), large-deflection cantilever against the published elastica
//! values, Euler buckling of a pinned-pinned rod, and step convergence.
//!
//! Error budget: the rod is integrated by a fixed-step scheme of order
//! p ≥ 4 (Dormand–Prince 8: p = 8), so the global error
//! in the tip state is about `C (κ h)^p L ≤ C (κ h)^4 L` for a rod of
//! curvature κ and step `h = L / steps` with κ h < 1 (C of order 0.01–1).
//! Each tolerance below is the order-4 estimate for the chosen step count,
//! with margin, so it holds for any such integrator, unless another error
//! (rounding of published digits) dominates.

mod common;

use std::f64::consts::PI;

use common::{rot, rotation_angle_between};
use nalgebra::{Matrix3, Vector3};
use pcr_fmu::model::rotation::{rx, ry, rz};
use pcr_fmu::rod::{Rod, RodState, RodTangent};
use pcr_fmu::{Robot, RobotParams};

/// Bending stiffness used by the unit-scale cases, N·m².
const EI: f64 = 2.0;
/// Torsional stiffness used by the unit-scale cases, N·m².
const GJ: f64 = 1.5;

fn state(p: Vector3<f64>, r: Matrix3<f64>, n: Vector3<f64>, m: Vector3<f64>) -> RodState {
    RodState { p, r, n, m }
}

/// A weightless rod of length `len` with bending stiffness `EI`, torsion
/// `GJ`, precurvature `kappa` and shear/extension compliance `kse_inv`.
fn unit_rod(kse_inv: f64, kappa: f64, len: f64, steps: u32) -> Rod {
    Rod::new(
        Vector3::repeat(kse_inv),
        Vector3::new(1.0 / EI, 1.0 / EI, 1.0 / GJ),
        Vector3::new(kappa, 0.0, 0.0),
        Vector3::zeros(),
        len,
        steps,
    )
}

/// Check that the rod from `base` with constant curvature `k` about its local
/// axis `Rx` (bend = "x") or `Ry` (bend = "y") is the circular arc of radius
/// 1/k: tip position, tip rotation, and every centre-line point on the
/// circle and in the arc plane. Returns the largest errors (m, rad).
fn check_arc(rod: &Rod, base: &RodState, k: f64, about_y: bool) -> (f64, f64) {
    let len = rod.length();
    let (pts, tip) = rod.centerline(base);
    let r0 = base.r;
    // Arc in the base frame: bending about x turns e_z towards -e_y, bending
    // about y turns it towards +e_x.
    let local = |s: f64| {
        let (sn, cs) = (k * s).sin_cos();
        if about_y {
            Vector3::new((1.0 - cs) / k, 0.0, sn / k)
        } else {
            Vector3::new(0.0, (cs - 1.0) / k, sn / k)
        }
    };
    let tip_rot = if about_y {
        r0 * ry(k * len)
    } else {
        r0 * rx(k * len)
    };
    let centre_local = if about_y {
        Vector3::new(1.0 / k, 0.0, 0.0)
    } else {
        Vector3::new(0.0, -1.0 / k, 0.0)
    };
    let centre = base.p + r0 * centre_local;
    let normal = if about_y {
        r0.column(1).into_owned()
    } else {
        r0.column(0).into_owned()
    };
    let p_err = (tip.p - (base.p + r0 * local(len))).norm();
    let r_err = rotation_angle_between(&tip.r, &tip_rot);
    let mut circle_err: f64 = 0.0;
    for (j, p) in pts.iter().enumerate() {
        let s = len * j as f64 / (pts.len() - 1) as f64;
        circle_err = circle_err.max(((p - centre).norm() - 1.0 / k).abs());
        circle_err = circle_err.max((p - base.p).dot(&normal).abs());
        circle_err = circle_err.max((p - (base.p + r0 * local(s))).norm());
    }
    (p_err.max(circle_err), r_err)
}

/// (a) Straight rod, no weight, pure end moment: n = 0, so m is constant
/// along the rod and equals the base moment M; the rod bends into an arc of
/// radius EI / M. Both bending axes, from a generic base frame.
#[test]
fn pure_end_moment_bends_into_circular_arc() {
    // steps = 100, κ L = M L / EI = 0.65: (κ h)^4 L ≈ 2e-12; bound 1e-10.
    let rod = unit_rod(1e-3, 0.0, 1.0, 100);
    let r0 = rot(0.3, -0.2, 0.5);
    let p0 = Vector3::new(0.1, -0.2, 0.3);
    let moment = 1.3;
    let k = moment / EI;
    for about_y in [false, true] {
        let axis = if about_y { 1 } else { 0 };
        let m = r0.column(axis) * moment;
        let base = state(p0, r0, Vector3::zeros(), m);
        let (p_err, r_err) = check_arc(&rod, &base, k, about_y);
        eprintln!("end moment arc: {p_err:.2e} m, {r_err:.2e} rad");
        assert!(
            p_err < 1e-10,
            "about_y={about_y}: position error {p_err:e} m"
        );
        assert!(
            r_err < 1e-10,
            "about_y={about_y}: rotation error {r_err:e} rad"
        );
        // The radius really is EI / M: a rod twice as stiff bends half as much.
        let stiff = Rod::new(
            Vector3::repeat(1e-3),
            Vector3::new(0.5 / EI, 0.5 / EI, 1.0 / GJ),
            Vector3::zeros(),
            Vector3::zeros(),
            1.0,
            100,
        );
        let (p2, r2) = check_arc(&stiff, &base, k / 2.0, about_y);
        assert!(
            p2 < 1e-10 && r2 < 1e-10,
            "stiffer rod: {p2:e} m, {r2:e} rad"
        );
        // Constant moment along the rod (n = 0 ⇒ m' = 0).
        let tip = rod.integrate(&base);
        assert!((tip.m - m).norm() < 1e-14, "tip moment {:?}", tip.m);
    }
}

/// (a') Pure twist: a moment along the rod axis leaves the rod straight and
/// turns the tip by M L / GJ about its axis.
#[test]
fn pure_torque_twists_straight_rod() {
    let rod = unit_rod(1e-3, 0.0, 1.0, 50);
    let r0 = rot(-0.4, 0.25, 1.0);
    let torque = 0.9;
    let base = state(
        Vector3::zeros(),
        r0,
        Vector3::zeros(),
        r0.column(2) * torque,
    );
    let tip = rod.integrate(&base);
    let p_err = (tip.p - r0.column(2).into_owned()).norm();
    let r_err = rotation_angle_between(&tip.r, &(r0 * rz(torque / GJ)));
    // Exact for any step count up to the order-4 phase error ((0.6/50)^5 ≈ 2e-10
    // per unit of rotation) and rounding.
    assert!(p_err < 1e-12, "position error {p_err:e} m");
    assert!(r_err < 1e-9, "rotation error {r_err:e} rad");
}

/// (b) Precurved, stress-free rod (n = m = 0): an arc of radius 1/kappa.
/// The PACOMA rod at its default step count, and a finer run.
#[test]
fn precurved_stress_free_rod_is_arc_of_radius_one_over_kappa() {
    let robot = Robot::new(RobotParams {
        gravity: [0.0; 3],
        ..RobotParams::default()
    })
    .unwrap();
    let kappa = robot.params().expect("PACOMA parameters").precurvature;
    let r0 = rot(0.1, 0.7, -0.3);
    let base = state(
        Vector3::new(0.2, 0.0, 0.05),
        r0,
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let rod = Rod::of_leg(&robot, 0);
    let steps = robot
        .params()
        .expect("PACOMA parameters")
        .initial_rod_steps();
    // κ L = 1.77 rad. At the default step count the bound is 1e-8, the
    // accuracy the crate promises for the robot solution (observed: 9.7e-9 m
    // / 8.6e-9 rad with 32 RK4 steps, 4.5e-12 m / 6.4e-13 rad with 4 DP8
    // steps). 16× finer: (κ h)^4 is 65536× smaller, bound 1e-12.
    let (p_err, r_err) = check_arc(&rod, &base, kappa, false);
    eprintln!("stress-free arc, {steps} steps: {p_err:.2e} m, {r_err:.2e} rad");
    assert!(
        p_err < 1e-8,
        "{steps} steps: position error {p_err:e} m (bound 1e-8)"
    );
    assert!(
        r_err < 1e-8,
        "{steps} steps: rotation error {r_err:e} rad (bound 1e-8)"
    );
    let fine = rod.with_steps(16 * steps);
    let (p_err, r_err) = check_arc(&fine, &base, kappa, false);
    assert!(p_err < 1e-12, "fine: position error {p_err:e} m");
    assert!(r_err < 1e-12, "fine: rotation error {r_err:e} rad");
    // Chord length and chord direction (model.md "starting guess").
    let tip = fine.integrate(&base);
    let chord = tip.p - base.p;
    assert!((chord.norm() - robot.chord_length(0)).abs() < 1e-12);
    let dir =
        r0 * rx(0.5 * kappa * robot.params().expect("PACOMA parameters").rod_length) * Vector3::z();
    assert!((chord.normalize() - dir).norm() < 1e-12);
}

/// Shooting for a cantilever (base clamped at the origin, axis e_z) with a
/// fixed tip force `n` (world): find the base moment m0 with m(L) = 0 by
/// Newton on the 3-vector m0, using the rod's forward sensitivities.
fn cantilever(rod: &Rod, n: Vector3<f64>) -> RodState {
    let mut m0 = Vector3::zeros();
    for _ in 0..30 {
        let base = state(Vector3::zeros(), Matrix3::identity(), n, m0);
        let mut dirs: [RodTangent; 3] = std::array::from_fn(|k| RodTangent {
            dm: Vector3::ith(k, 1.0),
            ..RodTangent::default()
        });
        let tip = rod.integrate_with_tangents(&base, &mut dirs);
        if tip.m.norm() < 1e-14 {
            return tip;
        }
        let jac = Matrix3::from_columns(&[dirs[0].dm, dirs[1].dm, dirs[2].dm]);
        m0 -= jac.lu().solve(&tip.m).expect("regular shooting Jacobian");
    }
    panic!("cantilever shooting did not converge");
}

/// (c) Large-deflection cantilever against the published elastica values
/// (Bisshopp & Drucker 1945; Timoshenko & Gere): PL²/EI = 1 gives tip
/// deflection 0.30172 L, axial shortening 0.05643 L, tip angle 0.46135 rad.
#[test]
fn cantilever_matches_published_elastica() {
    let len = 0.8;
    let p = EI / (len * len); // P L² / EI = 1
                              // Shear/extension compliance 1e-12 1/N: strains ~ 3e-12, invisible
                              // next to the 5 published digits (inextensible elastica).
    let rod = unit_rod(1e-12, 0.0, len, 400);
    let tip = cantilever(&rod, Vector3::new(0.0, -p, 0.0));
    let deflection = -tip.p.y / len;
    let shortening = (len - tip.p.z) / len;
    let angle = rotation_angle_between(&tip.r, &Matrix3::identity());
    eprintln!("elastica: deflection {deflection:.7}, shortening {shortening:.7}, angle {angle:.7}");
    // Published to 5 decimals: rounding ≤ 5e-6. Order ≥ 4, 400 steps at
    // curvature ≤ PL/EI = 1.25 1/m: (κ h)^4 ≈ 4e-12, negligible. Bound 6e-6.
    assert!(
        (deflection - 0.30172).abs() < 6e-6,
        "deflection {deflection}"
    );
    assert!(
        (shortening - 0.05643).abs() < 6e-6,
        "shortening {shortening}"
    );
    assert!((angle - 0.46135).abs() < 6e-6, "tip angle {angle}");
    // The deformation stays in the plane of load and rod, about e_x.
    assert!(tip.p.x.abs() < 1e-14);
    assert!((tip.r * Vector3::x() - Vector3::x()).norm() < 1e-14);
}

/// Tip lateral offset `p_y(L)` of a pinned-pinned rod under axial
/// compression `p` (N) as a function of the base angle `theta0` (rad): the
/// base is a pin (m(0) = 0) at the origin, the rod turned by `Rx(theta0)`,
/// the tip force (0, 0, -p) along the line of the pins. With m(0) = 0,
/// m(L) = -(p(L) - p(0)) × n, so `p_y(L) = 0` is also `m(L) = 0`.
fn tip_offset(rod: &Rod, p: f64, theta0: f64) -> RodState {
    rod.integrate(&state(
        Vector3::zeros(),
        rx(theta0),
        Vector3::new(0.0, 0.0, -p),
        Vector3::zeros(),
    ))
}

/// Bisection for the root of `f` in `[a, b]` (f(a), f(b) of opposite sign).
fn bisect(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) < 0.0, "no sign change on [{a}, {b}]");
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if (f(c) > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
        if (b - a).abs() < 1e-14 * b.abs().max(1.0) {
            break;
        }
    }
    0.5 * (a + b)
}

/// Complete elliptic integral of the first kind K(k) by the AGM.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        a = an;
        b = bn;
    }
    PI / (2.0 * a)
}

/// Linearised critical load of the extensible, shearable (Reissner) rod of
/// this model: θ'' = -(P/EI)(1 + P (1/GA - 1/EA)) θ, so the first pinned
/// mode appears at P (1 + P (1/GA - 1/EA)) = π² EI / L².
fn reissner_critical_load(ga: f64, ea: f64, len: f64) -> f64 {
    let pe = PI * PI * EI / (len * len);
    let c = 1.0 / ga - 1.0 / ea;
    if c.abs() < 1e-300 {
        pe
    } else {
        (-1.0 + (1.0 + 4.0 * c * pe).sqrt()) / (2.0 * c)
    }
}

/// (d) Euler buckling of a pinned-pinned rod: the critical load (sign change
/// of the linearised shooting map θ0 ↦ p_y(L) / θ0) is π² EI / L² within
/// 1e-3 (stiff rod), and matches the extensible formula within 1e-7 for
/// a rod soft in shear and extension (where it is 10 % below Euler).
#[test]
fn euler_buckling_load_of_pinned_pinned_rod() {
    let len = 1.0;
    let euler = PI * PI * EI / (len * len);
    for (ga, ea) in [(1e9, 1e9), (100.0, 300.0)] {
        let rod = Rod::new(
            Vector3::new(1.0 / ga, 1.0 / ga, 1.0 / ea),
            Vector3::new(1.0 / EI, 1.0 / EI, 1.0 / GJ),
            Vector3::zeros(),
            Vector3::zeros(),
            len,
            200,
        );
        // θ0 = 1e-7: the map is linear to (1e-7)^2 relative.
        let slope = |p: f64| tip_offset(&rod, p, 1e-7).p.y / 1e-7;
        let p_cr = bisect(0.5 * euler, 1.5 * euler, slope);
        let want = reissner_critical_load(ga, ea, len);
        eprintln!("buckling GA={ga}: P_cr {p_cr:.10} formula {want:.10} Euler {euler:.10}");
        // Order ≥ 4, 200 steps, k h = π/200: relative error of the zero of sin(kL)
        // ≈ (π/200)^4 / 30 ≈ 2e-9. Bound 1e-7.
        assert!(
            ((p_cr - want) / want).abs() < 1e-7,
            "GA={ga}, EA={ea}: P_cr {p_cr} vs extensible formula {want}"
        );
        if ga > 1e6 {
            assert!(
                ((p_cr - euler) / euler).abs() < 1e-3,
                "P_cr {p_cr} vs Euler {euler}"
            );
        } else {
            assert!(
                ((p_cr - euler) / euler).abs() > 0.03,
                "soft rod must show the extensibility correction: {p_cr} vs {euler}"
            );
        }
    }
}

/// (d') Below the critical load the straight rod is the only nearby
/// solution (θ0 ↦ p_y(L) strictly monotonic on |θ0| ≤ 1 rad); above it a
/// buckled branch exists, with θ0 ≠ 0, p_y(L) = 0, m(L) = 0, and its
/// amplitude is that of the inextensible elastica, L √(P/EI) = 2 K(sin(θ0/2)).
#[test]
fn buckled_branch_exists_only_above_critical_load() {
    let len = 1.0;
    let euler = PI * PI * EI / (len * len);
    let rod = unit_rod(1e-10, 0.0, len, 400);

    let below = 0.9 * euler;
    let offsets: Vec<f64> = (-100..=100)
        .map(|j| tip_offset(&rod, below, f64::from(j) * 0.01).p.y)
        .collect();
    for w in offsets.windows(2) {
        assert!(
            w[1] < w[0],
            "not monotonic below P_cr: {} then {}",
            w[0],
            w[1]
        );
    }

    let above = 1.1 * euler;
    let theta = bisect(0.05, 1.5, |t| tip_offset(&rod, above, t).p.y);
    let tip = tip_offset(&rod, above, theta);
    eprintln!("buckled θ0 = {theta:.12}");
    assert!(theta > 0.5, "buckled base angle {theta}");
    assert!(tip.p.y.abs() < 1e-12 && tip.p.x.abs() < 1e-15);
    assert!(tip.m.norm() < 1e-10, "m(L) = {:?}", tip.m);
    // The rod is really bent: the tip moves towards the base.
    assert!(tip.p.z < 0.95 * len, "tip z {}", tip.p.z);
    // Elastica amplitude. Order ≥ 4, 400 steps, curvature ≤ 2 1/m: ~1e-11;
    // compliance 1e-10: ~1e-9. Bound 1e-7 rad.
    let want = bisect(0.05, 3.0, |t| {
        2.0 * elliptic_k((t / 2.0).sin()) - len * (above / EI).sqrt()
    });
    assert!(
        (theta - want).abs() < 1e-7,
        "θ0 = {theta} vs elastica {want}"
    );
}

/// (e) Convergence in the step count: the PACOMA rod under loads of the
/// size the robot sees (n ~ 5 N, m ~ 0.1 N·m), at the default step count, vs
/// a 16× finer run. The bound is the accuracy the crate promises for the
/// robot (1e-8 m, 1e-8 rad); the moment is compared relative to the lever
/// |n| L (1e-8 m × |n|).
// Measured, worst case: 32 RK4 steps vs 512: tip position 2.06e-8 m,
// rotation 2.94e-8 rad, moment/|n| 1.99e-8 m (failed, so the integrator was
// changed); 4 Dormand-Prince 8 steps vs 64: 1.13e-9 m, 1.17e-9 rad,
// 1.07e-9 m.
#[test]
fn rod_tip_converges_with_default_steps() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let steps = robot
        .params()
        .expect("PACOMA parameters")
        .initial_rod_steps();
    let coarse = Rod::of_leg(&robot, 0);
    let fine = coarse.with_steps(16 * steps);
    let cases = [
        (
            Vector3::new(0.3, -0.8, -4.0),
            Vector3::new(0.02, 0.05, -0.01),
        ),
        (Vector3::new(-2.0, 1.0, 6.0), Vector3::new(-0.1, 0.03, 0.02)),
        (Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0)),
    ];
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (n, m) in cases {
        let base = state(Vector3::new(0.1, 0.2, 0.0), rot(0.3, 0.2, -0.4), n, m);
        let a = coarse.integrate(&base);
        let b = fine.integrate(&base);
        let dp = (a.p - b.p).norm();
        let dr = rotation_angle_between(&a.r, &b.r);
        let dm = (a.m - b.m).norm() / n.norm().max(1.0);
        eprintln!(
            "rod convergence n={:?}: dp {dp:.2e} m, dR {dr:.2e} rad, dm/|n| {dm:.2e} m",
            n.as_slice()
        );
        worst = (worst.0.max(dp), worst.1.max(dr), worst.2.max(dm));
        assert_eq!(a.n, b.n, "n(L) = n(0) - f L is exact");
    }
    let (dp, dr, dm) = worst;
    assert!(
        dp < 1e-8 && dr < 1e-8 && dm < 1e-8,
        "{steps} vs {} steps: tip position {dp:e} m, rotation {dr:e} rad, moment/|n| {dm:e} m (bound 1e-8)",
        16 * steps
    );
}

/// Order of the integrator: doubling the step count from the default divides
/// the tip error (against 64× the default) by at least 10 (16 for order 4,
/// more for a higher order), unless the error is already at rounding level.
#[test]
fn rod_integrator_is_at_least_fourth_order() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let steps = robot
        .params()
        .expect("PACOMA parameters")
        .initial_rod_steps();
    let rod = Rod::of_leg(&robot, 0);
    let base = state(
        Vector3::new(0.1, 0.2, 0.0),
        rot(0.3, 0.2, -0.4),
        Vector3::new(-2.0, 1.0, 6.0),
        Vector3::new(-0.1, 0.03, 0.02),
    );
    let reference = rod.with_steps(64 * steps).integrate(&base);
    let err = |n: u32| {
        let t = rod.with_steps(n).integrate(&base);
        (t.p - reference.p)
            .norm()
            .max(rotation_angle_between(&t.r, &reference.r))
    };
    let (e1, e2) = (err(steps), err(2 * steps));
    eprintln!(
        "tip error: {steps} steps {e1:.3e}, {} steps {e2:.3e}",
        2 * steps
    );
    assert!(e1 > 0.0 && e1 < 1e-6, "error at default steps {e1:e}");
    assert!(
        e2 < 1e-13 || e1 / e2 > 10.0,
        "halving the step divides the error by only {}",
        e1 / e2
    );
}
