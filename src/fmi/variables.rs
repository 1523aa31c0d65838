//! THE variable table of both FMUs: the single source of truth for the model
//! description ([`super::model_description`]) and for the value-reference
//! dispatch of `fmi2Get*`/`fmi2Set*` ([`super::instance`]).
//!
//! Value references are the same in both models for the same name:
//! `0..52` are the entries of the solver's output vector (`OUT_*` layout of
//! [`crate::solver`]: `p`, `rpy`, `quat`, `q`, `tau`, `f_leg`, `q_u`), `52..58`
//! the external wrench `F`, `M`, `58..61` the solver status, `61..65` the
//! solution's quality (`stable`, `stability_margin`, `error_estimate`,
//! `branch_changed`), `100..` the parameters, `200..` the stiffness `K`
//! and the rod base loads `n0`, `mz` (the `Q_*` layout of
//! [`super::core::quality_of`]). Each model lists its variables in value-reference order, so
//! the 1-based position of a variable in `<ModelVariables>` is its index in
//! [`Table::vars`] plus one.

use std::sync::OnceLock;

use crate::model::{RobotParams, LEGS};
use crate::solver::{
    IN_F, IN_M, IN_POSE_OR_Q, IN_RPY, OUT_F_LEG, OUT_P, OUT_Q, OUT_QUAT, OUT_Q_U, OUT_RPY, OUT_TAU,
};

/// Motor angles `q1` (rad) of the unloaded home pose `p = (0, 0, 0.5)` m,
/// `rpy = 0`, default (PACOMA) parameters: the start values of PcrForward's
/// inputs `q[1..6]`. `tests/fmi_table.rs` checks that they equal the inverse
/// solution of the home pose.
pub const HOME_Q: [f64; LEGS] = [0.394_959_328_711_836_5; LEGS];

/// Home platform position (m, world frame), PcrInverse's start of `p`.
pub const HOME_P: [f64; 3] = [0.0, 0.0, 0.5];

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
}

/// `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before or during initialization (or in step mode if tunable).
    Parameter,
    /// Set by the importer at any communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

/// `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May also change in step mode.
    Tunable,
    /// Changes only at communication points (Integer and Boolean outputs).
    Discrete,
    /// A Real that may change at any time.
    Continuous,
}

/// `initial` attribute (absent for inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is used as is.
    Exact,
    /// Computed by the FMU during initialization.
    Calculated,
}

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (C int).
    Integer,
    /// `fmi2Boolean` (C int).
    Boolean,
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Real start value.
    Real(f64),
    /// Integer start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
}

/// A Real field of [`RobotParams`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RealParam {
    /// `b`, m.
    BaseEdge,
    /// `D`, m.
    MotorHalfSpacing,
    /// `t`, m.
    PlatformEdge,
    /// `d`, m.
    JointHalfSpacing,
    /// `l1`, m.
    CrankLength,
    /// `L`, m.
    RodLength,
    /// `r`, m.
    RodRadius,
    /// `E`, Pa.
    YoungsModulus,
    /// `nu`, dimensionless.
    PoissonRatio,
    /// `rho`, kg/m³.
    Density,
    /// `kappa`, 1/m.
    Precurvature,
    /// `m_platform`, kg.
    PlatformMass,
    /// `gravity[k+1]`, world frame, m/s².
    Gravity(usize),
    /// `tolerance`, residual max-norm bound (mixed units).
    Tolerance,
}

impl RealParam {
    /// The field in `p`.
    pub fn field_mut(self, p: &mut RobotParams) -> &mut f64 {
        match self {
            RealParam::BaseEdge => &mut p.base_edge,
            RealParam::MotorHalfSpacing => &mut p.motor_half_spacing,
            RealParam::PlatformEdge => &mut p.platform_edge,
            RealParam::JointHalfSpacing => &mut p.joint_half_spacing,
            RealParam::CrankLength => &mut p.crank_length,
            RealParam::RodLength => &mut p.rod_length,
            RealParam::RodRadius => &mut p.rod_radius,
            RealParam::YoungsModulus => &mut p.youngs_modulus,
            RealParam::PoissonRatio => &mut p.poisson_ratio,
            RealParam::Density => &mut p.density,
            RealParam::Precurvature => &mut p.precurvature,
            RealParam::PlatformMass => &mut p.platform_mass,
            RealParam::Gravity(k) => &mut p.gravity[k],
            RealParam::Tolerance => &mut p.tolerance,
        }
    }

