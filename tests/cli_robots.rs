//! The CLI's robots: `pcr robots`, `pcr robot show` read back by
//! `--robot FILE`, an edited description (every joint clamped), PACOMA
//! parameter files, descriptions refused naming the leg and the field, and
//! `pcr fmu` without shipped FMUs.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("pcr runs")
}

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("pcr_cli_robots_{}_{name}", std::process::id()))
}

fn q_of(json: &str) -> Vec<f64> {
    let v: Value = serde_json::from_str(json).expect("JSON");
    v["q"]
        .as_array()
        .expect("q")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

const START: &str = "0,0.02,0.48,0,0,0";

#[test]
fn robots_lists_the_presets() {
    let text = stdout(&pcr(&["robots"]));
    for name in ["pacoma", "csg_benchmark", "csg_ik"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} in {text}"
        );
    }
}

#[test]
fn a_shown_preset_reads_back_and_edited_joints_solve() {
    let shown = stdout(&pcr(&["robot", "show", "csg_benchmark"]));
    let file = temp("csg.json");
    std::fs::write(&file, &shown).unwrap();
    let path = file.to_str().unwrap();
    let preset = q_of(&stdout(&pcr(&[
        "--robot",
        "csg_benchmark",
        "ik",
        "--pose",
        START,
    ])));
    let from_file = q_of(&stdout(&pcr(&["--robot", path, "ik", "--pose", START])));
    assert_eq!(preset, from_file, "the file is the preset");
    // Every joint clamped: the 42-unknown robot solves, to other lengths.
    let mut d: Value = serde_json::from_str(&shown).unwrap();
    for leg in d["legs"].as_array_mut().unwrap() {
        leg["base"]["joint"] = "prismatic".into();
        leg["tip"]["joint"] = "clamped".into();
    }
    std::fs::write(&file, d.to_string()).unwrap();
    let out = stdout(&pcr(&[
        "--robot",
        path,
        "ik",
        "--pose",
        "0.01,0.02,0.47,0.05,0,0",
    ]));
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["converged"], true);
    assert_eq!(v["stable"], true);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn a_pacoma_parameter_file_still_loads() {
    let file = temp("params.json");
    std::fs::write(&file, r#"{"m_platform": 0.2}"#).unwrap();
    let out = stdout(&pcr(&[
        "--robot",
        file.to_str().unwrap(),
        "ik",
        "--pose",
        "0,0,0.5,0,0,0",
    ]));
    let v: Value = serde_json::from_str(&out).unwrap();
    // The legs carry the platform's weight: Σ f_leg,z = m g.
    let fz: f64 = v["f_leg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f[2].as_f64().unwrap())
        .sum();
    assert!((fz - 0.2 * 9.81).abs() < 1e-8, "{fz}");
    let _ = std::fs::remove_file(&file);
}

/// The error of `--robot` with the description `d`, edited by `edit`.
fn refusal(edit: impl FnOnce(&mut Value)) -> String {
    let mut d: Value =
        serde_json::from_str(&stdout(&pcr(&["robot", "show", "csg_benchmark"]))).unwrap();
    edit(&mut d);
    let file = temp(&format!("bad{}.json", rand_tag(&d)));
    std::fs::write(&file, d.to_string()).unwrap();
    let out = pcr(&["--robot", file.to_str().unwrap(), "ik", "--pose", START]);
    let _ = std::fs::remove_file(&file);
    assert_eq!(out.status.code(), Some(2), "a usage error");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A tag for the file of `d` (its length and a checksum of its text).
fn rand_tag(d: &Value) -> String {
    let t = d.to_string();
    format!("{}_{}", t.len(), t.bytes().map(u64::from).sum::<u64>())
}

#[test]
fn bad_descriptions_are_refused_naming_the_leg_and_the_field() {
    let e = refusal(|d| d["legs"][2]["rod"]["radius"] = 0.0.into());
    assert!(e.contains("leg 3") && e.contains("radius"), "{e}");
    let e = refusal(|d| d["legs"][0]["base"]["joint"] = "hinge".into());
    assert!(e.contains("hinge"), "{e}");
    let e = refusal(|d| d["legs"][4]["tip"]["joint"] = "spherical".into());
    assert!(e.contains("leg 5") && e.contains("tip.joint"), "{e}");
    let e = refusal(|d| d["legs"][1]["rod"]["length"] = 0.3.into());
    assert!(e.contains("leg 2") && e.contains("length"), "{e}");
    let e = refusal(|d| d["legs"][0]["base"]["limits"] = serde_json::json!([0.3, 0.1]));
    assert!(e.contains("leg 1") && e.contains("limits"), "{e}");
    let e = refusal(|d| {
        d["solver"]["accuracy"] = 1e-11.into();
        d["solver"]["rod_steps"] = 8.into();
    });
    assert!(
        e.contains("solver.accuracy") && e.contains("rod_steps"),
        "{e}"
    );
}

#[test]
fn fmu_without_shipped_fmus_says_where_it_looked() {
    let dir = temp("no_fmus");
    std::fs::create_dir_all(&dir).unwrap();
    let out = pcr(&[
        "--robot",
        "csg_ik",
        "fmu",
        "--model",
        "inverse",
        "--out",
        temp("x.fmu").to_str().unwrap(),
        "--from",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("PcrInverse.fmu") && e.contains("--from"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
