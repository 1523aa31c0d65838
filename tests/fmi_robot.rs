//! The FMI layer serving a described robot, as an FMU that `pcr fmu` made
//! carries it: the description as `resources/robot.json` and a GUID derived
//! from the shipped one and the resource. In process, through the FMI 2.0
//! Co-Simulation functions: the answers are the solver's, the PACOMA
//! geometry parameters are no variables, and a resource that does not match
//! its GUID, or is no valid description, is refused with the reason logged.

mod fmi_common;

use std::path::{Path, PathBuf};

use fmi_common::{Fmu, Line, ERROR as FMI2_ERROR, OK as FMI2_OK};
use nalgebra::Vector3;
use pcr_fmu::fmi::{guid, FmuRobot, Model, ROBOT_RESOURCE};
use pcr_fmu::model::presets;
use pcr_fmu::{InverseSolver, Pose, Robot, Wrench};

/// A fresh folder `resources/` holding `text` as the robot resource; its
/// file URI.
fn resources(tag: &str, text: &str) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("pcr fmi_robot {tag} {}", std::process::id()));
    let res = dir.join("resources");
    std::fs::create_dir_all(&res).expect("a temporary folder");
    std::fs::write(res.join(ROBOT_RESOURCE), text).expect("the resource written");
    let uri = format!("file://{}", res.display()).replace(' ', "%20");
    (dir, uri)
}

fn text_of(robot: &FmuRobot) -> String {
    match robot {
        FmuRobot::Described(d) => d.text.clone(),
        FmuRobot::Pacoma => unreachable!("a described robot"),
    }
}

fn csg_ik() -> FmuRobot {
    FmuRobot::from_description(&presets::csg_ik()).expect("the preset is valid")
}

fn cleanup(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
}

fn refused_because(lines: &[Line], text: &str) -> bool {
    lines
        .iter()
        .any(|l| l.status == FMI2_ERROR && l.message.contains(text))
}

#[test]
fn a_described_robot_answers_as_its_solver() {
    let robot = csg_ik();
    let (dir, uri) = resources("answers", &text_of(&robot));
    let token = robot.token(Model::Inverse, false);
    assert_ne!(token, guid(Model::Inverse));
    let fmu = Fmu::try_new_at(Model::Inverse, &token, &uri, true).expect("instantiated");
    let pose = [0.004, -0.003, 0.41, 0.02, 0.15, -0.01];
    assert_eq!(fmu.set_real(&["p[1]", "p[2]", "p[3]"], &pose[..3]), FMI2_OK);
    assert_eq!(
        fmu.set_real(&["rpy[1]", "rpy[2]", "rpy[3]"], &pose[3..]),
        FMI2_OK
    );
    assert_eq!(fmu.init(), FMI2_OK, "{:?}", fmu.lines());
    let names: Vec<String> = (1..=6).map(|i| format!("q[{i}]")).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let (status, q) = fmu.get_real(&names);
    assert_eq!(status, FMI2_OK);
    let mut ik = InverseSolver::new(Robot::preset("csg_ik").expect("a preset"));
    let want = ik
        .solve(
            &Pose::from_rpy(
                Vector3::new(pose[0], pose[1], pose[2]),
                Vector3::new(pose[3], pose[4], pose[5]),
            ),
            &Wrench::default(),
        )
        .expect("solved")
        .q;
    assert_eq!(q, want.to_vec(), "the FMU's answer is the solver's");
    // The platform mass is a parameter, starting at the description's.
    let (_, m) = fmu.get_real(&["m_platform"]);
    assert_eq!(m, vec![0.1]);
    // The PACOMA geometry is no variable of this FMU.
    let e = fmi_common::vr_of(Model::Inverse, "E");
    let (status, _) = fmu.get_real_vr(&[e]);
    assert_eq!(status, FMI2_ERROR);
    drop(fmu);
    cleanup(&dir);
}

#[test]
fn a_resource_that_does_not_match_its_token_is_refused() {
    let robot = csg_ik();
    let token = robot.token(Model::Inverse, false);
    let mut edited = presets::csg_ik();
    edited.legs[2].rod.youngs_modulus = 150e9;
    let other = FmuRobot::from_description(&edited).expect("valid");
    let (dir, uri) = resources("edited", &text_of(&other));
    let lines = Fmu::try_new_at(Model::Inverse, &token, &uri, true)
        .err()
        .expect("refused");
    assert!(refused_because(&lines, ROBOT_RESOURCE), "{lines:?}");
    // Nor does the shipped GUID serve a robot resource.
    assert!(Fmu::try_new_at(Model::Inverse, guid(Model::Inverse), &uri, true).is_err());
    cleanup(&dir);
}

