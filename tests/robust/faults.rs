//! Solver faults through the C ABI, in both FMUs:
//! unreachable poses, loads beyond buckling, motor angles far outside the
//! limits, whole-workspace jumps in one step. Each either converges (then
//! the equilibrium meets the tolerance) or gives `fmi2Discard` /
//! `converged = false` with the last good outputs kept bit for bit; the next
//! good input recovers, in the three ways an importer gets there: master
//! rollback (`fmi2SetFMUstate` after the discard), `continue_on_failure`,
//! and a read that triggered the failed solve.

use crate::abi;
use crate::fmu::{bits, max_rel, motion_starts, Fmu, Status};
use crate::md::Model;

const H: f64 = 0.01;

/// What to do to the instance.
struct Fault {
    name: &'static str,
    model: Model,
    /// Motion inputs (PcrInverse p, rpy; PcrForward q), or None to keep.
    motion: Option<Vec<f64>>,
    /// External load F (N), M (N.m), or None to keep.
    load: Option<[f64; 6]>,
}

fn pose(p: [f64; 3], rpy: [f64; 3]) -> Option<Vec<f64>> {
    Some(p.iter().chain(&rpy).copied().collect())
}

fn faults() -> Vec<Fault> {
    use Model::*;
    let q = |v: [f64; 6]| Some(v.to_vec());
    vec![
        Fault {
            name: "pose 2 m above the base",
            model: Inverse,
            motion: pose([0.0, 0.0, 2.0], [0.0; 3]),
            load: None,
        },
        Fault {
            name: "pose 1 m sideways",
            model: Inverse,
            motion: pose([1.0, 0.0, 0.5], [0.0; 3]),
            load: None,
        },
        Fault {
            name: "yaw of 2.5 rad",
            model: Inverse,
            motion: pose([0.0, 0.0, 0.5], [0.0, 0.0, 2.5]),
            load: None,
        },
        Fault {
            name: "5 kN down (beyond buckling)",
            model: Inverse,
            motion: None,
            load: Some([0.0, 0.0, -5000.0, 0.0, 0.0, 0.0]),
        },
        Fault {
            name: "500 N.m about z",
            model: Inverse,
            motion: None,
            load: Some([0.0, 0.0, 0.0, 0.0, 0.0, 500.0]),
        },
        Fault {
            name: "workspace jump",
            model: Inverse,
            motion: pose([0.1, -0.1, 0.42], [0.25, -0.25, 0.4]),
            load: None,
        },
        Fault {
            name: "q = 3 rad (far above 90 deg)",
            model: Forward,
            motion: q([3.0; 6]),
            load: None,
        },
        Fault {
            name: "q = -2.5 rad (far below -20 deg)",
            model: Forward,
            motion: q([-2.5; 6]),
            load: None,
        },
        Fault {
            name: "alternating 1.5 / -0.3 rad",
            model: Forward,
            motion: q([1.5, -0.3, 1.5, -0.3, 1.5, -0.3]),
            load: None,
        },
        Fault {
            name: "5 kN down (beyond buckling)",
            model: Forward,
            motion: None,
            load: Some([0.0, 0.0, -5000.0, 0.0, 0.0, 0.0]),
        },
        Fault {
            name: "jump of all motors to 1.3 rad",
            model: Forward,
            motion: q([1.3; 6]),
            load: None,
        },
    ]
}

const LOADS: [&str; 6] = ["F[1]", "F[2]", "F[3]", "M[1]", "M[2]", "M[3]"];

fn apply(f: &mut Fmu, fault: &Fault) {
    if let Some(m) = &fault.motion {
        let s = f.set_motion(m);
        // PcrForward warns about motor angles outside the limits
        assert!(s.ok_or_warning(), "{}: set inputs {s:?}", fault.name);
    }
    if let Some(l) = &fault.load {
        f.set_real(&LOADS, l).expect_ok("set load");
    }
}

/// The good input after the fault: close to the start values, no load.
fn good(model: Model) -> Vec<f64> {
    motion_starts(model)
        .iter()
        .enumerate()
        .map(|(j, x)| x + 0.01 * (1.0 + j as f64 * 0.1))
        .collect()
}

fn set_good(f: &mut Fmu) {
    let g = good(f.model);
    f.set_motion(&g).expect_ok("good motion");
    f.set_real(&LOADS, &[0.0; 6]).expect_ok("no load");
}

/// Outputs of a fresh instance: initialized, one step, the good input, one step.
fn fresh_good(model: Model) -> Vec<f64> {
    let mut f = Fmu::initialized(model);
    f.step(H).expect_ok("fresh step");
    set_good(&mut f);
    f.step(H).expect_ok("fresh good step");
    f.outputs().1
}

