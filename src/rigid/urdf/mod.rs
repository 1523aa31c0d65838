//! URDF of the rigid 6-RUS (the poster's PyBullet model), generated from the
//! robot parameters.
//!
//! The tree, in model.md's frames (world = base frame, z up, origin at the
//! centre of the base triangle; legs numbered 1–6 as in model.md):
//!
//! - `base` (fixed to the world);
//! - `motor{i}`: revolute joint at `M_i` with the orientation `Rm_i`, about
//!   the motor frame's x, limits [`MOTOR_LIMITS`] (−20°…90°); its child
//!   `crank{i}` has the crank tip at `(0, l1, 0)`, so at angle `q1` the tip is
//!   `M_i + Rm_i (0, l1 cos q1, l1 sin q1)` (model.md's `p_i(0)`);
//! - the universal joint at the crank tip as two continuous joints,
//!   `ujoint{i}_y` about the crank's y then `ujoint{i}_x` about the turned x,
//!   carrying `leg{i}`: a straight rigid leg of length `L2` along its local
//!   z (the chord of the stress-free rod, [`RigidRobot::leg_length`]). The
//!   U-joint angles are measured in the crank frame, which turns with `q1`;
//!   model.md's `q2, q3` are measured in the motor frame (they agree at
//!   `q1 = 0`; [`joint_positions`] converts);
//! - leg 1 carries the `platform` through a ball joint written as three
//!   continuous joints `leg1_ball_x`, `leg1_ball_y`, `leg1_ball_z` at the leg
//!   end and the fixed `platform_mount`; the platform link frame is
//!   model.md's platform frame (origin `p_e`, orientation `R_e`);
//! - the other five loop closures: URDF has no closed chains, so each leg
//!   `i = 2..6` ends in a fixed frame `leg{i}_end` and the platform carries a
//!   fixed frame `platform_joint{i}` at `C_i`. Each pair
//!   ([`Urdf::loop_closures`]) is a ball joint: a simulator constrains the
//!   two origins to coincide (PyBullet: `createConstraint` with
//!   `JOINT_POINT2POINT` and zero frame offsets; these frames carry no
//!   offset between link and inertial frame, so the offsets are zero in
//!   either convention). The same text is a comment in the XML.
//!
//! Masses and inertias (kg, kg·m², about each link's inertial origin):
//! legs carry the rod mass `rho π r² L` as a solid cylinder of radius `r`
//! and length `L2`; the platform `m_platform` (at least
//! [`PLATFORM_MASS_FLOOR`]) as a disc through its joints, centred at its
//! origin, where model.md puts `m_e`; cranks are aluminium bars
//! ([`CRANK_DENSITY`], [`CRANK_SECTION`]; model.md gives no crank mass);
//! the joint links in between are small spheres of [`CONNECTOR_MASS`].
//! Visual and collision shapes are the same primitives.

mod xml;

use std::collections::BTreeMap;
use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::{RigidError, RigidRobot};
use crate::model::rotation::{rpy_to_matrix, rx, ry};
use crate::model::{Pose, LEGS, MOTOR_LIMITS};
use xml::{
    AxisEl, CollisionEl, ColorEl, GeometryEl, InertiaEl, InertialEl, JointEl, JointType, LimitEl,
    LinkEl, LinkRef, MaterialEl, MaterialRef, OriginEl, RobotEl, Shape, ValueEl, VisualEl,
};

/// Platform mass written when `m_platform` is smaller, kg: a massless link
/// has no dynamics in a simulator, and 0.05 kg keeps the platform within a
/// factor of two of a leg's mass (0.03 kg for PACOMA), which keeps the
/// constraint solver well conditioned.
pub const PLATFORM_MASS_FLOOR: f64 = 0.05;
/// Crank density, kg/m³ (aluminium; model.md's cranks are rigid and massless).
pub const CRANK_DENSITY: f64 = 2700.0;
/// Crank cross-section, m: width along the motor axis, thickness.
pub const CRANK_SECTION: [f64; 2] = [0.02, 0.01];
/// Mass of each joint link (U-joint cross, ball-joint links, loop frames), kg.
pub const CONNECTOR_MASS: f64 = 1e-3;
/// Radius of the joint links' spheres, m.
pub const CONNECTOR_RADIUS: f64 = 0.008;
/// Motor effort limit written in the URDF, N·m (nominal).
pub const MOTOR_EFFORT: f64 = 50.0;
/// Motor speed limit written in the URDF, rad/s (nominal).
pub const MOTOR_VELOCITY: f64 = 3.0;
/// Thickness of the base and platform discs, m.
pub const PLATE_THICKNESS: f64 = 0.01;
/// Mass of the base disc, kg (nominal: the base is fixed to the world).
pub const BASE_MASS: f64 = 1.0;

