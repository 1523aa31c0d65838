//! Bad parameters: every parameter out of its physical
//! range is refused at `fmi2ExitInitializationMode` with `fmi2Error` and a
//! logged message naming the parameter and its value; a non-finite value is
//! refused earlier, by `fmi2SetReal`, naming the variable; a geometry in
//! which no pose is reachable is refused at `fmi2ExitInitializationMode`.
//! In every case the instance recovers by `fmi2Reset`.

use crate::abi;
use crate::fmu::Fmu;
use crate::md::Model;

enum Value {
    Real(f64),
    Int(i32),
}

/// `(parameter, bad value, why)`: one case per range check.
fn cases() -> Vec<(&'static str, Value, &'static str)> {
    use Value::*;
    vec![
        ("r", Real(-0.002), "negative radius"),
        ("r", Real(0.0), "zero radius"),
        ("r", Real(0.1), "rod thicker than L/10"),
        ("L", Real(0.0), "zero rod length"),
        ("L", Real(-0.53), "negative rod length"),
        ("l1", Real(0.0), "zero crank"),
        ("b", Real(0.0), "zero base"),
        ("t", Real(-0.3), "negative platform"),
        ("D", Real(-0.01), "negative motor spacing"),
        ("D", Real(0.3), "motor pair wider than the base edge"),
        ("d", Real(0.4), "joint pair wider than the platform edge"),
        ("E", Real(0.0), "zero Young's modulus"),
        ("E", Real(-1e9), "negative Young's modulus"),
        ("nu", Real(0.5), "nu = 0.5 (incompressible)"),
        ("nu", Real(0.7), "nu > 0.5"),
        ("nu", Real(-1.0), "nu = -1"),
        ("rho", Real(0.0), "zero density"),
        ("kappa", Real(-1.0), "negative precurvature"),
        ("kappa", Real(12.0), "precurved arc closing on itself"),
        ("m_platform", Real(-1.0), "negative mass"),
        ("tolerance", Real(0.0), "zero tolerance"),
        ("tolerance", Real(1.0), "tolerance above 1e-2"),
        ("max_iterations", Int(0), "no iterations"),
        ("max_iterations", Int(-5), "negative iterations"),
        ("rod_steps", Int(100_001), "too many rod steps"),
        ("rod_steps", Int(-1), "negative rod steps"),
    ]
}

fn set(f: &mut Fmu, name: &str, v: &Value) -> crate::fmu::Status {
    match *v {
        Value::Real(x) => f.set_real(&[name], &[x]),
        Value::Int(x) => f.set_int(&[name], &[x]),
    }
}

fn value_text(v: &Value) -> String {
    match *v {
        Value::Real(x) => format!("{x}"),
        Value::Int(x) => format!("{x}"),
    }
}

/// The instance recovers: reset, default parameters, a normal initialization.
fn recovers(f: &mut Fmu) {
    f.reset().expect_ok("fmi2Reset");
    f.init().expect_ok("init after reset");
    assert!(f.converged());
}

#[test]
fn out_of_range_parameters_are_refused_at_exit_initialization_naming_them() {
    for model in Model::ALL {
        for (name, v, why) in cases() {
            let what = format!("{model:?}: {name} = {} ({why})", value_text(&v));
            let mut f = Fmu::new(model);
            set(&mut f, name, &v).expect_ok(&format!("{what}: the set itself is accepted"));
            f.setup(0.0).expect_ok("setup");
            f.enter_init().expect_ok("enter");
            let _ = f.log();
            f.exit_init().expect_error(&what);
            let msgs = f.messages();
            let named = msgs.iter().any(|m| {
                m.contains("logStatusError")
                    && m.contains("fmi2ExitInitializationMode")
                    && m.contains(&format!("`{name}`"))
                    && m.contains(&value_text(&v))
            });
            assert!(
                named,
                "{what}: no message naming `{name}` and its value: {msgs:?}"
            );
            // still not in step mode
            f.step(0.01)
                .expect_error(&format!("{what}: fmi2DoStep after the refusal"));
            recovers(&mut f);
        }
    }
}

#[test]
fn the_same_parameters_set_in_initialization_mode_are_refused_too() {
    for model in Model::ALL {
        for (name, v, why) in cases().into_iter().step_by(3) {
            let what = format!("{model:?}: {name} ({why}) set in initialization mode");
            let mut f = Fmu::new(model);
            f.setup(0.0).expect_ok("setup");
            f.enter_init().expect_ok("enter");
            set(&mut f, name, &v).expect_ok(&what);
            f.exit_init().expect_error(&what);
            assert!(
                f.messages()
                    .iter()
                    .any(|m| m.contains(&format!("`{name}`"))),
                "{what}: not named"
            );
            recovers(&mut f);
        }
    }
}

#[test]
fn non_finite_parameters_are_refused_when_set_naming_the_variable() {
    for model in Model::ALL {
        for name in ["r", "L", "E", "nu", "gravity[3]", "tolerance", "m_platform"] {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut f = Fmu::new(model);
                let _ = f.log();
                f.set_real(&[name], &[x])
                    .expect_error(&format!("{model:?}: {name} = {x}"));
                let msgs = f.messages();
                assert!(
                    msgs.iter()
                        .any(|m| m.contains(&format!("`{name}`")) && m.contains(&format!("{x}"))),
                    "{model:?}: {name} = {x}: {msgs:?}"
                );
                // the value did not get in: the default still initializes
                f.init().expect_ok("init with the default kept");
            }
        }
    }
}

#[test]
fn a_geometry_where_no_pose_is_reachable_is_refused_at_exit_initialization() {
    // the platform triangle far larger than rods and cranks can span, and
    // rods far too short for the home height
    let geometries: [&[(&str, f64)]; 2] = [&[("t", 3.0)], &[("L", 0.05), ("r", 0.001)]];
    for model in Model::ALL {
        for g in geometries {
            let what = format!("{model:?}: {g:?}");
            let mut f = Fmu::new(model);
            for (n, x) in g {
                f.set_real(&[n], &[*x]).expect_ok(&what);
            }
            f.setup(0.0).expect_ok("setup");
            f.enter_init().expect_ok("enter");
            let _ = f.log();
            let s = f.exit_init();
            let msgs = f.messages();
            assert_eq!(s.0, abi::ERROR, "{what}: exit returned {s:?}; log {msgs:?}");
            assert!(
                msgs.iter()
                    .any(|m| m.contains("fmi2ExitInitializationMode")),
                "{what}: no reason logged: {msgs:?}"
            );
            eprintln!("{what}: {}", msgs.last().unwrap());
            assert_ne!(
                f.try_converged(),
                Some(true),
                "{what}: converged after a failed exit"
            );
            recovers(&mut f);
        }
    }
}
