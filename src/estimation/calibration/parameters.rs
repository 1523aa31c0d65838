//! The parameters a calibration can fit, and the calibrated model they act
//! on: a robot description plus the actuators' zero offsets.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::error::CalibrationError;
use crate::model::{BaseKind, RobotDescription, TipKind, LEGS};

/// A group of parameters as the user names it (`--fit E,precurvature,…`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Group {
    /// `E`: Young's modulus of the rods, one value for all legs, Pa.
    YoungsModulus,
    /// `precurvature`: the x component of the rods' stress-free curvature
    /// `u*` (rod frame), one value for all legs, 1/m.
    Precurvature,
    /// `lengths`: the stress-free length of each fixed-length rod
    /// (`revolute_universal` legs), six values, m.
    Lengths,
    /// `mass`: the platform mass, kg.
    PlatformMass,
    /// `offsets`: the actuators' zero offsets, six values (rad for a crank,
    /// m for an insertion).
    Offsets,
}

/// The names of the groups, in the order of [`Group::ALL`].
pub const GROUP_NAMES: [&str; 5] = ["E", "precurvature", "lengths", "mass", "offsets"];

impl Group {
    /// Every group, in the order of [`GROUP_NAMES`].
    pub const ALL: [Group; 5] = [
        Group::YoungsModulus,
        Group::Precurvature,
        Group::Lengths,
        Group::PlatformMass,
        Group::Offsets,
    ];

    /// Parse a comma-separated list of group names (`E,lengths,offsets`),
    /// each at most once.
    pub fn parse_list(list: &str) -> Result<Vec<Group>, CalibrationError> {
        let mut groups = Vec::new();
        for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let g: Group = name.parse()?;
            if !groups.contains(&g) {
                groups.push(g);
            }
        }
        if groups.is_empty() {
            return Err(CalibrationError::NoParameters);
        }
        Ok(groups)
    }
}

impl FromStr for Group {
    type Err = CalibrationError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        GROUP_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(s))
            .map(|k| Group::ALL[k])
            .ok_or_else(|| CalibrationError::UnknownGroup(s.to_owned()))
    }
}

/// One fitted scalar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Parameter {
    /// Young's modulus of every rod, Pa.
    YoungsModulus,
    /// x component of every rod's precurvature `u*` (rod frame), 1/m.
    Precurvature,
    /// Stress-free length of leg `i`'s rod (0-based), m.
    Length(usize),
    /// Platform mass, kg.
    PlatformMass,
    /// Zero offset of actuator `i` (0-based): the model's coordinate is
    /// the measured one plus the offset, rad (crank) or m (insertion).
    Offset(usize),
}

/// How the columns of the residual's Jacobian are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianMethod {
    /// From the forward solver's sensitivities `∂pose/∂q`
    /// ([`crate::ForwardSolver::output_jacobian`]).
    Sensitivities,
    /// Central finite differences of the forward solve (one-sided where a
    /// step would leave the parameter's valid range).
    CentralDifferences,
}

impl Parameter {
    /// The name in the output: `E`, `precurvature`, `L[i]`,
    /// `platform_mass`, `offset[i]` (i 1-based).
    pub fn name(&self) -> String {
        match self {
            Parameter::YoungsModulus => "E".into(),
            Parameter::Precurvature => "precurvature".into(),
            Parameter::Length(i) => format!("L[{}]", i + 1),
            Parameter::PlatformMass => "platform_mass".into(),
            Parameter::Offset(i) => format!("offset[{}]", i + 1),
        }
    }

