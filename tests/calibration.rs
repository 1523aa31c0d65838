//! Calibration on synthetic data: samples made by the solver at perturbed
//! parameters plus noise. The fit must recover the truth within its
//! reported intervals, and data that cannot identify a parameter must say
//! so.

use pcr_fmu::estimation::calibration::{
    calibrate, pose_errors, synthesize, Calibration, CalibrationError, ErrorSummary, Group,
    JacobianMethod, Model, Options, Parameter, Sample, Synthesis,
};
use pcr_fmu::Robot;

fn nominal(name: &str) -> Model {
    Model::new(Robot::preset(name).unwrap().description().clone())
}

fn groups(list: &str) -> Vec<Group> {
    Group::parse_list(list).unwrap()
}

/// Every estimate within `k` standard errors of the truth.
fn assert_within(fit: &Calibration, truth: &Model, k: f64) {
    for e in &fit.estimates {
        let t = truth.get(e.parameter);
        assert!(e.std_error > 0.0 && e.std_error.is_finite(), "{}", e.name);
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
    }
}

/// The fit resolves the perturbation of `p`: the nominal value lies more
/// than `k` standard errors from the estimate.
fn assert_resolved(fit: &Calibration, nominal: &Model, p: Parameter, k: f64) {
    let e = fit.estimates.iter().find(|e| e.parameter == p).unwrap();
    let z = (e.value - nominal.get(p)) / e.std_error;
    assert!(
        z.abs() > k,
        "{}: {:e} ± {:e}, nominal {:e}",
        e.name,
        e.value,
        e.std_error,
        nominal.get(p)
    );
}

/// After the fit only the noise is left; before it, much more.
fn assert_errors_shrink(fit: &Calibration, spec: &Synthesis) {
    let before = ErrorSummary::of(&fit.before);
    let after = ErrorSummary::of(&fit.after);
    // The RMS length of 3-D Gaussian noise of σ per axis is √3 σ.
    let noise = 3f64.sqrt() * spec.noise.position;
    assert!(after.position_rms < 1.5 * noise, "{after:?}");
    assert!(after.position_rms > 0.5 * noise, "{after:?}");
    assert!(
        before.position_rms > 10.0 * after.position_rms,
        "{before:?} {after:?}"
    );
    assert!(
        (fit.residual_variance - 1.0).abs() < 0.3,
        "{}",
        fit.residual_variance
    );
}

fn options(spec: &Synthesis) -> Options {
    Options {
        weights: spec.noise,
        ..Options::default()
    }
}

#[test]
fn pacoma_recovers_e_precurvature_lengths_mass_and_offsets() {
    let nominal = nominal("pacoma");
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
        let l = nominal.get(Parameter::Length(i));
        truth.set(Parameter::Length(i), l + 1e-3 * (i as f64 - 2.5));
        truth.set(Parameter::Offset(i), 0.01 * ((i % 3) as f64 - 1.0));
    }
    truth.set(Parameter::PlatformMass, 0.2);
    let spec = Synthesis {
        samples: 60,
        position_spread: 0.04,
        rotation_spread: 0.2,
        force_spread: 5.0,
        moment_spread: 0.3,
        ..Synthesis::default()
    };
    let samples = synthesize(&truth, &spec).unwrap();
    let fit = calibrate(
        &nominal,
        &groups("E,precurvature,lengths,mass,offsets"),
        &samples,
        &options(&spec),
    )
    .unwrap();
    assert!(fit.converged, "{fit:?}");
    assert_eq!(fit.estimates.len(), 15);
    assert_eq!(fit.dof, 6 * 60 - 15);
    assert_within(&fit, &truth, 3.0);
    for p in [
        Parameter::YoungsModulus,
        Parameter::Precurvature,
        Parameter::PlatformMass,
    ] {
        assert_resolved(&fit, &nominal, p, 3.0);
    }
    assert_errors_shrink(&fit, &spec);
    for e in &fit.estimates {
        let analytic = matches!(e.parameter, Parameter::Offset(_));
        assert_eq!(
            e.jacobian == JacobianMethod::Sensitivities,
            analytic,
            "{}",
            e.name
        );
    }
    // A symmetric correlation matrix with a unit diagonal.
    for (i, row) in fit.correlation.iter().enumerate() {
        assert!((row[i] - 1.0).abs() < 1e-12);
        for (j, c) in row.iter().enumerate() {
            assert!(c.abs() <= 1.0 + 1e-12);
            assert!((c - fit.correlation[j][i]).abs() < 1e-9);
        }
    }
    // The fitted model reproduces the errors it reports, and its
    // description is a robot that `--robot` takes.
    let again = pose_errors(&fit.model, &samples).unwrap();
    for (a, b) in again.iter().zip(&fit.after) {
        assert!((a.position_norm() - b.position_norm()).abs() < 1e-8);
    }
    let json = serde_json::to_string(&fit.model.description).unwrap();
    let robot = Robot::from_json(&json).unwrap();
    let e = fit.estimates[0].value;
    assert!(robot
        .description()
        .legs
        .iter()
        .all(|l| l.rod.youngs_modulus == e));
}

