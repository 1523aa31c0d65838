//! THE variable table of the three FMUs: one static list per model, the
//! single source of truth for all three interfaces.
//!
//! - the packager (`pcr-package`) writes the FMI 2.0 and FMI 3.0 model
//!   descriptions from it;
//! - `fmi2Get*`/`fmi2Set*` and `fmi3Get*`/`fmi3Set*` dispatch their value
//!   references through it;
//! - the FMU state serialises every variable it lists, by name.
//!
//! The outputs are the rows of the solver's output table
//! ([`crate::solver::outputs`]), each becoming a variable of every model
//! (PcrForward's `q` and PcrInverse's `p` and `rpy` become inputs;
//! PcrInverse has no `quat`; PcrWrench's `q` and `tau` are inputs and its
//! `converged` and `failure` are those of sensing); this file adds the
//! wrench inputs (PcrForward, PcrInverse), the sensing outputs
//! ([`crate::estimation::wrench::SENSED`], PcrWrench), the parameters and
//! time.
//!
//! A variable is a scalar or a row-major array ([`Var::dims`]). In FMI 3.0
//! it is one variable with value reference [`Var::vr`]; in FMI 2.0 its
//! elements are the scalars `name[i,j]` (1-based) with the value references
//! `vr, vr + 1, ...` in row-major order.
//!
//! Every value reference is fixed here, written beside its variable (the
//! outputs' in `OUTPUT_VRS`): none follows from the order or the size of
//! another row, so adding a variable leaves every published one where it
//! was. A new variable takes a value reference no variable has had, in the
//! range of its kind:
//!
//! | range | what |
//! |---|---|
//! | 0 .. 99 | the motion outputs (pose, motor angles, torques, leg forces, joint angles), the wrench `F`, `M`, the quality outputs |
//! | 100 .. 199 | the parameters |
//! | 200 .. 999 | the loads outputs (stiffness `K`, rod base loads `n0`, `mz`), PcrWrench's covariance `W_cov` |
//! | 1000 | `time` |
//!
//! The variables of a model are listed in value-reference order; two that
//! overlap do not compile. `tests/fmi_table.rs` checks every value
//! reference against the model descriptions of the last release.

use crate::estimation::wrench::{Sensed, SENSED};
use crate::model::RobotParams;
use crate::solver::outputs::{self, Derivative, Output, OUTPUTS};
use crate::solver::{IN_F, IN_M, IN_POSE_OR_Q, IN_RPY};

/// Which of the three FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// `PcrForward`: motor angles + wrench → pose, leg forces, torques.
    Forward,
    /// `PcrInverse`: pose + wrench → motor angles, leg forces, torques.
    Inverse,
    /// `PcrWrench`: actuator coordinates + measured efforts → pose and
    /// the external wrench with its covariance.
    Wrench,
}

impl Model {
    /// The two kinetostatics models (inputs: a pose or actuator
    /// coordinates, and the wrench).
    pub const ALL: [Model; 2] = [Model::Forward, Model::Inverse];

    /// Every shipped FMU: the kinetostatics models and PcrWrench.
    pub const SHIPPED: [Model; 3] = [Model::Forward, Model::Inverse, Model::Wrench];

