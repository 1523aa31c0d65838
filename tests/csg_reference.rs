//! Checks of the independent CSG reference (`common/csg_reference.rs`)
//! against closed forms, the robots' symmetries and its own step
//! convergence. Each robot test prints its lengths (run with
//! `--nocapture`), so that other implementations can be compared with them.
//!
//! Error budget: RK4 with Richardson extrapolation has a global error of
//! O(h⁵); with the default 128 + 256 steps per rod the lengths of the CSG
//! robots move by under 1e-13 m when the steps are doubled. Cases whose exact
//! solution is a polynomial of degree ≤ 4 in s (straight rods, constant
//! force) are integrated exactly, so they are held to rounding (1e-12 m).

#[path = "common/csg_reference.rs"]
mod csg_reference;

use csg_reference::*;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn benchmark_start() -> Pose {
    Pose::new(Vector3::new(0.0, 0.02, 0.48), Matrix3::identity())
}

fn ik_example_pose() -> Pose {
    Pose::new(Vector3::new(0.0, 0.0, 0.4), rot_y(10.0 * DEG))
}

/// A pose off every symmetry of the hole pattern.
fn generic_pose() -> Pose {
    Pose::new(
        Vector3::new(0.012, -0.021, 0.46),
        rot_z(7.0 * DEG) * rot_y(-4.0 * DEG) * rot_x(6.0 * DEG),
    )
}

fn generic_wrench() -> Wrench {
    Wrench {
        force: Vector3::new(0.4, -0.3, -1.5),
        moment: Vector3::new(0.02, -0.015, 0.01),
    }
}

fn solve(robot: &CsgRobot, pose: &Pose, wrench: &Wrench) -> Solution {
    let s = inverse(robot, pose, wrench).unwrap_or_else(|e| panic!("reference: {e}"));
    assert!(s.residual < 1e-12, "residual {:e}", s.residual);
    s
}

fn print_lengths(label: &str, s: &Solution) {
    let l: Vec<String> = s.lengths.iter().map(|l| format!("{l:.15}")).collect();
    println!(
        "{label}: L = [{}] m (residual {:.1e}, {} iterations)",
        l.join(", "),
        s.residual,
        s.iterations
    );
}

fn straight_distances(robot: &CsgRobot, pose: &Pose) -> [f64; 6] {
    std::array::from_fn(|i| {
        let leg = &robot.legs[i];
        (pose.position + pose.rotation * leg.tip_position - leg.base_position).norm()
    })
}

fn rod_state(n: Vector3<f64>, m: Vector3<f64>) -> RodState {
    RodState {
        p: Vector3::zeros(),
        r: Matrix3::identity(),
        n,
        m,
    }
}

// ---- one rod ----

