//! THE variable table of both FMUs: one static list per model, the single
//! source of truth for all three interfaces.
//!
//! - the packager (`pcr-package`) writes the FMI 2.0 and FMI 3.0 model
//!   descriptions from it;
//! - `fmi2Get*`/`fmi2Set*` and `fmi3Get*`/`fmi3Set*` dispatch their value
//!   references through it;
//! - the FMU state serialises every variable it lists, by name.
//!
//! The outputs are the rows of the solver's output table
//! ([`crate::solver::outputs`]), each becoming a variable of both models
//! (PcrForward's `q` and PcrInverse's `p` and `rpy` become inputs;
//! PcrInverse has no `quat`); this file adds the wrench inputs, the
//! parameters and time.
//!
//! A variable is a scalar or a row-major array ([`Var::dims`]). In FMI 3.0
//! it is one variable with value reference [`Var::vr`]; in FMI 2.0 its
//! elements are the scalars `name[i,j]` (1-based) with the value references
//! `vr, vr + 1, ...` in row-major order. The value references follow from
//! the order of the rows, in blocks that are the same for both models:
//!
//! | first | what |
//! |---|---|
//! | 0 | the motion outputs (pose, motor angles, torques, leg forces, joint angles), then the wrench `F`, `M`, then the quality outputs |
//! | 100 | the parameters |
//! | 200 | the loads outputs (stiffness `K`, rod base loads `n0`, `mz`) |
//! | 1000 | `time` |
//!
//! `tests/fmi_table.rs` checks that the blocks do not overlap.

use crate::model::RobotParams;
use crate::solver::outputs::{self, Derivative, Group, Output, OUTPUTS};
use crate::solver::{IN_F, IN_M, IN_POSE_OR_Q, IN_RPY};

/// Which of the two FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// `PcrForward`: motor angles + wrench → pose, leg forces, torques.
    Forward,
    /// `PcrInverse`: pose + wrench → motor angles, leg forces, torques.
    Inverse,
}

impl Model {
    /// Both models.
    pub const ALL: [Model; 2] = [Model::Forward, Model::Inverse];

    /// `modelIdentifier` and `modelName`.
    pub fn identifier(self) -> &'static str {
        match self {
            Model::Forward => "PcrForward",
            Model::Inverse => "PcrInverse",
        }
    }

    /// One-line description of the model.
    pub fn description(self) -> &'static str {
        match self {
            Model::Forward => {
                "Forward kinetostatics of the 6-RUS parallel continuum robot (Cosserat rods): \
                 motor angles and external wrench -> platform pose, leg forces, motor torques"
            }
            Model::Inverse => {
                "Inverse kinetostatics of the 6-RUS parallel continuum robot (Cosserat rods): \
                 platform pose and external wrench -> motor angles, leg forces, motor torques"
            }
        }
    }

    /// The variables of this model, in `<ModelVariables>` order.
    pub fn vars(self) -> &'static [Var] {
        match self {
            Model::Forward => &FORWARD.0[..FORWARD.1],
            Model::Inverse => &INVERSE.0[..INVERSE.1],
        }
    }

    /// The variable named `name` (FMI 3.0 name: `f_leg`, not `f_leg[1,1]`).
    pub fn var(self, name: &str) -> Option<&'static Var> {
        self.vars().iter().find(|v| v.name == name)
    }

    /// The variable and element index of the FMI 2.0 value reference `vr`.
    pub fn fmi2_element(self, vr: u32) -> Option<(&'static Var, usize)> {
        self.vars()
            .iter()
            .find(|v| (v.vr..v.vr + v.len() as u32).contains(&vr))
            .map(|v| (v, (vr - v.vr) as usize))
    }

    /// The variable of the FMI 3.0 value reference `vr`.
    pub fn fmi3_var(self, vr: u32) -> Option<&'static Var> {
        self.vars().iter().find(|v| v.vr == vr)
    }

    /// Every FMI 2.0 scalar: (variable, element index), in
    /// `<ModelVariables>` order (the variables in table order, each
    /// expanded row-major).
    pub fn fmi2_scalars(self) -> impl Iterator<Item = (&'static Var, usize)> {
        self.vars()
            .iter()
            .flat_map(|v| (0..v.len()).map(move |k| (v, k)))
    }

    /// The FMI 2.0 scalar named `name` (e.g. `f_leg[2,3]`): its variable
    /// and element index.
    pub fn fmi2_scalar(self, name: &str) -> Option<(&'static Var, usize)> {
        self.fmi2_scalars()
            .find(|(v, k)| v.element_name(*k) == name)
    }
}

