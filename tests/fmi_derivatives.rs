//! fmi2GetDirectionalDerivative against central finite differences of the
//! FMU's own outputs.

mod fmi_common;

use fmi_common::*;
use pcr_fmu::fmi::fmi2::common::fmi2GetDirectionalDerivative;
use pcr_fmu::fmi::table::{Causality, VarType};
use pcr_fmu::fmi::Model;

/// Inputs of `model` with their finite-difference steps.
fn inputs(model: Model) -> Vec<(String, f64)> {
    model
        .fmi2_scalars()
        .filter(|(v, _)| v.causality == Causality::Input && v.ty == VarType::Real)
        .map(|(v, k)| {
            let h = match v.unit {
                Some("N") => 1e-3,
                Some("N.m") => 1e-4,
                _ => 1e-6,
            };
            (v.element_name(k), h)
        })
        .collect()
}

/// Quality outputs (stability, stiffness, error estimate, rod base loads)
/// have no directional derivative.
fn is_quality(model: Model, vr: u32) -> bool {
    let (v, _) = model.fmi2_element(vr).unwrap();
    [
        "stable",
        "stability_margin",
        "error_estimate",
        "branch_changed",
        "K",
        "n0",
        "mz",
    ]
    .contains(&v.name)
}

#[test]
fn quality_outputs_refuse_directional_derivatives() {
    let f = Fmu::new(Model::Inverse);
    assert_eq!(f.init(), OK);
    let unknown = [f.vr("K[1,1]")];
    let known = [f.vr("p[1]")];
    let mut d = [0.0];
    // SAFETY: a live instance, arrays of the lengths passed.
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknown.as_ptr(),
            1,
            known.as_ptr(),
            1,
            [1.0].as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, ERROR);
}

fn check(model: Model) {
    let f = Fmu::new(model);
    assert_eq!(f.set_real(&["tolerance"], &[1e-13]), OK);
    assert_eq!(f.set_int("max_iterations", 200), OK);
    assert_eq!(f.init(), OK);
    // A loaded, tilted configuration, away from symmetry.
    let (names, values): (Vec<&str>, Vec<f64>) = match model {
        Model::Inverse => (
            vec!["p[1]", "p[3]", "rpy[1]", "rpy[3]", "F[1]", "F[3]", "M[2]"],
            vec![0.01, 0.48, 0.05, -0.03, 0.8, -4.0, 0.1],
        ),
        Model::Forward => (
            vec!["q[1]", "q[4]", "F[2]", "F[3]", "M[1]"],
            vec![0.45, 0.35, -0.6, -3.0, 0.05],
        ),
        Model::Wrench => unreachable!("PcrWrench provides no derivatives"),
    };
    assert_eq!(f.set_real(&names, &values), OK);
    let unknown: Vec<u32> = f
        .real_outputs()
        .into_iter()
        .filter(|&vr| vr != f.vr("residual_norm") && !is_quality(model, vr))
        .collect();
    let (_, y0) = f.get_real_vr(&unknown);
    for (name, h) in inputs(model) {
        let known = [f.vr(&name)];
        let mut d = vec![f64::NAN; unknown.len()];
        // SAFETY: arrays of the stated lengths.
        let s = unsafe {
            fmi2GetDirectionalDerivative(
                f.c,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                1,
                [1.0].as_ptr(),
                d.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK);
        let (_, u0) = f.get_real(&[&name]);
        assert_eq!(f.set_real(&[&name], &[u0[0] + h]), OK);
        let (_, yp) = f.get_real_vr(&unknown);
        assert_eq!(f.set_real(&[&name], &[u0[0] - h]), OK);
        let (_, ym) = f.get_real_vr(&unknown);
        assert_eq!(f.set_real(&[&name], &[u0[0]]), OK);
        assert_eq!(f.get_real_vr(&unknown).1.len(), y0.len());
        let scale = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0, "{name}: zero column");
        for (k, vr) in unknown.iter().enumerate() {
            let fd = (yp[k] - ym[k]) / (2.0 * h);
            let err = (fd - d[k]).abs();
            assert!(
                err <= 1e-5 * d[k].abs().max(1e-3 * scale),
                "{model:?} d(vr {vr})/d({name}): analytic {} vs fd {fd}",
                d[k]
            );
        }
    }
    // A seed vector combines the columns linearly; residual_norm has derivative 0.
    let known = f.vrs(&names[..2]);
    let unknown2 = [unknown[0], f.vr("residual_norm")];
    let mut d = [f64::NAN; 2];
    // SAFETY: arrays of the stated lengths.
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknown2.as_ptr(),
            2,
            known.as_ptr(),
            2,
            [0.0, 0.0].as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!((s, d), (OK, [0.0, 0.0]));
    // Knowns must be inputs, unknowns outputs.
    let bad = [f.vr("L")];
    // SAFETY: arrays of length 1.
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknown.as_ptr(),
            1,
            bad.as_ptr(),
            1,
            [1.0].as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!(s, ERROR);
}

#[test]
fn inverse_directional_derivatives_match_finite_differences() {
    check(Model::Inverse);
}

#[test]
fn forward_directional_derivatives_match_finite_differences() {
    check(Model::Forward);
}