/// After a converged solve: the residual meets the tolerance, outputs finite.
fn check_converged(f: &mut Fmu, what: &str) {
    assert!(f.converged(), "{what}: status OK but converged = false");
    let (res, tol) = f.residual_and_tolerance();
    assert!(
        res <= tol,
        "{what}: converged with residual {res} > tolerance {tol}"
    );
    let (_, y) = f.outputs();
    assert!(
        y.iter().all(|x| x.is_finite()),
        "{what}: non-finite outputs"
    );
}

/// Walk from the start to the fault's inputs in `n` small steps (the
/// continuation an importer would do by hand); the final outputs.
fn walked(fault: &Fault, n: usize) -> Option<Vec<f64>> {
    let mut f = Fmu::initialized(fault.model);
    let m0 = motion_starts(fault.model);
    let m1 = fault.motion.clone().unwrap_or_else(|| m0.clone());
    let l1 = fault.load.unwrap_or([0.0; 6]);
    for k in 1..=n {
        let a = k as f64 / n as f64;
        let m: Vec<f64> = m0.iter().zip(&m1).map(|(x, y)| x + a * (y - x)).collect();
        let l: Vec<f64> = l1.iter().map(|y| a * y).collect();
        let _ = f.set_motion(&m);
        f.set_real(&LOADS, &l).expect_ok("load");
        if !f.step(H).ok_or_warning() || !f.converged() {
            return None;
        }
    }
    Some(f.outputs().1)
}

#[derive(Debug, Default)]
struct Tally {
    converged: Vec<String>,
    discarded: Vec<String>,
}

/// Default mode: fmi2Discard, then master rollback to the saved state.
fn discard_and_rollback(fault: &Fault, tally: &mut Tally) {
    let what = format!("{:?} / {}", fault.model, fault.name);
    let mut f = Fmu::initialized(fault.model);
    f.step(H).expect_ok("first step");
    let (_, y0) = f.outputs();
    let (s, saved) = f.get_state();
    s.expect_ok("get state");
    let t0 = f.time;
    let _ = f.log();
    apply(&mut f, fault);
    let st = f.step(H);
    match st.0 {
        abi::OK | abi::WARNING => {
            check_converged(&mut f, &what);
            tally.converged.push(what.clone());
            if fault.motion.is_some() {
                // a converged jump must land where walking there lands:
                // the solution branch is kept
                let (_, y) = f.outputs();
                if let Some(w) = walked(fault, 100) {
                    let d = max_rel(&y, &w);
                    assert!(
                        d < 1e-6,
                        "{what}: the one-step jump converged to another solution than walking \
                         there in 100 steps (max rel. difference {d:e})"
                    );
                }
            }
        }
        abi::DISCARD => {
            tally.discarded.push(what.clone());
            assert!(!f.converged(), "{what}: fmi2Discard with converged = true");
            let (_, y) = f.outputs();
            assert_eq!(
                bits(&y),
                bits(&y0),
                "{what}: outputs changed by a discarded step"
            );
            let msgs = f.messages();
            assert!(
                msgs.iter().any(|m| m.contains("residual")
                    || m.contains("iterations")
                    || m.contains("unreachable")),
                "{what}: the discard log gives neither a residual nor a reason: {msgs:?}"
            );
            let (s, term) = f.terminated_status();
            assert!(
                s.0 == abi::OK && term,
                "{what}: fmi2Terminated after a discard"
            );
            let (s, lst) = f.last_successful_time();
            assert!(
                s.0 == abi::OK && lst == t0,
                "{what}: last successful time {lst} vs {t0}"
            );
            // stepFailed: no more steps, inputs not settable
            f.step(H).expect_error("fmi2DoStep in stepFailed");
            // master rollback, then the good input
            f.set_state(saved).expect_ok("rollback");
            f.time = t0;
            set_good(&mut f);
            f.step(H).expect_ok("step after rollback");
            check_converged(&mut f, &what);
            let (_, y) = f.outputs();
            assert_eq!(
                bits(&y),
                bits(&fresh_good(fault.model)),
                "{what}: after rollback the good input differs from a fresh instance's"
            );
        }
        s => panic!("{what}: fmi2DoStep returned {s}: a solver fault is no fmi2Error"),
    }
    f.free_state(saved).expect_ok("free state");
}

