//! Calibration on synthetic data: samples made by the solver at perturbed
//! parameters plus noise; the fit must recover the truth within its
//! reported intervals, and data that cannot identify a parameter must say
//! so.

use pcr_fmu::estimation::calibration::{
    calibrate, pose_errors, synthesize, Calibration, CalibrationError, Group, Model, Options,
    Parameter, Synthesis, Weights,
};
use pcr_fmu::model::presets;
use pcr_fmu::model::RobotDescription;
use pcr_fmu::Robot;

fn nominal(name: &str) -> RobotDescription {
    Robot::preset(name).unwrap().description().clone()
}

/// Every estimate within `k` standard errors of the truth's value.
fn assert_within(fit: &Calibration, truth: &Model, k: f64) {
    for e in &fit.estimates {
        let t = truth.get(e.parameter);
        let z = (e.value - t) / e.std_error;
        assert!(
            z.abs() <= k,
            "{}: fitted {:e} ± {:e} {}, truth {:e} ({z:.2} σ)",
            e.name,
            e.value,
            e.std_error,
            e.unit,
            t
        );
        assert!(e.std_error > 0.0 && e.std_error.is_finite(), "{}", e.name);
    }
}

#[test]
fn pacoma_recovers_e_precurvature_lengths_mass_and_offsets() {
    let nominal = Model::new(nominal("pacoma"));
    let mut truth = nominal.clone();
    truth.set(
        Parameter::YoungsModulus,
        1.05 * nominal.get(Parameter::YoungsModulus),
    );
    truth.set(
        Parameter::Precurvature,
        0.97 * nominal.get(Parameter::Precurvature),
    );
    for i in 0..6 {
        truth.set(
            Parameter::Length(i),
            nominal.get(Parameter::Length(i)) + 1e-3 * (i as f64 - 2.5),
        );
        truth.set(Parameter::Offset(i), 0.01 * ((i % 3) as f64 - 1.0));
    }
    truth.set(Parameter::PlatformMass, 0.2);
    let spec = Synthesis {
        samples: 40,
        force_spread: 2.0,
        moment_spread: 0.1,
        ..Synthesis::default()
    };
    let samples = synthesize(&truth, &spec).unwrap();
    let groups = Group::parse_list("E,precurvature,lengths,mass,offsets").unwrap();
    let options = Options {
        weights: spec.noise,
        ..Options::default()
    };
    let fit = calibrate(&nominal, &groups, &samples, &options).unwrap();
    assert!(fit.converged, "{fit:?}");
    assert_within(&fit, &truth, 3.0);
    let before = pcr_fmu::estimation::calibration::ErrorSummary::of(&fit.before);
    let after = pcr_fmu::estimation::calibration::ErrorSummary::of(&fit.after);
    // After the fit only the noise is left: its RMS length is √3 σ.
    assert!(
        after.position_rms < 2.0 * 3f64.sqrt() * spec.noise.position,
        "{after:?}"
    );
    assert!(
        before.position_rms > 10.0 * after.position_rms,
        "{before:?} {after:?}"
    );
    // The fitted model reproduces the errors it reports.
    let again = pose_errors(&fit.model, &samples).unwrap();
    for (a, b) in again.iter().zip(&fit.after) {
        assert!((a.position_norm() - b.position_norm()).abs() < 1e-8);
    }
    let _ = presets::PRESETS;
    let _ = Weights::default();
    let _: Option<CalibrationError> = None;
}