/// `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before or during initialization (or later if tunable).
    Parameter,
    /// Set by the importer at any communication point.
    Input,
    /// Computed by the FMU.
    Output,
    /// The independent variable, time.
    Independent,
}

/// `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May also change after initialization (in step or event mode).
    Tunable,
    /// Changes only at events or communication points.
    Discrete,
    /// A Real that may change at any time.
    Continuous,
}

/// The base type of a variable: `Real` is `fmi2Real` / `fmi3Float64`,
/// `Integer` is `fmi2Integer` / `fmi3Int32`, `Boolean` is `fmi2Boolean` /
/// `fmi3Boolean`.
pub type VarType = outputs::Kind;

/// Where a variable lives in the instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Binding {
    /// Entries `at..` of the solver's input vector (`IN_*` layout).
    Input(usize),
    /// Entries `at..` of the flat output values ([`outputs::offset`]).
    Output(usize),
    /// A Real field of [`RobotParams`].
    Real(RealParam),
    /// `max_iterations` (Integer).
    MaxIterations,
    /// `rod_steps` (Integer).
    RodSteps,
    /// `legacy_bcs` (Boolean).
    LegacyBcs,
    /// `continue_on_failure` (Boolean, FMU layer only).
    ContinueOnFailure,
    /// The current time, s.
    Time,
    /// `discard_unstable` (Boolean, FMU layer only).
    DiscardUnstable,
}

/// One variable of an FMU: a scalar or a row-major array.
#[derive(Debug, Clone, Copy)]
pub struct Var {
    /// Name (FMI 3.0); FMI 2.0 elements are `name[i,j]`.
    pub name: &'static str,
    /// Value reference (FMI 3.0); FMI 2.0 element `k` has `vr + k`.
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// Array dimensions (empty for a scalar), row-major.
    pub dims: &'static [usize],
    /// Unit name (declared in `UnitDefinitions`), None if dimensionless.
    pub unit: Option<&'static str>,
    /// `description`, with unit and frame.
    pub description: &'static str,
    /// The solver output this variable shows (outputs, and the inputs that
    /// are outputs of the other model), if any.
    pub output: Option<&'static Output>,
    /// Where the values live.
    pub(crate) binding: Binding,
}

impl PartialEq for Var {
    /// Equal attributes and binding (the solver output follows from them).
    fn eq(&self, other: &Self) -> bool {
        (
            self.name,
            self.vr,
            self.ty,
            self.causality,
            self.variability,
        ) == (
            other.name,
            other.vr,
            other.ty,
            other.causality,
            other.variability,
        ) && (self.dims, self.unit, self.description, self.binding)
            == (other.dims, other.unit, other.description, other.binding)
    }
}

impl Var {
    /// Number of scalar elements.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the variable has no elements (never: kept for clippy).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// FMI 2.0 name of element `k`: `name` for a scalar, else `name[i]`
    /// or `name[i,j]`, 1-based.
    pub fn element_name(&self, k: usize) -> String {
        outputs::element_name(self.name, self.dims, k)
    }

