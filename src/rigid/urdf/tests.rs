use std::collections::BTreeMap;

use nalgebra::Vector3;
use quick_xml::events::Event;
use quick_xml::Reader;

use super::*;
use crate::model::{Robot, RobotParams};

fn rigid(params: RobotParams) -> RigidRobot {
    RigidRobot::new(&Robot::new(params).expect("valid parameters"))
}

fn pacoma() -> (RigidRobot, Urdf) {
    let r = rigid(RobotParams::default());
    let u = Urdf::new(&r);
    (r, u)
}

fn count(u: &Urdf, kind: JointType) -> usize {
    u.robot.joints.iter().filter(|j| j.kind == kind).count()
}

fn link_mass(u: &Urdf, name: &str) -> f64 {
    let l = u.robot.links.iter().find(|l| l.name == name).expect(name);
    l.inertial.mass.value
}

#[test]
fn the_tree_has_every_joint_once_and_the_motor_limits() {
    let (_, u) = pacoma();
    assert_eq!(count(&u, JointType::Revolute), 6);
    // two per universal joint, three for leg 1's ball joint
    assert_eq!(count(&u, JointType::Continuous), 15);
    // platform mount, five leg ends, five platform joints
    assert_eq!(count(&u, JointType::Fixed), 11);
    assert_eq!(u.robot.links.len(), u.robot.joints.len() + 1);
    for l in u.robot.links.iter().filter(|l| l.name != "base") {
        let parents = u
            .robot
            .joints
            .iter()
            .filter(|j| j.child.link == l.name)
            .count();
        assert_eq!(
            parents, 1,
            "{} must be the child of exactly one joint",
            l.name
        );
    }
    for j in u
        .robot
        .joints
        .iter()
        .filter(|j| j.kind == JointType::Revolute)
    {
        assert!(j.name.starts_with("motor"));
        let lim = j.limit.expect("motor joints are limited");
        assert_eq!((lim.lower, lim.upper), MOTOR_LIMITS);
        assert!((lim.lower.to_degrees() + 20.0).abs() < 1e-12);
        assert!((lim.upper.to_degrees() - 90.0).abs() < 1e-12);
    }
    assert_eq!(u.movable_joints().len(), 21);
}

#[test]
fn the_crank_tips_are_those_of_the_model() {
    let (r, u) = pacoma();
    for q1 in [0.0, 0.3, -0.2] {
        let q: BTreeMap<String, f64> = (1..=LEGS).map(|n| (format!("motor{n}"), q1)).collect();
        for leg in 0..LEGS {
            let tip = u
                .link_frame(&format!("ujoint{}", leg + 1), &q)
                .expect("link");
            let want = r.robot().crank_tip(leg, q1);
            assert!((tip.position - want).norm() < 1e-14, "leg {leg}, q1 {q1}");
        }
    }
    // at zero angles the legs point along the motor frames' z (model.md: R_i(0) = Rm_i)
    let zero = BTreeMap::new();
    for leg in 0..LEGS {
        let f = u
            .link_frame(&format!("leg{}", leg + 1), &zero)
            .expect("link");
        assert!((f.rotation - r.robot().motor_rot[leg]).norm() < 1e-14);
    }
}

#[test]
fn the_ik_joint_positions_close_every_loop_at_the_pose() {
    let (r, u) = pacoma();
    let poses = [
        Pose::home(),
        Pose::from_rpy(
            Vector3::new(0.1, -0.05, 0.45),
            Vector3::new(0.05, -0.03, 0.2),
        ),
        Pose::from_rpy(
            Vector3::new(-0.15, 0.1, 0.52),
            Vector3::new(-0.1, 0.08, -0.3),
        ),
    ];
    for pose in &poses {
        let q = joint_positions(&r, pose).expect("reachable");
        assert_eq!(q.len(), u.movable_joints().len());
        let plat = u.link_frame("platform", &q).expect("platform");
        assert!((plat.position - pose.position).norm() < 1e-12);
        assert!((plat.rotation - pose.rotation).norm() < 1e-12);
        let ball = u.link_frame("leg1_ball_a", &q).expect("ball");
        assert!((ball.position - r.robot().joint_world(0, pose)).norm() < 1e-12);
        for (end, joint) in Urdf::loop_closures() {
            let a = u.link_frame(&end, &q).expect("leg end").position;
            let b = u.link_frame(&joint, &q).expect("platform joint").position;
            let leg: usize = end[3..4].parse().expect("leg number");
            assert!((a - b).norm() < 1e-12, "{end} vs {joint}");
            assert!((b - r.robot().joint_world(leg - 1, pose)).norm() < 1e-12);
        }
        let motors = r.motor_angles(pose).expect("reachable");
        for (leg, m) in motors.iter().enumerate() {
            assert_eq!(q[&format!("motor{}", leg + 1)], *m);
        }
    }
}

#[test]
fn masses_follow_the_parameters() {
    let (r, u) = pacoma();
    let p = r.robot().params().expect("PACOMA parameters");
    let rod = p.density * PI * p.rod_radius.powi(2) * p.rod_length;
    assert!((link_mass(&u, "leg3") - rod).abs() < 1e-15);
    assert!((rod - 0.0295).abs() < 1e-3, "PACOMA rod mass {rod} kg");
    assert_eq!(link_mass(&u, "platform"), PLATFORM_MASS_FLOOR);
    let heavy = Urdf::new(&rigid(RobotParams {
        platform_mass: 0.5,
        ..RobotParams::default()
    }));
    assert_eq!(link_mass(&heavy, "platform"), 0.5);
    for l in &u.robot.links {
        let i = l.inertial.inertia;
        assert!(l.inertial.mass.value > 0.0, "{}", l.name);
        // principal moments of a real body satisfy the triangle inequality
        assert!(i.ixx > 0.0 && i.iyy > 0.0 && i.izz > 0.0, "{}", l.name);
        assert!(i.ixx + i.iyy >= i.izz && i.iyy + i.izz >= i.ixx && i.ixx + i.izz >= i.iyy);
    }
}

#[test]
fn the_xml_is_well_formed_with_every_element() {
    let (r, u) = pacoma();
    let text = u.xml();
    assert!(text.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
    let mut reader = Reader::from_str(&text);
    let (mut joints, mut links, mut comments) = (0, 0, 0);
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Comment(c) => {
                comments += 1;
                let c: &str = c.as_ref();
                assert!(c.contains("JOINT_POINT2POINT") && !c.contains("--"));
            }
            Event::Start(e) | Event::Empty(e) => match e.local_name().as_ref() {
                "joint" => joints += 1,
                "link" => links += 1,
                _ => {}
            },
            _ => {}
        }
    }
    assert_eq!((joints, links, comments), (32, 33, 1));
    // the legs are cylinders of the chord length
    assert_eq!(
        text.matches(&format!("length=\"{}\"", r.leg_length()))
            .count(),
        12
    );
    assert!(text.contains("<joint name=\"motor1\" type=\"revolute\">"));
    assert!(text.contains(&format!("lower=\"{}\"", MOTOR_LIMITS.0)));
}