    /// The value in `p`.
    pub fn get(self, p: &RobotParams) -> f64 {
        let mut q = *p;
        *self.field_mut(&mut q)
    }
}

/// Where a variable lives in the core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    /// Entry of the solver's 12-input vector (`IN_*` layout).
    Input(usize),
    /// Entry of the solver's 52-output vector (`OUT_*` layout).
    Output(usize),
    /// Max-norm of the last residual.
    ResidualNorm,
    /// Newton iterations of the last solve.
    Iterations,
    /// Whether the last solve converged.
    Converged,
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
    /// `discard_unstable` (Boolean, FMU layer only).
    DiscardUnstable,
    /// Entry of the quality vector (`Q_*` layout of [`super::core`]):
    /// Real, or Boolean for `stable` and `branch_changed`.
    Quality(usize),
}

/// One scalar variable of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `f_leg[2,3]`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `description`, with unit and frame.
    pub description: String,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial` (None for inputs).
    pub initial: Option<Initial>,
    /// Base type.
    pub ty: VarType,
    /// Unit name (declared in `UnitDefinitions`), None if dimensionless.
    pub unit: Option<&'static str>,
    /// Start value (inputs and parameters).
    pub start: Option<Start>,
    /// Mapping to the core.
    pub binding: Binding,
}

/// The variables of one model, in value-reference order.
#[derive(Debug)]
pub struct Table {
    /// The variables; position + 1 = `ModelStructure` index.
    pub vars: Vec<Variable>,
    by_vr: Vec<Option<usize>>,
}

impl Table {
    /// Position of the variable with value reference `vr` and type `ty`.
    pub fn find(&self, vr: u32, ty: VarType) -> Option<&Variable> {
        let i = (*self.by_vr.get(vr as usize)?)?;
        let v = &self.vars[i];
        (v.ty == ty).then_some(v)
    }

    /// The variable named `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// 1-based indices of the variables with `causality`.
    pub fn indices(&self, pred: impl Fn(&Variable) -> bool) -> Vec<usize> {
        (1..=self.vars.len())
            .filter(|&i| pred(&self.vars[i - 1]))
            .collect()
    }
}

/// The table of `model` (built once per process).
pub fn table(model: Model) -> &'static Table {
    static FORWARD: OnceLock<Table> = OnceLock::new();
    static INVERSE: OnceLock<Table> = OnceLock::new();
    let cell = match model {
        Model::Forward => &FORWARD,
        Model::Inverse => &INVERSE,
    };
    cell.get_or_init(|| build(model))
}

const XYZ: [&str; 3] = ["x", "y", "z"];
const RPY: [&str; 3] = [
    "roll (about world x)",
    "pitch (about world y)",
    "yaw (about world z)",
];
const WXYZ: [&str; 4] = ["w (scalar)", "x", "y", "z"];

struct Builder {
    vars: Vec<Variable>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        vr: u32,
        description: String,
        causality: Causality,
        ty: VarType,
        unit: Option<&'static str>,
        start: Option<Start>,
        binding: Binding,
    ) {
        let (variability, initial) = match (causality, ty) {
            (Causality::Input, VarType::Real) => (Variability::Continuous, None),
            (Causality::Input, _) => (Variability::Discrete, None),
            (Causality::Output, VarType::Real) => {
                (Variability::Continuous, Some(Initial::Calculated))
            }
            (Causality::Output, _) => (Variability::Discrete, Some(Initial::Calculated)),
            (Causality::Parameter, _)
                if matches!(
                    binding,
                    Binding::ContinueOnFailure | Binding::DiscardUnstable
                ) =>
            {
                (Variability::Tunable, Some(Initial::Exact))
            }
            (Causality::Parameter, _) => (Variability::Fixed, Some(Initial::Exact)),
        };
        self.vars.push(Variable {
            name,
            vr,
            description,
            causality,
            variability,
            initial,
            ty,
            unit,
            start,
            binding,
        });
    }

    fn real_in(&mut self, name: String, vr: u32, d: String, unit: &'static str, s: f64, i: usize) {
        let start = Some(Start::Real(s));
        let c = Causality::Input;
        self.push(
            name,
            vr,
            d,
            c,
            VarType::Real,
            Some(unit),
            start,
            Binding::Input(i),
        );
    }

    fn real_out(&mut self, name: String, vr: u32, d: String, unit: Option<&'static str>) {
        let b = Binding::Output(vr as usize);
        self.push(name, vr, d, Causality::Output, VarType::Real, unit, None, b);
    }

    fn param(&mut self, name: &str, vr: u32, d: &str, unit: Option<&'static str>, p: RealParam) {
        let start = Some(Start::Real(p.get(&RobotParams::default())));
        let (c, t) = (Causality::Parameter, VarType::Real);
        self.push(
            name.into(),
            vr,
            d.into(),
            c,
            t,
            unit,
            start,
            Binding::Real(p),
        );
    }
}

