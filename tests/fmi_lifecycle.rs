//! Life cycle, call order, NULL pointers, value references, GUIDs and
//! parameters through the exported fmi2 functions.

mod fmi_common;

use std::ptr::{null, null_mut};

use fmi_common::*;
use pcr_fmu::fmi::fmi2::common::*;
use pcr_fmu::fmi::fmi2::cs::*;
use pcr_fmu::fmi::fmi2::types::*;
use pcr_fmu::fmi::{guid, Model, HOME_P, HOME_Q};

#[test]
fn version_and_platform() {
    // SAFETY: static strings.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str(),
            Ok("2.0")
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
    }
}

#[test]
fn whole_life_cycle_of_both_models() {
    for model in Model::ALL {
        let f = Fmu::new(model);
        assert_eq!(f.init(), OK, "{:?}", f.lines());
        let (s, conv) = f.get_bool("converged");
        assert!(s == OK && conv);
        let (_, it) = f.get_int("iterations");
        assert!(it > 0);
        let mut t = 0.0;
        for k in 0..5 {
            let fz = -2.0 * f64::from(k);
            assert_eq!(f.set_real(&["F[3]"], &[fz]), OK);
            assert_eq!(f.step(t, 0.1), OK, "{:?}", f.lines());
            t += 0.1;
            let (s, tau) = f.get_real(&["tau[1]", "f_leg[1,3]", "residual_norm"]);
            assert_eq!(s, OK);
            assert!(tau.iter().all(|v| v.is_finite()));
            assert!(tau[2] <= 1e-10);
        }
        let mut last = f64::NAN;
        // SAFETY: live instance, writable out value.
        unsafe {
            assert_eq!(fmi2GetRealStatus(f.c, 2, &mut last), OK);
            assert!((last - 0.5).abs() < 1e-12);
            assert_eq!(fmi2Terminate(f.c), OK);
            assert_eq!(f.get_real(&["tau[1]"]).0, OK);
            assert_eq!(fmi2Reset(f.c), OK);
        }
        // After reset: start values again, and a second run works.
        assert_eq!(f.init(), OK);
        let (_, f3) = f.get_real(&["F[3]"]);
        assert_eq!(f3, vec![0.0]);
    }
}

#[test]
fn start_values_are_the_home_pose() {
    let inv = Fmu::new(Model::Inverse);
    assert_eq!(inv.init(), OK);
    let (_, v) = inv.get_real(&["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"]);
    assert_eq!(v, vec![HOME_P[0], HOME_P[1], HOME_P[2], 0.0, 0.0, 0.0]);
    let (_, q) = inv.get_real(&["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"]);
    let fwd = Fmu::new(Model::Forward);
    assert_eq!(fwd.init(), OK);
    let (_, q0) = fwd.get_real(&["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"]);
    assert_eq!(q0, HOME_Q.to_vec());
    for (a, b) in q.iter().zip(&q0) {
        assert!((a - b).abs() < 1e-9, "{q:?} vs {q0:?}");
    }
    let (_, p) = fwd.get_real(&["p[1]", "p[2]", "p[3]", "rpy[1]", "quat[1]"]);
    assert!((p[2] - 0.5).abs() < 1e-8 && p[0].abs() < 1e-8 && p[3].abs() < 1e-8);
    assert!((p[4] - 1.0).abs() < 1e-12);
}

#[test]
fn wrong_call_order_is_an_error() {
    let f = Fmu::new(Model::Inverse);
    // SAFETY: live instance; every array argument is valid or nvr = 0.
    unsafe {
        let vr = [f.vr("q[1]")];
        let mut v = [0.0];
        // instantiated
        assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 1, v.as_mut_ptr()), ERROR);
        assert_eq!(fmi2Terminate(f.c), ERROR);
        assert_eq!(fmi2CancelStep(f.c), ERROR);
        let mut b = 0;
        assert_eq!(fmi2GetBooleanStatus(f.c, 3, &mut b), ERROR);
        assert_eq!(
            fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()),
            ERROR
        );
        assert!(f.logged(ERROR, "fmi2DoStep: illegal call in state instantiated"));
        // initialization mode
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), ERROR);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2Terminate(f.c), ERROR);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        // step mode
        assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
        assert_eq!(fmi2EnterInitializationMode(f.c), ERROR);
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(fmi2CancelStep(f.c), ERROR);
        assert_eq!(fmi2Terminate(f.c), OK);
        // terminated
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2Terminate(f.c), ERROR);
        assert_eq!(f.set_real(&["p[1]"], &[0.01]), ERROR);
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 1, v.as_mut_ptr()), OK);
        assert!(f.logged(ERROR, "fmi2Terminate: illegal call in state terminated"));
    }
}

