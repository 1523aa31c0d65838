//! The robot an FMU serves: PACOMA from its parameters (the shipped
//! `PcrInverse`/`PcrForward`), or a robot description carried in the FMU
//! as the resource [`ROBOT_RESOURCE`] (an FMU that `pcr fmu` generated).
//!
//! A generated FMU has the variables and value references of the shipped
//! one, less the PACOMA geometry and material parameters
//! ([`FmuRobot::has`]), the actuators' units of its legs
//! ([`FmuRobot::element_unit`]), and a GUID (FMI 2.0) or instantiation
//! token (FMI 3.0) derived from the shipped one and the resource's text
//! ([`FmuRobot::token`]): an instance whose resource does not match its
//! token is refused.

use std::sync::Arc;

use uuid::Uuid;

use super::table::{Binding, Model, Var};
use super::tokens;
use crate::model::{BaseKind, DescriptionError, Robot, RobotDescription, RobotParams, LEGS};

/// File name of the robot description in a generated FMU's `resources/`.
pub const ROBOT_RESOURCE: &str = "robot.json";

/// A robot description as a generated FMU carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct Described {
    /// The description (checked: it builds a robot).
    pub description: RobotDescription,
    /// The resource's text, from which the token is derived.
    pub text: String,
}

/// The robot of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub enum FmuRobot {
    /// PACOMA, its geometry and material set by the FMU's parameters.
    Pacoma,
    /// A described robot; its mass, gravity and solver settings are the
    /// FMU's parameters, starting at the description's values.
    Described(Arc<Described>),
}

impl FmuRobot {
    /// The robot of the resource text `text` (a robot description as `pcr
    /// robot show` prints it), checked by building it.
    pub fn from_text(text: &str) -> Result<Self, DescriptionError> {
        let description: RobotDescription = serde_json::from_str(text)
            .map_err(|e| DescriptionError::Syntax(format!("{ROBOT_RESOURCE}: {e}")))?;
        Robot::from_description(description.clone())?;
        Ok(FmuRobot::Described(Arc::new(Described {
            description,
            text: text.to_string(),
        })))
    }

    /// The robot of a description: its JSON text as the resource.
    pub fn from_description(description: &RobotDescription) -> Result<Self, DescriptionError> {
        let text = serde_json::to_string_pretty(description)
            .map_err(|e| DescriptionError::Syntax(e.to_string()))?;
        Self::from_text(&text)
    }

    /// The description, if this is a described robot.
    pub fn description(&self) -> Option<&RobotDescription> {
        match self {
            FmuRobot::Pacoma => None,
            FmuRobot::Described(d) => Some(&d.description),
        }
    }

    /// Whether `var` is a variable of this robot's FMUs: every variable for
    /// PACOMA; for a described robot all but the parameters that bind
    /// PACOMA's geometry, material and boundary conditions.
    pub fn has(&self, var: &Var) -> bool {
        match self {
            FmuRobot::Pacoma => true,
            FmuRobot::Described(_) => !var.binding.is_pacoma_parameter(),
        }
    }

    /// The variables of `model` for this robot, in `<ModelVariables>` order.
    pub fn vars(&self, model: Model) -> impl Iterator<Item = &'static Var> + '_ {
        model.vars().iter().filter(move |v| self.has(v))
    }

    /// Every FMI 2.0 scalar of `model` for this robot: (variable, element).
    pub fn fmi2_scalars(&self, model: Model) -> impl Iterator<Item = (&'static Var, usize)> + '_ {
        self.vars(model)
            .flat_map(|v| (0..v.len()).map(move |k| (v, k)))
    }

    /// The base joint of leg `leg` (PACOMA's: a crank).
    fn base_joint(&self, leg: usize) -> BaseKind {
        self.description()
            .map_or(BaseKind::RevoluteUniversal, |d| d.legs[leg].base.joint)
    }

    /// The unit of element `k` of `var`: for the actuator coordinates `q`
    /// rad (crank) or m (insertion), for the efforts `tau` and their
    /// standard deviations `tau_std` N.m or N, by leg;
    /// else [`Var::element_unit`].
    pub fn element_unit(&self, var: &Var, k: usize) -> Option<&'static str> {
        match var.name {
            "q" => Some(self.base_joint(k).actuator_unit()),
            "tau" | "tau_std" => Some(self.base_joint(k).effort_unit()),
            _ => var.element_unit(k),
        }
    }

