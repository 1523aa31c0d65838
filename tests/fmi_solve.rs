//! Solving through the FMU: forward/inverse round trip, agreement with the
//! library, lazy solves, unreachable poses, side-by-side instances, threads.

mod fmi_common;

use fmi_common::*;
use nalgebra::Vector3;
use pcr_fmu::fmi::Model;
use pcr_fmu::{InverseSolver, Pose, Robot, RobotParams, Wrench};

const Q: [&str; 6] = ["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"];
const POSE: [&str; 6] = ["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"];

fn helix(k: usize) -> [f64; 6] {
    let s = k as f64 * 0.05;
    [
        0.02 * s.cos() - 0.02,
        0.02 * s.sin(),
        0.5 - 0.002 * s,
        0.02 * s.sin(),
        0.0,
        0.01 * s,
    ]
}

#[test]
fn inverse_then_forward_gives_the_pose_back() {
    let inv = Fmu::new(Model::Inverse);
    let fwd = Fmu::new(Model::Forward);
    assert_eq!(inv.init(), OK);
    assert_eq!(fwd.init(), OK);
    for k in 0..20 {
        let t = k as f64 * 0.01;
        let pose = helix(k);
        assert_eq!(inv.set_real(&POSE, &pose), OK);
        assert_eq!(inv.step(t, 0.01), OK);
        let (_, q) = inv.get_real(&Q);
        assert_eq!(fwd.set_real(&Q, &q), OK);
        assert_eq!(fwd.step(t, 0.01), OK);
        let (s, back) = fwd.get_real(&POSE);
        assert_eq!(s, OK);
        for (a, b) in back.iter().zip(pose) {
            assert!((a - b).abs() < 1e-8, "step {k}: {back:?} vs {pose:?}");
        }
    }
}

#[test]
fn outputs_equal_the_library_bit_for_bit() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let mut lib = InverseSolver::new(Robot::new(RobotParams::default()).unwrap());
    let w = Wrench::new(Vector3::new(0.5, 0.0, -3.0), Vector3::new(0.0, 0.1, 0.0));
    lib.solve(&Pose::home(), &Wrench::default()).unwrap();
    let pose = helix(3);
    let want = *lib
        .solve(
            &Pose::from_rpy(
                Vector3::new(pose[0], pose[1], pose[2]),
                Vector3::new(pose[3], pose[4], pose[5]),
            ),
            &w,
        )
        .unwrap();
    assert_eq!(f.set_real(&POSE, &pose), OK);
    assert_eq!(f.set_real(&["F[1]", "F[3]", "M[2]"], &[0.5, -3.0, 0.1]), OK);
    let (s, v) = f.get_real(&["q[1]", "q[6]", "tau[2]", "f_leg[3,2]", "q_u[4,2]"]);
    assert_eq!(s, OK);
    assert_eq!(
        v,
        vec![
            want.q[0],
            want.q[5],
            want.tau[1],
            want.f_leg[2].y,
            want.q_u[3][1]
        ]
    );
}

/// The parameter `accuracy` reaches the solver: along a loaded path every
/// error estimate is at most the accuracy asked for (the default's is not),
/// and the outputs are the library's with the same `accuracy`, bit for bit.
#[test]
fn the_accuracy_parameter_bounds_the_error_estimate_of_every_step() {
    const ACCURACY: f64 = 1e-11;
    let fine = Fmu::new(Model::Inverse);
    let plain = Fmu::new(Model::Inverse);
    assert_eq!(fine.set_real(&["accuracy"], &[ACCURACY]), OK);
    assert_eq!(fine.init(), OK);
    assert_eq!(plain.init(), OK);
    let params = RobotParams {
        accuracy: ACCURACY,
        ..RobotParams::default()
    };
    let mut lib = InverseSolver::new(Robot::new(params).unwrap());
    lib.solve(&Pose::home(), &Wrench::default()).unwrap();
    let w = Wrench::new(Vector3::new(2.0, 0.0, -5.0), Vector3::zeros());
    let mut default_above = 0;
    for k in 1..=6 {
        let pose = helix(k);
        let want = *lib
            .solve(
                &Pose::from_rpy(
                    Vector3::new(pose[0], pose[1], pose[2]),
                    Vector3::new(pose[3], pose[4], pose[5]),
                ),
                &w,
            )
            .unwrap();
        for f in [&fine, &plain] {
            assert_eq!(f.set_real(&POSE, &pose), OK);
            assert_eq!(f.set_real(&["F[1]", "F[3]"], &[2.0, -5.0]), OK);
        }
        let (s, v) = fine.get_real(&["error_estimate", "q[1]", "q[4]"]);
        assert_eq!(s, OK);
        assert!(v[0] <= ACCURACY, "step {k}: error estimate {:e}", v[0]);
        assert_eq!(v, vec![want.quality.error_estimate, want.q[0], want.q[3]]);
        let (_, e) = plain.get_real(&["error_estimate"]);
        default_above += usize::from(e[0] > ACCURACY);
    }
    assert!(
        default_above > 0,
        "the default meets 1e-11 too: nothing tested"
    );
}

#[test]
fn a_read_after_set_solves_once_and_reflects_the_new_inputs() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let (_, q0) = f.get_real(&["q[1]"]);
    assert_eq!(f.set_real(&["p[3]"], &[0.47]), OK);
    let (_, it1) = f.get_int("iterations");
    assert!(it1 > 0);
    let (_, q1) = f.get_real(&["q[1]"]);
    assert_ne!(q0, q1);
    // Same inputs again: no new solve, outputs identical.
    assert_eq!(f.set_real(&["p[3]"], &[0.47]), OK);
    assert_eq!(f.get_real(&["q[1]"]).1, q1);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.get_real(&["q[1]"]).1, q1);
}