/// The URDF of one rigid 6-RUS.
#[derive(Debug, Clone)]
pub struct Urdf {
    robot: RobotEl,
}

impl Urdf {
    /// The URDF of `rigid` (its layout, leg length and mass parameters).
    pub fn new(rigid: &RigidRobot) -> Self {
        Self {
            robot: build(rigid),
        }
    }

    /// The URDF document (XML 1.0, UTF-8), with the loop-closure
    /// convention as a comment before `<robot>`.
    pub fn xml(&self) -> String {
        xml::render(&self.robot, &comment())
    }

    /// The five loop closures as `(leg{i}_end, platform_joint{i})` link
    /// pairs, `i = 2..6`: ball joints, the two link origins coincide.
    pub fn loop_closures() -> [(String, String); LEGS - 1] {
        std::array::from_fn(|k| {
            (
                format!("leg{}_end", k + 2),
                format!("platform_joint{}", k + 2),
            )
        })
    }

    /// Names of the movable joints (revolute and continuous), in file order.
    pub fn movable_joints(&self) -> Vec<&str> {
        self.robot
            .joints
            .iter()
            .filter(|j| j.kind != JointType::Fixed)
            .map(|j| j.name.as_str())
            .collect()
    }

    /// World frame of `link` (position m, rotation link → world) by forward
    /// kinematics of the tree with the joint positions `q` (rad, by joint
    /// name; joints not in `q` are at 0). `None` if `link` is not in the URDF.
    pub fn link_frame(&self, link: &str, q: &BTreeMap<String, f64>) -> Option<Pose> {
        if link == "base" {
            return Some(Pose {
                position: Vector3::zeros(),
                rotation: Matrix3::identity(),
            });
        }
        let joint = self.robot.joints.iter().find(|j| j.child.link == link)?;
        let parent = self.link_frame(&joint.parent.link, q)?;
        let o = joint.origin;
        let mut rot = parent.rotation * rpy_to_matrix(&Vector3::from(o.rpy));
        let position = parent.position + parent.rotation * Vector3::from(o.xyz);
        if let Some(axis) = joint.axis {
            let angle = q.get(&joint.name).copied().unwrap_or(0.0);
            let axis = Unit::new_normalize(Vector3::from(axis.xyz));
            rot *= Rotation3::from_axis_angle(&axis, angle).into_inner();
        }
        Some(Pose {
            position,
            rotation: rot,
        })
    }
}

/// Joint positions of the URDF (rad, by joint name) that put the platform at
/// `pose`: the motor angles of the closed-form IK ([`RigidRobot::ik`]), the
/// U-joint angles in the crank frame and the ball-joint angles of leg 1.
/// With them every loop closes ([`Urdf::loop_closures`]).
pub fn joint_positions(
    rigid: &RigidRobot,
    pose: &Pose,
) -> Result<BTreeMap<String, f64>, RigidError> {
    let angles = rigid.ik(pose)?;
    let mut q = BTreeMap::new();
    for (leg, a) in angles.iter().enumerate() {
        let n = leg + 1;
        // leg direction in the crank frame Rm Rx(q1): Rx(-q1) Ry(q2) Rx(q3) e_z = Ry(ua) Rx(ub) e_z
        let dir = rx(-a.q1) * ry(a.q2) * rx(a.q3) * Vector3::z();
        let ua = dir.x.atan2(dir.z);
        let ub = (-dir.y).clamp(-1.0, 1.0).asin();
        q.insert(format!("motor{n}"), a.q1);
        q.insert(format!("ujoint{n}_y"), ua);
        q.insert(format!("ujoint{n}_x"), ub);
        if leg == 0 {
            let leg_rot = rigid.robot().motor_rot[0] * rx(a.q1) * ry(ua) * rx(ub);
            // R_leg Rx(α) Ry(β) Rz(γ) = R_e
            let r = leg_rot.transpose() * pose.rotation;
            q.insert("leg1_ball_x".into(), (-r[(1, 2)]).atan2(r[(2, 2)]));
            q.insert("leg1_ball_y".into(), r[(0, 2)].clamp(-1.0, 1.0).asin());
            q.insert("leg1_ball_z".into(), (-r[(0, 1)]).atan2(r[(0, 0)]));
        }
    }
    Ok(q)
}

const GREY: &str = "grey";
const BLUE: &str = "blue";
const ORANGE: &str = "orange";
const GREEN: &str = "green";