    /// The unit of the whole variable `var` (FMI 3.0): that of its elements
    /// where they share one, else none.
    pub fn unit(&self, var: &Var) -> Option<&'static str> {
        let first = self.element_unit(var, 0);
        match var.name {
            "q" | "tau" | "tau_std" => (1..LEGS)
                .all(|k| self.element_unit(var, k) == first)
                .then_some(first)
                .flatten(),
            _ => var.unit,
        }
    }

    /// The description of `var` (its element `k` for FMI 2.0), with the
    /// actuators named by their joints for a described robot.
    pub fn var_description(&self, var: &Var, k: Option<usize>) -> String {
        let base = match (self, var.name) {
            (FmuRobot::Described(_), "q") => {
                "actuator coordinates: crank angle (rad, revolute_universal legs) or inserted \
                 rod length from the hole to the platform (m, prismatic legs)"
            }
            (FmuRobot::Described(_), "tau") => {
                "actuator efforts holding the legs: motor torque about the motor axis (N.m, \
                 revolute_universal legs) or insertion force along the hole axis (N, positive \
                 pushes the rod in; prismatic legs)"
            }
            (FmuRobot::Described(_), "q_u") => {
                "universal-joint angles (q2, q3) of leg i (row i), rad: those of a \
                 revolute_universal leg; 0 for a prismatic leg, which has no universal joint"
            }
            (FmuRobot::Described(_), "mz") => {
                "base moment coordinate of leg i: for a revolute_universal leg the magnitude mz \
                 of m_i(0) = mz Rm_i Ry(q2) e_z (world frame); for a prismatic leg the component \
                 of m_i(0) along its hole frame's x axis"
            }
            (FmuRobot::Described(_), "n0") => {
                "base force n_i(0) of rod i (force of the rod on its crank tip or its hole; row \
                 i: x, y, z), world frame"
            }
            _ => var.description,
        };
        match k {
            Some(k) if !var.dims.is_empty() => {
                // A described robot's actuators name each element's unit,
                // and the leg outputs whose meaning follows from the joint
                // name that joint.
                let unit = match (self, var.name) {
                    (FmuRobot::Described(_), "q" | "tau") => self.element_unit(var, k),
                    _ => None,
                };
                let unit = unit.map_or(String::new(), |u| format!(" ({u})"));
                let joint = match (self, var.name) {
                    (FmuRobot::Described(_), "q_u" | "mz") => {
                        let leg = k / var.dims.get(1).copied().unwrap_or(1);
                        format!(", a {} leg", self.base_joint(leg).name())
                    }
                    _ => String::new(),
                };
                format!("{base}; element {}{unit}{joint}", var.element_name(k))
            }
            _ => base.to_string(),
        }
    }

    /// The FMI 2.0 GUID or FMI 3.0 instantiation token of `model` for this
    /// robot: the shipped one for PACOMA; for a described robot the UUID v5
    /// of the resource's text in the shipped token's namespace.
    pub fn token(&self, model: Model, fmi3: bool) -> String {
        let shipped = tokens::token(model, fmi3);
        match self {
            FmuRobot::Pacoma => shipped.to_string(),
            FmuRobot::Described(d) => {
                let namespace = Uuid::parse_str(shipped.trim_matches(|c| c == '{' || c == '}'))
                    .unwrap_or(Uuid::NAMESPACE_OID);
                format!("{{{}}}", Uuid::new_v5(&namespace, d.text.as_bytes()))
            }
        }
    }

    /// The model whose token for this robot ([`FmuRobot::token`]) is `t`
    /// (never the empty one).
    pub(crate) fn model_of_token(&self, fmi3: bool, t: &str) -> Option<Model> {
        Model::SHIPPED
            .into_iter()
            .find(|m| !t.is_empty() && self.token(*m, fmi3) == t)
    }

    /// The parameters a fresh instance starts from: PACOMA's defaults, or
    /// for a described robot its mass, gravity and solver settings (the
    /// other fields unused).
    pub(crate) fn start_params(&self) -> RobotParams {
        let mut p = RobotParams::default();
        if let Some(d) = self.description() {
            p.platform_mass = d.platform_mass;
            p.gravity = d.gravity;
            p.tolerance = d.solver.tolerance;
            p.max_iterations = d.solver.max_iterations;
            p.rod_steps = d.solver.rod_steps;
            p.accuracy = d.solver.accuracy;
            p.legacy_bcs = d.legacy_bcs;
        }
        p
    }

    /// The robot of the parameters `p`: PACOMA from them, or the
    /// description with their mass, gravity and solver settings.
    pub(crate) fn build(&self, p: RobotParams) -> Result<Robot, DescriptionError> {
        match self.description() {
            None => Robot::new(p).map_err(DescriptionError::Robot),
            Some(d) => {
                let mut d = d.clone();
                d.platform_mass = p.platform_mass;
                d.gravity = p.gravity;
                d.solver.tolerance = p.tolerance;
                d.solver.max_iterations = p.max_iterations;
                d.solver.rod_steps = p.rod_steps;
                d.solver.accuracy = p.accuracy;
                Robot::from_description(d)
            }
        }
    }

    /// The legs (1-based) whose actuator coordinate `q[i]` lies outside its
    /// limits, and the limits' text for messages.
    pub(crate) fn legs_outside_limits(&self, q: &[f64]) -> (Vec<usize>, String) {
        let limits: Vec<(f64, f64)> = match self.description() {
            None => vec![crate::model::MOTOR_LIMITS; LEGS],
            Some(d) => d
                .legs
                .iter()
                .map(|l| (l.base.limits[0], l.base.limits[1]))
                .collect(),
        };
        let legs = (0..q.len().min(LEGS))
            .filter(|&i| !(limits[i].0..=limits[i].1).contains(&q[i]))
            .map(|i| i + 1)
            .collect();
        let text = match self {
            FmuRobot::Pacoma => "-20 deg .. 90 deg".to_string(),
            FmuRobot::Described(_) => "their limits".to_string(),
        };
        (legs, text)
    }
}

