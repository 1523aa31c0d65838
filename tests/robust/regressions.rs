//! Bugs of the FMI layer found by the fuzz driver, as plain tests (see
//! `docs/robustness.md`, "Findings"). Both come from one root cause: a solve
//! that fails with no converged solution to fall back to returns
//! `fmi2Error` but leaves the instance's `dirty` flag cleared, and the
//! instance stays where it was (the error state is only entered on a
//! caught panic), so a retry of the same call skips the solve and succeeds.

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
        f.exit_init().expect_error("first fmi2ExitInitializationMode");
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