/// `continue_on_failure = true`: fmi2Warning holding the last good outputs;
/// the next good input recovers in step mode.
fn continue_and_recover(fault: &Fault) {
    let what = format!("{:?} / {} (continue_on_failure)", fault.model, fault.name);
    let mut f = Fmu::new(fault.model);
    f.set_bool(&["continue_on_failure"], &[true])
        .expect_ok("set continue");
    f.init().expect_ok("init");
    f.step(H).expect_ok("first step");
    let (_, y0) = f.outputs();
    apply(&mut f, fault);
    let st = f.step(H);
    assert!(st.ok_or_warning(), "{what}: {st:?}, expected OK or Warning");
    let fault_converged = f.converged();
    if !fault_converged {
        assert_eq!(st.0, abi::WARNING, "{what}: failed solve without a warning");
        let (_, y) = f.outputs();
        assert_eq!(bits(&y), bits(&y0), "{what}: held outputs changed");
    }
    set_good(&mut f);
    let _ = f.log();
    let st = f.step(H);
    expect_ok_or_branch_warning(&f, st, fault_converged, &format!("{what}: good step"));
    check_converged(&mut f, &what);
    let (_, y) = f.outputs();
    expect_recovered(&what, fault, fault_converged, &y);
}

/// The status of the first good input after a fault: OK, or, after a fault
/// that converged far away (say, a crank turned down), a warning with
/// branch_changed when the way back needed a cold restart.
fn expect_ok_or_branch_warning(f: &Fmu, st: Status, fault_converged: bool, what: &str) {
    let branch_warning = fault_converged
        && st.0 == abi::WARNING
        && f.messages()
            .iter()
            .any(|m| m.contains("branch_changed = true"));
    assert!(
        st.0 == abi::OK || branch_warning,
        "{what} returned {st:?}; log {:?}",
        f.messages()
    );
}

/// After a fault that failed, the state is the one before it, so the good
/// input gives a fresh instance's outputs. After a fault that converged, the
/// solver follows the solution branch continuously from there, which may
/// end on another assembly mode than a fresh instance's (the quasi-static
/// answer is path-dependent): it must then equal walking the same path.
fn expect_recovered(what: &str, fault: &Fault, fault_converged: bool, y: &[f64]) {
    let reference = if fault_converged {
        walked_back(fault)
    } else {
        fresh_good(fault.model)
    };
    // The primary outputs must agree to the solver's accuracy; the quality
    // outputs (K, margin, error estimate, base loads) come from a coarser
    // grid and are sensitive to where the solver converged within its
    // tolerance, so they are compared at their documented accuracy (1e-6).
    let md = fault.model.md();
    let primary = md.differentiable_real_outputs();
    let all = md.real_outputs();
    for (k, vr) in all.iter().enumerate() {
        let tol = if primary.contains(vr) { 1e-8 } else { 1e-6 };
        let d = max_rel(&y[k..=k], &reference[k..=k]);
        assert!(
            d < tol,
            "{what}: recovered output {k} (vr {vr}) differs from the reference by {d:e}: {} vs {}",
            y[k],
            reference[k]
        );
    }
}

/// Outputs of a fresh instance that steps to the fault's inputs, then to the
/// good inputs.
fn walked_back(fault: &Fault) -> Vec<f64> {
    let mut f = Fmu::initialized(fault.model);
    f.step(H).expect_ok("first step");
    apply(&mut f, fault);
    assert!(f.step(H).ok_or_warning(), "fault step of the reference");
    set_good(&mut f);
    // the way back from a far configuration may warn with branch_changed
    assert!(f.step(H).ok_or_warning(), "good step of the reference");
    f.outputs().1
}

/// A read that triggers the failed solve: fmi2Warning, outputs kept; the
/// next good input read recovers.
fn read_and_recover(fault: &Fault) {
    let what = format!("{:?} / {} (read)", fault.model, fault.name);
    let mut f = Fmu::initialized(fault.model);
    f.step(H).expect_ok("first step");
    let (_, y0) = f.outputs();
    apply(&mut f, fault);
    let (st, y) = f.outputs();
    assert!(st.ok_or_warning(), "{what}: read returned {st:?}");
    let fault_converged = f.converged();
    if !fault_converged {
        assert_eq!(
            st.0,
            abi::WARNING,
            "{what}: failed solve read without a warning"
        );
        assert_eq!(
            bits(&y),
            bits(&y0),
            "{what}: outputs changed by a failed solve"
        );
    }
    set_good(&mut f);
    let _ = f.log();
    let (st, y) = f.outputs();
    expect_ok_or_branch_warning(
        &f,
        st,
        fault_converged,
        &format!("{what}: read at the good input"),
    );
    check_converged(&mut f, &what);
    expect_recovered(&what, fault, fault_converged, &y);
}

#[test]
fn solver_faults_discard_or_converge_and_the_next_good_input_recovers() {
    let mut tally = Tally::default();
    for fault in faults() {
        discard_and_rollback(&fault, &mut tally);
        continue_and_recover(&fault);
        read_and_recover(&fault);
    }
    eprintln!(
        "converged: {:?}\ndiscarded: {:?}",
        tally.converged, tally.discarded
    );
    // the cases are chosen so that both outcomes occur in both models
    for m in ["Inverse", "Forward"] {
        assert!(
            tally.discarded.iter().any(|w| w.starts_with(m)),
            "no discard in {m}"
        );
    }
}