fn build(model: Model) -> Table {
    let mut b = Builder { vars: Vec::new() };
    pose_and_motors(&mut b, model);
    loads_and_reactions(&mut b);
    status(&mut b);
    quality(&mut b);
    parameters(&mut b);
    stiffness_and_base_loads(&mut b);
    let size = b.vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
    let mut by_vr = vec![None; size];
    for (i, v) in b.vars.iter().enumerate() {
        by_vr[v.vr as usize] = Some(i);
    }
    Table {
        vars: b.vars,
        by_vr,
    }
}

fn pose_and_motors(b: &mut Builder, model: Model) {
    for k in 0..3 {
        let name = format!("p[{}]", k + 1);
        let d = format!("platform position p_e, {} component, world frame", XYZ[k]);
        let vr = (OUT_P + k) as u32;
        match model {
            Model::Forward => b.real_out(name, vr, d, Some("m")),
            Model::Inverse => b.real_in(name, vr, d, "m", HOME_P[k], IN_POSE_OR_Q + k),
        }
    }
    for (k, axis) in RPY.iter().enumerate() {
        let name = format!("rpy[{}]", k + 1);
        let d = format!(
            "platform orientation, {axis}, ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll)"
        );
        let vr = (OUT_RPY + k) as u32;
        match model {
            Model::Forward => b.real_out(name, vr, d, Some("rad")),
            Model::Inverse => b.real_in(name, vr, d, "rad", 0.0, IN_RPY + k),
        }
    }
    if model == Model::Forward {
        for (k, c) in WXYZ.iter().enumerate() {
            let name = format!("quat[{}]", k + 1);
            let d = format!(
                "platform orientation R_e as a unit quaternion (w, x, y, z), component {c}, w >= 0"
            );
            b.real_out(name, (OUT_QUAT + k) as u32, d, None);
        }
    }
    for (i, q0) in HOME_Q.iter().enumerate() {
        let name = format!("q[{}]", i + 1);
        let d = format!(
            "motor angle q1 of leg {} about the motor axis (0: crank horizontal, pointing \
             outwards; limits -20 deg .. 90 deg)",
            i + 1
        );
        let vr = (OUT_Q + i) as u32;
        match model {
            Model::Forward => b.real_in(name, vr, d, "rad", *q0, IN_POSE_OR_Q + i),
            Model::Inverse => b.real_out(name, vr, d, Some("rad")),
        }
    }
}

fn loads_and_reactions(b: &mut Builder) {
    for i in 0..LEGS {
        let d = format!(
            "torque of motor {} about its axis a_i = Rm_i e_x holding the crank in equilibrium",
            i + 1
        );
        b.real_out(
            format!("tau[{}]", i + 1),
            (OUT_TAU + i) as u32,
            d,
            Some("N.m"),
        );
    }
    for i in 0..LEGS {
        for (k, axis) in XYZ.iter().enumerate() {
            let d = format!(
                "force of leg {} on the platform f_i = -n_i(L), {} component, world frame",
                i + 1,
                axis
            );
            let name = format!("f_leg[{},{}]", i + 1, k + 1);
            b.real_out(name, (OUT_F_LEG + 3 * i + k) as u32, d, Some("N"));
        }
    }
    for i in 0..LEGS {
        for (k, q) in ["q2", "q3"].iter().enumerate() {
            let d = format!("universal-joint angle {q} of leg {}", i + 1);
            let name = format!("q_u[{},{}]", i + 1, k + 1);
            b.real_out(name, (OUT_Q_U + 2 * i + k) as u32, d, Some("rad"));
        }
    }
    for (k, axis) in XYZ.iter().enumerate() {
        let d = format!(
            "external force on the platform at its origin, {} component, world frame",
            axis
        );
        b.real_in(
            format!("F[{}]", k + 1),
            52 + k as u32,
            d,
            "N",
            0.0,
            IN_F + k,
        );
    }
    for (k, axis) in XYZ.iter().enumerate() {
        let d = format!(
            "external moment on the platform about its origin, {} component, world frame",
            axis
        );
        b.real_in(
            format!("M[{}]", k + 1),
            55 + k as u32,
            d,
            "N.m",
            0.0,
            IN_M + k,
        );
    }
}

