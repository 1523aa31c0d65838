//! The `pcr` command line, run as a separate process: JSON and CSV outputs
//! against the library, round trips, batch warm/cold agreement, robot files,
//! exit codes.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output};

use nalgebra::Vector3;
use pcr_fmu::{InverseSolver, Pose, Robot, RobotParams, Wrench};
use serde_json::Value;

/// Published IK motor angles of `model.md` (legacy_bcs, roll 10°), rad.
const Q_CHECK: [f64; 6] = [
    0.48785652, 0.48785652, 0.42037453, 0.28121425, 0.28121425, 0.42037453,
];

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("run pcr")
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// Run and require exit code 0; parse the JSON on stdout.
fn json(args: &[&str]) -> Value {
    let out = pcr(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    serde_json::from_str(&stdout(&out)).expect("JSON on stdout")
}

fn vec_of(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn csv_list(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// A file in the target's scratch directory with `contents`.
fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// Parsed CSV output: header and rows of strings.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    // An empty field is an output of a failed row.
    rows.iter()
        .map(|r| match r[k].as_str() {
            "" => f64::NAN,
            x => x.parse().unwrap(),
        })
        .collect()
}

/// The expected CSV header (FMU structured names).
fn expected_header() -> Vec<String> {
    let mut h = Vec::new();
    for (name, n) in [("p", 3), ("rpy", 3), ("quat", 4), ("q", 6), ("tau", 6)] {
        h.extend((1..=n).map(|i| format!("{name}[{i}]")));
    }
    for (name, n) in [("f_leg", 3), ("q_u", 2)] {
        for i in 1..=6 {
            h.extend((1..=n).map(|j| format!("{name}[{i},{j}]")));
        }
    }
    h.extend(
        [
            "residual_norm",
            "iterations",
            "converged",
            "stable",
            "stability_margin",
            "error_estimate",
            "branch_changed",
            "failure",
        ]
        .map(String::from),
    );
    for (name, rows, cols) in [("K", 6, 6), ("n0", 6, 3)] {
        for i in 1..=rows {
            h.extend((1..=cols).map(|j| format!("{name}[{i},{j}]")));
        }
    }
    h.extend((1..=6).map(|i| format!("mz[{i}]")));
    h.push("message".into());
    h
}

#[test]
fn ik_at_home_prints_every_key_and_the_library_motor_angles() {
    let v = json(&["ik", "--pose", "0,0,0.5,0,0,0"]);
    for (key, len) in [
        ("q", 6),
        ("p", 3),
        ("rpy", 3),
        ("quat", 4),
        ("tau", 6),
        ("f_leg", 6),
        ("q_u", 6),
    ] {
        assert_eq!(v[key].as_array().map(Vec::len), Some(len), "key {key}");
    }
    for leg in 0..6 {
        assert_eq!(v["f_leg"][leg].as_array().unwrap().len(), 3);
        assert_eq!(v["q_u"][leg].as_array().unwrap().len(), 2);
    }
    assert_eq!(v["converged"], Value::Bool(true));
    assert!(v["iterations"].as_u64().is_some());
    assert!(v["residual_norm"].as_f64().unwrap() <= 1e-10);
    assert!(v.get("centerlines").is_none());

    let mut ik = InverseSolver::new(Robot::new(RobotParams::default()).unwrap());
    let sol = ik.solve(&Pose::home(), &Wrench::default()).unwrap();
    assert_eq!(vec_of(&v, "q"), sol.q.to_vec());
    assert_eq!(vec_of(&v, "tau"), sol.tau.to_vec());
    assert_eq!(vec_of(&v, "p"), vec![0.0, 0.0, 0.5]);
}

#[test]
fn fk_of_the_ik_motor_angles_gives_back_the_pose() {
    let cases: [(&str, &[&str]); 2] = [
        ("0,0,0.5,0,0,0", &[]),
        (
            "0.05,-0.03,0.48,0.1,-0.05,0.2",
            &[
                "--force=1,-2,-5",
                "--moment=0.1,0,-0.05",
                "--platform-mass=0.3",
            ],
        ),
    ];
    for (pose, opts) in cases {
        let mut args = vec!["ik", "--pose", pose];
        args.extend_from_slice(opts);
        let ik = json(&args);
        let q = csv_list(&vec_of(&ik, "q"));
        let mut args = vec!["fk", "--q", &q];
        args.extend_from_slice(opts);
        let fk = json(&args);
        let want: Vec<f64> = pose.split(',').map(|x| x.parse().unwrap()).collect();
        let got: Vec<f64> = [vec_of(&fk, "p"), vec_of(&fk, "rpy")].concat();
        assert!(
            common::max_abs_diff(&got, &want) < 1e-9,
            "pose {pose}: got {got:?}"
        );
        assert!(common::max_abs_diff(&vec_of(&fk, "tau"), &vec_of(&ik, "tau")) < 1e-8);
    }
}

#[test]
fn centerlines_are_six_rods_from_crank_tip_to_joint() {
    let v = json(&["ik", "--pose", "0,0,0.5,0,0,0", "--centerlines"]);
    let lines = v["centerlines"].as_array().expect("centerlines");
    assert_eq!(lines.len(), 6);
    let steps = (RobotParams::default().initial_rod_steps() as usize)
        .max(pcr_fmu::solver::CENTERLINE_POINTS as usize - 1);
    for line in lines {
        let pts = line.as_array().unwrap();
        assert_eq!(pts.len(), steps + 1);
        let last: Vec<f64> = pts[steps]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        // The rods end on the platform plane z = 0.5 at zero rotation.
        assert!((last[2] - 0.5).abs() < 1e-9, "tip {last:?}");
    }
}

/// Helix-like poses with varying wrenches, as an `ik --poses` CSV.
fn pose_rows() -> Vec<[f64; 12]> {
    (0..6)
        .map(|k| {
            let a = f64::from(k) * 0.15;
            [
                0.05 * a.cos(),
                0.05 * a.sin(),
                0.45 + 0.01 * f64::from(k),
                0.02 * f64::from(k),
                -0.01 * f64::from(k),
                0.03,
                0.5 * f64::from(k),
                0.0,
                -2.0 - f64::from(k),
                0.0,
                0.02 * f64::from(k),
                0.0,
            ]
        })
        .collect()
}

fn rows_csv(header: &str, rows: &[Vec<f64>]) -> String {
    let mut s = format!("{header}\n");
    for r in rows {
        s.push_str(&csv_list(r));
        s.push('\n');
    }
    s
}

fn run_csv(args: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let out = pcr(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    parse_csv(&stdout(&out))
}

#[test]
fn batch_ik_and_fk_warm_and_cold_agree_and_honour_the_wrench() {
    let rows = pose_rows();
    let header = "x,y,z,roll,pitch,yaw,fx,fy,fz,mx,my,mz";
    let text = rows_csv(header, &rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>());
    let poses = temp_file("cli_poses.csv", &text);
    let poses = poses.to_str().unwrap();

    let (h, warm) = run_csv(&["ik", "--poses", poses]);
    assert_eq!(h, expected_header());
    assert_eq!(warm.len(), rows.len());
    let (h_cold, cold) = run_csv(&["ik", "--poses", poses, "--cold"]);
    assert_eq!(h_cold, h);
    let values = |rows: &[Vec<String>], name: &str| column(&h, rows, name);
    let quality = |n: &str| n.starts_with("K[") || n == "stability_margin" || n == "error_estimate";
    let text = |rows: &[Vec<String>]| {
        rows.iter()
            .map(|r| r[h.len() - 1].clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(h.last().map(String::as_str), Some("message"));
    assert_eq!(
        text(&warm),
        text(&cold),
        "messages of the warm and cold runs"
    );
    for name in h.iter().filter(|n| {
        !matches!(n.as_str(), "iterations" | "residual_norm" | "message") && !quality(n)
    }) {
        let d = common::max_abs_diff(&values(&warm, name), &values(&cold, name));
        assert!(d < 1e-9, "column {name}: warm and cold differ by {d:e}");
    }
    // the stiffness agrees to the accuracy of its grid (relative 1e-6)
    for name in h
        .iter()
        .filter(|n| n.starts_with("K[") || *n == "stability_margin")
    {
        let d = common::max_abs_diff(&values(&warm, name), &values(&cold, name));
        assert!(
            d < 1e-6 * 2000.0,
            "column {name}: warm and cold differ by {d:e}"
        );
    }
    assert!(values(&warm, "converged").iter().all(|c| *c == 1.0));
    assert!(values(&warm, "stable").iter().all(|c| *c == 1.0));
    assert!(values(&warm, "error_estimate")
        .iter()
        .all(|e| *e > 0.0 && *e <= 1e-9));

    // Each row equals a single solve with the row's wrench as options, and
    // differs from the unloaded solve.
    let k = 4;
    let r = &rows[k];
    let pose = csv_list(&r[..6]);
    let force = format!("--force={}", csv_list(&r[6..9]));
    let moment = format!("--moment={}", csv_list(&r[9..]));
    let single = json(&["ik", "--pose", &pose, &force, &moment]);
    let unloaded = json(&["ik", "--pose", &pose]);
    let row_q: Vec<f64> = (1..=6)
        .map(|i| values(&warm, &format!("q[{i}]"))[k])
        .collect();
    assert!(common::max_abs_diff(&row_q, &vec_of(&single, "q")) < 1e-9);
    assert!(common::max_abs_diff(&row_q, &vec_of(&unloaded, "q")) > 1e-5);

    // FK of the motor angles with the same wrenches gives back the poses.
    let q_rows: Vec<Vec<f64>> = (0..rows.len())
        .map(|k| {
            let mut r: Vec<f64> = (1..=6)
                .map(|i| values(&warm, &format!("q[{i}]"))[k])
                .collect();
            r.extend_from_slice(&rows[k][6..]);
            r
        })
        .collect();
    let qs = temp_file(
        "cli_qs.csv",
        &rows_csv("q1,q2,q3,q4,q5,q6,fx,fy,fz,mx,my,mz", &q_rows),
    );
    let qs = qs.to_str().unwrap();
    let (hf, fk_warm) = run_csv(&["fk", "--qs", qs]);
    assert_eq!(hf, h);
    let (_, fk_cold) = run_csv(&["fk", "--qs", qs, "--cold"]);
    for (i, name) in ["p[1]", "p[2]", "p[3]", "rpy[1]", "rpy[2]", "rpy[3]"]
        .iter()
        .enumerate()
    {
        let want: Vec<f64> = rows.iter().map(|r| r[i]).collect();
        assert!(
            common::max_abs_diff(&column(&hf, &fk_warm, name), &want) < 1e-9,
            "{name}"
        );
        assert!(
            common::max_abs_diff(&column(&hf, &fk_cold, name), &want) < 1e-9,
            "{name}"
        );
    }
}

#[test]
fn batch_without_wrench_columns_uses_the_force_option() {
    let text = "x,y,z,roll,pitch,yaw\n0,0,0.5,0,0,0\n0.01,0,0.5,0,0,0\n";
    let poses = temp_file("cli_poses_nowrench.csv", text);
    let poses = poses.to_str().unwrap();
    let (h, rows) = run_csv(&["ik", "--poses", poses, "--force=0,0,-5"]);
    let single = json(&["ik", "--pose", "0.01,0,0.5,0,0,0", "--force=0,0,-5"]);
    let q: Vec<f64> = (1..=6)
        .map(|i| column(&h, &rows, &format!("q[{i}]"))[1])
        .collect();
    assert!(common::max_abs_diff(&q, &vec_of(&single, "q")) < 1e-9);
}

#[test]
fn robot_file_is_honoured() {
    let legacy = temp_file("cli_legacy.json", r#"{ "legacy_bcs": true }"#);
    let legacy = legacy.to_str().unwrap();
    let pose = format!("0,0,0.5,{},0,0", 10f64.to_radians());
    let v = json(&["ik", "--pose", &pose, "--robot", legacy]);
    let q = vec_of(&v, "q");
    assert!(common::max_abs_diff(&q, &Q_CHECK) < 5e-7, "q = {q:?}");
    let flag = json(&["ik", "--pose", &pose, "--legacy-bcs"]);
    assert_eq!(vec_of(&flag, "q"), q);
    let corrected = json(&["ik", "--pose", &pose]);
    assert!(common::max_abs_diff(&vec_of(&corrected, "q"), &Q_CHECK) > 2e-6);

    // m_platform from the file equals --platform-mass; the option wins.
    let q_check = csv_list(&Q_CHECK);
    let heavy = temp_file(
        "cli_heavy.json",
        r#"{"m_platform": 0.5, "legacy_bcs": true}"#,
    );
    let heavy = heavy.to_str().unwrap();
    let file = json(&["fk", "--q", &q_check, "--robot", heavy]);
    let opt = json(&[
        "fk",
        "--q",
        &q_check,
        "--legacy-bcs",
        "--platform-mass",
        "0.5",
    ]);
    assert_eq!(vec_of(&file, "p"), vec_of(&opt, "p"));
    let p = vec_of(&file, "p");
    assert!((p[1] - 7.30108e-4).abs() < 1.2e-6 && (p[2] - 0.497398602).abs() < 2e-6);
    let light = json(&["fk", "--q", &q_check, "--robot", heavy, "--platform-mass=0"]);
    assert!((vec_of(&light, "p")[2] - p[2]).abs() > 1e-4);
}

/// `--accuracy` and the robot file's `accuracy` ask for the same target:
/// the error estimate of the answer meets it (the default's does not); on a
/// fixed grid it is refused.
#[test]
fn accuracy_is_met_from_the_option_and_from_the_robot_file() {
    let side = "--force=3,-1,0";
    let default = json(&["ik", "--pose", "0,0,0.5,0,0,0", side]);
    let est = |v: &Value| v["error_estimate"].as_f64().expect("an error estimate");
    assert!(est(&default) > 1e-11, "{}", est(&default));
    let asked = json(&["ik", "--pose", "0,0,0.5,0,0,0", side, "--accuracy", "1e-11"]);
    assert!(est(&asked) <= 1e-11, "{}", est(&asked));
    let file = temp_file("cli_accuracy.json", r#"{"accuracy": 1e-11}"#);
    let from_file = json(&[
        "ik",
        "--pose",
        "0,0,0.5,0,0,0",
        side,
        "--robot",
        file.to_str().unwrap(),
    ]);
    assert_eq!(vec_of(&from_file, "q"), vec_of(&asked, "q"));
    let fixed = temp_file("cli_accuracy_fixed.json", r#"{"rod_steps": 8}"#);
    let out = pcr(&[
        "ik",
        "--pose",
        "0,0,0.5,0,0,0",
        "--accuracy",
        "1e-11",
        "--robot",
        fixed.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
    assert!(stderr(&out).contains("`accuracy`"), "{}", stderr(&out));
}

/// Exit code 2, exactly one line on stderr, nothing on stdout.
fn assert_usage_error(args: &[&str]) {
    let out = pcr(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
    assert!(err.starts_with("error"), "{args:?}: {err:?}");
    assert!(out.stdout.is_empty(), "{args:?}");
}

#[test]
fn bad_arguments_exit_2_with_one_line() {
    let home = "0,0,0.5,0,0,0";
    let unknown = temp_file("cli_unknown_field.json", r#"{"legacy": true}"#);
    let bad_json = temp_file("cli_bad.json", "{ b: ");
    let bad_param = temp_file("cli_bad_param.json", r#"{"E": -1}"#);
    let bad_header = temp_file("cli_bad_header.csv", "x,y,z,roll,pitch\n0,0,0.5,0,0\n");
    let bad_field = temp_file(
        "cli_bad_field.csv",
        "x,y,z,roll,pitch,yaw\n0,0,0.5,0,zero,0\n",
    );
    let short_row = temp_file("cli_short_row.csv", "x,y,z,roll,pitch,yaw\n0,0,0.5,0,0\n");
    let wrench = temp_file(
        "cli_wrench.csv",
        "x,y,z,roll,pitch,yaw,fx,fy,fz,mx,my,mz\n0,0,0.5,0,0,0,0,0,-1,0,0,0\n",
    );
    let path = |p: &PathBuf| p.to_str().unwrap().to_owned();
    let cases: Vec<Vec<String>> = vec![
        vec![],
        vec!["ik".into()],
        vec!["sideways".into()],
        vec!["ik".into(), "--pose".into(), "0,0,0.5".into()],
        vec!["ik".into(), "--pose".into(), "0,0,0.5,0,0,x".into()],
        vec!["ik".into(), "--pose".into(), "0,0,0.5,0,0,NaN".into()],
        vec!["fk".into(), "--q".into(), "0,0,0,0,0".into()],
        vec!["ik".into(), "--pose".into(), home.into(), "--bogus".into()],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--force=1,2".into(),
        ],
        vec!["ik".into(), "--pose".into(), home.into(), "--cold".into()],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--poses".into(),
            path(&wrench),
        ],
        vec![
            "ik".into(),
            "--poses".into(),
            path(&wrench),
            "--centerlines".into(),
        ],
        vec![
            "ik".into(),
            "--poses".into(),
            path(&wrench),
            "--force=0,0,-1".into(),
        ],
        vec!["ik".into(), "--poses".into(), "/no/such/file.csv".into()],
        vec!["ik".into(), "--poses".into(), path(&bad_header)],
        vec!["ik".into(), "--poses".into(), path(&bad_field)],
        vec!["ik".into(), "--poses".into(), path(&short_row)],
        vec!["fk".into(), "--qs".into(), path(&wrench)],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--platform-mass=-1".into(),
        ],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--robot".into(),
            path(&unknown),
        ],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--robot".into(),
            path(&bad_json),
        ],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--robot".into(),
            path(&bad_param),
        ],
        vec![
            "ik".into(),
            "--pose".into(),
            home.into(),
            "--robot".into(),
            "/no/such.json".into(),
        ],
    ];
    for args in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_usage_error(&args);
    }
    let out = pcr(&["ik", "--pose", home, "--robot", &path(&unknown)]);
    assert!(stderr(&out).contains("unknown field `legacy`"));
}

#[test]
fn help_names_units_and_frames() {
    let out = pcr(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    for word in ["rad", "N.m", "world", "ZYX", "Exit codes"] {
        assert!(text.contains(word), "--help lacks {word}");
    }
    let out = pcr(&["ik", "--help"]);
    assert!(stdout(&out).contains("converged = 0"));
}

#[test]
fn unreachable_pose_exits_1_with_the_reason_and_no_answer() {
    let out = pcr(&["ik", "--pose", "0,0,2,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("ik failed"), "{}", stderr(&out));
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["converged"], Value::Bool(false));
    assert_eq!(v["failure"], Value::from(3), "out of reach");
    assert!(v["message"].as_str().unwrap().contains("reach"), "{v}");
    for key in ["q", "p", "stable", "stability_margin", "K"] {
        let nulls = match &v[key] {
            Value::Array(a) => a
                .iter()
                .flat_map(|x| x.as_array().cloned().unwrap_or(vec![x.clone()]))
                .all(|x| x.is_null()),
            x => x.is_null(),
        };
        assert!(nulls, "{key} = {}", v[key]);
    }
}

#[test]
fn batch_row_that_fails_is_empty_but_for_its_failure_code_and_message() {
    let text = "x,y,z,roll,pitch,yaw\n0,0,0.5,0,0,0\n0,0,2,0,0,0\n0.01,0,0.5,0,0,0\n";
    let poses = temp_file("cli_poses_unreachable.csv", text);
    let out = pcr(&["ik", "--poses", poses.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("row 2"), "{}", stderr(&out));
    let (h, rows) = parse_csv(&stdout(&out));
    assert_eq!(rows.len(), 3);
    assert_eq!(column(&h, &rows, "converged"), vec![1.0, 0.0, 1.0]);
    assert_eq!(column(&h, &rows, "failure"), vec![0.0, 3.0, 0.0]);
    let message = h.iter().position(|c| c == "message").unwrap();
    assert!(rows[1][message].contains("reach"), "{:?}", rows[1][message]);
    assert!(rows[0][message].is_empty() && rows[2][message].is_empty());
    for (k, name) in h.iter().enumerate() {
        if !["converged", "failure", "message"].contains(&name.as_str()) {
            assert!(
                rows[1][k].is_empty(),
                "{name} = {} in a failed row",
                rows[1][k]
            );
        }
    }
    let q1 = column(&h, &rows, "q[1]");
    assert_ne!(q1[2], q1[0]);
    assert_eq!(column(&h, &rows, "stable")[0], 1.0);

    let mut ik = InverseSolver::new(Robot::new(RobotParams::default()).unwrap());
    let pose = Pose::from_rpy(Vector3::new(0.01, 0.0, 0.5), Vector3::zeros());
    let sol = ik.solve(&pose, &Wrench::default()).unwrap();
    assert!((q1[2] - sol.q[0]).abs() < 1e-9);
}

/// Home motor angles (rad) from the CLI's own IK.
fn home_q() -> Vec<f64> {
    vec_of(&json(&["ik", "--pose", "0,0,0.5,0,0,0"]), "q")
}

#[test]
fn an_unstable_answer_is_flagged_and_warned_about() {
    let q = csv_list(&home_q());
    let ok = pcr(&["fk", "--q", &q, "--force", "0,0,-20"]);
    assert_eq!(ok.status.code(), Some(0));
    assert!(!stderr(&ok).contains("unstable"), "{}", stderr(&ok));
    let v: Value = serde_json::from_str(&stdout(&ok)).unwrap();
    assert_eq!(v["stable"], Value::Bool(true));
    assert!(v["stability_margin"].as_f64().unwrap() > 0.0);
    assert!(v["K"][2][2].as_f64().unwrap() > 500.0);
    let e = v["error_estimate"].as_f64().unwrap();
    assert!(e > 0.0 && e <= 1e-9, "error estimate {e}");
    // 60 N: the symmetric branch, beyond the 49 N buckling load
    let bad = pcr(&["fk", "--q", &q, "--force", "0,0,-60"]);
    assert_eq!(bad.status.code(), Some(0), "{}", stderr(&bad));
    assert!(
        stderr(&bad).contains("warning: unstable equilibrium"),
        "{}",
        stderr(&bad)
    );
    let v: Value = serde_json::from_str(&stdout(&bad)).unwrap();
    assert_eq!(v["stable"], Value::Bool(false));
    assert!(v["stability_margin"].as_f64().unwrap() < 0.0);
}

#[test]
fn a_batch_warns_about_an_unstable_row_and_goes_on() {
    let q = home_q();
    let rows: Vec<Vec<f64>> = [-20.0, -40.0, -60.0, -40.0, -20.0]
        .iter()
        .map(|fz| {
            q.iter()
                .copied()
                .chain([0.0, 0.0, *fz, 0.0, 0.0, 0.0])
                .collect()
        })
        .collect();
    let path = temp_file(
        "cli_unstable.csv",
        &rows_csv("q1,q2,q3,q4,q5,q6,fx,fy,fz,mx,my,mz", &rows),
    );
    let out = pcr(&["fk", "--qs", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("row 3 (line 4): unstable equilibrium"),
        "{err}"
    );
    assert!(!err.contains("row 2 ") && !err.contains("row 4 "), "{err}");
    let (h, table) = parse_csv(&stdout(&out));
    assert_eq!(table.len(), 5);
    assert_eq!(column(&h, &table, "stable"), vec![1.0, 1.0, 0.0, 1.0, 1.0]);
}

#[test]
fn params_prints_the_defaults_and_a_completed_robot_file() {
    let out = pcr(&["params", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let got: RobotParams = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(got, RobotParams::default());
    let json: Value = serde_json::from_str(&stdout(&out)).unwrap();
    let keys = "b D t d l1 L r E nu rho kappa m_platform";
    for key in keys.split(' ') {
        assert!(json[key].is_number(), "{key} missing in {json}");
    }
    let file = temp_file("params_longer_rods.json", r#"{"L": 0.6}"#);
    let out = pcr(&["params", "--robot", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let got: RobotParams = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(got.rod_length, 0.6);
    assert_eq!(got.base_edge, RobotParams::default().base_edge);
    let file = temp_file("params_negative_length.json", r#"{"L": -1}"#);
    let out = pcr(&["params", "--robot", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
}

#[test]
fn columns_pick_the_outputs_of_a_batch() {
    let rows = pose_rows();
    let six: Vec<Vec<f64>> = rows.iter().map(|r| r[..6].to_vec()).collect();
    let poses = temp_file("cli_columns.csv", &rows_csv("x,y,z,roll,pitch,yaw", &six));
    let poses = poses.to_str().unwrap();
    let (h_all, all) = run_csv(&["ik", "--poses", poses]);
    for jobs in ["1", "2"] {
        let (h, some) = run_csv(&["ik", "--poses", poses, "--columns", "tau,q", "--jobs", jobs]);
        let mut expected: Vec<String> = (1..=6).map(|k| format!("q[{k}]")).collect();
        expected.extend((1..=6).map(|k| format!("tau[{k}]")));
        expected.push("message".into());
        assert_eq!(h, expected, "--jobs {jobs}");
        for name in &expected[..12] {
            assert_eq!(
                column(&h, &some, name),
                column(&h_all, &all, name),
                "{name}, --jobs {jobs}"
            );
        }
    }
    // `message`, always the last column, may be named
    let (h_q, q) = run_csv(&["ik", "--poses", poses, "--columns", "q"]);
    let (h_qm, qm) = run_csv(&["ik", "--poses", poses, "--columns", "q,message"]);
    assert_eq!(h_qm, h_q);
    assert_eq!(h_qm.last().map(String::as_str), Some("message"));
    assert_eq!(qm, q);
    assert_usage_error(&["ik", "--poses", poses, "--columns", "q,torque"]);
    assert_usage_error(&["ik", "--pose", "0,0,0.5,0,0,0", "--columns", "q"]);
    let out = pcr(&["ik", "--poses", poses, "--columns", "q,torque"]);
    assert!(stderr(&out).contains("`torque`"), "{}", stderr(&out));
}

#[test]
fn checks_off_gives_the_same_answers_without_the_checks() {
    // The start of the CSG benchmark's zigzag: 1 mm up in y and z a row.
    let rows: Vec<Vec<f64>> = (1..=12)
        .map(|k| {
            let s = 1e-3 * f64::from(k);
            vec![0.0, 0.02 + s, 0.48 + s, 0.0, 0.0, 0.0]
        })
        .collect();
    let poses = temp_file(
        "cli_checks_csg.csv",
        &rows_csv("x,y,z,roll,pitch,yaw", &rows),
    );
    let poses = poses.to_str().unwrap();
    let base = [
        "--robot",
        "csg_benchmark",
        "ik",
        "--poses",
        poses,
        "--jobs",
        "1",
    ];
    let with = |checks: &str| run_csv(&[&base[..], &["--checks", checks]].concat());
    let (h_on, on) = with("on");
    let (h_off, off) = with("off");
    assert_eq!(h_on, h_off);
    assert_eq!(h_on, expected_header());
    assert_eq!((on.len(), off.len()), (rows.len(), rows.len()));
    assert_eq!(
        run_csv(&base),
        (h_on.clone(), on.clone()),
        "on is the default"
    );
    for k in 1..=6 {
        let name = format!("q[{k}]");
        for (a, b) in column(&h_on, &on, &name)
            .iter()
            .zip(column(&h_off, &off, &name))
        {
            assert!((a - b).abs() <= 1e-9, "{name}: {a} vs {b}");
        }
    }
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    let unchecked = |name: &str| name.starts_with("K[") || name == "stability_margin";
    for (r_on, r_off) in on.iter().zip(&off) {
        for (k, name) in h_off.iter().enumerate() {
            if unchecked(name) || name == "stable" || name == "error_estimate" {
                assert_eq!(r_off[k], "", "{name} with the checks off");
                assert!(!r_on[k].is_empty(), "{name} with the checks on");
            } else if name != "message" {
                assert!(!r_off[k].is_empty(), "{name} with the checks off");
            }
        }
        assert_eq!(r_on[col(&h_on, "stable")], "1");
        assert_eq!(r_off[col(&h_off, "converged")], "1");
        let estimate: f64 = r_on[col(&h_on, "error_estimate")].parse().unwrap();
        assert!(estimate < 1e-9, "error estimate {estimate}");
    }
    // An accuracy needs the estimate: with one, the checks off leave out
    // the stability test alone.
    let (h_acc, acc) = run_csv(&[&base[..], &["--checks", "off", "--accuracy", "1e-9"]].concat());
    for r in &acc {
        assert_eq!(r[col(&h_acc, "stable")], "");
        assert_eq!(r[col(&h_acc, "stability_margin")], "");
        let estimate: f64 = r[col(&h_acc, "error_estimate")].parse().unwrap();
        assert!(estimate <= 1e-9, "error estimate {estimate}");
    }
    // A single solve: the checks' outputs are null in the JSON.
    let v = json(&[
        "--robot",
        "csg_benchmark",
        "ik",
        "--pose",
        "0,0.02,0.48,0,0,0",
        "--checks",
        "off",
    ]);
    assert_eq!(v["converged"], Value::Bool(true));
    for key in ["stable", "stability_margin", "error_estimate"] {
        assert_eq!(v[key], Value::Null, "{key}");
    }
    assert!(v["K"][0].as_array().unwrap().iter().all(Value::is_null));
    assert_usage_error(&["ik", "--poses", poses, "--checks", "maybe"]);
}