    /// The unit of the value on the robot `d`: `Pa`, `1/m`, `m`, `kg`,
    /// or the actuator's `rad` / `m`.
    pub fn unit(&self, d: &RobotDescription) -> &'static str {
        match self {
            Parameter::YoungsModulus => "Pa",
            Parameter::Precurvature => "1/m",
            Parameter::Length(_) => "m",
            Parameter::PlatformMass => "kg",
            Parameter::Offset(i) => d.legs[*i].base.joint.actuator_unit(),
        }
    }

    /// How its Jacobian column is computed.
    pub fn method(&self) -> JacobianMethod {
        match self {
            Parameter::Offset(_) => JacobianMethod::Sensitivities,
            _ => JacobianMethod::CentralDifferences,
        }
    }

    /// A typical size of the value `v`, in its unit: the finite-difference
    /// step is `1e-4` of it.
    pub(crate) fn scale(&self, v: f64) -> f64 {
        match self {
            Parameter::YoungsModulus | Parameter::Length(_) => v.abs(),
            Parameter::Precurvature => v.abs().max(1.0),
            Parameter::PlatformMass => v.abs().max(0.1),
            Parameter::Offset(_) => 1.0,
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// The calibrated model: a robot description and the actuators' zero
/// offsets (`q_model = q_measured + offsets`, rad for a crank, m for an
/// insertion), which a description has no field for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// The robot (frames and units of [`RobotDescription`]).
    pub description: RobotDescription,
    /// Zero offset of each actuator, rad (crank) or m (insertion).
    pub offsets: [f64; LEGS],
}

impl Model {
    /// `description` with zero offsets.
    pub fn new(description: RobotDescription) -> Self {
        Self {
            description,
            offsets: [0.0; LEGS],
        }
    }

    /// The value of `p` in this model, in its unit.
    pub fn get(&self, p: Parameter) -> f64 {
        let d = &self.description;
        match p {
            Parameter::YoungsModulus => d.legs[0].rod.youngs_modulus,
            Parameter::Precurvature => d.legs[0].rod.precurvature[0],
            Parameter::Length(i) => d.legs[i].rod.length.unwrap_or(f64::NAN),
            Parameter::PlatformMass => d.platform_mass,
            Parameter::Offset(i) => self.offsets[i],
        }
    }

    /// Set `p` to `v` (its unit); the E and the precurvature of every leg.
    /// A rod given with `nu` keeps it (its `G` follows `E`); one given with
    /// `G` keeps `G`.
    pub fn set(&mut self, p: Parameter, v: f64) {
        let d = &mut self.description;
        match p {
            Parameter::YoungsModulus => d.legs.iter_mut().for_each(|l| l.rod.youngs_modulus = v),
            Parameter::Precurvature => d.legs.iter_mut().for_each(|l| l.rod.precurvature[0] = v),
            Parameter::Length(i) => d.legs[i].rod.length = Some(v),
            Parameter::PlatformMass => d.platform_mass = v,
            Parameter::Offset(i) => self.offsets[i] = v,
        }
    }

    /// The model with the values `values` of `params`.
    pub(crate) fn with(&self, params: &[Parameter], values: &[f64]) -> Self {
        let mut m = self.clone();
        for (&p, &v) in params.iter().zip(values) {
            m.set(p, v);
        }
        m
    }
}

/// The scalars of `groups` on the robot `d`, in the order of the groups;
/// a group that does not apply to `d` is an error that says why.
pub fn expand(groups: &[Group], d: &RobotDescription) -> Result<Vec<Parameter>, CalibrationError> {
    let not = |parameter: &str, reason: String| CalibrationError::NotApplicable {
        parameter: parameter.to_owned(),
        reason,
    };
    let mut out = Vec::new();
    for g in groups {
        match g {
            Group::YoungsModulus => {
                let e = d.legs[0].rod.youngs_modulus;
                if let Some(k) = d.legs.iter().position(|l| l.rod.youngs_modulus != e) {
                    return Err(not(
                        "E",
                        format!(
                            "leg {} has E = {} Pa, leg 1 {e} Pa: one E is fitted for all legs",
                            k + 1,
                            d.legs[k].rod.youngs_modulus
                        ),
                    ));
                }
                out.push(Parameter::YoungsModulus);
            }
            Group::Precurvature => {
                let u = d.legs[0].rod.precurvature[0];
                if let Some(k) = d.legs.iter().position(|l| l.rod.precurvature[0] != u) {
                    return Err(not(
                        "precurvature",
                        format!(
                            "leg {} has u*_x = {} 1/m, leg 1 {u} 1/m: one precurvature is fitted for all legs",
                            k + 1,
                            d.legs[k].rod.precurvature[0]
                        ),
                    ));
                }
                if let Some(k) = d.legs.iter().position(|l| {
                    l.base.joint == BaseKind::PrismaticFreeTwist
                        && l.tip.joint != TipKind::Clamped
                        && l.rod.precurvature == [0.0; 3]
                }) {
                    return Err(not(
                        "precurvature",
                        format!(
                            "leg {}: a straight rod free to twist at both ends has no twist \
                             unknown, and any precurvature would add one",
                            k + 1
                        ),
                    ));
                }
                out.push(Parameter::Precurvature);
            }
            Group::Lengths => {
                if let Some(k) = d
                    .legs
                    .iter()
                    .position(|l| l.base.joint != BaseKind::RevoluteUniversal)
                {
                    return Err(not(
                        "lengths",
                        format!(
                            "leg {}: a prismatic leg's length is its actuator coordinate; \
                             fit `offsets` for its length offset",
                            k + 1
                        ),
                    ));
                }
                out.extend((0..LEGS).map(Parameter::Length));
            }
            Group::PlatformMass => out.push(Parameter::PlatformMass),
            Group::Offsets => out.extend((0..LEGS).map(Parameter::Offset)),
        }
    }
    Ok(out)
}
