//! Warm solves along the paper's helix (500 samples, about 3 mm apart)
//! meet the accuracy that their tolerance promises (`docs/model.md`,
//! "Warm solves on two grids"): against the same solves to a residual of
//! 1e-13, on the same rod grid, the motor angles of every solve are within
//! its own error estimate (which includes the part left by the solver's
//! residual), and the typical solve is far more accurate than the
//! tolerance needs.

mod common;
#[path = "common/reference.rs"]
mod reference;

use nalgebra::Vector3;
use pcr_fmu::{InverseSolver, Pose, Robot, RobotParams, Wrench};

/// Warm solves checked: the first 200 samples of the helix.
const SOLVES: usize = 200;

#[test]
fn warm_solves_along_the_helix_are_as_accurate_as_their_estimate() {
    let params = RobotParams::default();
    let tight = RobotParams {
        tolerance: 1e-13,
        ..params
    };
    let mut ik = InverseSolver::new(Robot::new(params).expect("default robot"));
    let mut reference = InverseSolver::new(Robot::new(tight).expect("tight robot"));
    let helix = reference::ReferencePath::named("helix");
    let none = Wrench::default();
    let mut errors = Vec::new();
    for k in 0..=SOLVES {
        let p = helix.at(k as f64 / 500.0);
        let pose = Pose::from_rpy(Vector3::from(p), Vector3::zeros());
        let sol = *ik.solve(&pose, &none).expect("helix IK");
        let exact = reference.solve(&pose, &none).expect("helix IK to 1e-13");
        assert_eq!(sol.quality.rod_steps, exact.quality.rod_steps);
        let err = common::max_abs_diff(&sol.q, &exact.q);
        let est = sol.quality.error_estimate;
        assert!(
            err <= est,
            "sample {k}: motor angles {err:e} from the 1e-13 solve, estimate {est:e}"
        );
        errors.push(err);
    }
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let largest = errors[errors.len() - 1];
    eprintln!(
        "{} warm solves: error against a solve to 1e-13 median {median:.2e}, largest {largest:.2e} rad",
        errors.len()
    );
    // Chord steps usually end far below the tolerance.
    assert!(median <= 2e-11, "median error {median:e}");
}
