//! Cases found by the fuzz driver, as plain tests (`docs/robustness.md`,
//! "Findings"): a solve that fails with no converged solution to fall back
//! to returns `fmi2Error`, and a retry of the same call solves again
//! instead of reading outputs that were never computed; a huge finite
//! geometry is refused without hanging; a step whose end time overflows is
//! refused.

use crate::abi;
use crate::fmu::Fmu;
use crate::md::Model;

/// An instance in initialization mode whose start inputs cannot be solved:
/// a platform triangle far larger than the legs can span.
fn unsolvable(model: Model) -> Fmu {
    let mut f = Fmu::new(model);
    f.set_real(&["t"], &[3.0]).expect_ok("t");
    f.setup(0.0).expect_ok("setup");
    f.enter_init().expect_ok("enter");
    f
}

#[test]
fn a_retried_exit_initialization_does_not_enter_step_mode_without_a_solution() {
    for model in Model::ALL {
        let mut f = unsolvable(model);
        f.exit_init()
            .expect_error("first fmi2ExitInitializationMode");
        let again = f.exit_init();
        assert!(
            again.0 == abi::ERROR || f.converged(),
            "{model:?}: the retried fmi2ExitInitializationMode returned {again:?} and entered \
             step mode with converged = false (outputs never computed: {:?})",
            &f.outputs().1[..3]
        );
    }
}

#[test]
fn a_retried_read_in_initialization_mode_returns_no_uncomputed_outputs() {
    for model in Model::ALL {
        let mut f = unsolvable(model);
        let (s, _) = f.outputs();
        s.expect_error("first read of the outputs");
        let (again, y) = f.outputs();
        assert!(
            again.0 == abi::ERROR || f.converged(),
            "{model:?}: the retried fmi2GetReal returned {again:?} with converged = false and \
             outputs that were never computed: {:?}",
            &y[..3]
        );
    }
}

/// A huge but finite geometry parameter passes `validate()`, and
/// PcrForward's cold start then runs the rigid FK on non-finite matrices:
/// `fmi2ExitInitializationMode` returns fmi2Error within seconds.
#[test]
fn a_huge_geometry_is_refused_and_does_not_hang_exit_initialization() {
    for model in Model::ALL {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut f = Fmu::new(model);
            f.set_real(&["b"], &[1e300]).expect_ok("b");
            f.setup(0.0).expect_ok("setup");
            f.enter_init().expect_ok("enter");
            let s = f.exit_init();
            let _ = tx.send(s.0);
            // a hung instance is leaked with its thread; a returned one is freed
        });
        match rx.recv_timeout(std::time::Duration::from_secs(30)) {
            Ok(s) => assert_eq!(s, abi::ERROR, "{model:?}: b = 1e300 accepted"),
            Err(_) => panic!(
                "{model:?}: fmi2ExitInitializationMode with b = 1e300 did not return within 30 s \
                 (hang in the rigid FK: nalgebra from_matrix without an iteration bound)"
            ),
        }
    }
}

/// `fmi2DoStep` refuses a step whose end `t + h` is not finite (from
/// t = 1.7e308 a step of 1.7e308), keeping the FMU time and
/// `fmi2LastSuccessfulTime` finite.
#[test]
fn a_step_whose_end_time_overflows_is_refused() {
    for model in Model::ALL {
        let mut f = Fmu::initialized(model);
        let big = f64::MAX;
        let s = f.step(big);
        assert!(
            s.ok_or_warning(),
            "{model:?}: a step of f64::MAX from 0: {s:?}"
        );
        let s = f.step(big);
        let (_, t) = f.last_successful_time();
        assert!(
            s.0 == abi::ERROR && t.is_finite(),
            "{model:?}: a step from {big} by {big} returned {s:?}; last successful time {t}"
        );
    }
}
