//! The URDF elements (`robot`, `link`, `joint`, ...) as serde types, written
//! with quick-xml. Only the subset of URDF the rigid 6-RUS needs.

use nalgebra::{Matrix3, Vector3};
use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;
use serde::{Serialize, Serializer};

/// `<robot name>`: materials, links and joints.
#[derive(Debug, Clone, Serialize)]
pub(super) struct RobotEl {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "material")]
    pub materials: Vec<MaterialEl>,
    #[serde(rename = "link")]
    pub links: Vec<LinkEl>,
    #[serde(rename = "joint")]
    pub joints: Vec<JointEl>,
}

/// A named colour.
#[derive(Debug, Clone, Serialize)]
pub(super) struct MaterialEl {
    #[serde(rename = "@name")]
    pub name: &'static str,
    pub color: ColorEl,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct ColorEl {
    #[serde(rename = "@rgba", serialize_with = "numbers")]
    pub rgba: [f64; 4],
}

/// `<link>` with optional inertial, visual and collision.
#[derive(Debug, Clone, Serialize)]
pub(super) struct LinkEl {
    #[serde(rename = "@name")]
    pub name: String,
    pub inertial: InertialEl,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visual: Option<VisualEl>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision: Option<CollisionEl>,
}

/// `<origin xyz rpy>`: translation (m) and fixed-axis roll-pitch-yaw (rad),
/// `R = Rz(yaw) Ry(pitch) Rx(roll)` (URDF's convention, the same as model.md's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(super) struct OriginEl {
    #[serde(rename = "@xyz", serialize_with = "numbers")]
    pub xyz: [f64; 3],
    #[serde(rename = "@rpy", serialize_with = "numbers")]
    pub rpy: [f64; 3],
}

impl OriginEl {
    pub fn at(xyz: Vector3<f64>) -> Self {
        Self {
            xyz: xyz.into(),
            rpy: [0.0; 3],
        }
    }

    pub fn new(xyz: Vector3<f64>, rot: &Matrix3<f64>) -> Self {
        Self {
            xyz: xyz.into(),
            rpy: crate::model::rotation::matrix_to_rpy(rot).into(),
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct InertialEl {
    pub origin: OriginEl,
    pub mass: ValueEl,
    pub inertia: InertiaEl,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct ValueEl {
    #[serde(rename = "@value")]
    pub value: f64,
}

/// Principal moments about the inertial origin's axes, kg·m².
#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct InertiaEl {
    #[serde(rename = "@ixx")]
    pub ixx: f64,
    #[serde(rename = "@ixy")]
    pub ixy: f64,
    #[serde(rename = "@ixz")]
    pub ixz: f64,
    #[serde(rename = "@iyy")]
    pub iyy: f64,
    #[serde(rename = "@iyz")]
    pub iyz: f64,
    #[serde(rename = "@izz")]
    pub izz: f64,
}

impl InertiaEl {
    pub fn diagonal(d: [f64; 3]) -> Self {
        Self {
            ixx: d[0],
            ixy: 0.0,
            ixz: 0.0,
            iyy: d[1],
            iyz: 0.0,
            izz: d[2],
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct VisualEl {
    pub origin: OriginEl,
    pub geometry: GeometryEl,
    pub material: MaterialRef,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct CollisionEl {
    pub origin: OriginEl,
    pub geometry: GeometryEl,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct MaterialRef {
    #[serde(rename = "@name")]
    pub name: &'static str,
}

/// `<geometry>` holding one shape.
#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct GeometryEl {
    #[serde(rename = "$value")]
    pub shape: Shape,
}

/// A URDF primitive shape (m). Cylinders lie along their local z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(super) enum Shape {
    #[serde(rename = "box")]
    Box {
        #[serde(rename = "@size", serialize_with = "numbers")]
        size: [f64; 3],
    },
    #[serde(rename = "cylinder")]
    Cylinder {
        #[serde(rename = "@radius")]
        radius: f64,
        #[serde(rename = "@length")]
        length: f64,
    },
    #[serde(rename = "sphere")]
    Sphere {
        #[serde(rename = "@radius")]
        radius: f64,
    },
}

/// URDF joint types used here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum JointType {
    /// Rotation about `axis` within `limit`.
    Revolute,
    /// Rotation about `axis`, unlimited.
    Continuous,
    /// Rigid attachment.
    Fixed,
}

/// `<joint>`: `child = parent · T(origin) · Rot(axis, q)`.
#[derive(Debug, Clone, Serialize)]
pub(super) struct JointEl {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type")]
    pub kind: JointType,
    pub parent: LinkRef,
    pub child: LinkRef,
    pub origin: OriginEl,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis: Option<AxisEl>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<LimitEl>,
}

#[derive(Debug, Clone, Serialize)]
pub(super) struct LinkRef {
    #[serde(rename = "@link")]
    pub link: String,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct AxisEl {
    #[serde(rename = "@xyz", serialize_with = "numbers")]
    pub xyz: [f64; 3],
}

/// Joint limits: rad, N·m, rad/s.
#[derive(Debug, Clone, Copy, Serialize)]
pub(super) struct LimitEl {
    #[serde(rename = "@lower")]
    pub lower: f64,
    #[serde(rename = "@upper")]
    pub upper: f64,
    #[serde(rename = "@effort")]
    pub effort: f64,
    #[serde(rename = "@velocity")]
    pub velocity: f64,
}

/// Space-separated numbers, as URDF writes vectors; round-off below 1e-15
/// (e.g. `cos 90°`) is written as 0.
fn numbers<S: Serializer, const N: usize>(v: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
    let text: Vec<String> = v
        .iter()
        .map(|x| {
            let x = if x.abs() < 1e-15 { 0.0 } else { *x };
            format!("{x}")
        })
        .collect();
    s.serialize_str(&text.join(" "))
}

/// The whole document: XML declaration, a comment, the `<robot>` element.
pub(super) fn render(robot: &RobotEl, comment: &str) -> String {
    let mut buf = Vec::new();
    let mut w = Writer::new_with_indent(&mut buf, b' ', 2);
    let res = w
        .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .map_err(quick_xml::SeError::from)
        .and_then(|()| {
            w.write_event(Event::Comment(BytesText::from_escaped(comment)))
                .map_err(quick_xml::SeError::from)
        })
        .and_then(|()| w.write_serializable("robot", robot));
    // Writing to a Vec cannot fail and every value is a number or a name.
    res.unwrap_or_else(|e| unreachable!("the URDF always serialises: {e}"));
    buf.push(b'\n');
    String::from_utf8(buf).unwrap_or_else(|e| unreachable!("quick-xml writes UTF-8: {e}"))
}
