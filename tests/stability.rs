//! Elastic stability with the motors held (`docs/model.md`, "Stability"):
//! reference cases from physics and an independent finite-difference
//! stiffness.

mod common;

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use pcr_fmu::model::rotation::exp_so3;
use pcr_fmu::rod::{HeldTip, Rod, RodState, RodTangent};
use pcr_fmu::solver::Stability;
use pcr_fmu::{ForwardSolver, InverseSolver, Pose, Robot, RobotParams, Wrench, LEGS};

fn home_q(robot: &Robot) -> [f64; LEGS] {
    let mut ik = InverseSolver::new(robot.clone());
    ik.solve(&Pose::home(), &Wrench::default()).unwrap().q
}

fn load_z(fz: f64) -> Wrench {
    Wrench::new(Vector3::new(0.0, 0.0, fz), Vector3::zeros())
}

/// FK at the home motor angles under a vertical load `fz` (N), walked there
/// from zero load in 5 N increments so the symmetric branch is followed.
fn fk_under(robot: &Robot, fz: f64) -> pcr_fmu::Solution {
    let q = home_q(robot);
    let mut fk = ForwardSolver::new(robot.clone());
    let n = (fz.abs() / 5.0).ceil().max(1.0) as usize;
    for k in 1..=n {
        fk.solve(&q, &load_z(fz * k as f64 / n as f64)).unwrap();
    }
    *fk.last().unwrap()
}

fn stability(sol: &pcr_fmu::Solution) -> Stability {
    sol.quality.stability.expect("the stability check is on")
}

#[test]
fn home_pose_is_stable_with_a_positive_definite_symmetric_stiffness() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let mut ik = InverseSolver::new(robot);
    let sol = ik.solve(&Pose::home(), &Wrench::default()).unwrap();
    let st = stability(sol);
    assert!(st.stable, "home: {st:?}");
    assert!(st.margin > 50.0, "margin {}", st.margin);
    let k = st.stiffness;
    let asym = (k - k.transpose()).amax() / k.amax();
    assert!(asym < 1e-6, "K not symmetric: {asym:e}\n{k}");
    // axial stiffness: the rods in parallel, about 2 kN/m (docs/studies.md)
    assert!((1500.0..2500.0).contains(&k[(2, 2)]), "k_z = {}", k[(2, 2)]);
    assert!(st.conjugate_points.iter().all(Option::is_none));
}

#[test]
fn vertical_load_45_n_is_stable_and_55_n_is_not() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let at45 = stability(&fk_under(&robot, -45.0));
    let at55 = stability(&fk_under(&robot, -55.0));
    assert!(at45.stable && at45.margin > 0.0, "45 N: {at45:?}");
    assert!(!at55.stable && at55.margin < 0.0, "55 N: {at55:?}");
}

#[test]
fn twisted_pose_is_stable_at_70_deg_and_unstable_at_85_deg() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let mut ik = InverseSolver::new(robot);
    let mut at = |deg: f64| {
        let yaw = deg.to_radians();
        let pose = Pose::from_rpy(Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, 0.0, yaw));
        stability(ik.solve(&pose, &Wrench::default()).unwrap())
    };
    let s70 = at(70.0);
    let s85 = at(85.0);
    assert!(s70.stable, "70 deg: {s70:?}");
    assert!(!s85.stable, "85 deg: {s85:?}");
}

/// Compliance `d(p, θ)/d(F, M)` by central differences of forward solves,
/// then `K` = its inverse: independent of the Schur-complement stiffness.
fn fd_stiffness(q: &[f64; LEGS], w: &Wrench, start: &ForwardSolver) -> Matrix6<f64> {
    let h = [0.05, 0.05, 0.05, 0.005, 0.005, 0.005];
    let mut c = Matrix6::zeros();
    let pose_at = |dw: &Vector6<f64>| {
        let mut fk = start.clone();
        let wp = Wrench::new(
            w.force + dw.fixed_rows::<3>(0),
            w.moment + dw.fixed_rows::<3>(3),
        );
        fk.solve(q, &wp).unwrap().pose
    };
    let base = pose_at(&Vector6::zeros());
    for (j, &hj) in h.iter().enumerate() {
        let e = Vector6::ith(j, hj);
        let plus = pose_at(&e);
        let minus = pose_at(&-e);
        let dp = (plus.position - minus.position) / (2.0 * hj);
        let rel = |r: &Matrix3<f64>| {
            let d = r * base.rotation.transpose();
            Vector3::new(
                d[(2, 1)] - d[(1, 2)],
                d[(0, 2)] - d[(2, 0)],
                d[(1, 0)] - d[(0, 1)],
            ) * 0.5
        };
        let dth = (rel(&plus.rotation) - rel(&minus.rotation)) / (2.0 * hj);
        c.fixed_view_mut::<3, 1>(0, j).copy_from(&dp);
        c.fixed_view_mut::<3, 1>(3, j).copy_from(&dth);
    }
    c.try_inverse().expect("compliance invertible")
}

