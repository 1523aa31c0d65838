//! `pcr calibrate`: synthetic samples of a perturbed robot, the fit, its
//! report, its fitted robot file and its residuals file; data that cannot
//! identify a parameter; a bad data file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("pcr runs")
}

/// `pcr args`, which must succeed: its standard output.
fn pcr_ok(args: &[&str]) -> Vec<u8> {
    let out = pcr(args);
    assert!(
        out.status.success(),
        "pcr {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pcr_cli_calibrate_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn calibrate_recovers_a_perturbed_pacoma_and_writes_a_robot_that_fk_reads() {
    let dir = scratch("fit");
    let mut truth: Value = serde_json::from_slice(&pcr_ok(&["robot", "show", "pacoma"])).unwrap();
    let e_true = 1.04 * truth["legs"][0]["rod"]["E"].as_f64().unwrap();
    for leg in truth["legs"].as_array_mut().unwrap() {
        leg["rod"]["E"] = e_true.into();
    }
    truth["platform_mass"] = 0.25.into();
    let truth_file = dir.join("truth.json");
    std::fs::write(&truth_file, truth.to_string()).unwrap();
    let offsets = [0.01, -0.01, 0.005, 0.0, -0.005, 0.01];
    let list = offsets.map(|o| o.to_string()).join(",");
    let synth = pcr_ok(&[
        "calibrate",
        "--robot",
        s(&truth_file),
        "--synthesize",
        "40",
        "--load",
        "5,0.3",
        "--spread",
        "0.04,0.2",
        "--offsets",
        &list,
        "--seed",
        "3",
    ]);
    let csv = String::from_utf8(synth).unwrap();
    assert!(csv.starts_with("q1,q2,q3,q4,q5,q6,x,y,z,roll,pitch,yaw,fx,fy,fz,mx,my,mz\n"));
    assert_eq!(csv.lines().count(), 41);
    let data = dir.join("samples.csv");
    std::fs::write(&data, &csv).unwrap();
    let (fitted, residuals) = (dir.join("fitted.json"), dir.join("residuals.csv"));
    let out = pcr_ok(&[
        "calibrate",
        "--robot",
        "pacoma",
        "--data",
        s(&data),
        "--fit",
        "E,mass,offsets",
        "--out",
        s(&fitted),
        "--residuals",
        s(&residuals),
    ]);
    let report: Value = serde_json::from_slice(&out).unwrap();
    let params = report["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 8);
    let truth_of = |name: &str| match name {
        "E" => e_true,
        "platform_mass" => 0.25,
        n => offsets[n[7..8].parse::<usize>().unwrap() - 1],
    };
    for p in params {
        let name = p["name"].as_str().unwrap();
        let (v, se) = (
            p["value"].as_f64().unwrap(),
            p["std_error"].as_f64().unwrap(),
        );
        assert!((v - truth_of(name)).abs() <= 3.0 * se, "{p}");
        let method = if name.starts_with("offset") {
            "sensitivities"
        } else {
            "central_differences"
        };
        assert_eq!(p["jacobian"], method, "{p}");
    }
    let e = &params[0];
    assert!(
        (e["value"].as_f64().unwrap() - e["initial"].as_f64().unwrap()).abs()
            > 3.0 * e["std_error"].as_f64().unwrap()
    );
    assert_eq!(report["converged"], true);
    assert!(
        report["after"]["position_rms"].as_f64().unwrap()
            < 0.1 * report["before"]["position_rms"].as_f64().unwrap()
    );
    // The fitted robot is a --robot file with the fitted E and mass.
    pcr_ok(&[
        "fk",
        "--robot",
        s(&fitted),
        "--q",
        "0.3,0.3,0.3,0.3,0.3,0.3",
    ]);
    let robot: Value = serde_json::from_str(&std::fs::read_to_string(&fitted).unwrap()).unwrap();
    assert_eq!(robot["legs"][3]["rod"]["E"], e["value"]);
    assert_eq!(robot["platform_mass"], params[1]["value"]);
    // One residuals row per sample, 13 columns.
    let res = std::fs::read_to_string(&residuals).unwrap();
    let mut lines = res.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("sample,before_dx,before_dy,before_dz,before_rx"));
    assert_eq!(lines.clone().count(), 40);
    assert!(lines.all(|l| l.split(',').count() == 13));
}

#[test]
fn calibrate_names_what_the_data_cannot_identify_and_refuses_bad_files() {
    let dir = scratch("bad");
    let synth = pcr_ok(&["calibrate", "--robot", "csg_benchmark", "--synthesize", "6"]);
    let data = dir.join("samples.csv");
    std::fs::write(&data, &synth).unwrap();
    let out = pcr(&[
        "calibrate",
        "--robot",
        "csg_benchmark",
        "--data",
        s(&data),
        "--fit",
        "mass,offsets",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot identify platform_mass"), "{err}");
    assert!(out.stdout.is_empty());
    let out = pcr(&[
        "calibrate",
        "--robot",
        "csg_benchmark",
        "--data",
        s(&data),
        "--fit",
        "lengths",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("prismatic"));
    let out = pcr(&["calibrate", "--data", s(&data), "--fit", "stiffness"]);
    assert_eq!(out.status.code(), Some(2));
    let wrong = dir.join("wrong.csv");
    std::fs::write(&wrong, "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0,0,0.5\n").unwrap();
    let out = pcr(&["calibrate", "--data", s(&wrong), "--fit", "E"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("header must be"));
    let help = pcr(&["calibrate", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    for text in [
        "roll,pitch,yaw",
        "fx,fy,fz",
        "offset",
        "std_error",
        "--synthesize",
    ] {
        assert!(help.contains(text), "{text}");
    }
}