    /// Whether the variable has a start value (parameters and inputs).
    pub fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// Unit of element `k` (FMI 2.0 scalars): the variable's unit, but for
    /// the stiffness `K` the unit of its block (N/m, N/rad; N.m/m, N.m/rad).
    pub fn element_unit(&self, k: usize) -> Option<&'static str> {
        match self.output {
            Some(o) if self.causality == Causality::Output => o.element_unit(k),
            _ => self.unit,
        }
    }

    /// Whether a tunable parameter (`continue_on_failure`): the outputs do
    /// not depend on it.
    pub fn is_tunable(&self) -> bool {
        self.variability == Variability::Tunable
    }

    /// How the derivative of this output is defined (None: no output).
    pub fn derivative(&self) -> Option<Derivative> {
        self.output
            .filter(|_| self.causality == Causality::Output)
            .map(|o| o.derivative)
    }
}

const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    dims: &'static [usize],
    unit: Option<&'static str>,
    description: &'static str,
    binding: Binding,
) -> Var {
    let variability = match causality {
        Causality::Parameter => Variability::Fixed,
        _ => Variability::Continuous,
    };
    Var {
        name,
        vr,
        ty: VarType::Real,
        causality,
        variability,
        dims,
        unit,
        description,
        output: None,
        binding,
    }
}

use Causality::{Input, Output as Out, Parameter};

/// First value reference of the motion outputs, the wrench and the quality
/// outputs.
const SIGNALS_VR: u32 = 0;
/// First value reference of the parameters.
const PARAMETERS_VR: u32 = 100;
/// First value reference of the loads outputs.
const LOADS_VR: u32 = 200;
/// Value reference of `time`.
const TIME_VR: u32 = 1000;

const F_VR: u32 = SIGNALS_VR + outputs::MOTION_LEN as u32;
const F: Var = real(
    "F",
    F_VR,
    Input,
    &[3],
    Some("N"),
    "external force on the platform at its origin (x, y, z), world frame",
    Binding::Input(IN_F),
);
const M: Var = real(
    "M",
    F_VR + 3,
    Input,
    &[3],
    Some("N.m"),
    "external moment on the platform about its origin (x, y, z), world frame",
    Binding::Input(IN_M),
);

/// Value reference of the output `OUTPUTS[i]` (the same in both models).
const fn output_vr(i: usize) -> u32 {
    let o = &OUTPUTS[i];
    let mut first = 0;
    while !matches!(
        (OUTPUTS[first].group, o.group),
        (Group::Motion, Group::Motion)
            | (Group::Quality, Group::Quality)
            | (Group::Loads, Group::Loads)
    ) {
        first += 1;
    }
    let within = (outputs::offset_of_index(i) - outputs::offset_of_index(first)) as u32;
    match o.group {
        Group::Motion => SIGNALS_VR + within,
        Group::Quality => M.vr + 3 + within,
        Group::Loads => LOADS_VR + within,
    }
}

/// What a row of the solver's output table is in one model.
enum Role {
    /// An output.
    Output,
    /// An input, at this offset of the input vector.
    Input(usize),
    /// No variable (PcrInverse's `quat`, a function of its inputs).
    Absent,
}

/// What output `OUTPUTS[i]` is in `model`.
const fn role(model: Model, i: usize) -> Role {
    match model {
        Model::Forward if i == outputs::index("q") => Role::Input(IN_POSE_OR_Q),
        Model::Inverse if i == outputs::index("p") => Role::Input(IN_POSE_OR_Q),
        Model::Inverse if i == outputs::index("rpy") => Role::Input(IN_RPY),
        Model::Inverse if i == outputs::index("quat") => Role::Absent,
        _ => Role::Output,
    }
}

/// The variable of output `OUTPUTS[i]` in `model`, if it has one.
const fn output_var(model: Model, i: usize) -> Option<Var> {
    let o: &'static Output = &OUTPUTS[i];
    let (causality, variability, binding) = match role(model, i) {
        Role::Input(at) => (Input, Variability::Continuous, Binding::Input(at)),
        Role::Absent => return None,
        Role::Output => {
            let variability = match o.kind {
                VarType::Real => Variability::Continuous,
                _ => Variability::Discrete,
            };
            (
                Out,
                variability,
                Binding::Output(outputs::offset_of_index(i)),
            )
        }
    };
    Some(Var {
        name: o.name,
        vr: output_vr(i),
        ty: o.kind,
        causality,
        variability,
        dims: o.dims,
        unit: o.unit,
        description: o.description,
        output: Some(o),
        binding,
    })
}