impl Binding {
    /// Whether this is a parameter of PACOMA's geometry, material or
    /// boundary conditions, which a described robot takes from its
    /// description.
    pub(crate) fn is_pacoma_parameter(&self) -> bool {
        use super::table::RealParam as P;
        match self {
            Binding::Real(p) => matches!(
                p,
                P::BaseEdge
                    | P::MotorHalfSpacing
                    | P::PlatformEdge
                    | P::JointHalfSpacing
                    | P::CrankLength
                    | P::RodLength
                    | P::RodRadius
                    | P::YoungsModulus
                    | P::PoissonRatio
                    | P::Density
                    | P::Precurvature
            ),
            Binding::LegacyBcs => true,
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::presets;

    fn var(name: &str) -> &'static Var {
        Model::Inverse
            .vars()
            .iter()
            .find(|v| v.name == name)
            .expect("a variable of PcrInverse")
    }

    #[test]
    fn the_joint_names_are_those_of_the_description_format() {
        for kind in [
            BaseKind::RevoluteUniversal,
            BaseKind::Prismatic,
            BaseKind::PrismaticFreeTwist,
        ] {
            let json = serde_json::to_string(&kind).expect("a joint serialises");
            assert_eq!(json, format!("\"{}\"", kind.name()));
        }
    }

    #[test]
    fn the_leg_outputs_of_a_described_robot_name_each_legs_joint() {
        let mut d = presets::csg_benchmark();
        d.legs[2].base.joint = BaseKind::Prismatic;
        let robot = FmuRobot::from_description(&d).expect("a valid description");
        let q_u = var("q_u");
        // q_u[3,2]: row-major element 5 belongs to leg 3.
        let text = robot.var_description(q_u, Some(5));
        assert!(text.contains("0 for a prismatic leg"), "{text}");
        assert!(
            text.ends_with("element q_u[3,2], a prismatic leg"),
            "{text}"
        );
        let text = robot.var_description(q_u, Some(0));
        assert!(
            text.ends_with("element q_u[1,1], a prismatic_free_twist leg"),
            "{text}"
        );
        let text = robot.var_description(var("mz"), Some(2));
        assert!(text.contains("hole frame's x axis"), "{text}");
        assert!(text.ends_with("element mz[3], a prismatic leg"), "{text}");
        // PACOMA's texts are the table's.
        let pacoma = FmuRobot::Pacoma.var_description(var("mz"), Some(2));
        assert_eq!(pacoma, format!("{}; element mz[3]", var("mz").description));
    }
}