#[test]
fn variables_settable_only_in_the_allowed_states() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.set_real(&["L"], &[0.55]), OK); // instantiated: parameter
    assert_eq!(f.set_real(&["p[3]"], &[0.49]), OK); // instantiated: input
    assert_eq!(f.set_real(&["q[1]"], &[0.1]), ERROR); // output, never
    assert!(f.logged(ERROR, "variable `q[1]` cannot be set"));
    assert_eq!(f.init(), OK);
    assert_eq!(f.set_real(&["L"], &[0.53]), ERROR); // fixed, step mode
    assert_eq!(f.set_int("max_iterations", 20), ERROR);
    assert_eq!(f.set_bool("legacy_bcs", true), ERROR);
    assert_eq!(f.set_bool("continue_on_failure", true), OK); // tunable
    assert_eq!(f.set_real(&["p[3]"], &[0.5]), OK); // input
    let (_, l) = f.get_real(&["L"]);
    assert_eq!(l, vec![0.55]);
}

#[test]
fn null_pointers_and_empty_calls() {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.init(), OK);
    // SAFETY: NULL arguments are what is tested; the FMU must check them.
    unsafe {
        // NULL component
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2GetReal(null_mut(), null(), 0, null_mut()), ERROR);
        fmi2FreeInstance(null_mut());
        // nvr = 0 with NULL arrays is fine
        assert_eq!(fmi2GetReal(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2GetInteger(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetInteger(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2GetBoolean(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetBoolean(f.c, null(), 0, null()), OK);
        assert_eq!(fmi2GetString(f.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetString(f.c, null(), 0, null()), OK);
        assert_eq!(
            fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()),
            OK
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()),
            OK
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut()),
            OK
        );
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 0, null()), OK);
        // NULL arrays with nvr > 0
        let vr = [f.vr("p[1]")];
        let mut v = [0.0];
        assert_eq!(fmi2GetReal(f.c, null(), 1, v.as_mut_ptr()), ERROR);
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!(fmi2SetReal(f.c, vr.as_ptr(), 1, null()), ERROR);
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 2, null()), ERROR);
        assert!(f.logged(ERROR, "argument `value` is NULL"));
        // NULL out pointers of the status and state functions
        assert_eq!(fmi2GetRealStatus(f.c, 2, null_mut()), ERROR);
        assert_eq!(fmi2GetBooleanStatus(f.c, 3, null_mut()), ERROR);
        assert_eq!(fmi2GetFMUstate(f.c, null_mut()), ERROR);
        assert_eq!(fmi2SetFMUstate(f.c, null_mut()), ERROR);
        let mut size = 0usize;
        assert_eq!(
            fmi2SerializedFMUstateSize(f.c, null_mut(), &mut size),
            ERROR
        );
        assert_eq!(fmi2FreeFMUstate(f.c, null_mut()), ERROR);
        let mut none: fmi2FMUstate = null_mut();
        assert_eq!(fmi2FreeFMUstate(f.c, &mut none), OK);
        // the instance still works
        assert_eq!(f.step(0.0, 0.1), OK);
    }
}

#[test]
fn unknown_value_references_change_nothing() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let good = f.vr("p[3]");
    // SAFETY: arrays of length 2.
    unsafe {
        let vr = [good, 9999];
        let mut v = [0.0; 2];
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 2, v.as_mut_ptr()), ERROR);
        assert_eq!(
            fmi2SetReal(f.c, vr.as_ptr(), 2, [0.45, 1.0].as_ptr()),
            ERROR
        );
        assert!(f.logged(ERROR, "unknown value reference 9999"));
        // a Boolean's value reference is no Real
        let vr = [good, f.vr("converged")];
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 2, v.as_mut_ptr()), ERROR);
        let s = [leak("x")];
        assert_eq!(fmi2SetString(f.c, [good].as_ptr(), 1, s.as_ptr()), ERROR);
    }
    assert_eq!(f.get_real(&["p[3]"]).1, vec![0.5]);
}