#[test]
fn csg_ik_recovers_e_mass_and_length_offsets() {
    let nominal = nominal("csg_ik");
    let mut truth = nominal.clone();
    truth.set(
        Parameter::YoungsModulus,
        0.97 * nominal.get(Parameter::YoungsModulus),
    );
    truth.set(Parameter::PlatformMass, 0.15);
    truth.offsets = [1e-3, -1e-3, 2e-3, 0.0, -2e-3, 5e-4];
    let spec = Synthesis {
        samples: 40,
        position_spread: 0.04,
        rotation_spread: 0.2,
        force_spread: 2.0,
        moment_spread: 0.1,
        seed: 7,
        ..Synthesis::default()
    };
    let samples = synthesize(&truth, &spec).unwrap();
    let fit = calibrate(
        &nominal,
        &groups("E,mass,offsets"),
        &samples,
        &options(&spec),
    )
    .unwrap();
    assert!(fit.converged, "{fit:?}");
    assert_within(&fit, &truth, 3.0);
    assert_resolved(&fit, &nominal, Parameter::YoungsModulus, 3.0);
    for i in [0, 1, 2, 4] {
        assert_resolved(&fit, &nominal, Parameter::Offset(i), 3.0);
    }
    assert!(fit.estimates.iter().all(|e| e.unit != "rad"));
    assert_errors_shrink(&fit, &spec);
}

#[test]
fn samples_at_one_pose_cannot_identify_lengths_and_offsets() {
    let nominal = nominal("pacoma");
    let spec = Synthesis {
        samples: 1,
        ..Synthesis::default()
    };
    let one = synthesize(&nominal, &spec).unwrap()[0];
    let samples: Vec<Sample> = std::iter::repeat_n(one, 5).collect();
    let err = calibrate(
        &nominal,
        &groups("lengths,offsets"),
        &samples,
        &options(&spec),
    )
    .unwrap_err();
    let CalibrationError::Unidentifiable {
        parameters,
        ratio,
        at,
        ..
    } = &err
    else {
        panic!("{err:?}");
    };
    assert_eq!(*at, "initial");
    assert!(*ratio < 1e-8, "{ratio}");
    assert!(parameters.len() >= 6, "{parameters:?}");
    assert!(err.to_string().contains("cannot identify"), "{err}");
}

#[test]
fn a_mass_without_gravity_is_named_unidentifiable() {
    let nominal = nominal("csg_benchmark");
    let spec = Synthesis {
        samples: 10,
        force_spread: 1.0,
        ..Synthesis::default()
    };
    let samples = synthesize(&nominal, &spec).unwrap();
    let err = calibrate(&nominal, &groups("mass,offsets"), &samples, &options(&spec)).unwrap_err();
    assert!(
        matches!(&err, CalibrationError::Unidentifiable { parameters, ratio, .. }
            if parameters == &["platform_mass"] && *ratio == 0.0),
        "{err:?}"
    );
    // The offsets alone are identified: the truth has none.
    let fit = calibrate(&nominal, &groups("offsets"), &samples, &options(&spec)).unwrap();
    assert_within(&fit, &nominal, 3.0);
}

#[test]
fn parameters_a_robot_does_not_have_are_refused_with_the_reason() {
    let csg = nominal("csg_benchmark");
    let samples = synthesize(
        &csg,
        &Synthesis {
            samples: 3,
            ..Synthesis::default()
        },
    )
    .unwrap();
    let err = calibrate(&csg, &groups("lengths"), &samples, &Options::default()).unwrap_err();
    assert!(
        matches!(&err, CalibrationError::NotApplicable { parameter, reason }
        if parameter == "lengths" && reason.contains("prismatic")),
        "{err:?}"
    );
    let err = calibrate(&csg, &groups("precurvature"), &samples, &Options::default()).unwrap_err();
    assert!(
        matches!(&err, CalibrationError::NotApplicable { parameter, .. }
        if parameter == "precurvature"),
        "{err:?}"
    );
    let pacoma = nominal("pacoma");
    let one = synthesize(
        &pacoma,
        &Synthesis {
            samples: 2,
            ..Synthesis::default()
        },
    )
    .unwrap();
    let err = calibrate(
        &pacoma,
        &groups("lengths,offsets"),
        &one,
        &Options::default(),
    )
    .unwrap_err();
    assert_eq!(
        err,
        CalibrationError::TooFewResiduals {
            residuals: 12,
            parameters: 12
        }
    );
    let bad = Options {
        weights: pcr_fmu::estimation::calibration::Weights {
            position: 0.0,
            rotation: 1e-3,
        },
        ..Options::default()
    };
    let err = calibrate(&pacoma, &groups("E"), &one, &bad).unwrap_err();
    assert_eq!(
        err,
        CalibrationError::BadWeight {
            name: "position",
            value: 0.0
        }
    );
    let mut nan = one.clone();
    nan[1].q[3] = f64::NAN;
    let err = calibrate(&pacoma, &groups("E"), &nan, &Options::default()).unwrap_err();
    assert_eq!(err, CalibrationError::NonFiniteSample { sample: 2 });
}

#[test]
fn synthetic_samples_follow_the_seed_and_the_truth() {
    let truth = nominal("pacoma");
    let spec = Synthesis {
        samples: 8,
        noise: pcr_fmu::estimation::calibration::Weights {
            position: 0.0,
            rotation: 0.0,
        },
        ..Synthesis::default()
    };
    let a = synthesize(&truth, &spec).unwrap();
    assert_eq!(a, synthesize(&truth, &spec).unwrap());
    assert_ne!(
        a,
        synthesize(&truth, &Synthesis { seed: 2, ..spec }).unwrap()
    );
    // Without noise, the truth's forward solves give the measured poses.
    for e in pose_errors(&truth, &a).unwrap() {
        assert!(
            e.position_norm() < 1e-8 && e.rotation_norm() < 1e-8,
            "{e:?}"
        );
    }
}