const TIME: Var = Var {
    name: "time",
    vr: TIME_VR,
    ty: VarType::Real,
    causality: Causality::Independent,
    variability: Variability::Continuous,
    dims: &[],
    unit: Some("s"),
    description: "simulation time (advanced by the steps in Co-Simulation, set by the importer in Model Exchange)",
    output: None,
    binding: Binding::Time,
};

/// Elements of the parameters before `PARAMETERS[i]`.
const fn parameter_offset(i: usize) -> u32 {
    let mut at = 0;
    let mut k = 0;
    while k < i {
        let mut n = 1;
        let mut d = 0;
        while d < PARAMETERS[k].dims.len() {
            n *= PARAMETERS[k].dims[d];
            d += 1;
        }
        at += n;
        k += 1;
    }
    at as u32
}

/// Most variables a model can have.
const MAX_VARS: usize = OUTPUTS.len() + 2 + PARAMETERS.len() + 1;

/// The variables of `model` in value-reference order, and their number.
const fn build(model: Model) -> ([Var; MAX_VARS], usize) {
    let mut vars = [TIME; MAX_VARS];
    let mut n = 0;
    let mut block = 0;
    while block < 5 {
        let mut i = 0;
        let count = match block {
            1 => 2,
            3 => PARAMETERS.len(),
            _ => OUTPUTS.len(),
        };
        while i < count {
            let var = match block {
                0 | 2 | 4 => {
                    let group = match block {
                        0 => Group::Motion,
                        2 => Group::Quality,
                        _ => Group::Loads,
                    };
                    if OUTPUTS[i].group as u8 == group as u8 {
                        output_var(model, i)
                    } else {
                        None
                    }
                }
                1 => Some(if i == 0 { F } else { M }),
                _ => Some(Var {
                    vr: PARAMETERS_VR + parameter_offset(i),
                    ..PARAMETERS[i]
                }),
            };
            if let Some(v) = var {
                vars[n] = v;
                n += 1;
            }
            i += 1;
        }
        block += 1;
    }
    vars[n] = TIME;
    (vars, n + 1)
}

static FORWARD: ([Var; MAX_VARS], usize) = build(Model::Forward);
static INVERSE: ([Var; MAX_VARS], usize) = build(Model::Inverse);

/// The parameters, in value-reference order from [`PARAMETERS_VR`] (their
/// `vr` here is a placeholder: [`build`] assigns it by position), and
/// [`RealParam`], the Real fields of [`RobotParams`] they bind. An entry is
/// `name, type, variability, unit, dims, description => binding;`, the
/// binding of a Real field `Real(Variant)`, after the list of the Real
/// fields `Variant: field` (`field[k]` for an array).
macro_rules! parameters {
    (
        reals($p:ident, $k:ident): $($real:ident: $field:ident$([$index:ident])?),*;
        $($name:literal, $ty:ident, $variability:ident, $unit:expr, [$($dim:literal)?],
          $description:literal => $binding:ident$(($variant:ident))?;)*
    ) => {
        /// A Real field of [`RobotParams`].
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub(crate) enum RealParam {
            $(
                #[doc = concat!("`", stringify!($field), "`.")]
                $real,
            )*
        }

        impl RealParam {
            /// Element `k` of the field in `p` (`k` picks a component of an
            /// array field).
            pub(crate) fn field_mut(self, $p: &mut RobotParams, $k: usize) -> &mut f64 {
                let _ = $k;
                match self {
                    $(RealParam::$real => &mut $p.$field$([$index])?,)*
                }
            }

            /// Element `k` of the field in `p`.
            pub(crate) fn get(self, p: &RobotParams, k: usize) -> f64 {
                let mut q = *p;
                *self.field_mut(&mut q, k)
            }
        }

        const PARAMETERS: [Var; [$($name),*].len()] = [$(
            Var {
                name: $name,
                vr: 0,
                ty: VarType::$ty,
                causality: Parameter,
                variability: Variability::$variability,
                dims: &[$($dim)?],
                unit: $unit,
                description: $description,
                output: None,
                binding: Binding::$binding$((RealParam::$variant))?,
            },
        )*];
    };
}

