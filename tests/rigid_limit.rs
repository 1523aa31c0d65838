//! The rigid 6-RUS (`pcr_fmu::rigid`) on its own, and as the limit of the
//! continuum model: very stiff, straight, weightless rods are two-force
//! members, so the continuum IK must equal the rigid closed-form IK with
//! leg length L; and the stress-free precurved rod is exactly the chord leg.

mod common;

use common::{max_abs_diff, robot_with, rotation_angle_between, test_poses, test_wrenches};
use nalgebra::Vector3;
use pcr_fmu::rigid::RigidRobot;
use pcr_fmu::{InverseSolver, Robot, Wrench, LEGS};

/// Straight (kappa = 0), weightless (gravity 0) rods with E = 1e14 Pa
/// (900× titanium): axial compliance L / EA = 4e-10 m/N.
fn stiff_straight_weightless() -> Robot {
    robot_with(|p| {
        p.youngs_modulus = 1e14;
        p.precurvature = 0.0;
        p.gravity = [0.0; 3];
    })
}

/// Continuum IK = rigid IK (leg length L) within 1e-6 rad, under loads.
/// A straight rod carrying only an axial force is a solution of the rod
/// equations; the one difference from the rigid leg is its stretch
/// |n| L / EA ≤ 10 N × 4e-10 m/N = 4e-9 m, which moves the angles by
/// ≈ 4e-9 m / l1 ≈ 2e-8 rad. The leg forces then equal the rigid statics.
#[test]
fn stiff_straight_weightless_continuum_ik_equals_rigid_ik() {
    let robot = stiff_straight_weightless();
    let len = robot.params().expect("PACOMA parameters").rod_length;
    let rigid = RigidRobot::with_leg_length(&robot, len).unwrap();
    let mut ik = InverseSolver::new(robot.clone());
    for wrench in test_wrenches() {
        for (k, pose) in test_poses().iter().enumerate() {
            let sol = *ik.solve(pose, &wrench).expect("continuum IK converges");
            let angles = rigid.ik(pose).expect("rigid IK");
            let q_rigid = angles.map(|a| a.q1);
            let qu_rigid = angles.map(|a| [a.q2, a.q3]);
            let dq = max_abs_diff(&sol.q, &q_rigid);
            let dqu = max_abs_diff(sol.q_u.as_flattened(), qu_rigid.as_flattened());
            assert!(dq < 1e-6, "pose {k}, {wrench:?}: |dq| {dq:e} rad");
            assert!(dqu < 1e-6, "pose {k}, {wrench:?}: |dq_u| {dqu:e} rad");
            // Leg forces: rigid statics (forces along the legs). The stiff rod
            // carries bending moments of order EI × curvature error; a force
            // difference of 1e-6 N relative to 10 N is the same 1e-7 level.
            let st = rigid.statics(pose, &q_rigid, &wrench).expect("statics");
            for i in 0..LEGS {
                let df = (sol.f_leg[i] - st.f_leg[i]).amax();
                assert!(
                    df < 1e-6,
                    "pose {k}, {wrench:?}: leg {i} force differs by {df:e} N"
                );
            }
        }
    }
}

/// With the default titanium rods (still straight and weightless), the
/// load stretches the rods by |n| L / EA ≈ 10 N × 3.8e-7 m/N ≈ 4e-6 m and
/// moves the motor angles by several 1e-6 rad (measured 5.8e-6): the 1e-6
/// bound above needs the stiff rods, so it is not met for a trivial reason.
#[test]
fn default_stiffness_under_load_departs_from_rigid() {
    let robot = robot_with(|p| {
        p.precurvature = 0.0;
        p.gravity = [0.0; 3];
    });
    let rigid = RigidRobot::with_leg_length(
        &robot,
        robot.params().expect("PACOMA parameters").rod_length,
    )
    .unwrap();
    let pose = test_poses()[4];
    let wrench = test_wrenches()[3];
    let sol = *InverseSolver::new(robot).solve(&pose, &wrench).unwrap();
    let dq = max_abs_diff(&sol.q, &rigid.motor_angles(&pose).unwrap());
    assert!(dq > 2e-6, "|dq| = {dq:e}");
}