    /// `modelIdentifier` and `modelName`.
    pub fn identifier(self) -> &'static str {
        match self {
            Model::Forward => "PcrForward",
            Model::Inverse => "PcrInverse",
            Model::Wrench => "PcrWrench",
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
            Model::Wrench => {
                "Wrench sensing of the 6-RUS parallel continuum robot (Cosserat rods): motor \
                 angles and measured motor torques -> platform pose and external wrench with its \
                 covariance"
            }
        }
    }

    /// Whether the FMU provides directional (and adjoint) derivatives: the
    /// kinetostatics models do, PcrWrench does not.
    pub fn provides_derivatives(self) -> bool {
        self != Model::Wrench
    }

    /// The variables of this model, in `<ModelVariables>` order.
    pub fn vars(self) -> &'static [Var] {
        match self {
            Model::Forward => &FORWARD.0[..FORWARD.1],
            Model::Inverse => &INVERSE.0[..INVERSE.1],
            Model::Wrench => &WRENCH_MODEL.0[..WRENCH_MODEL.1],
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
    /// Entries `at..` of the flat sensing values
    /// ([`crate::estimation::wrench::sensed_offset`]; PcrWrench).
    Sensed(usize),
    /// The efforts' standard deviations `tau_std` (PcrWrench).
    TauStd,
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
    pub const fn len(&self) -> usize {
        outputs::element_count(self.dims)
    }

    /// Whether the variable has no elements (never: kept for clippy).
    pub const fn is_empty(&self) -> bool {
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

/// The value reference of every row of the solver's output table, by name
/// (the same in both models, also where the row is an input or absent).
/// A new output needs a row here: without one the table does not compile.
const OUTPUT_VRS: &[(&str, u32)] = &[
    ("p", 0),
    ("rpy", 3),
    ("quat", 6),
    ("q", 10),
    ("tau", 16),
    ("f_leg", 22),
    ("q_u", 40),
    ("residual_norm", 58),
    ("iterations", 59),
    ("converged", 60),
    ("stable", 61),
    ("stability_margin", 62),
    ("error_estimate", 63),
    ("branch_changed", 64),
    ("failure", 65),
    ("K", 200),
    ("n0", 236),
    ("mz", 254),
];

/// The wrench inputs.
const WRENCH: [Var; 2] = [
    real(
        "F",
        52,
        Input,
        &[3],
        Some("N"),
        "external force on the platform at its origin (x, y, z), world frame",
        Binding::Input(IN_F),
    ),
    real(
        "M",
        55,
        Input,
        &[3],
        Some("N.m"),
        "external moment on the platform about its origin (x, y, z), world frame",
        Binding::Input(IN_M),
    ),
];

const TIME: Var = Var {
    name: "time",
    vr: 1000,
    ty: VarType::Real,
    causality: Causality::Independent,
    variability: Variability::Continuous,
    dims: &[],
    unit: Some("s"),
    description: "simulation time (advanced by the steps in Co-Simulation, set by the importer in Model Exchange)",
    output: None,
    binding: Binding::Time,
};

/// The variables of PcrForward and PcrInverse that are no row of the
/// solver's output table: the wrench, the parameters and time.
const OTHER_VARS: [&[Var]; 3] = [&WRENCH, &PARAMETERS, &[TIME]];

/// The value reference of every row of the sensing outputs
/// ([`SENSED`], PcrWrench), by name. `F`, `M`, `converged` and `failure`
/// take those of the variables of the same name in the other models.
const SENSED_VRS: &[(&str, u32)] = &[
    ("F", 52),
    ("M", 55),
    ("F_std", 66),
    ("M_std", 69),
    ("W_cov", 300),
    ("condition", 72),
    ("ill_conditioned", 73),
    ("effort_residual", 74),
    ("sensing_iterations", 75),
    ("converged", 60),
    ("failure", 65),
];

/// The standard deviations of the efforts, a parameter of PcrWrench.
const TAU_STD: Var = Var {
    name: "tau_std",
    vr: 122,
    ty: VarType::Real,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    dims: &[6],
    unit: None,
    description: "standard deviations of the measured efforts tau (N.m for a crank, N for an \
                  insertion), independent errors: the covariance W_cov",
    output: None,
    binding: Binding::TauStd,
};

/// The variable of the sensing output `s` at `offset` of the flat sensing
/// values.
const fn sensed_var(s: &Sensed, offset: usize) -> Var {
    let variability = match s.kind {
        VarType::Real => Variability::Continuous,
        _ => Variability::Discrete,
    };
    Var {
        name: s.name,
        vr: output_vr(SENSED_VRS, s.name),
        ty: s.kind,
        causality: Out,
        variability,
        dims: s.dims,
        unit: s.unit,
        description: s.description,
        output: None,
        binding: Binding::Sensed(offset),
    }
}

/// The variables of the sensing outputs and `tau_std`.
const fn sensing_vars() -> [Var; SENSED.len() + 1] {
    let mut vars = [TAU_STD; SENSED.len() + 1];
    let mut offset = 0;
    let mut i = 0;
    while i < SENSED.len() {
        vars[i] = sensed_var(&SENSED[i], offset);
        offset += SENSED[i].len();
        i += 1;
    }
    vars
}

const SENSING_VARS: [Var; SENSED.len() + 1] = sensing_vars();

/// The variables of PcrWrench that are no row of the solver's output
/// table: the sensing outputs, `tau_std`, the parameters and time.
const WRENCH_OTHER_VARS: [&[Var]; 3] = [&SENSING_VARS, &PARAMETERS, &[TIME]];

/// The variables of `model` that are no row of the solver's output table.
const fn other_vars(model: Model) -> &'static [&'static [Var]; 3] {
    match model {
        Model::Wrench => &WRENCH_OTHER_VARS,
        _ => &OTHER_VARS,
    }
}

/// Whether `a` and `b` are the same name (in a constant).
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The value reference of the output `name` in `vrs`.
const fn output_vr(vrs: &[(&str, u32)], name: &str) -> u32 {
    let mut i = 0;
    while i < vrs.len() {
        if same(vrs[i].0, name) {
            return vrs[i].1;
        }
        i += 1;
    }
    panic!("an output has no value reference: give it one in OUTPUT_VRS (src/fmi/table.rs)")
}

/// What a row of the solver's output table is in one model.
enum Role {
    /// An output.
    Output,
    /// An input, at this offset of the input vector.
    Input(usize),
    /// No variable (PcrInverse's `quat`, a function of its inputs;
    /// PcrWrench's solver `converged` and `failure`, given way to those of
    /// sensing).
    Absent,
}

/// What the output `o` is in `model`.
const fn role(model: Model, o: &Output) -> Role {
    match model {
        Model::Forward if same(o.name, "q") => Role::Input(IN_POSE_OR_Q),
        Model::Inverse if same(o.name, "p") => Role::Input(IN_POSE_OR_Q),
        Model::Inverse if same(o.name, "rpy") => Role::Input(IN_RPY),
        Model::Inverse if same(o.name, "quat") => Role::Absent,
        Model::Wrench if same(o.name, "q") => Role::Input(IN_POSE_OR_Q),
        Model::Wrench if same(o.name, "tau") => Role::Input(IN_TAU),
        Model::Wrench if same(o.name, "converged") || same(o.name, "failure") => Role::Absent,
        _ => Role::Output,
    }
}

/// The variable of the output `o`, at `offset` of the flat output values,
/// in `model`, if it has one.
const fn output_var(model: Model, o: &'static Output, offset: usize, vr: u32) -> Option<Var> {
    let (causality, variability, binding) = match role(model, o) {
        Role::Input(at) => (Input, Variability::Continuous, Binding::Input(at)),
        Role::Absent => return None,
        Role::Output => {
            let variability = match o.kind {
                VarType::Real => Variability::Continuous,
                _ => Variability::Discrete,
            };
            (Out, variability, Binding::Output(offset))
        }
    };
    Some(Var {
        name: o.name,
        vr,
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

/// Most variables a model of the output table `outputs` can have.
const fn max_vars(outputs: &[Output]) -> usize {
    let lists = [&OTHER_VARS, &WRENCH_OTHER_VARS];
    let mut most = 0;
    let mut l = 0;
    while l < lists.len() {
        let mut n = outputs.len();
        let mut i = 0;
        while i < lists[l].len() {
            n += lists[l][i].len();
            i += 1;
        }
        if n > most {
            most = n;
        }
        l += 1;
    }
    most
}

/// Most variables a model can have.
const MAX_VARS: usize = max_vars(OUTPUTS);

/// The variables of `model` from the output table `outputs` with the value
/// references `vrs` and from [`OTHER_VARS`], in value-reference order, and
/// their number (`N` at least [`max_vars`]). Variables whose value
/// references overlap do not compile (in a static).
const fn build<const N: usize>(
    model: Model,
    outputs: &'static [Output],
    vrs: &[(&str, u32)],
) -> ([Var; N], usize) {
    assert!(N >= max_vars(outputs), "too few places for the variables");
    let mut vars = [TIME; N];
    let mut n = 0;
    let mut offset = 0;
    let mut i = 0;
    while i < outputs.len() {
        let o = &outputs[i];
        if let Some(v) = output_var(model, o, offset, output_vr(vrs, o.name)) {
            vars[n] = v;
            n += 1;
        }
        offset += o.len();
        i += 1;
    }
    let others = other_vars(model);
    let mut list = 0;
    while list < others.len() {
        let mut k = 0;
        while k < others[list].len() {
            vars[n] = others[list][k];
            n += 1;
            k += 1;
        }
        list += 1;
    }
    // Insertion sort by value reference; then no variable may reach into
    // the next.
    let mut i = 1;
    while i < n {
        let mut j = i;
        while j > 0 && vars[j - 1].vr > vars[j].vr {
            vars.swap(j - 1, j);
            j -= 1;
        }
        i += 1;
    }
    let mut i = 1;
    while i < n {
        assert!(
            vars[i - 1].vr + vars[i - 1].len() as u32 <= vars[i].vr,
            "two variables share a value reference (src/fmi/table.rs)"
        );
        i += 1;
    }
    (vars, n)
}

static FORWARD: ([Var; MAX_VARS], usize) = build(Model::Forward, OUTPUTS, OUTPUT_VRS);
static INVERSE: ([Var; MAX_VARS], usize) = build(Model::Inverse, OUTPUTS, OUTPUT_VRS);
static WRENCH_MODEL: ([Var; MAX_VARS], usize) = build(Model::Wrench, OUTPUTS, OUTPUT_VRS);

/// Offset of `tau[1..6]` (PcrWrench's measured efforts) in the input
/// vector: the places of `F` and `M` in the other models.
pub(crate) const IN_TAU: usize = IN_F;

/// The parameters, and [`RealParam`], the Real fields of [`RobotParams`]
/// they bind. An entry is `name @ value reference, type, variability, unit,
/// dims, description => binding;`, the binding of a Real field
/// `Real(Variant)`, after the list of the Real fields `Variant: field`
/// (`field[k]` for an array).
macro_rules! parameters {
    (
        reals($p:ident, $k:ident): $($real:ident: $field:ident$([$index:ident])?),*;
        $($name:literal @ $vr:literal, $ty:ident, $variability:ident, $unit:expr, [$($dim:literal)?],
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
                vr: $vr,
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
    "b" @ 100, Real, Fixed, METRES, [], "edge of the base triangle" => Real(BaseEdge);
    "D" @ 101, Real, Fixed, METRES, [], "half spacing of a motor pair" => Real(MotorHalfSpacing);
    "t" @ 102, Real, Fixed, METRES, [], "edge of the end-effector triangle" => Real(PlatformEdge);
    "d" @ 103, Real, Fixed, METRES, [], "half spacing of a spherical-joint pair on the platform"
        => Real(JointHalfSpacing);
    "l1" @ 104, Real, Fixed, METRES, [], "crank length (rigid)" => Real(CrankLength);
    "L" @ 105, Real, Fixed, METRES, [], "rod length (stress-free arc length)" => Real(RodLength);
    "r" @ 106, Real, Fixed, METRES, [], "rod radius (solid circular section)" => Real(RodRadius);
    "E" @ 107, Real, Fixed, Some("Pa"), [], "Young's modulus of the rods" => Real(YoungsModulus);
    "nu" @ 108, Real, Fixed, None, [], "Poisson's ratio of the rods, G = E / (2 (1 + nu))"
        => Real(PoissonRatio);
    "rho" @ 109, Real, Fixed, Some("kg/m3"), [], "density of the rods" => Real(Density);
    "kappa" @ 110, Real, Fixed, Some("1/m"), [],
        "rod precurvature about the rod's local x axis, u* = (kappa, 0, 0)" => Real(Precurvature);
    "m_platform" @ 111, Real, Fixed, Some("kg"), [], "platform mass m_e, acting at the platform origin"
        => Real(PlatformMass);
    "gravity" @ 112, Real, Fixed, Some("m/s2"), [3], "gravitational acceleration (x, y, z), world frame"
        => Real(Gravity);
    "tolerance" @ 115, Real, Fixed, None, [],
        "solver acceptance bound on the residual max-norm (mixed units m, N, N.m)"
        => Real(Tolerance);
    "max_iterations" @ 116, Integer, Fixed, None, [], "iteration limit of one Newton solve"
        => MaxIterations;
    "rod_steps" @ 117, Integer, Fixed, None, [],
        "fixed number of Runge-Kutta (Dormand-Prince 8) steps along each rod" => RodSteps;
    "legacy_bcs" @ 118, Boolean, Fixed, None, [],
        "use the authors' script boundary conditions (base moment (0, 0, mz), no p_e x W term)"
        => LegacyBcs;
    "continue_on_failure" @ 119, Boolean, Tunable, None, [],
        "on a failed solve, a step holds the last converged outputs and returns a warning \
         instead of discard" => ContinueOnFailure;
    "discard_unstable" @ 120, Boolean, Tunable, None, [],
        "an unstable solution makes a step return discard (keeping the last stable state) \
         instead of a warning" => DiscardUnstable;
    "accuracy" @ 121, Real, Fixed, None, [],
        "requested accuracy of the primary outputs (rad for q and rpy, m for p): every solve's \
         error_estimate at most this; 0: the automatic grid's discretisation part at most 1e-9"
        => Real(Accuracy);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::outputs::{Group, Kind, Source};

    /// A new motion output, among the motion rows (which come first).
    const NEW: Output = Output {
        name: "new_motion",
        kind: Kind::Real,
        group: Group::Motion,
        dims: &[6],
        unit: Some("m"),
        description: "an output that is not in the table",
        source: Source::Solution(|_, y| y.fill(0.0)),
        derivative: Derivative::Jacobian,
    };

    /// The solver's output table with [`NEW`] after its last motion row.
    const fn with_new_row() -> [Output; OUTPUTS.len() + 1] {
        let at = outputs::index("q_u") + 1;
        let mut rows = [NEW; OUTPUTS.len() + 1];
        let mut i = 0;
        while i < OUTPUTS.len() {
            rows[if i < at { i } else { i + 1 }] = OUTPUTS[i];
            i += 1;
        }
        rows
    }

    static WIDER: [Output; OUTPUTS.len() + 1] = with_new_row();

    #[test]
    fn adding_an_output_leaves_every_value_reference_in_place() {
        let vrs: Vec<(&str, u32)> = OUTPUT_VRS.iter().copied().chain([(NEW.name, 76)]).collect();
        for model in Model::SHIPPED {
            let (wider, n) = build::<{ MAX_VARS + 1 }>(model, &WIDER, &vrs);
            let wider = &wider[..n];
            assert_eq!(n, model.vars().len() + 1, "{model:?}");
            for v in model.vars() {
                let w = wider.iter().find(|w| w.name == v.name).unwrap();
                assert_eq!(w.vr, v.vr, "{model:?}: {} moved", v.name);
            }
            let new = wider.iter().find(|w| w.name == NEW.name).unwrap();
            assert_eq!((new.vr, new.causality), (76, Causality::Output));
            assert!(wider.windows(2).all(|w| w[0].vr < w[1].vr));
        }
    }

    #[test]
    #[should_panic(expected = "no value reference")]
    fn an_output_without_a_value_reference_is_refused() {
        output_vr(OUTPUT_VRS, NEW.name);
    }
}