/// The margin of a stiffness, by its definition on cases whose smallest
/// eigenvalue is known: a diagonal `K` whose rotational entries are so stiff
/// that a translational entry is the smallest, one with a negative
/// rotational entry, and the same with a skew-symmetric part added or
/// transposed (the margin is that of the symmetric part).
#[test]
fn the_margin_of_a_stiffness_is_the_smallest_eigenvalue_of_its_symmetric_part() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let stiff = Matrix6::from_diagonal(&Vector6::new(300.0, 200.0, 500.0, 1e9, 1e9, 1e9));
    let margin = |k: &Matrix6<f64>| Stability::margin_of(&robot, k);
    assert!((margin(&stiff) - 200.0).abs() < 1e-6, "{}", margin(&stiff));
    let mut soft = stiff;
    soft[(4, 4)] = -1.0;
    assert!(margin(&soft) < 0.0, "{}", margin(&soft));
    let mut skew = Matrix6::zeros();
    for (i, j, v) in [(0, 1, 40.0), (2, 4, 7e3), (3, 5, 2e6)] {
        skew[(i, j)] = v;
        skew[(j, i)] = -v;
    }
    for k in [stiff, soft] {
        for other in [k + skew, k.transpose(), (k - skew).transpose()] {
            assert!(
                (margin(&other) - margin(&k)).abs() <= 1e-9 * margin(&k).abs(),
                "{} vs {}",
                margin(&other),
                margin(&k)
            );
        }
    }
    assert!(margin(&Matrix6::from_element(f64::NAN)).is_nan());
}

#[test]
fn stiffness_matches_finite_differences_of_forward_solves() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let q = home_q(&robot);
    for fz in [0.0, -30.0] {
        let w = load_z(fz);
        let mut fk = ForwardSolver::new(robot.clone());
        for k in 1..=6 {
            fk.solve(&q, &load_z(fz * k as f64 / 6.0)).unwrap();
        }
        let k = stability(fk.last().unwrap()).stiffness;
        let k_fd = fd_stiffness(&q, &w, &fk);
        let err = (k - k_fd).amax() / k.amax();
        assert!(
            err < 1e-4,
            "Fz = {fz}: |K - K_fd| / |K| = {err:e}\nK = {k}\nK_fd = {k_fd}"
        );
    }
}