const METRES: Option<&str> = Some("m");
parameters! {
    reals(p, k): BaseEdge: base_edge, MotorHalfSpacing: motor_half_spacing,
        PlatformEdge: platform_edge, JointHalfSpacing: joint_half_spacing,
        CrankLength: crank_length, RodLength: rod_length,
        RodRadius: rod_radius, YoungsModulus: youngs_modulus, PoissonRatio: poisson_ratio,
        Density: density, Precurvature: precurvature, PlatformMass: platform_mass,
        Gravity: gravity[k], Tolerance: tolerance, Accuracy: accuracy;
    "b", Real, Fixed, METRES, [], "edge of the base triangle" => Real(BaseEdge);
    "D", Real, Fixed, METRES, [], "half spacing of a motor pair" => Real(MotorHalfSpacing);
    "t", Real, Fixed, METRES, [], "edge of the end-effector triangle" => Real(PlatformEdge);
    "d", Real, Fixed, METRES, [], "half spacing of a spherical-joint pair on the platform"
        => Real(JointHalfSpacing);
    "l1", Real, Fixed, METRES, [], "crank length (rigid)" => Real(CrankLength);
    "L", Real, Fixed, METRES, [], "rod length (stress-free arc length)" => Real(RodLength);
    "r", Real, Fixed, METRES, [], "rod radius (solid circular section)" => Real(RodRadius);
    "E", Real, Fixed, Some("Pa"), [], "Young's modulus of the rods" => Real(YoungsModulus);
    "nu", Real, Fixed, None, [], "Poisson's ratio of the rods, G = E / (2 (1 + nu))"
        => Real(PoissonRatio);
    "rho", Real, Fixed, Some("kg/m3"), [], "density of the rods" => Real(Density);
    "kappa", Real, Fixed, Some("1/m"), [],
        "rod precurvature about the rod's local x axis, u* = (kappa, 0, 0)" => Real(Precurvature);
    "m_platform", Real, Fixed, Some("kg"), [], "platform mass m_e, acting at the platform origin"
        => Real(PlatformMass);
    "gravity", Real, Fixed, Some("m/s2"), [3], "gravitational acceleration (x, y, z), world frame"
        => Real(Gravity);
    "tolerance", Real, Fixed, None, [],
        "solver acceptance bound on the residual max-norm (mixed units m, N, N.m)"
        => Real(Tolerance);
    "max_iterations", Integer, Fixed, None, [], "iteration limit of one Newton solve"
        => MaxIterations;
    "rod_steps", Integer, Fixed, None, [],
        "fixed number of Runge-Kutta (Dormand-Prince 8) steps along each rod" => RodSteps;
    "legacy_bcs", Boolean, Fixed, None, [],
        "use the authors' script boundary conditions (base moment (0, 0, mz), no p_e x W term)"
        => LegacyBcs;
    "continue_on_failure", Boolean, Tunable, None, [],
        "on a failed solve, a step holds the last converged outputs and returns a warning \
         instead of discard" => ContinueOnFailure;
    "discard_unstable", Boolean, Tunable, None, [],
        "an unstable solution makes a step return discard (keeping the last stable state) \
         instead of a warning" => DiscardUnstable;
    "accuracy", Real, Fixed, None, [],
        "requested accuracy of the primary outputs (rad for q and rpy, m for p): every solve's \
         error_estimate at most this; 0: the automatic grid's discretisation part at most 1e-9"
        => Real(Accuracy);
}