fn comment() -> String {
    format!(
        " Rigid 6-RUS (PACOMA layout) generated by pcr-fmu {} (pcr urdf) from RobotParams.
     Units SI (m, kg, rad). World = base frame: z up, origin at the centre of the base
     triangle (model.md). Tree: base, motor{{i}} (revolute about the motor frame x,
     limits -20 to 90 deg), crank{{i}}, universal joint ujoint{{i}}_y then ujoint{{i}}_x,
     leg{{i}} (straight rigid leg along its local z, the chord of the stress-free rod).
     Leg 1 carries the platform through the ball joint leg1_ball_x, _y, _z and the fixed
     platform_mount; the platform link frame is model.md's platform frame.
     Closed loops: URDF has no closed chains. For i = 2..6 the links leg{{i}}_end and
     platform_joint{{i}} form a ball joint: a simulator must constrain their origins to
     coincide (PyBullet: createConstraint JOINT_POINT2POINT, zero frame offsets). ",
        env!("CARGO_PKG_VERSION")
    )
}

fn build(rigid: &RigidRobot) -> RobotEl {
    let rob = rigid.robot();
    let d = rob.description();
    let rod = &d.legs[0].rod;
    let l1 = rob.leg(0).crank_length;
    let l2 = rigid.leg_length();
    let r = rod.radius;
    let joint_radius = rob.joint_pos[0].norm();
    let base_radius = rob.motor_pos[0].norm() + CRANK_SECTION[0];

    let mut links = vec![link(
        "base",
        BASE_MASS,
        Vector3::new(0.0, 0.0, -PLATE_THICKNESS / 2.0),
        disc_inertia(BASE_MASS, base_radius, PLATE_THICKNESS),
        Some((
            Shape::Cylinder {
                radius: base_radius,
                length: PLATE_THICKNESS,
            },
            GREY,
        )),
    )];
    let mut joints = Vec::new();

    let crank_mass = CRANK_DENSITY * CRANK_SECTION[0] * CRANK_SECTION[1] * l1;
    let [cw, ct] = CRANK_SECTION;
    let rod_mass = rod.density * PI * r * r * rob.leg(0).length;
    for leg in 0..LEGS {
        let n = leg + 1;
        let (crank, cross, leg_link) =
            (format!("crank{n}"), format!("ujoint{n}"), format!("leg{n}"));
        links.push(link(
            &crank,
            crank_mass,
            Vector3::new(0.0, l1 / 2.0, 0.0),
            box_inertia(crank_mass, [cw, l1, ct]),
            Some((Shape::Box { size: [cw, l1, ct] }, BLUE)),
        ));
        joints.push(JointEl {
            name: format!("motor{n}"),
            kind: JointType::Revolute,
            parent: link_ref("base"),
            child: link_ref(&crank),
            origin: OriginEl::new(rob.motor_pos[leg], &rob.motor_rot[leg]),
            axis: Some(AxisEl {
                xyz: [1.0, 0.0, 0.0],
            }),
            limit: Some(LimitEl {
                lower: MOTOR_LIMITS.0,
                upper: MOTOR_LIMITS.1,
                effort: MOTOR_EFFORT,
                velocity: MOTOR_VELOCITY,
            }),
        });
        links.push(connector(&cross));
        joints.push(hinge(
            &format!("ujoint{n}_y"),
            &crank,
            &cross,
            Vector3::new(0.0, l1, 0.0),
            [0.0, 1.0, 0.0],
        ));
        let mid = Vector3::new(0.0, 0.0, l2 / 2.0);
        links.push(link(
            &leg_link,
            rod_mass,
            mid,
            cylinder_inertia(rod_mass, r, l2),
            Some((
                Shape::Cylinder {
                    radius: r,
                    length: l2,
                },
                ORANGE,
            )),
        ));
        joints.push(hinge(
            &format!("ujoint{n}_x"),
            &cross,
            &leg_link,
            Vector3::zeros(),
            [1.0, 0.0, 0.0],
        ));
        let end = Vector3::new(0.0, 0.0, l2);
        if leg == 0 {
            let names = ["leg1_ball_a", "leg1_ball_b", "leg1_ball_c"];
            let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let mut parent = leg_link.clone();
            for (k, (name, axis)) in names.iter().zip(axes).enumerate() {
                links.push(connector(name));
                let at = if k == 0 { end } else { Vector3::zeros() };
                let joint = ["leg1_ball_x", "leg1_ball_y", "leg1_ball_z"][k];
                joints.push(hinge(joint, &parent, name, at, axis));
                parent = (*name).to_owned();
            }
            joints.push(fixed(
                "platform_mount",
                &parent,
                "platform",
                -rob.joint_pos[0],
            ));
        } else {
            let name = format!("leg{n}_end");
            links.push(connector(&name));
            joints.push(fixed(&format!("{name}_fixed"), &leg_link, &name, end));
        }
    }

    let m_e = d.platform_mass.max(PLATFORM_MASS_FLOOR);
    links.push(link(
        "platform",
        m_e,
        Vector3::zeros(),
        disc_inertia(m_e, joint_radius, PLATE_THICKNESS),
        Some((
            Shape::Cylinder {
                radius: joint_radius,
                length: PLATE_THICKNESS,
            },
            GREEN,
        )),
    ));
    for leg in 1..LEGS {
        let name = format!("platform_joint{}", leg + 1);
        links.push(connector(&name));
        joints.push(fixed(
            &format!("{name}_fixed"),
            "platform",
            &name,
            rob.joint_pos[leg],
        ));
    }

    let material = |name, rgba| MaterialEl {
        name,
        color: ColorEl { rgba },
    };
    RobotEl {
        name: "pcr_rigid_6rus".into(),
        materials: vec![
            material(GREY, [0.6, 0.6, 0.6, 1.0]),
            material(BLUE, [0.2, 0.35, 0.8, 1.0]),
            material(ORANGE, [0.95, 0.55, 0.1, 1.0]),
            material(GREEN, [0.2, 0.7, 0.3, 0.8]),
        ],
        links,
        joints,
    }
}

