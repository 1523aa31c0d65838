//! THE variable table of both FMUs: one static list per model, the single
//! source of truth for all three interfaces.
//!
//! - the packager (`pcr-package`) writes the FMI 2.0 and FMI 3.0 model
//!   descriptions from it;
//! - `fmi2Get*`/`fmi2Set*` and `fmi3Get*`/`fmi3Set*` dispatch their value
//!   references through it;
//! - the FMU state serialises every variable it lists, by name.
//!
//! A variable is a scalar or a row-major array ([`Var::dims`]). In FMI 3.0
//! it is one variable with value reference [`Var::vr`]; in FMI 2.0 its
//! elements are the scalars `name[i,j]` (1-based) with the value references
//! `vr, vr + 1, ...` in row-major order. The value references are assigned
//! here, literally; `tests/fmi_table.rs` checks that they do not overlap.

use super::solvers::{Q_BRANCH, Q_ERROR, Q_K, Q_MARGIN, Q_MZ, Q_N0, Q_STABLE};
use crate::model::RobotParams;
use crate::solver::{
    IN_F, IN_M, IN_POSE_OR_Q, IN_RPY, OUT_F_LEG, OUT_P, OUT_Q, OUT_QUAT, OUT_Q_U, OUT_RPY, OUT_TAU,
};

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
            Model::Forward => FORWARD,
            Model::Inverse => INVERSE,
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

/// The base type of a variable (FMI 2.0 name / FMI 3.0 name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real` / `fmi3Float64`.
    Real,
    /// `fmi2Integer` / `fmi3Int32`.
    Integer,
    /// `fmi2Boolean` / `fmi3Boolean`.
    Boolean,
}

/// A Real field of [`RobotParams`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RealParam {
    BaseEdge,
    MotorHalfSpacing,
    PlatformEdge,
    JointHalfSpacing,
    CrankLength,
    RodLength,
    RodRadius,
    YoungsModulus,
    PoissonRatio,
    Density,
    Precurvature,
    PlatformMass,
    /// The 3 components of `gravity` (the element index picks one).
    Gravity,
    Tolerance,
}

impl RealParam {
    /// Element `k` of the field in `p`.
    pub(crate) fn field_mut(self, p: &mut RobotParams, k: usize) -> &mut f64 {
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
            RealParam::Gravity => &mut p.gravity[k],
            RealParam::Tolerance => &mut p.tolerance,
        }
    }

    /// Element `k` of the field in `p`.
    pub(crate) fn get(self, p: &RobotParams, k: usize) -> f64 {
        let mut q = *p;
        *self.field_mut(&mut q, k)
    }
}

/// Where a variable lives in the instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Bind {
    /// Entries `at..` of the solver's input vector (`IN_*` layout).
    Input(usize),
    /// Entries `at..` of the solver's output vector (`OUT_*` layout).
    Output(usize),
    /// Max-norm of the last residual.
    ResidualNorm,
    /// Newton iterations of the last solve.
    Iterations,
    /// Whether the last solve converged.
    Converged,
    /// Why the last solve failed (`status::failure_code`), Integer.
    Failure,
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
    /// Entries `at..` of the quality vector (`Q_*` layout of
    /// `solvers::quality_of`): Real, or Boolean for `stable` and
    /// `branch_changed`.
    Quality(usize),
}

/// One variable of an FMU: a scalar or a row-major array.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Where the values live.
    pub(crate) bind: Bind,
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
        match self.dims {
            [] => self.name.to_string(),
            [_] => format!("{}[{}]", self.name, k + 1),
            [_, n] => format!("{}[{},{}]", self.name, k / n + 1, k % n + 1),
            _ => unreachable!("the table has at most two dimensions"),
        }
    }

    /// Whether the variable has a start value (parameters and inputs).
    pub fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// Unit of element `k` (FMI 2.0 scalars): the variable's unit, but for
    /// the stiffness `K` the unit of its block (N/m, N/rad; N.m/m, N.m/rad).
    pub fn element_unit(&self, k: usize) -> Option<&'static str> {
        const BLOCKS: [[&str; 2]; 2] = [["N/m", "N/rad"], ["N.m/m", "N.m/rad"]];
        match self.bind {
            Bind::Quality(Q_K) => Some(BLOCKS[k / 6 / 3][k % 6 / 3]),
            _ => self.unit,
        }
    }

    /// Whether a tunable parameter (`continue_on_failure`): the outputs do
    /// not depend on it.
    pub fn is_tunable(&self) -> bool {
        self.variability == Variability::Tunable
    }
}