#[test]
fn stability_flag_crossing_agrees_with_the_eigenvalue_crossing() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let q = home_q(&robot);
    // the flag, by bisection on the load
    let (mut lo, mut hi): (f64, f64) = (-45.0, -55.0);
    while (hi - lo).abs() > 0.05 {
        let mid = 0.5 * (lo + hi);
        if fk_under(&robot, mid).quality.stability.unwrap().stable {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let flag_crossing = 0.5 * (lo + hi);
    // the smallest eigenvalue of a finite-difference K, interpolated
    let eig = |fz: f64| {
        let mut fk = ForwardSolver::new(robot.clone());
        let n = (fz.abs() / 5.0).ceil() as usize;
        for k in 1..=n {
            fk.solve(&q, &load_z(fz * k as f64 / n as f64)).unwrap();
        }
        Stability::margin_of(&robot, &fd_stiffness(&q, &load_z(fz), &fk))
    };
    let (f1, f2) = (-47.0, -51.0);
    let (e1, e2) = (eig(f1), eig(f2));
    assert!(e1 > 0.0 && e2 < 0.0, "eigenvalues {e1}, {e2}");
    let eig_crossing = f1 + (f2 - f1) * e1 / (e1 - e2);
    assert!(
        (flag_crossing - eig_crossing).abs() < 0.5,
        "flag crossing {flag_crossing} N, eigenvalue crossing {eig_crossing} N"
    );
    // and near docs/studies.md's 49.2 N
    assert!(
        (flag_crossing + 49.2).abs() < 0.5,
        "crossing {flag_crossing}"
    );
}

/// A straight titanium column of 4 mm (kappa = 0) on a grid of `steps`, in
/// a leg's end conditions, with the six base tangents of those conditions.
struct Column {
    rod: Rod,
    dirs: [RodTangent; 6],
    /// Euler's pinned-pinned load `π² EI / L²`, N.
    euler: f64,
    /// Bending stiffness, N·m².
    ei: f64,
    /// Length, m.
    length: f64,
}

impl Column {
    fn new(steps: u32) -> Self {
        let (e, nu, r, l) = (110.3e9, 0.31, 0.002, 0.53);
        let g = e / (2.0 * (1.0 + nu));
        let a = std::f64::consts::PI * r * r;
        let i = std::f64::consts::PI * r.powi(4) / 4.0;
        let kse_inv = Vector3::new(1.0 / (g * a), 1.0 / (g * a), 1.0 / (e * a));
        let kbt_inv = Vector3::new(1.0 / (e * i), 1.0 / (e * i), 1.0 / (2.0 * g * i));
        let rod = Rod::new(
            kse_inv,
            kbt_inv,
            Vector3::zeros(),
            Vector3::zeros(),
            l,
            steps,
        );
        let z = Vector3::zeros();
        let dirs = [
            base_tangent(z, Vector3::x(), z),
            base_tangent(z, Vector3::y(), z),
            base_tangent(z, Vector3::z(), z),
            base_tangent(z, z, Vector3::z()),
            base_tangent(Vector3::y(), z, z),
            base_tangent(Vector3::x(), z, z),
        ];
        Self {
            rod,
            dirs,
            euler: std::f64::consts::PI.powi(2) * e * i / (l * l),
            ei: e * i,
            length: l,
        }
    }
}

/// A straight rod (kappa = 0) in a leg's end conditions: base point held
/// with the two universal-joint rotations free and torsion held, tip point
/// held with the ball joint free. It buckles at Euler's pinned-pinned load
/// `π² EI / L²`.
#[test]
fn straight_rod_buckles_at_the_euler_load() {
    let Column {
        rod,
        dirs,
        euler,
        ei,
        length: l,
    } = Column::new(16);
    let z = Vector3::zeros();
    let base = |p: f64| RodState {
        p: z,
        r: Matrix3::identity(),
        n: Vector3::new(0.0, 0.0, -p),
        m: z,
    };
    let reference = rod.jacobi_reference_sign(&base(0.0), &dirs, &HeldTip::BALL);
    let buckled = |p: f64| {
        let mut d = dirs;
        rod.integrate_with_stability(&base(p), &mut d, &HeldTip::BALL, reference)
            .conjugate_point
            .is_some()
    };
    assert!(!buckled(0.0) && !buckled(0.9 * euler) && buckled(1.1 * euler));
    let (mut lo, mut hi) = (0.9 * euler, 1.1 * euler);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if buckled(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let rel = (0.5 * (lo + hi) - euler).abs() / euler;
    assert!(
        rel < 1e-3,
        "critical load {} N vs Euler {euler} N",
        0.5 * (lo + hi)
    );
    // the conjugate point of a longer compression sits at π √(EI/P)
    let p = 2.0 * euler;
    let mut d = dirs;
    let s = rod
        .integrate_with_stability(&base(p), &mut d, &HeldTip::BALL, reference)
        .conjugate_point
        .unwrap();
    let expected = std::f64::consts::PI * (ei / p).sqrt();
    assert!(
        (s - expected).abs() < l / 16.0,
        "conjugate point {s} m, expected {expected} m"
    );
}

/// Six such columns at once, in the SIMD lanes, on a grid of 2 steps that
/// resolves none of the loaded ones: those are scanned together on the
/// finest grid any of them needs, and find the same conjugate points as
/// each alone on its own grid, at `π √(EI/P)`.
#[test]
fn six_columns_in_the_lanes_find_the_conjugate_points_of_each_alone() {
    use pcr_fmu::rod::Rods;
    let Column {
        rod,
        dirs,
        euler,
        ei,
        ..
    } = Column::new(2);
    let z = Vector3::zeros();
    let loads = [0.0, 0.5, 1.5, 4.0, 9.0, 30.0].map(|k| k * euler);
    let bases = loads.map(|p| RodState {
        p: z,
        r: Matrix3::identity(),
        n: Vector3::new(0.0, 0.0, -p),
        m: z,
    });
    let reference = rod.jacobi_reference_sign(&bases[0], &dirs, &HeldTip::BALL);
    let rods = Rods::same(rod);
    let mut six = [dirs; LEGS];
    let together = rods.integrate_six_with_stability(
        &bases,
        &mut six,
        &[HeldTip::BALL; LEGS],
        &[reference; LEGS],
    );
    for (k, p) in loads.iter().enumerate() {
        let mut d = dirs;
        let alone = rod.integrate_with_stability(&bases[k], &mut d, &HeldTip::BALL, reference);
        assert_eq!(together[k].tip, alone.tip, "load {p} N: the tips");
        assert_eq!(six[k], d, "load {p} N: the tip tangents");
        match (together[k].conjugate_point, alone.conjugate_point) {
            (None, None) => assert!(*p < euler, "load {p} N: no conjugate point"),
            (Some(s6), Some(s1)) => {
                let expected = std::f64::consts::PI * (ei / p).sqrt();
                let step = expected / 4.0;
                assert!(
                    (s6 - expected).abs() < step && (s6 - s1).abs() < step,
                    "load {p} N: {s6} m in the lanes, {s1} m alone, {expected} m expected"
                );
            }
            (s6, s1) => panic!("load {p} N: {s6:?} in the lanes, {s1:?} alone"),
        }
    }
}

/// The stable sign of the Jacobi determinant is the same for every state
/// of a leg (what lets the solver compute it once).
#[test]
fn reference_sign_is_the_same_for_every_leg_state() {
    let robot = Robot::new(RobotParams::default()).unwrap();
    let rod = Rod::of_leg(&robot, 0).with_steps(4);
    let mut ik = InverseSolver::new(robot.clone());
    let mut signs = Vec::new();
    for pose in common::test_poses() {
        for w in common::test_wrenches() {
            let sol = ik.solve(&pose, &w).unwrap();
            for (leg, v) in sol.legs().iter().enumerate() {
                let base = v.base_state(&robot, leg);
                let mut rotated = base;
                rotated.r = exp_so3(&Vector3::new(0.3, -0.2, 0.1)) * base.r;
                for b in [base, rotated] {
                    signs.push(rod.jacobi_reference_sign(
                        &b,
                        &leg_dirs(&robot, leg, v),
                        &HeldTip::BALL,
                    ));
                }
            }
        }
    }
    assert!(
        signs.iter().all(|s| *s == signs[0] && s.abs() == 1.0),
        "{signs:?}"
    );
}

/// A base tangent that turns the rod frame by `theta` (rod frame, rad) and
/// changes the base force by `dn` (N) and moment by `dm` (N·m), the base
/// held in place.
fn base_tangent(theta: Vector3<f64>, dn: Vector3<f64>, dm: Vector3<f64>) -> RodTangent {
    RodTangent {
        dp: Vector3::zeros(),
        theta,
        dn,
        dm,
    }
}

fn leg_dirs(robot: &Robot, leg: usize, v: &pcr_fmu::solver::LegVars) -> [RodTangent; 6] {
    let (s3, c3) = v.q3.sin_cos();
    let z = Vector3::zeros();
    [
        base_tangent(z, Vector3::x(), z),
        base_tangent(z, Vector3::y(), z),
        base_tangent(z, Vector3::z(), z),
        base_tangent(z, z, robot.base_moment_dir(leg, v.q2)),
        base_tangent(
            Vector3::new(0.0, c3, -s3),
            z,
            robot.base_moment_dir_dq2(leg, v.q2) * v.mz,
        ),
        base_tangent(Vector3::x(), z, z),
    ]
}

#[test]
fn legacy_bcs_report_the_symmetric_part() {
    let robot = common::robot_with(|p| p.legacy_bcs = true);
    let q = home_q(&robot);
    let mut fk = ForwardSolver::new(robot.clone());
    // unloaded, the legacy model is nearly the corrected one
    let legacy0 = stability(fk.solve(&q, &Wrench::default()).unwrap());
    let default0 = stability(&fk_under(&Robot::new(RobotParams::default()).unwrap(), 0.0));
    assert!(legacy0.stable);
    assert!((legacy0.margin - default0.margin).abs() < 0.01 * default0.margin);
    // loaded, K is nearly symmetric and the margin is its symmetric part's
    let w = Wrench::new(Vector3::new(3.0, -2.0, -10.0), Vector3::zeros());
    let st = stability(fk.solve(&q, &w).unwrap());
    let k = st.stiffness;
    assert!(
        (k - k.transpose()).amax() < 1e-2 * k.amax(),
        "legacy K\n{k}"
    );
    assert!(st.stable);
    let expected = Stability::margin_of(&robot, &k);
    assert!((st.margin - expected).abs() < 1e-9 * expected.abs().max(1.0));
}