fn unreachable_case(continue_on_failure: bool) {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.set_bool("continue_on_failure", continue_on_failure), OK);
    assert_eq!(f.init(), OK);
    assert_eq!(f.set_real(&["p[3]"], &[0.48]), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    let all = f.real_outputs();
    let (_, good) = f.get_real_vr(&all);
    // Far out of reach: rods are 0.53 m, cranks 0.23 m.
    assert_eq!(f.set_real(&["p[3]"], &[1.6]), OK);
    let expect = if continue_on_failure {
        WARNING
    } else {
        DISCARD
    };
    assert_eq!(f.step(0.1, 0.1), expect);
    assert!(f.logged(expect, "solve failed"), "{:?}", f.lines());
    assert!(f.lines().iter().any(|l| l.message.contains("residual")));
    let (s, held) = f.get_real_vr(&all);
    assert_eq!(s, OK);
    assert_eq!(held, good);
    assert_eq!(f.get_bool("converged"), (OK, false));
    let mut terminated = 0;
    let mut last = 0.0;
    // SAFETY: live instance, writable outs.
    unsafe {
        use pcr_fmu::fmi::fmi2::cs::*;
        assert_eq!(fmi2GetBooleanStatus(f.c, 3, &mut terminated), OK);
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut last), OK);
    }
    if continue_on_failure {
        assert_eq!((terminated, last), (0, 0.2));
        // The next reachable pose recovers.
        assert_eq!(f.set_real(&["p[3]"], &[0.49]), OK);
        assert_eq!(f.step(0.2, 0.1), OK);
        assert_eq!(f.get_bool("converged"), (OK, true));
    } else {
        assert_eq!((terminated, last), (1, 0.1));
        // stepFailed: no more steps; outputs are readable.
        assert_eq!(f.step(0.1, 0.1), ERROR);
    }
}

#[test]
fn an_unreachable_pose_discards_and_keeps_the_last_outputs() {
    unreachable_case(false);
}

#[test]
fn with_continue_on_failure_an_unreachable_pose_warns_and_recovers() {
    unreachable_case(true);
}

#[test]
fn a_read_that_fails_warns_and_the_next_reachable_input_recovers() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let (_, q0) = f.get_real(&Q);
    assert_eq!(f.set_real(&["p[3]"], &[1.6]), OK);
    assert_eq!(f.get_real(&Q), (WARNING, q0.clone()));
    assert_eq!(f.get_bool("converged"), (OK, false));
    assert_eq!(f.set_real(&["p[3]"], &[0.49]), OK);
    let (s, q1) = f.get_real(&Q);
    assert_eq!(s, OK);
    assert_ne!(q1, q0);
    assert_eq!(f.get_bool("converged"), (OK, true));
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn two_instances_with_different_parameters_side_by_side() {
    let a = Fmu::new(Model::Forward);
    let b = Fmu::new(Model::Forward);
    assert_eq!(b.set_real(&["m_platform", "E"], &[0.5, 100e9]), OK);
    assert_eq!(b.set_bool("legacy_bcs", true), OK);
    assert_eq!(a.init(), OK);
    assert_eq!(b.init(), OK);
    let (_, pa) = a.get_real(&["p[3]"]);
    let (_, pb) = b.get_real(&["p[3]"]);
    assert!(pa[0] - pb[0] > 1e-4, "{pa:?} {pb:?}");
    // Interleaved use does not mix them up.
    let (_, pa2) = a.get_real(&["p[3]"]);
    assert_eq!(pa, pa2);
    let (_, m) = b.get_real(&["m_platform"]);
    assert_eq!(m, vec![0.5]);
    assert_eq!(a.get_real(&["m_platform"]).1, vec![0.0]);
}

fn trajectory(model: Model, steps: usize) -> Vec<u64> {
    let f = Fmu::new(model);
    assert_eq!(f.init(), OK);
    let all = f.real_outputs();
    let mut bits = Vec::new();
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        match model {
            Model::Inverse => assert_eq!(f.set_real(&POSE, &helix(k)), OK),
            Model::Forward => {
                let dq = 0.01 * (k as f64 * 0.1).sin();
                let q: Vec<f64> = pcr_fmu::fmi::HOME_Q
                    .iter()
                    .enumerate()
                    .map(|(i, q)| q + dq * (i as f64 - 2.5))
                    .collect();
                assert_eq!(f.set_real(&Q, &q), OK);
            }
            Model::Wrench => unreachable!("the kinetostatics models only"),
        }
        assert_eq!(f.set_real(&["F[3]"], &[-(k as f64) * 0.1]), OK);
        assert_eq!(f.step(t, 1e-3), OK);
        bits.extend(f.get_real_vr(&all).1.iter().map(|v| v.to_bits()));
    }
    bits
}

#[test]
fn eight_threads_give_the_single_threaded_results_bit_for_bit() {
    let reference: Vec<Vec<u64>> = Model::ALL.iter().map(|m| trajectory(*m, 15)).collect();
    let handles: Vec<_> = (0..8)
        .map(|i| std::thread::spawn(move || (i % 2, trajectory(Model::ALL[i % 2], 15))))
        .collect();
    for h in handles {
        let (m, bits) = h.join().unwrap();
        assert!(bits == reference[m], "thread result differs for model {m}");
    }
}