const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    dims: &'static [usize],
    unit: Option<&'static str>,
    description: &'static str,
    bind: Bind,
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
        bind,
    }
}

const fn param(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    description: &'static str,
    p: RealParam,
) -> Var {
    real(
        name,
        vr,
        Causality::Parameter,
        &[],
        unit,
        description,
        Bind::Real(p),
    )
}

const fn flip(v: Var, causality: Causality, bind: Bind) -> Var {
    let variability = match causality {
        Causality::Parameter => Variability::Fixed,
        _ => Variability::Continuous,
    };
    Var {
        causality,
        variability,
        bind,
        ..v
    }
}

use Causality::{Input, Output, Parameter};

const P: Var = real(
    "p",
    0,
    Output,
    &[3],
    Some("m"),
    "platform position p_e (x, y, z), world frame",
    Bind::Output(OUT_P),
);
const RPY: Var = real(
    "rpy",
    3,
    Output,
    &[3],
    Some("rad"),
    "platform orientation (roll about world x, pitch about world y, yaw about world z), \
     ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll)",
    Bind::Output(OUT_RPY),
);
const QUAT: Var = real(
    "quat",
    6,
    Output,
    &[4],
    None,
    "platform orientation R_e as a unit quaternion (w, x, y, z), w >= 0",
    Bind::Output(OUT_QUAT),
);
const Q: Var = real(
    "q",
    10,
    Output,
    &[6],
    Some("rad"),
    "motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing \
     outwards; limits -20 deg .. 90 deg)",
    Bind::Output(OUT_Q),
);
const TAU: Var = real(
    "tau",
    16,
    Output,
    &[6],
    Some("N.m"),
    "torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium",
    Bind::Output(OUT_TAU),
);
const F_LEG: Var = real(
    "f_leg",
    22,
    Output,
    &[6, 3],
    Some("N"),
    "force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame",
    Bind::Output(OUT_F_LEG),
);
const Q_U: Var = real(
    "q_u",
    40,
    Output,
    &[6, 2],
    Some("rad"),
    "universal-joint angles (q2, q3) of leg i (row i)",
    Bind::Output(OUT_Q_U),
);
const F: Var = real(
    "F",
    52,
    Input,
    &[3],
    Some("N"),
    "external force on the platform at its origin (x, y, z), world frame",
    Bind::Input(IN_F),
);
const M: Var = real(
    "M",
    55,
    Input,
    &[3],
    Some("N.m"),
    "external moment on the platform about its origin (x, y, z), world frame",
    Bind::Input(IN_M),
);
const RESIDUAL_NORM: Var = real(
    "residual_norm",
    58,
    Output,
    &[],
    None,
    "max-norm of the residual of the last solve (mixed units m, N, N.m)",
    Bind::ResidualNorm,
);
const ITERATIONS: Var = Var {
    name: "iterations",
    vr: 59,
    ty: VarType::Integer,
    causality: Output,
    variability: Variability::Discrete,
    dims: &[],
    unit: None,
    description: "Newton iterations of the last solve",
    bind: Bind::Iterations,
};
const CONVERGED: Var = Var {
    name: "converged",
    vr: 60,
    ty: VarType::Boolean,
    description:
        "true if the last solve met the tolerance; false: outputs hold the last converged values",
    bind: Bind::Converged,
    ..ITERATIONS
};