#[test]
fn a_pure_end_moment_bends_the_rod_into_a_circular_arc() {
    let rod = CsgRobot::benchmark().legs[0].rod;
    let length = 0.4;
    let kappa = 1.0 / length; // one radian of arc
    let moment = kappa * rod.kbt().x;
    let end = integrate(
        &rod,
        &Vector3::zeros(),
        &rod_state(Vector3::zeros(), Vector3::new(moment, 0.0, 0.0)),
        length,
        Settings::default().steps,
    );
    let a = kappa * length;
    let arc = Vector3::new(0.0, (a.cos() - 1.0) / kappa, a.sin() / kappa);
    assert!((end.p - arc).norm() < 1e-13, "{:e}", (end.p - arc).norm());
    assert!((end.r - rot_x(a)).norm() < 1e-13);
    assert!((end.m - Vector3::new(moment, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn an_axial_load_and_the_rod_weight_stretch_a_vertical_rod_as_in_closed_form() {
    let robot = CsgRobot::ik_example();
    let rod = robot.legs[0].rod;
    let (ea, w) = (rod.kse().z, -rod.weight_per_length(&robot.gravity).z);
    let length = 0.4;
    // n_z(s) = T + w s (n' = −ρ A g), p_z(L) = L + (T L + w L² / 2) / EA.
    for tension in [-w * length, 0.0, 50.0, -20.0] {
        let end = integrate(
            &rod,
            &robot.gravity,
            &rod_state(Vector3::new(0.0, 0.0, tension), Vector3::zeros()),
            length,
            8,
        );
        let z = length + (tension * length + w * length * length / 2.0) / ea;
        assert!(
            (end.p - Vector3::new(0.0, 0.0, z)).norm() < 1e-15,
            "T = {tension}"
        );
        assert!((end.n.z - (tension + w * length)).abs() < 1e-12);
        assert!((end.r - Matrix3::identity()).norm() < 1e-15);
    }
}

/// Tip deflection and slope of a cantilever under a small transverse tip
/// force P, by fixed-point iteration on the base moment m(0) = (p(L) − p(0)) × P
/// (so that m(L) = 0).
fn cantilever(rod: &Rod, length: f64, force: f64) -> (f64, f64) {
    let n = Vector3::new(force, 0.0, 0.0);
    let mut m = Vector3::zeros();
    let mut end = rod_state(n, m);
    for _ in 0..50 {
        end = integrate(rod, &Vector3::zeros(), &rod_state(n, m), length, 64);
        m = end.p.cross(&n);
    }
    assert!(
        end.m.norm() < 1e-15 * force.abs().max(1.0),
        "{:e}",
        end.m.norm()
    );
    (end.p.x, end.r[(0, 2)].asin())
}

#[test]
fn a_small_tip_force_deflects_a_cantilever_as_timoshenko_predicts() {
    let rod = CsgRobot::benchmark().legs[0].rod;
    let (ei, ga) = (rod.kbt().x, rod.kse().x);
    // Stubby: shear is 0.8 % of the deflection, nonlinearity ~1e-12 of it.
    // Slender: nonlinearity ~(δ/L)² ~ 1e-5 of it.
    for (length, force, tol) in [(0.01, 1e-3, 1e-9), (0.3, 1e-3, 1e-4)] {
        let (deflection, slope) = cantilever(&rod, length, force);
        let bending = force * length.powi(3) / (3.0 * ei);
        let shear = force * length / ga;
        let expected = bending + shear;
        let rel = (deflection - expected).abs() / expected;
        assert!(
            rel < tol,
            "L = {length}: deflection {deflection:e}, expected {expected:e}"
        );
        let expected_slope = force * length.powi(2) / (2.0 * ei);
        let rel_slope = (slope - expected_slope).abs() / expected_slope;
        assert!(
            rel_slope < tol,
            "L = {length}: slope {slope:e} vs {expected_slope:e}"
        );
    }
}

// ---- robots ----

#[test]
fn the_presets_have_the_published_hole_pattern_and_unknown_counts() {
    let base = [-10.0, 10.0, 110.0, 130.0, 230.0, 250.0];
    let platform = [-50.0, 50.0, 70.0, 170.0, 190.0, 290.0];
    for i in 0..6 {
        assert!((base_hole_angle(i) / DEG - base[i]).abs() < 1e-12);
        assert!((platform_hole_angle(i) / DEG - platform[i]).abs() < 1e-12);
    }
    let robot = CsgRobot::benchmark();
    assert_eq!(robot.unknowns(), 36);
    assert_eq!(robot.all_clamped().unknowns(), 42);
    let mixed = robot.with_joints(BaseJoint::PrismaticFreeTwist, TipJoint::Clamped);
    assert_eq!(mixed.unknowns(), 42);
    let g = robot.legs[0].rod.shear_modulus;
    assert!((g - 207e9 / 2.61).abs() < 1e-3);
}

/// The robot with every rod along its straight chord to the platform at
/// `pose`: hole and tip frames with z along the chord.
fn straight_legged(mut robot: CsgRobot, pose: &Pose) -> CsgRobot {
    for leg in &mut robot.legs {
        let chord = pose.position + pose.rotation * leg.tip_position - leg.base_position;
        let frame = nalgebra::Rotation3::rotation_between(&Vector3::z(), &chord)
            .expect("chord not along −z")
            .into_inner();
        leg.base_rotation = frame;
        leg.tip_rotation = pose.rotation.transpose() * frame;
    }
    robot
}

#[test]
fn straight_legs_carry_the_rigid_stewart_platforms_axial_forces() {
    // Straight rods along their chords under axial forces c_i alone satisfy
    // every boundary condition: Σ c_i d_i = W, Σ p_i × c_i d_i = p_e × W + M,
    // and each rod is stretched to its chord: L_i (1 + c_i / EA) = |chord_i|.
    let pose = generic_pose();
    let wrench = generic_wrench();
    let mut weighted = CsgRobot::benchmark();
    weighted.gravity = Vector3::new(0.0, 0.0, -9.81);
    weighted.platform_mass = 2.0;
    for (robot, label) in [
        (CsgRobot::benchmark(), "free twist"),
        (CsgRobot::benchmark().all_clamped(), "clamped"),
        (weighted, "platform mass"),
    ] {
        let robot = straight_legged(robot, &pose);
        let w = wrench.force + robot.gravity * robot.platform_mass;
        let rhs = Vector6::from_iterator(
            w.iter()
                .copied()
                .chain((pose.position.cross(&w) + wrench.moment).iter().copied()),
        );
        let mut a = Matrix6::zeros();
        let mut chords = [0.0; 6];
        for (i, leg) in robot.legs.iter().enumerate() {
            let tip = pose.position + pose.rotation * leg.tip_position;
            let chord = tip - leg.base_position;
            chords[i] = chord.norm();
            let d = chord / chords[i];
            a.fixed_view_mut::<3, 1>(0, i).copy_from(&d);
            a.fixed_view_mut::<3, 1>(3, i).copy_from(&tip.cross(&d));
        }
        let c = a.lu().solve(&rhs).expect("non-singular legs");
        let s = solve(&robot, &pose, &wrench);
        let ea = robot.legs[0].rod.kse().z;
        for i in 0..6 {
            let expected = chords[i] / (1.0 + c[i] / ea);
            assert!(
                (s.lengths[i] - expected).abs() < 1e-12,
                "{label}, leg {i}: {} vs {expected}",
                s.lengths[i]
            );
            // The axial load is visible: it moves L by c L / EA ≫ 1e-12.
            assert!((chords[i] - expected).abs() > 1e-7, "{label}, leg {i}");
        }
    }
}

#[test]
fn csg_benchmark_start_pose() {
    // With R_e = I, no load and no weight, the point reflection through
    // p_e / 2 maps leg i (reversed) onto leg i + 3: L_i = L_{i+3}.
    let robot = CsgRobot::benchmark();
    let pose = benchmark_start();
    let s = solve(&robot, &pose, &Wrench::default());
    print_lengths("csg_benchmark at (0, 0.02, 0.48), R_e = I", &s);
    for i in 0..3 {
        assert!(
            (s.lengths[i] - s.lengths[i + 3]).abs() < 1e-12,
            "legs {i}, {}",
            i + 3
        );
    }
    // Each rod is an S between parallel end tangents, offset δ sideways over
    // a height h: a little longer than its chord, by about 0.1 δ² / h.
    let d = straight_distances(&robot, &pose);
    for (i, leg) in robot.legs.iter().enumerate() {
        let offset = pose.position + leg.tip_position - leg.base_position;
        let excess = 0.1 * (offset.x.powi(2) + offset.y.powi(2)) / offset.z;
        let actual = s.lengths[i] - d[i];
        assert!(
            actual > 0.5 * excess && actual < 2.0 * excess,
            "leg {i}: L − d = {actual:e}, estimate {excess:e}"
        );
    }
    // Clamping every joint adds no twist here (the tangent's path on the
    // sphere retraces itself, so it encloses no area), and the clamped
    // robot's 42 unknowns give the same lengths.
    let clamped = solve(&robot.all_clamped(), &pose, &Wrench::default());
    print_lengths("csg_benchmark, all prismatic/clamped, same pose", &clamped);
    for i in 0..6 {
        assert!((clamped.lengths[i] - s.lengths[i]).abs() < 1e-12, "leg {i}");
        let twist = clamped.base_moments[i].dot(&robot.legs[i].base_rotation.column(2));
        assert!(twist.abs() < 1e-12, "leg {i}: twisting moment {twist:e}");
    }
}

#[test]
fn csg_ik_example_pose() {
    // The pose lies in the xz-plane, a mirror plane of the hole pattern:
    // legs (0, 1), (2, 5), (3, 4) mirror each other.
    let robot = CsgRobot::ik_example();
    let pose = ik_example_pose();
    for (robot, label) in [
        (robot, "csg_ik at (0, 0, 0.4), R_e = Ry(10°)"),
        (
            robot.all_clamped(),
            "csg_ik, all prismatic/clamped, same pose",
        ),
    ] {
        let s = solve(&robot, &pose, &Wrench::default());
        print_lengths(label, &s);
        for (a, b) in [(0, 1), (2, 5), (3, 4)] {
            assert!(
                (s.lengths[a] - s.lengths[b]).abs() < 1e-12,
                "{label}: legs {a}, {b}"
            );
        }
        check_solution(&robot, &pose, &Wrench::default(), &s);
    }
}

/// Checks a solution's boundary conditions from its states, and its tip
/// states by integrating its base states again with other steps.
fn check_solution(robot: &CsgRobot, pose: &Pose, wrench: &Wrench, s: &Solution) {
    let w = wrench.force + robot.gravity * robot.platform_mass;
    let mut force = -w;
    let mut moment = -(pose.position.cross(&w) + wrench.moment);
    for (i, (leg, tip)) in robot.legs.iter().zip(&s.tips).enumerate() {
        let start = RodState {
            p: leg.base_position,
            r: leg.base_rotation * rot_z(s.twists[i]),
            n: s.base_forces[i],
            m: s.base_moments[i],
        };
        let again = integrate(&leg.rod, &robot.gravity, &start, s.lengths[i], 200);
        assert!((again.p - tip.p).norm() < 1e-12, "leg {i}");
        // Rounding of the sums of 600 steps, relative to |n| (up to 11 N here).
        let scale = 1.0 + tip.n.norm();
        assert!((again.n - tip.n).norm() < 1e-12 * scale, "leg {i}");
        let target = pose.position + pose.rotation * leg.tip_position;
        assert!((tip.p - target).norm() < 1e-12, "leg {i}");
        let frame = pose.rotation * leg.tip_rotation;
        let tangent_error = (tip.r.column(2) - frame.column(2)).norm();
        assert!(tangent_error < 1e-12, "leg {i}: tangent {tangent_error:e}");
        if leg.tip == TipJoint::Clamped {
            assert!((tip.r - frame).norm() < 1e-11, "leg {i}: frame");
        } else {
            assert!(tip.m.dot(&tip.r.column(2)).abs() < 1e-12, "leg {i}: twist");
        }
        if leg.base == BaseJoint::PrismaticFreeTwist {
            let axis = leg.base_rotation.column(2);
            assert!(s.base_moments[i].dot(&axis).abs() < 1e-15, "leg {i}");
        }
        force += tip.n;
        moment += tip.p.cross(&tip.n) + tip.m;
    }
    assert!(force.norm() < 1e-12 && moment.norm() < 1e-12);
}

#[test]
fn every_joint_combination_solves_under_load() {
    let pose = generic_pose();
    let wrench = generic_wrench();
    for base in [BaseJoint::Prismatic, BaseJoint::PrismaticFreeTwist] {
        for tip in [TipJoint::Clamped, TipJoint::ClampedFreeTwist] {
            for robot in [CsgRobot::benchmark(), CsgRobot::ik_example()] {
                let robot = robot.with_joints(base, tip);
                let s = solve(&robot, &pose, &wrench);
                check_solution(&robot, &pose, &wrench, &s);
            }
        }
    }
    let s = solve(&CsgRobot::benchmark(), &pose, &wrench);
    print_lengths("csg_benchmark at the generic pose and wrench", &s);
    let s = solve(&CsgRobot::benchmark().all_clamped(), &pose, &wrench);
    print_lengths("csg_benchmark, all clamped, generic pose and wrench", &s);
}

#[test]
fn a_turn_of_120_degrees_about_z_moves_each_leg_two_places_on() {
    let q = rot_z(120.0 * DEG);
    let pose = generic_pose();
    let wrench = generic_wrench();
    let turned = Pose::new(q * pose.position, q * pose.rotation * q.transpose());
    let turned_wrench = Wrench {
        force: q * wrench.force,
        moment: q * wrench.moment,
    };
    for robot in [CsgRobot::ik_example(), CsgRobot::ik_example().all_clamped()] {
        let a = solve(&robot, &pose, &wrench);
        let b = solve(&robot, &turned, &turned_wrench);
        for i in 0..6 {
            let j = (i + 2) % 6;
            assert!((a.lengths[i] - b.lengths[j]).abs() < 1e-12, "legs {i}, {j}");
        }
    }
}

#[test]
fn the_mirror_y_to_minus_y_swaps_the_legs_in_pairs() {
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let pose = generic_pose();
    let wrench = generic_wrench();
    let mirrored = Pose::new(mirror * pose.position, mirror * pose.rotation * mirror);
    // A force is a vector, a moment an axial vector: M ↦ det(S) S M.
    let mirrored_wrench = Wrench {
        force: mirror * wrench.force,
        moment: -(mirror * wrench.moment),
    };
    let partner = [1, 0, 5, 4, 3, 2];
    for robot in [CsgRobot::ik_example(), CsgRobot::benchmark().all_clamped()] {
        let a = solve(&robot, &pose, &wrench);
        let b = solve(&robot, &mirrored, &mirrored_wrench);
        for (i, &j) in partner.iter().enumerate() {
            assert!((a.lengths[i] - b.lengths[j]).abs() < 1e-12, "legs {i}, {j}");
        }
    }
}

#[test]
fn doubling_the_steps_moves_the_lengths_by_less_than_1e_11() {
    let coarse = Settings::default();
    let fine = Settings {
        steps: 2 * coarse.steps,
        ..coarse
    };
    for (robot, pose) in [
        (CsgRobot::benchmark(), benchmark_start()),
        (CsgRobot::ik_example(), ik_example_pose()),
        (CsgRobot::ik_example().all_clamped(), generic_pose()),
    ] {
        let wrench = Wrench::default();
        let a = inverse_with(&robot, &pose, &wrench, &coarse, None).expect("coarse");
        let b = inverse_with(&robot, &pose, &wrench, &fine, Some(&a.unknowns)).expect("fine");
        for i in 0..6 {
            let change = (a.lengths[i] - b.lengths[i]).abs();
            assert!(change < 1e-11, "leg {i}: {change:e}");
        }
    }
}

#[test]
fn a_guess_of_the_wrong_size_is_refused() {
    let robot = CsgRobot::benchmark();
    let err = inverse_with(
        &robot,
        &benchmark_start(),
        &Wrench::default(),
        &Settings::default(),
        Some(&[0.0; 3]),
    )
    .unwrap_err();
    assert!(err.contains("3 unknowns"), "{err}");
}
