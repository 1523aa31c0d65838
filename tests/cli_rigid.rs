//! `pcr urdf` and `pcr rigid-fk`, run as separate processes: the URDF's
//! joints, limits and masses; the rigid FK against the library's closed-form
//! IK; batch CSV; exit codes.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output};

use common::rotation_angle_between;
use nalgebra::Vector3;
use pcr_fmu::model::rotation::rpy_to_matrix;
use pcr_fmu::model::MOTOR_LIMITS;
use pcr_fmu::rigid::RigidRobot;
use pcr_fmu::{Pose, Robot, RobotParams};
use serde_json::Value;

fn pcr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pcr"))
        .args(args)
        .output()
        .expect("run pcr")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn vec3(v: &Value, key: &str) -> Vector3<f64> {
    let a: Vec<f64> = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Vector3::new(a[0], a[1], a[2])
}

fn rigid() -> RigidRobot {
    RigidRobot::new(&Robot::new(RobotParams::default()).unwrap())
}

/// The value of attribute `attr` of the element that starts with `start`.
fn attribute(xml: &str, start: &str, attr: &str) -> f64 {
    let at = xml.find(start).unwrap_or_else(|| panic!("no `{start}`"));
    let rest = &xml[at..];
    let key = format!("{attr}=\"");
    let from = rest.find(&key).unwrap() + key.len();
    let to = from + rest[from..].find('"').unwrap();
    rest[from..to].parse().unwrap()
}

#[test]
fn urdf_has_the_joints_limits_and_masses_of_the_robot() {
    let out = pcr(&["urdf"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let xml = text(&out.stdout);
    assert_eq!(xml.matches("type=\"revolute\"").count(), 6);
    assert_eq!(xml.matches("type=\"continuous\"").count(), 15);
    assert_eq!(xml.matches("type=\"fixed\"").count(), 11);
    assert_eq!(xml.matches("<link name=").count(), 33);
    for n in 2..=6 {
        assert!(xml.contains(&format!("<link name=\"leg{n}_end\">")));
        assert!(xml.contains(&format!("<link name=\"platform_joint{n}\">")));
    }
    let motor = "<joint name=\"motor4\"";
    assert_eq!(attribute(&xml, motor, "lower"), MOTOR_LIMITS.0);
    assert_eq!(attribute(&xml, motor, "upper"), MOTOR_LIMITS.1);
    let p = RobotParams::default();
    let rod = p.density * std::f64::consts::PI * p.rod_radius.powi(2) * p.rod_length;
    let leg_mass = attribute(&xml, "<link name=\"leg2\">", "value");
    assert!((leg_mass - rod).abs() < 1e-15, "{leg_mass} vs {rod}");
    assert_eq!(attribute(&xml, "<link name=\"platform\">", "value"), 0.05);

    let heavy = pcr(&["urdf", "--platform-mass", "0.5"]);
    assert_eq!(heavy.status.code(), Some(0));
    let xml = text(&heavy.stdout);
    assert_eq!(attribute(&xml, "<link name=\"platform\">", "value"), 0.5);
}

#[test]
fn urdf_follows_the_robot_file_and_refuses_a_bad_one() {
    let file = temp_file("urdf_robot.json", r#"{"L": 0.6, "kappa": 0.0}"#);
    let out = pcr(&["urdf", "--robot", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // kappa = 0: the legs are as long as the rods
    assert!(text(&out.stdout).contains("length=\"0.6\""));
    let bad = temp_file("urdf_bad.json", r#"{"L": -1}"#);
    let out = pcr(&["urdf", "--robot", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(text(&out.stderr).contains("L"), "{}", text(&out.stderr));
}

#[test]
fn rigid_fk_of_the_closed_form_ik_gives_back_the_pose() {
    let rigid = rigid();
    let pose = Pose::from_rpy(
        Vector3::new(0.08, -0.04, 0.47),
        Vector3::new(0.05, -0.02, 0.15),
    );
    let q = rigid.motor_angles(&pose).unwrap();
    let arg = q.map(|v| format!("{v:e}")).join(",");
    let out = pcr(&["rigid-fk", "--q", &arg]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert!((vec3(&v, "p") - pose.position).norm() < 1e-12);
    let rot = rpy_to_matrix(&vec3(&v, "rpy"));
    assert!(rotation_angle_between(&rot, &pose.rotation) < 1e-12);
    let legs = rigid.ik(&pose).unwrap();
    let q_u = v["q_u"].as_array().unwrap();
    for (leg, a) in legs.iter().enumerate() {
        let got = q_u[leg].as_array().unwrap();
        assert!((got[0].as_f64().unwrap() - a.q2).abs() < 1e-10);
        assert!((got[1].as_f64().unwrap() - a.q3).abs() < 1e-10);
    }
    assert_eq!(v["converged"], Value::Bool(true));
}

#[test]
fn rigid_fk_batch_marks_a_failed_row_and_exits_1() {
    let rigid = rigid();
    let poses = [
        Pose::home(),
        Pose::from_rpy(Vector3::new(0.15, 0.0, 0.5), Vector3::zeros()),
    ];
    let rows: Vec<String> = poses
        .iter()
        .map(|p| {
            let q = rigid.motor_angles(p).unwrap();
            q.map(|v| format!("{v:e}")).join(",")
        })
        .collect();
    // cranks of each motor pair pointing straight up and straight down: Newton finds no pose
    let body = format!(
        "q1,q2,q3,q4,q5,q6\n{}\n1.5,-1.5,1.5,-1.5,1.5,-1.5\n{}\n",
        rows[0], rows[1]
    );
    let file = temp_file("rigid_fk_rows.csv", &body);
    let out = pcr(&["rigid-fk", "--qs", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("row 2"), "{}", text(&out.stderr));
    let mut r = csv::Reader::from_reader(out.stdout.as_slice());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header.len(), 6 + 3 + 3 + 4 + 12 + 1);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(recs.len(), 3);
    let conv: Vec<&str> = recs.iter().map(|r| &r[col("converged")]).collect();
    assert_eq!(conv, ["1", "0", "1"]);
    assert_eq!(&recs[1][col("p[1]")], "NaN");
    for (rec, pose) in [&recs[0], &recs[2]].into_iter().zip(&poses) {
        let p = Vector3::new(
            rec[col("p[1]")].parse::<f64>().unwrap(),
            rec[col("p[2]")].parse::<f64>().unwrap(),
            rec[col("p[3]")].parse::<f64>().unwrap(),
        );
        assert!((p - pose.position).norm() < 1e-12);
    }
}
