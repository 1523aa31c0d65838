//! The quality outputs of the FMUs (`stable`, `stability_margin`, `K`,
//! `error_estimate`, `branch_changed`, `n0`, `mz`) and the status of an
//! unstable answer: `fmi2Warning` with a message naming the load and the
//! margin, or `fmi2Discard` with `discard_unstable`, keeping the last stable
//! state.

mod fmi_common;

use fmi_common::*;
use pcr_fmu::fmi::fmi2::common::{fmi2FreeFMUstate, fmi2GetFMUstate, fmi2SetFMUstate};
use pcr_fmu::fmi::fmi2::types::{fmi2FMUstate, fmi2Status};
use pcr_fmu::fmi::Model;

const H: f64 = 0.01;

fn forward_at_home() -> Fmu {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.init(), OK);
    f
}

/// Step from zero load to `fz` (N) in `n` communication steps.
fn load(f: &Fmu, t: &mut f64, fz: f64, n: usize) -> fmi2Status {
    let mut last = OK;
    for k in 1..=n {
        assert_eq!(f.set_real(&["F[3]"], &[fz * k as f64 / n as f64]), OK);
        last = f.step(*t, H);
        *t += H;
    }
    last
}

#[test]
fn home_is_stable_with_the_stiffness_and_error_estimate_of_the_core() {
    for model in Model::ALL {
        let f = Fmu::new(model);
        assert_eq!(f.init(), OK);
        let (s, stable) = f.get_bool("stable");
        assert_eq!(s, OK);
        assert!(stable, "{model:?}");
        let (_, v) = f.get_real(&[
            "stability_margin",
            "error_estimate",
            "K[3,3]",
            "K[1,5]",
            "K[5,1]",
        ]);
        assert!(v[0] > 100.0, "{model:?}: margin {}", v[0]);
        assert!(
            v[1] > 0.0 && v[1] <= 1e-9,
            "{model:?}: error estimate {}",
            v[1]
        );
        assert!(
            (1800.0..2100.0).contains(&v[2]),
            "{model:?}: K[3,3] = {}",
            v[2]
        );
        assert!(
            (v[3] - v[4]).abs() < 1e-6 * v[3].abs(),
            "K not symmetric: {v:?}"
        );
        let (_, branch) = f.get_bool("branch_changed");
        assert!(!branch);
        // unloaded and with a massless platform the cranks carry the rods'
        // weight: the rods push down on them, Σ n0_z = -weight
        let n0: Vec<String> = (1..=6).map(|i| format!("n0[{i},3]")).collect();
        let names: Vec<&str> = n0.iter().map(String::as_str).collect();
        let (_, n0z) = f.get_real(&names);
        let (_, mz) = f.get_real(&["mz[1]", "mz[2]"]);
        let weight = 6.0 * 4428.8 * std::f64::consts::PI * 0.002f64.powi(2) * 0.53 * 9.81;
        let sum: f64 = n0z.iter().sum();
        assert!(
            (sum + weight).abs() < 1e-9,
            "Σ n0_z = {sum}, rod weight {weight}"
        );
        assert!(mz.iter().all(|m| m.is_finite()));
    }
}

#[test]
fn an_unstable_load_warns_naming_the_load_and_the_margin() {
    let f = forward_at_home();
    let mut t = 0.0;
    assert_eq!(load(&f, &mut t, -45.0, 9), OK);
    assert!(f.get_bool("stable").1);
    assert_eq!(load(&f, &mut t, -55.0, 1), WARNING);
    assert!(!f.get_bool("stable").1);
    let (_, m) = f.get_real(&["stability_margin"]);
    assert!(m[0] < 0.0, "margin {}", m[0]);
    assert!(
        f.logged(WARNING, "unstable with the motors held"),
        "{:?}",
        f.lines()
    );
    assert!(
        f.logged(WARNING, "F = [0.0, 0.0, -55.0] N"),
        "{:?}",
        f.lines()
    );
    assert!(
        f.logged(WARNING, &format!("{:.4} N/m", m[0])),
        "{:?}",
        f.lines()
    );
    // back to a stable load: OK again
    assert_eq!(load(&f, &mut t, -20.0, 1), OK);
    assert!(f.get_bool("stable").1);
}

fn get_state(f: &Fmu) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: a live instance and a valid out pointer.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, OK);
    s
}

#[test]
fn discard_unstable_refuses_the_step_and_keeps_the_last_stable_state() {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.set_bool("discard_unstable", true), OK);
    assert_eq!(f.init(), OK);
    let mut t = 0.0;
    assert_eq!(load(&f, &mut t, -45.0, 9), OK);
    let (_, before) = f.get_real(&["p[1]", "p[2]", "p[3]", "stability_margin"]);
    let mut saved = get_state(&f);
    assert_eq!(f.set_real(&["F[3]"], &[-55.0]), OK);
    assert_eq!(f.step(t, H), DISCARD);
    assert!(
        f.logged(DISCARD, "refused (discard_unstable = true)"),
        "{:?}",
        f.lines()
    );
    let (_, after) = f.get_real(&["p[1]", "p[2]", "p[3]", "stability_margin"]);
    assert_eq!(before, after, "the refused step changed the outputs");
    assert!(
        f.get_bool("stable").1,
        "outputs are the last stable solution's"
    );
    assert!(!f.get_bool("converged").1);
    // roll back and go on with a stable load
    // SAFETY: `saved` came from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, saved) }, OK);
    assert_eq!(f.set_real(&["F[3]"], &[-30.0]), OK);
    assert_eq!(f.step(t, H), OK);
    assert!(f.get_bool("stable").1);
    // SAFETY: freed once.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut saved) }, OK);
}

#[test]
fn an_explicit_rod_grid_is_kept_and_still_estimates_its_error() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.set_int("rod_steps", 2), OK);
    assert_eq!(f.init(), OK);
    let (_, coarse) = f.get_real(&["error_estimate"]);
    let g = Fmu::new(Model::Inverse);
    assert_eq!(g.init(), OK);
    let (_, auto) = g.get_real(&["error_estimate"]);
    // 2 steps are about 2^8 times less accurate than the automatic 4
    assert!(
        coarse[0] > 20.0 * auto[0],
        "2 steps: {coarse:?}, automatic: {auto:?}"
    );
    assert!(auto[0] <= 1e-9);
}