fn link_ref(name: &str) -> LinkRef {
    LinkRef {
        link: name.to_owned(),
    }
}

/// A link with its mass at `com` (link frame), and optionally the same
/// shape, centred at `com`, as visual and collision geometry.
fn link(
    name: &str,
    mass: f64,
    com: Vector3<f64>,
    inertia: [f64; 3],
    shape: Option<(Shape, &'static str)>,
) -> LinkEl {
    let origin = OriginEl::at(com);
    LinkEl {
        name: name.to_owned(),
        inertial: InertialEl {
            origin,
            mass: ValueEl { value: mass },
            inertia: InertiaEl::diagonal(inertia),
        },
        visual: shape.map(|(shape, colour)| VisualEl {
            origin,
            geometry: GeometryEl { shape },
            material: MaterialRef { name: colour },
        }),
        collision: shape.map(|(shape, _)| CollisionEl {
            origin,
            geometry: GeometryEl { shape },
        }),
    }
}

/// A joint link: a small sphere of [`CONNECTOR_MASS`] at the link origin.
fn connector(name: &str) -> LinkEl {
    let i = 0.4 * CONNECTOR_MASS * CONNECTOR_RADIUS * CONNECTOR_RADIUS;
    let mut l = link(
        name,
        CONNECTOR_MASS,
        Vector3::zeros(),
        [i; 3],
        Some((
            Shape::Sphere {
                radius: CONNECTOR_RADIUS,
            },
            GREY,
        )),
    );
    // the spheres overlap the cranks and legs they join: no collision shape
    l.collision = None;
    l
}

fn hinge(name: &str, parent: &str, child: &str, at: Vector3<f64>, axis: [f64; 3]) -> JointEl {
    JointEl {
        name: name.to_owned(),
        kind: JointType::Continuous,
        parent: link_ref(parent),
        child: link_ref(child),
        origin: OriginEl::at(at),
        axis: Some(AxisEl { xyz: axis }),
        limit: None,
    }
}

fn fixed(name: &str, parent: &str, child: &str, at: Vector3<f64>) -> JointEl {
    JointEl {
        name: name.to_owned(),
        kind: JointType::Fixed,
        parent: link_ref(parent),
        child: link_ref(child),
        origin: OriginEl::at(at),
        axis: None,
        limit: None,
    }
}

/// Solid box of edges `s` (m) about its centre, kg·m².
fn box_inertia(m: f64, s: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = s.map(|v| v * v);
    [m * (y + z) / 12.0, m * (x + z) / 12.0, m * (x + y) / 12.0]
}

/// Solid cylinder along z (radius `r`, length `h`, m) about its centre, kg·m².
fn cylinder_inertia(m: f64, r: f64, h: f64) -> [f64; 3] {
    let t = m * (3.0 * r * r + h * h) / 12.0;
    [t, t, m * r * r / 2.0]
}

/// A disc is a short cylinder.
fn disc_inertia(m: f64, r: f64, h: f64) -> [f64; 3] {
    cylinder_inertia(m, r, h)
}

#[cfg(test)]
mod tests;