#[test]
fn wrong_guid_and_bad_fmu_type_are_refused_model_exchange_is_accepted() {
    assert!(Fmu::try_new(
        Model::Forward,
        "{00000000-0000-0000-0000-000000000000}",
        true
    )
    .is_none());
    assert!(Fmu::try_new(Model::Forward, "", true).is_none());
    assert_ne!(guid(Model::Forward), guid(Model::Inverse));
    // Each GUID gives its own model.
    let f = Fmu::try_new(Model::Inverse, guid(Model::Inverse), false).unwrap();
    assert_eq!(f.init(), OK);
    assert_eq!(f.get_real(&["q[1]"]).0, OK);
    // SAFETY: valid strings; NULL callbacks and NULL GUID are tested.
    unsafe {
        let g = leak(guid(Model::Forward));
        let me = fmi2Instantiate(leak("me"), 0, g, null(), null(), 0, 1);
        assert!(!me.is_null());
        // A Model Exchange instance cannot step.
        assert_eq!(fmi2SetupExperiment(me, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(me), OK);
        assert_eq!(fmi2ExitInitializationMode(me), OK);
        assert_eq!(fmi2DoStep(me, 0.0, 0.1, 1), ERROR);
        fmi2FreeInstance(me);
        let bad_type = fmi2Instantiate(leak("x"), 7, g, null(), null(), 0, 1);
        assert!(bad_type.is_null());
        assert!(fmi2Instantiate(leak("x"), 1, null(), null(), null(), 0, 1).is_null());
    }
}

#[test]
fn null_callbacks_logger_and_resource_locations_are_accepted() {
    let g = leak(guid(Model::Forward));
    let locations = [
        null(),
        leak(""),
        leak("file:///tmp/a%20b/resources"),
        leak("file:/tmp/resources"),
        leak("file://localhost/tmp/resources"),
        leak("/tmp/plain"),
    ];
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    for (k, loc) in locations.into_iter().enumerate() {
        let cb: *const fmi2CallbackFunctions = if k % 2 == 0 { null() } else { &no_logger };
        // SAFETY: valid strings (or NULL) and callbacks.
        unsafe {
            let c = fmi2Instantiate(null(), 1, g, loc, cb, 0, 1);
            assert!(!c.is_null(), "location {k}");
            // Errors are logged through a NULL logger: nothing happens.
            assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), ERROR);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), OK);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn debug_logging_switches_categories() {
    let f = Fmu::try_new(Model::Inverse, guid(Model::Inverse), false).unwrap();
    assert_eq!(f.init(), OK);
    assert!(f.lines().is_empty(), "{:?}", f.lines());
    // Errors are logged even with logging off.
    assert_eq!(f.step(5.0, 1.0), ERROR);
    assert_eq!(f.lines().len(), 1);
    // SAFETY: one valid category string, then an unknown one.
    unsafe {
        let cats = [leak("logSolver")];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), OK);
        let bad = [leak("logNothing")];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, bad.as_ptr()), ERROR);
    }
    assert_eq!(f.set_real(&["p[3]"], &[0.48]), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    let lines = f.lines();
    assert!(lines
        .iter()
        .any(|l| l.category == "logSolver" && l.message.contains("converged")));
    assert!(lines.iter().all(|l| l.category != "logCalls"));
    let known = [
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logSolver",
        "logCalls",
    ];
    assert!(lines.iter().all(|l| known.contains(&l.category.as_str())));
}

