//! `pcr wrench`: the wrench of `pcr ik` comes back from its `q` and `tau`
//! (one sample and a batch, PACOMA and the CSG benchmark); standard
//! deviations give a covariance; efforts no wrench explains fail with exit
//! code 1 and their failure code; a bad header is a usage error.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("pcr runs")
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("pcr_cli_wrench_{}_{name}", std::process::id()))
}

/// `pcr ik` under `(force, moment)`: its `q` and `tau`.
fn ik(robot: &str, pose: &str, force: &str, moment: &str) -> (Vec<f64>, Vec<f64>) {
    let out = pcr(&[
        "--robot",
        robot,
        "ik",
        "--pose",
        pose,
        &format!("--force={force}"),
        &format!("--moment={moment}"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    (numbers(&v["q"]), numbers(&v["tau"]))
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < tol, "{what}: {a:?} vs {b:?}");
    }
}

#[test]
fn one_sample_returns_the_wrench_of_ik_with_its_covariance() {
    let (f, m) = ([1.0, -0.5, -3.0], [0.05, 0.02, -0.03]);
    let (q, tau) = ik(
        "pacoma",
        "0.02,-0.01,0.48,0.05,-0.03,0.08",
        &list(&f),
        &list(&m),
    );
    let out = pcr(&[
        "wrench",
        "--q",
        &list(&q),
        "--tau",
        &list(&tau),
        "--tau-std",
        "0.01,0.01,0.01,0.01,0.01,0.01",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    assert_eq!(v["converged"], true);
    assert_eq!(v["failure"], 0);
    assert_close(&numbers(&v["F"]), &f, 1e-6, "F");
    assert_close(&numbers(&v["M"]), &m, 1e-7, "M");
    assert_close(&numbers(&v["p"]), &[0.02, -0.01, 0.48], 1e-8, "p");
    let cov: Vec<Vec<f64>> = v["W_cov"].as_array().unwrap().iter().map(numbers).collect();
    let sd = [numbers(&v["F_std"]), numbers(&v["M_std"])].concat();
    for k in 0..6 {
        assert!(cov[k][k] > 0.0);
        assert!((cov[k][k].sqrt() - sd[k]).abs() <= 1e-12 * sd[k].max(1e-300));
        for j in 0..6 {
            assert!((cov[k][j] - cov[j][k]).abs() <= 1e-12 * cov[k][k].max(cov[j][j]));
        }
    }
    assert!(v["condition"].as_f64().unwrap() >= 1.0);
    assert_eq!(v["ill_conditioned"], false);
}

#[test]
fn a_batch_of_csg_benchmark_samples_returns_each_wrench() {
    let loads = [
        ([0.0, 0.0, -1.0], [0.0, 0.0, 0.0]),
        ([0.3, -0.2, -0.5], [0.01, -0.02, 0.005]),
    ];
    let file = temp("samples.csv");
    let mut text = String::from("q1,q2,q3,q4,q5,q6,tau1,tau2,tau3,tau4,tau5,tau6\n");
    for (f, m) in &loads {
        let (q, tau) = ik("csg_benchmark", "0.01,0.03,0.47,0,0,0", &list(f), &list(m));
        text.push_str(&format!("{},{}\n", list(&q), list(&tau)));
    }
    std::fs::write(&file, text).unwrap();
    let out = pcr(&[
        "--robot",
        "csg_benchmark",
        "wrench",
        "--samples",
        file.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&file);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut reader = csv::Reader::from_reader(&out.stdout[..]);
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), loads.len());
    for (row, (f, m)) in rows.iter().zip(&loads) {
        let get = |name: &str| row[col(name)].parse::<f64>().unwrap();
        let sensed_f = [get("F[1]"), get("F[2]"), get("F[3]")];
        let sensed_m = [get("M[1]"), get("M[2]"), get("M[3]")];
        assert_close(&sensed_f, f, 1e-6, "F");
        assert_close(&sensed_m, m, 1e-7, "M");
        assert_eq!(&row[col("converged")], "1");
        assert_eq!(&row[col("W_cov[1,1]")], "", "no covariance without tau_std");
    }
    assert_eq!(header.iter().next_back(), Some("message"));
}

#[test]
fn efforts_no_wrench_explains_fail_with_their_code() {
    let (q, _) = ik("pacoma", "0,0,0.5,0,0,0", "0,0,0", "0,0,0");
    let out = pcr(&[
        "wrench",
        "--q",
        &list(&q),
        "--tau",
        "1000,1000,1000,1000,1000,1000",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    assert_eq!(v["converged"], false);
    let code = v["failure"].as_i64().unwrap();
    assert!(code == 1 || code == 2, "{v}");
    assert!(v["F"][0].is_null());
    assert!(!String::from_utf8_lossy(&out.stderr).is_empty());
}

#[test]
fn bad_arguments_and_headers_are_usage_errors() {
    let out = pcr(&["wrench", "--q", "0,0,0,0,0,NaN", "--tau", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(2));
    let out = pcr(&["wrench", "--q", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(2), "--q needs --tau");
    let file = temp("bad.csv");
    std::fs::write(&file, "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n").unwrap();
    let out = pcr(&["wrench", "--samples", file.to_str().unwrap()]);
    let _ = std::fs::remove_file(&file);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("tau1"));
}