#[test]
fn a_resource_that_is_no_description_is_refused_naming_it() {
    let (dir, uri) = resources("garbage", "{\"legs\": [1, 2]}");
    let lines = Fmu::try_new_at(Model::Forward, guid(Model::Forward), &uri, true)
        .err()
        .expect("refused");
    assert!(refused_because(&lines, ROBOT_RESOURCE), "{lines:?}");
    cleanup(&dir);
}

#[test]
fn the_forward_fmu_starts_at_the_home_poses_actuators() {
    let robot = csg_ik();
    let (dir, uri) = resources("forward", &text_of(&robot));
    let token = robot.token(Model::Forward, false);
    let fmu = Fmu::try_new_at(Model::Forward, &token, &uri, true).expect("instantiated");
    assert_eq!(fmu.init(), FMI2_OK, "{:?}", fmu.lines());
    let (status, p) = fmu.get_real(&["p[1]", "p[2]", "p[3]", "rpy[2]"]);
    assert_eq!(status, FMI2_OK);
    let home = presets::csg_ik().home;
    assert!((p[2] - home.position[2]).abs() < 1e-8, "{p:?}");
    assert!((p[3] - home.rpy[1]).abs() < 1e-8, "{p:?}");
    drop(fmu);
    cleanup(&dir);
}

/// The parameter `accuracy` reaches a described robot's solver: it starts
/// at the description's `solver.accuracy`; set to 1e-11, the answer is the
/// solver's with that accuracy, its error estimate within it (the
/// default's is not).
#[test]
fn the_accuracy_parameter_reaches_a_described_robot() {
    const ACCURACY: f64 = 1e-11;
    let mut d = presets::csg_ik();
    d.solver.accuracy = 1e-10;
    let robot = FmuRobot::from_description(&d).expect("valid");
    let (dir, uri) = resources("accuracy", &text_of(&robot));
    let token = robot.token(Model::Inverse, false);
    let start = Fmu::try_new_at(Model::Inverse, &token, &uri, true).expect("instantiated");
    assert_eq!(start.init(), FMI2_OK, "{:?}", start.lines());
    assert_eq!(start.get_real(&["accuracy"]), (FMI2_OK, vec![1e-10]));
    drop(start);
    let fmu = Fmu::try_new_at(Model::Inverse, &token, &uri, true).expect("instantiated");
    assert_eq!(fmu.set_real(&["accuracy"], &[ACCURACY]), FMI2_OK);
    let pose = [0.0, 0.0, 0.4, 0.0, 0.17, 0.0];
    assert_eq!(fmu.set_real(&["p[1]", "p[2]", "p[3]"], &pose[..3]), FMI2_OK);
    assert_eq!(
        fmu.set_real(&["rpy[1]", "rpy[2]", "rpy[3]"], &pose[3..]),
        FMI2_OK
    );
    assert_eq!(fmu.init(), FMI2_OK, "{:?}", fmu.lines());
    let (status, got) = fmu.get_real(&["q[1]", "q[4]", "error_estimate"]);
    assert_eq!(status, FMI2_OK);
    let solve = |accuracy| {
        let mut d = d.clone();
        d.solver.accuracy = accuracy;
        *InverseSolver::new(Robot::from_description(d).expect("valid"))
            .solve(
                &Pose::from_rpy(
                    Vector3::new(pose[0], pose[1], pose[2]),
                    Vector3::new(pose[3], pose[4], pose[5]),
                ),
                &Wrench::default(),
            )
            .expect("solved")
    };
    let want = solve(ACCURACY);
    let estimate = want.quality.error_estimate;
    assert_eq!(got, vec![want.q[0], want.q[3], estimate]);
    assert!(estimate <= ACCURACY, "error estimate {estimate:e}");
    let default = solve(0.0).quality.error_estimate;
    assert!(default > ACCURACY, "the default's estimate {default:e}");
    drop(fmu);
    cleanup(&dir);
}