const FAILURE: Var = Var {
    name: "failure",
    vr: 65,
    description: "why the last solve failed (0 if it converged): 1 not converged, no proof of \
                  unreachability (the solver gave up); 2 fold: the solution branch followed \
                  from the last solution turns back before the inputs (out of reach along it); \
                  3 out of reach: a platform joint lies farther from its crank circle than a \
                  rod can span; 4 unstable, refused by discard_unstable; 5 singular Jacobian \
                  or no initial guess",
    bind: Bind::Failure,
    ..ITERATIONS
};

const TIME: Var = Var {
    name: "time",
    vr: 1000,
    ty: VarType::Real,
    causality: Causality::Independent,
    variability: Variability::Continuous,
    dims: &[],
    unit: Some("s"),
    description: "simulation time (advanced by the steps in Co-Simulation, set by the importer in Model Exchange)",
    bind: Bind::Time,
};

const STABLE: Var = Var {
    name: "stable",
    vr: 61,
    ty: VarType::Boolean,
    causality: Output,
    variability: Variability::Discrete,
    dims: &[],
    unit: None,
    description: "true if the last converged solution is a stable equilibrium with the motors \
                  held: platform stiffness K positive definite and no rod unstable under its \
                  end constraints",
    bind: Bind::Quality(Q_STABLE),
};
const STABILITY_MARGIN: Var = real(
    "stability_margin",
    62,
    Output,
    &[],
    Some("N/m"),
    "smallest eigenvalue of the symmetric part of K with rotations scaled by the platform \
     radius t/sqrt(3) (negative: unstable)",
    Bind::Quality(Q_MARGIN),
);
const ERROR_ESTIMATE: Var = real(
    "error_estimate",
    63,
    Output,
    &[],
    None,
    "estimated discretisation error of the primary outputs, max-norm: q (rad) for \
     PcrInverse, p (m) and rpy (rad) for PcrForward",
    Bind::Quality(Q_ERROR),
);
const BRANCH_CHANGED: Var = Var {
    name: "branch_changed",
    vr: 64,
    description: "true if the last solve did not continue the branch of the previous solution \
                  (a cold restart or a jump of a joint angle by more than 0.5 rad)",
    bind: Bind::Quality(Q_BRANCH),
    ..STABLE
};
const K: Var = real(
    "K",
    200,
    Output,
    &[6, 6],
    None,
    "platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external \
     wrench (at the platform origin, world frame) per platform displacement along equilibria, \
     theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, \
     theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6)",
    Bind::Quality(Q_K),
);
const N0: Var = real(
    "n0",
    236,
    Output,
    &[6, 3],
    Some("N"),
    "base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame",
    Bind::Quality(Q_N0),
);
const MZ: Var = real(
    "mz",
    254,
    Output,
    &[6],
    Some("N.m"),
    "base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame)",
    Bind::Quality(Q_MZ),
);