fn status(b: &mut Builder) {
    let out = Causality::Output;
    b.push(
        "residual_norm".into(),
        58,
        "max-norm of the residual of the last solve (mixed units m, N, N.m)".into(),
        out,
        VarType::Real,
        None,
        None,
        Binding::ResidualNorm,
    );
    b.push(
        "iterations".into(),
        59,
        "Newton iterations of the last solve".into(),
        out,
        VarType::Integer,
        None,
        None,
        Binding::Iterations,
    );
    b.push(
        "converged".into(),
        60,
        "true if the last solve met the tolerance; false: outputs hold the last converged values"
            .into(),
        out,
        VarType::Boolean,
        None,
        None,
        Binding::Converged,
    );
}

fn quality(b: &mut Builder) {
    use super::core::{Q_BRANCH, Q_ERROR, Q_MARGIN, Q_STABLE};
    let out = Causality::Output;
    b.push(
        "stable".into(),
        61,
        "true if the last converged solution is a stable equilibrium with the motors held: \
         platform stiffness K positive definite and no rod unstable under its end constraints"
            .into(),
        out,
        VarType::Boolean,
        None,
        None,
        Binding::Quality(Q_STABLE),
    );
    b.push(
        "stability_margin".into(),
        62,
        "smallest eigenvalue of the symmetric part of K with rotations scaled by the platform \
         radius t/sqrt(3) (negative: unstable)"
            .into(),
        out,
        VarType::Real,
        Some("N/m"),
        None,
        Binding::Quality(Q_MARGIN),
    );
    b.push(
        "error_estimate".into(),
        63,
        "estimated discretisation error of the primary outputs, max-norm: q (rad) for \
         PcrInverse, p (m) and rpy (rad) for PcrForward"
            .into(),
        out,
        VarType::Real,
        None,
        None,
        Binding::Quality(Q_ERROR),
    );
    b.push(
        "branch_changed".into(),
        64,
        "true if the last solve did not continue the branch of the previous solution \
         (a cold restart or a jump of a joint angle by more than 0.5 rad)"
            .into(),
        out,
        VarType::Boolean,
        None,
        None,
        Binding::Quality(Q_BRANCH),
    );
}

fn stiffness_and_base_loads(b: &mut Builder) {
    use super::core::{Q_K, Q_MZ, Q_N0};
    const WRENCH: [&str; 6] = ["F_x", "F_y", "F_z", "M_x", "M_y", "M_z"];
    const MOTION: [&str; 6] = ["x", "y", "z", "theta_x", "theta_y", "theta_z"];
    const UNITS: [[&str; 2]; 2] = [["N/m", "N/rad"], ["N.m/m", "N.m/rad"]];
    let out = Causality::Output;
    for r in 0..6 {
        for c in 0..6 {
            let d = format!(
                "platform stiffness with the motors held, d{}/d{}: change of the external \
                 wrench (at the platform origin, world frame) per platform displacement along \
                 equilibria, theta a world-frame rotation vector",
                WRENCH[r], MOTION[c]
            );
            let k = Q_K + 6 * r + c;
            b.push(
                format!("K[{},{}]", r + 1, c + 1),
                200 + (6 * r + c) as u32,
                d,
                out,
                VarType::Real,
                Some(UNITS[r / 3][c / 3]),
                None,
                Binding::Quality(k),
            );
        }
    }
    for i in 0..LEGS {
        for (k, axis) in XYZ.iter().enumerate() {
            let d = format!(
                "base force n_i(0) of rod {} (force of the rod on its crank tip), {} component, \
                 world frame",
                i + 1,
                axis
            );
            b.push(
                format!("n0[{},{}]", i + 1, k + 1),
                236 + (3 * i + k) as u32,
                d,
                out,
                VarType::Real,
                Some("N"),
                None,
                Binding::Quality(Q_N0 + 3 * i + k),
            );
        }
    }
    for i in 0..LEGS {
        let d = format!(
            "base moment magnitude mz of rod {}: m_i(0) = mz Rm_i Ry(q2) e_z (world frame)",
            i + 1
        );
        b.push(
            format!("mz[{}]", i + 1),
            254 + i as u32,
            d,
            out,
            VarType::Real,
            Some("N.m"),
            None,
            Binding::Quality(Q_MZ + i),
        );
    }
}