/// Rigid FK(rigid IK(pose)) = pose, and every leg has length L2 along the
/// direction (sin q2 cos q3, -sin q3, cos q2 cos q3) of the motor frame.
/// The rigid FK stops at a leg-length residual < 1e-13 m; the loop Jacobian
/// is well conditioned near the centre, so the pose is good to ~1e-12.
#[test]
fn rigid_fk_inverts_rigid_ik() {
    let robot = Robot::new(Default::default()).unwrap();
    for rigid in [
        RigidRobot::new(&robot),
        RigidRobot::with_leg_length(&robot, 0.5).unwrap(),
    ] {
        let l2 = rigid.leg_length();
        for (k, pose) in test_poses().iter().enumerate() {
            let angles = rigid.ik(pose).expect("rigid IK");
            let q = angles.map(|a| a.q1);
            let lo = (-20f64).to_radians();
            let hi = 90f64.to_radians();
            assert!(q.iter().all(|q| (lo..=hi).contains(q)), "limits: {q:?}");
            for (i, a) in angles.iter().enumerate() {
                let leg = robot.joint_world(i, pose) - robot.crank_tip(i, a.q1);
                assert!((leg.norm() - l2).abs() < 1e-12, "pose {k} leg {i} length");
                let dir = robot.motor_rot[i].transpose() * leg / l2;
                let (s2, c2) = a.q2.sin_cos();
                let (s3, c3) = a.q3.sin_cos();
                let want = Vector3::new(s2 * c3, -s3, c2 * c3);
                assert!((dir - want).amax() < 1e-12, "pose {k} leg {i} direction");
            }
            let back = rigid.fk(&q, &pcr_fmu::Pose::home()).expect("rigid FK");
            let dp = (back.position - pose.position).amax();
            let dr = rotation_angle_between(&back.rotation, &pose.rotation);
            assert!(dp < 1e-11 && dr < 1e-11, "pose {k}: {dp:e} m, {dr:e} rad");
        }
    }
}

/// Rigid statics: Σ f_leg + W = 0 and Σ s_i × f_leg_i + p_e × W + M = 0,
/// forces along the legs, torques from the crank balance. A 6×6 LU solve of
/// forces ~10 N: rounding ~1e-14; bound 1e-11.
#[test]
fn rigid_statics_balance_the_platform() {
    let robot = robot_with(|p| p.platform_mass = 0.4);
    let rigid = RigidRobot::new(&robot);
    for wrench in test_wrenches() {
        for (k, pose) in test_poses().iter().enumerate() {
            let q = rigid.motor_angles(pose).unwrap();
            let st = rigid.statics(pose, &q, &wrench).expect("statics");
            let w = robot.total_force(&wrench);
            let mut force = w;
            let mut moment = pose.position.cross(&w) + wrench.moment;
            for (i, &qi) in q.iter().enumerate() {
                let s = robot.joint_world(i, pose);
                let leg = (robot.crank_tip(i, qi) - s).normalize();
                force += st.f_leg[i];
                moment += s.cross(&st.f_leg[i]);
                assert!((st.f_leg[i] - leg * st.tension[i]).amax() < 1e-12);
                let arm = robot.crank_tip(i, qi) - robot.motor_pos[i];
                let tau = -robot.motor_axis(i).dot(&arm.cross(&(-st.f_leg[i])));
                assert!((tau - st.tau[i]).abs() < 1e-12);
            }
            assert!(force.amax() < 1e-11, "pose {k}, {wrench:?}: {force:?}");
            assert!(moment.amax() < 1e-11, "pose {k}, {wrench:?}: {moment:?}");
            // A load actually loads the legs.
            let t_max = st.tension.iter().fold(0.0f64, |a, t| a.max(t.abs()));
            assert_eq!(t_max > 0.1, w.norm() + wrench.moment.norm() > 0.0);
        }
    }
}