const M_: Option<&str> = Some("m");
const PARAMETERS: [Var; 19] = [
    param(
        "b",
        100,
        M_,
        "edge of the base triangle",
        RealParam::BaseEdge,
    ),
    param(
        "D",
        101,
        M_,
        "half spacing of a motor pair",
        RealParam::MotorHalfSpacing,
    ),
    param(
        "t",
        102,
        M_,
        "edge of the end-effector triangle",
        RealParam::PlatformEdge,
    ),
    param(
        "d",
        103,
        M_,
        "half spacing of a spherical-joint pair on the platform",
        RealParam::JointHalfSpacing,
    ),
    param(
        "l1",
        104,
        M_,
        "crank length (rigid)",
        RealParam::CrankLength,
    ),
    param(
        "L",
        105,
        M_,
        "rod length (stress-free arc length)",
        RealParam::RodLength,
    ),
    param(
        "r",
        106,
        M_,
        "rod radius (solid circular section)",
        RealParam::RodRadius,
    ),
    param(
        "E",
        107,
        Some("Pa"),
        "Young's modulus of the rods",
        RealParam::YoungsModulus,
    ),
    param(
        "nu",
        108,
        None,
        "Poisson's ratio of the rods, G = E / (2 (1 + nu))",
        RealParam::PoissonRatio,
    ),
    param(
        "rho",
        109,
        Some("kg/m3"),
        "density of the rods",
        RealParam::Density,
    ),
    param(
        "kappa",
        110,
        Some("1/m"),
        "rod precurvature about the rod's local x axis, u* = (kappa, 0, 0)",
        RealParam::Precurvature,
    ),
    param(
        "m_platform",
        111,
        Some("kg"),
        "platform mass m_e, acting at the platform origin",
        RealParam::PlatformMass,
    ),
    real(
        "gravity",
        112,
        Parameter,
        &[3],
        Some("m/s2"),
        "gravitational acceleration (x, y, z), world frame",
        Bind::Real(RealParam::Gravity),
    ),
    param(
        "tolerance",
        115,
        None,
        "solver acceptance bound on the residual max-norm (mixed units m, N, N.m)",
        RealParam::Tolerance,
    ),
    Var {
        name: "max_iterations",
        vr: 116,
        ty: VarType::Integer,
        causality: Parameter,
        variability: Variability::Fixed,
        dims: &[],
        unit: None,
        description: "iteration limit of one Newton solve",
        bind: Bind::MaxIterations,
    },
    Var {
        name: "rod_steps",
        vr: 117,
        ty: VarType::Integer,
        causality: Parameter,
        variability: Variability::Fixed,
        dims: &[],
        unit: None,
        description: "fixed number of Runge-Kutta (Dormand-Prince 8) steps along each rod",
        bind: Bind::RodSteps,
    },
    Var {
        name: "legacy_bcs",
        vr: 118,
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Variability::Fixed,
        dims: &[],
        unit: None,
        description:
            "use the authors' script boundary conditions (base moment (0, 0, mz), no p_e x W term)",
        bind: Bind::LegacyBcs,
    },
    Var {
        name: "continue_on_failure",
        vr: 119,
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Variability::Tunable,
        dims: &[],
        unit: None,
        description: "on a failed solve, a step holds the last converged outputs and returns a \
                      warning instead of discard",
        bind: Bind::ContinueOnFailure,
    },
    Var {
        name: "discard_unstable",
        vr: 120,
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Variability::Tunable,
        dims: &[],
        unit: None,
        description: "an unstable solution makes a step return discard (keeping the last stable \
                      state) instead of a warning",
        bind: Bind::DiscardUnstable,
    },
];

/// `&[leading..., every parameter, time]`.
macro_rules! table {
    ($($v:expr),* $(,)?) => {
        &[$($v),*,
          PARAMETERS[0], PARAMETERS[1], PARAMETERS[2], PARAMETERS[3], PARAMETERS[4],
          PARAMETERS[5], PARAMETERS[6], PARAMETERS[7], PARAMETERS[8], PARAMETERS[9],
          PARAMETERS[10], PARAMETERS[11], PARAMETERS[12], PARAMETERS[13], PARAMETERS[14],
          PARAMETERS[15], PARAMETERS[16], PARAMETERS[17], PARAMETERS[18],
          STABLE, STABILITY_MARGIN, ERROR_ESTIMATE, BRANCH_CHANGED, K, N0, MZ, FAILURE, TIME]
    };
}

static FORWARD: &[Var] = table![
    P,
    RPY,
    QUAT,
    flip(Q, Input, Bind::Input(IN_POSE_OR_Q)),
    TAU,
    F_LEG,
    Q_U,
    F,
    M,
    RESIDUAL_NORM,
    ITERATIONS,
    CONVERGED,
];

static INVERSE: &[Var] = table![
    flip(P, Input, Bind::Input(IN_POSE_OR_Q)),
    flip(RPY, Input, Bind::Input(IN_RPY)),
    Q,
    TAU,
    F_LEG,
    Q_U,
    F,
    M,
    RESIDUAL_NORM,
    ITERATIONS,
    CONVERGED,
];