#[test]
fn bad_parameters_are_refused_at_exit_initialization_naming_them() {
    let cases: [(&str, f64, &str); 3] = [
        ("L", -0.5, "`L` = -0.5"),
        ("nu", 0.7, "`nu` = 0.7"),
        ("r", 0.2, "`r` = 0.2"),
    ];
    for (name, value, text) in cases {
        let f = Fmu::new(Model::Forward);
        assert_eq!(f.set_real(&[name], &[value]), OK);
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(f.c), OK);
            assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
        }
        assert!(f.logged(ERROR, text), "{name}: {:?}", f.lines());
        // Still in initialization mode: fix it and go on.
        let (var, k) = Model::Forward.fmi2_scalar(name).unwrap();
        let d = pcr_fmu::fmi::start_values(Model::Forward, &pcr_fmu::fmi::FmuRobot::Pacoma, var)
            .unwrap()[k];
        assert_eq!(f.set_real(&[name], &[d]), OK);
        // SAFETY: live instance.
        unsafe { assert_eq!(fmi2ExitInitializationMode(f.c), OK) };
    }
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.set_int("max_iterations", -3), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
    }
    assert!(f.logged(ERROR, "`max_iterations` = -3"));
}

#[test]
fn non_finite_inputs_are_errors_naming_the_variable() {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.init(), OK);
    assert_eq!(f.set_real(&["q[1]", "F[2]"], &[0.3, f64::NAN]), ERROR);
    assert!(f.logged(ERROR, "`F[2]` = NaN"));
    assert_eq!(f.set_real(&["M[3]"], &[f64::INFINITY]), ERROR);
    assert!(f.logged(ERROR, "`M[3]` = inf"));
    // Nothing was changed by the refused calls.
    assert_eq!(f.get_real(&["q[1]", "F[2]"]).1, vec![HOME_Q[0], 0.0]);
}

#[test]
fn motor_angles_outside_the_limits_warn_and_still_solve() {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.init(), OK);
    let q = [-0.4, HOME_Q[1], HOME_Q[2], HOME_Q[3], HOME_Q[4], HOME_Q[5]];
    assert_eq!(
        f.set_real(&["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"], &q),
        WARNING
    );
    assert!(f.logged(WARNING, "outside -20 deg .. 90 deg"));
    assert_eq!(f.step(0.0, 0.1), OK);
    assert!(f.get_bool("converged").1);
}

#[test]
fn do_step_checks_time_and_step_size() {
    let f = Fmu::new(Model::Inverse);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 1.0, 1, 1.3), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.step(1.0, 0.0), ERROR);
    assert_eq!(f.step(1.0, -0.1), ERROR);
    assert_eq!(f.step(1.0, f64::NAN), ERROR);
    assert_eq!(f.step(0.9, 0.1), ERROR);
    assert!(f.logged(ERROR, "differs from the FMU time 1"));
    let mut t = 1.0;
    for _ in 0..3 {
        assert_eq!(f.step(t, 0.1), OK);
        t += 0.1; // accumulates rounding: 1.3000000000000003
    }
    assert_eq!(f.step(t, 0.1), ERROR); // past the stop time
    let mut last = 0.0;
    // SAFETY: live instance, writable outs; kinds 0, 1 unsupported.
    unsafe {
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut last), OK);
        assert_eq!(last, 1.3);
        let mut st = fmi2Status::fmi2OK;
        assert_eq!(fmi2GetStatus(f.c, 0, &mut st), DISCARD);
        assert_eq!(fmi2GetRealStatus(f.c, 3, &mut last), DISCARD);
        let mut i = 0;
        assert_eq!(fmi2GetIntegerStatus(f.c, 2, &mut i), DISCARD);
        let mut s = null();
        assert_eq!(fmi2GetStringStatus(f.c, 1, &mut s), DISCARD);
        let mut b = 1;
        assert_eq!(fmi2GetBooleanStatus(f.c, 3, &mut b), OK);
        assert_eq!(b, 0);
        assert_eq!(fmi2GetBooleanStatus(f.c, 99, &mut b), DISCARD);
    }
}

#[test]
fn input_and_output_derivatives_are_refused_as_declared() {
    let f = Fmu::new(Model::Forward);
    assert_eq!(f.init(), OK);
    let vr = [f.vr("q[1]")];
    let out = [f.vr("p[1]")];
    let mut v = [0.0];
    // SAFETY: arrays of length 1.
    unsafe {
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, vr.as_ptr(), 1, [1].as_ptr(), [0.1].as_ptr()),
            ERROR
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(f.c, out.as_ptr(), 1, [1].as_ptr(), v.as_mut_ptr()),
            ERROR
        );
    }
    assert!(f.logged(ERROR, "canInterpolateInputs = false"));
    assert!(f.logged(ERROR, "maxOutputDerivativeOrder = 0"));
}