/// Without weight and load the stress-free precurved rod is an exact
/// continuum solution, and it is the chord leg of the default rigid model
/// (`model.md`): same q1 and q2, q3 turned back by kappa L / 2, no force.
/// With 128 steps the arc's discretisation error is ≤ 1e-8 m × (32/128)⁴
/// ≈ 4e-11 m for any integrator of order ≥ 4 (see `rod_closed_form.rs`),
/// ≈ 2e-10 rad over the crank l1 = 0.23 m; bound 1e-9 rad (and N).
#[test]
fn weightless_unloaded_continuum_is_the_chord_model() {
    let robot = robot_with(|p| {
        p.gravity = [0.0; 3];
        p.rod_steps = 128;
    });
    let rigid = RigidRobot::new(&robot);
    let half_arc = 0.5
        * robot.params().expect("PACOMA parameters").precurvature
        * robot.params().expect("PACOMA parameters").rod_length;
    let mut ik = InverseSolver::new(robot);
    for (k, pose) in test_poses().iter().enumerate() {
        let sol = *ik.solve(pose, &Wrench::default()).unwrap();
        let angles = rigid.ik(pose).unwrap();
        for (i, a) in angles.iter().enumerate() {
            assert!((sol.q[i] - a.q1).abs() < 1e-9, "pose {k} leg {i} q1");
            assert!((sol.q_u[i][0] - a.q2).abs() < 1e-9, "pose {k} leg {i} q2");
            assert!(
                (sol.q_u[i][1] - (a.q3 - half_arc)).abs() < 1e-9,
                "pose {k} leg {i} q3"
            );
            assert!(sol.f_leg[i].amax() < 1e-9, "pose {k} leg {i} force");
        }
    }
}

/// The default rigid chord model vs the continuum model at zero external
/// load: they differ only because the rods weigh 0.29 N each. A uniform
/// load w = rho A g on a rod of length L bends it by ~ w L⁴ / (8 EI) =
/// 3.9e-3 m, turning the crank by ~ 3.9e-3 / l1 = 1.7e-2 rad; the bound
/// is 3× that estimate. The difference is linear in the weight: halving
/// the density halves it (to within the 10 % of second-order effects).
#[test]
fn chord_model_vs_continuum_differs_by_rod_weight() {
    let dq_for = |rho_scale: f64| {
        let robot = robot_with(|p| p.density *= rho_scale);
        let rigid = RigidRobot::new(&robot);
        let mut ik = InverseSolver::new(robot.clone());
        let mut worst: f64 = 0.0;
        for pose in test_poses() {
            let sol = *ik.solve(&pose, &Wrench::default()).unwrap();
            let q = rigid.motor_angles(&pose).unwrap();
            worst = worst.max(max_abs_diff(&sol.q, &q));
        }
        worst
    };
    let full = dq_for(1.0);
    let half = dq_for(0.5);
    eprintln!("chord model vs continuum, zero load: {full:.3e} rad (half density {half:.3e})");
    let robot = Robot::new(Default::default()).unwrap();
    let p = robot.params().expect("PACOMA parameters");
    let w = robot.leg(0).rod_weight.norm();
    let estimate = w * p.rod_length.powi(4) * robot.leg(0).kbt_inv.x / 8.0 / p.crank_length;
    assert!(
        full < 3.0 * estimate,
        "{full:e} rad vs estimate {estimate:e}"
    );
    assert!(
        full > 0.05 * estimate,
        "{full:e} rad: weight has no effect?"
    );
    assert!((half / full - 0.5).abs() < 0.05, "ratio {}", half / full);
}