fn parameters(b: &mut Builder) {
    use RealParam as P;
    let m = Some("m");
    b.param("b", 100, "edge of the base triangle", m, P::BaseEdge);
    b.param(
        "D",
        101,
        "half spacing of a motor pair",
        m,
        P::MotorHalfSpacing,
    );
    b.param(
        "t",
        102,
        "edge of the end-effector triangle",
        m,
        P::PlatformEdge,
    );
    let dj = "half spacing of a spherical-joint pair on the platform";
    b.param("d", 103, dj, m, P::JointHalfSpacing);
    b.param("l1", 104, "crank length (rigid)", m, P::CrankLength);
    let l = "rod length (stress-free arc length)";
    b.param("L", 105, l, m, P::RodLength);
    b.param(
        "r",
        106,
        "rod radius (solid circular section)",
        m,
        P::RodRadius,
    );
    b.param(
        "E",
        107,
        "Young's modulus of the rods",
        Some("Pa"),
        P::YoungsModulus,
    );
    let nu = "Poisson's ratio of the rods, G = E / (2 (1 + nu))";
    b.param("nu", 108, nu, None, P::PoissonRatio);
    b.param("rho", 109, "density of the rods", Some("kg/m3"), P::Density);
    let kappa = "rod precurvature about the rod's local x axis, u* = (kappa, 0, 0)";
    b.param("kappa", 110, kappa, Some("1/m"), P::Precurvature);
    let me = "platform mass m_e, acting at the platform origin";
    b.param("m_platform", 111, me, Some("kg"), P::PlatformMass);
    for (k, axis) in XYZ.iter().enumerate() {
        let name = format!("gravity[{}]", k + 1);
        let d = format!(
            "gravitational acceleration, {} component, world frame",
            axis
        );
        b.param(&name, 112 + k as u32, &d, Some("m/s2"), P::Gravity(k));
    }
    let tol = "solver acceptance bound on the residual max-norm (mixed units m, N, N.m)";
    b.param("tolerance", 115, tol, None, P::Tolerance);
    let def = RobotParams::default();
    let (par, int, boo) = (Causality::Parameter, VarType::Integer, VarType::Boolean);
    let start_i = |v: u32| Some(Start::Integer(v as i32));
    b.push(
        "max_iterations".into(),
        116,
        "iteration limit of one Newton solve".into(),
        par,
        int,
        None,
        start_i(def.max_iterations),
        Binding::MaxIterations,
    );
    b.push(
        "rod_steps".into(),
        117,
        "Runge-Kutta (Dormand-Prince 8) steps along each rod; 0: chosen automatically so that \
         error_estimate <= 1e-9"
            .into(),
        par,
        int,
        None,
        start_i(def.rod_steps),
        Binding::RodSteps,
    );
    b.push(
        "legacy_bcs".into(),
        118,
        "use the authors' script boundary conditions (base moment (0, 0, mz), no p_e x W term)"
            .into(),
        par,
        boo,
        None,
        Some(Start::Boolean(def.legacy_bcs)),
        Binding::LegacyBcs,
    );
    b.push(
        "continue_on_failure".into(),
        119,
        "on a failed solve, fmi2DoStep holds the last converged outputs and returns fmi2Warning \
         instead of fmi2Discard"
            .into(),
        par,
        boo,
        None,
        Some(Start::Boolean(false)),
        Binding::ContinueOnFailure,
    );
    b.push(
        "discard_unstable".into(),
        120,
        "an unstable solution makes fmi2DoStep return fmi2Discard (keeping the last stable \
         state) instead of fmi2Warning"
            .into(),
        par,
        boo,
        None,
        Some(Start::Boolean(false)),
        Binding::DiscardUnstable,
    );
}
