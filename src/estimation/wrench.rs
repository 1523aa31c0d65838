//! Wrench sensing: the external wrench on the platform from the actuator
//! coordinates and the measured actuator efforts.
//!
//! # Problem
//!
//! Inputs: the actuator coordinates `q` (rad for a crank, m for an
//! insertion) and the measured efforts `tau_m` (N·m for a crank's motor
//! torque, N for an insertion force), optionally with the standard
//! deviations `sigma` of the efforts (same units). Unknowns: the 42 of the
//! forward problem ([`crate::solver::ForwardSolver`]) and the wrench
//! `W = (F, M)` at the platform origin, world frame (N, N·m; the solver's
//! [`Wrench`] input). Equations: the 42 of the forward problem and the six
//! effort balances `tau(x, W) - tau_m = 0`.
//!
//! # Method
//!
//! Newton on `W` with the 42 forward unknowns eliminated: each iterate
//! solves the forward problem at `(q, W_k)` (warm from the previous
//! iterate) and takes the step `ΔW = A⁻¹ (tau_m − tau(W_k))` with
//! `A = ∂tau/∂W`, the exact derivative of the efforts along the forward
//! solutions (implicit function theorem, [`ForwardSolver::output_jacobian`]).
//! `A` is the Schur complement of the forward Jacobian in the Jacobian of
//! the 48-unknown system, so the iteration is Newton's method on that
//! system, solved by block elimination: it converges quadratically. A step
//! whose forward solve fails or whose effort residual grows is halved.
//!
//! # Quality
//!
//! - covariance `C = A⁻¹ diag(sigma²) A⁻ᵀ` (first-order propagation of
//!   independent effort errors; rows and columns `F_x, F_y, F_z, M_x, M_y,
//!   M_z`, units N², N·N·m, N²·m²);
//! - condition number of `A` made dimensionless: efforts in N·m (an
//!   insertion force times the platform radius `ℓ`,
//!   [`Robot::platform_radius`]) and wrenches as `(F ℓ, M)`; a condition
//!   number above [`SensingSettings::condition_limit`] is a failure
//!   ([`SensingError::IllConditioned`]): the efforts barely see some
//!   wrench direction.

use nalgebra::{Matrix6, Vector3, Vector6};
use thiserror::Error;

use crate::model::{Robot, Wrench, LEGS};
use crate::solver::outputs::Kind;
use crate::solver::{ForwardSolver, Solution, SolveError, IN_F, OUT_TAU};

/// Settings of the sensing Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensingSettings {
    /// Most Newton iterations on the wrench (each one forward solve).
    pub max_iterations: u32,
    /// Acceptance bound on the max-norm of the effort residual
    /// `tau(W) − tau_m` (N·m for a crank, N for an insertion).
    pub effort_tolerance: f64,
    /// Largest accepted condition number of the scaled effort sensitivity
    /// (dimensionless; see the module docs).
    pub condition_limit: f64,
}

impl Default for SensingSettings {
    /// 30 iterations, efforts to 1e-9 (N·m or N), condition number at most
    /// 1e8.
    fn default() -> Self {
        Self {
            max_iterations: 30,
            effort_tolerance: 1e-9,
            condition_limit: 1e8,
        }
    }
}

/// Why a wrench could not be sensed. A failure leaves the sensor's last
/// good estimate and warm start untouched.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum SensingError {
    /// An input is NaN or infinite.
    #[error("input `{name}[{index}]` = {value} is not finite")]
    NonFiniteInput {
        /// `q`, `tau` or `tau_std`.
        name: &'static str,
        /// Leg (1-based).
        index: usize,
        /// Offending value.
        value: f64,
    },
    /// A standard deviation is negative.
    #[error("tau_std[{index}] = {value} is negative")]
    NegativeStd {
        /// Leg (1-based).
        index: usize,
        /// Offending value (N·m or N).
        value: f64,
    },
    /// The forward solve at an iterate failed and halving the step did not
    /// help: no wrench near the iterates explains the efforts.
    #[error("forward solve failed at sensing iteration {iteration}: {source}")]
    Solve {
        /// Sensing iteration (0: the first forward solve).
        iteration: u32,
        /// The forward solver's error.
        source: SolveError,
    },
    /// The efforts barely see some wrench direction: the scaled effort
    /// sensitivity is ill-conditioned.
    #[error(
        "ill-conditioned: condition number {condition:e} of the effort sensitivity dtau/dW \
         exceeds {limit:e}"
    )]
    IllConditioned {
        /// Condition number (dimensionless; see the module docs).
        condition: f64,
        /// The accepted limit.
        limit: f64,
    },
    /// The iteration stopped without meeting the effort tolerance: no
    /// wrench explains the efforts (or the iteration stalled).
    #[error(
        "not converged after {iterations} sensing iterations: effort residual max-norm \
         {residual:e} (N.m or N)"
    )]
    NotConverged {
        /// Iterations done.
        iterations: u32,
        /// Max-norm of the smallest effort residual reached (N·m or N).
        residual: f64,
    },
}

/// One failure kind of sensing: its integer `code` (the `failure` output of
/// the CLI, the C API and the `PcrWrench` FMU), a short `name` and what it
/// means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SensingFailure {
    /// The code (its index in [`SENSING_FAILURES`]).
    pub code: i32,
    /// A short identifier.
    pub name: &'static str,
    /// What the code means.
    pub description: &'static str,
}

/// Every sensing failure code, indexed by code; 0 is a converged estimate.
pub const SENSING_FAILURES: [SensingFailure; 5] = [
    SensingFailure {
        code: 0,
        name: "converged",
        description: "the wrench was sensed",
    },
    SensingFailure {
        code: 1,
        name: "not_converged",
        description: "no wrench found that explains the efforts to the tolerance",
    },
    SensingFailure {
        code: 2,
        name: "solve_failed",
        description: "the forward solve at an iterate failed (the efforts ask for a wrench the \
                      robot cannot carry at these actuator coordinates)",
    },
    SensingFailure {
        code: 3,
        name: "ill_conditioned",
        description: "the efforts barely see some wrench direction (condition number above \
                      the limit)",
    },
    SensingFailure {
        code: 4,
        name: "invalid",
        description: "an input is not finite or a standard deviation is negative",
    },
];

impl SensingError {
    /// The failure code of this error ([`SENSING_FAILURES`]).
    pub fn code(&self) -> i32 {
        match self {
            SensingError::NotConverged { .. } => 1,
            SensingError::Solve { source, .. } if !source.is_convergence_failure() => 4,
            SensingError::Solve { .. } => 2,
            SensingError::IllConditioned { .. } => 3,
            SensingError::NonFiniteInput { .. } | SensingError::NegativeStd { .. } => 4,
        }
    }

    /// The kind of this error: code, name and description.
    pub fn kind(&self) -> &'static SensingFailure {
        &SENSING_FAILURES[self.code() as usize]
    }

    /// Whether the inputs are valid but no wrench was found (codes 1 to
    /// 3), rather than invalid (code 4).
    pub fn is_convergence_failure(&self) -> bool {
        self.code() != 4
    }
}

/// A sensed wrench with its quality. Frames: world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchEstimate {
    /// The wrench at the platform origin: force `F` (N), moment `M` (N·m).
    pub wrench: Wrench,
    /// The forward solution at `(q, wrench)`: pose, efforts, leg forces.
    pub solution: Solution,
    /// `∂tau/∂(F, M)` at the solution: row = leg, columns `F_x, F_y, F_z`
    /// (m for a crank, 1 for an insertion) and `M_x, M_y, M_z` (1 for a
    /// crank, 1/m for an insertion).
    pub sensitivity: Matrix6<f64>,
    /// Covariance of `(F, M)` propagated from the efforts' standard
    /// deviations: `F` rows/columns 1-3, `M` 4-6; N², N·N·m, N²·m². None
    /// when no standard deviations were given.
    pub covariance: Option<Matrix6<f64>>,
    /// Condition number of the scaled sensitivity (dimensionless).
    pub condition: f64,
    /// Max-norm of the final effort residual `tau(W) − tau_m` (N·m or N).
    pub effort_residual: f64,
    /// Sensing iterations (forward solves accepted).
    pub iterations: u32,
}

impl WrenchEstimate {
    /// The wrench as `[F_x, F_y, F_z, M_x, M_y, M_z]` (N, N·m).
    pub fn wrench_vector(&self) -> [f64; 6] {
        to_array(&wrench_vec(&self.wrench))
    }

    /// Standard deviations of `[F_x, F_y, F_z, M_x, M_y, M_z]` (N, N·m):
    /// the square roots of the covariance's diagonal (None without
    /// standard deviations of the efforts).
    pub fn std_dev(&self) -> Option<[f64; 6]> {
        self.covariance
            .map(|c| std::array::from_fn(|k| c[(k, k)].max(0.0).sqrt()))
    }
}

/// The wrench sensor of one robot: a forward solver (the warm start of the
/// 42 unknowns) and the last sensed wrench (the warm start of the wrench).
#[derive(Clone)]
pub struct WrenchSensor {
    fk: ForwardSolver,
    settings: SensingSettings,
    last: Option<WrenchEstimate>,
    warm: Wrench,
}

fn wrench_vec(w: &Wrench) -> Vector6<f64> {
    Vector6::new(
        w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z,
    )
}

fn wrench_of(v: &Vector6<f64>) -> Wrench {
    Wrench::new(
        Vector3::new(v[0], v[1], v[2]),
        Vector3::new(v[3], v[4], v[5]),
    )
}

fn to_array(v: &Vector6<f64>) -> [f64; 6] {
    std::array::from_fn(|k| v[k])
}

fn check_finite(name: &'static str, a: &[f64; LEGS]) -> Result<(), SensingError> {
    match a.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(SensingError::NonFiniteInput {
            name,
            index: i + 1,
            value: a[i],
        }),
        None => Ok(()),
    }
}

impl WrenchSensor {
    /// Sensor for `robot` with the default settings and no estimate yet.
    pub fn new(robot: Robot) -> Self {
        Self::with_settings(robot, SensingSettings::default())
    }

    /// Sensor for `robot` with `settings`.
    pub fn with_settings(robot: Robot, settings: SensingSettings) -> Self {
        Self {
            fk: ForwardSolver::new(robot),
            settings,
            last: None,
            warm: Wrench::default(),
        }
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        self.fk.robot()
    }

    /// The settings.
    pub fn settings(&self) -> &SensingSettings {
        &self.settings
    }

    /// The last good estimate, if any.
    pub fn last(&self) -> Option<&WrenchEstimate> {
        self.last.as_ref()
    }

    /// The forward solver (its warm start and checks).
    pub fn forward_solver(&mut self) -> &mut ForwardSolver {
        &mut self.fk
    }

    /// The forward solver, read only.
    pub fn forward(&self) -> &ForwardSolver {
        &self.fk
    }

    /// The wrench the next estimate starts from (N, N·m, world): the last
    /// estimate's, zero before the first.
    pub fn warm_wrench(&self) -> Wrench {
        self.warm
    }

    /// Start the next estimate from `w` (a restored state's last wrench).
    pub fn set_warm_wrench(&mut self, w: Wrench) {
        self.warm = w;
    }

    /// Forget the warm start (the next estimate starts from a zero wrench
    /// and a cold forward solve).
    pub fn reset(&mut self) {
        self.fk.reset();
        self.last = None;
        self.warm = Wrench::default();
    }

    /// Sense the wrench from the actuator coordinates `q` (rad or m) and the
    /// measured efforts `tau` (N·m or N), with the efforts' standard
    /// deviations `tau_std` (same units) if known. Warm from the last
    /// estimate; a failure leaves it untouched.
    pub fn sense(
        &mut self,
        q: &[f64; LEGS],
        tau: &[f64; LEGS],
        tau_std: Option<&[f64; LEGS]>,
    ) -> Result<&WrenchEstimate, SensingError> {
        check_finite("q", q)?;
        check_finite("tau", tau)?;
        if let Some(s) = tau_std {
            check_finite("tau_std", s)?;
            if let Some(i) = s.iter().position(|v| *v < 0.0) {
                return Err(SensingError::NegativeStd {
                    index: i + 1,
                    value: s[i],
                });
            }
        }
        let backup = self.fk.clone();
        match self.iterate(q, tau, tau_std, self.warm) {
            Ok(est) => {
                self.warm = est.wrench;
                self.last = Some(est);
                Ok(self.last.as_ref().expect("just set"))
            }
            Err(e) => {
                self.fk = backup;
                Err(e)
            }
        }
    }

    /// Row scales that turn the efforts into N·m (an insertion force times
    /// the platform radius) and the column scales of `(F ℓ, M)`.
    fn scales(&self) -> (Vector6<f64>, Vector6<f64>) {
        let robot = self.fk.robot();
        let l = robot.platform_radius();
        let rows = Vector6::from_fn(|i, _| if robot.leg(i).is_revolute() { 1.0 } else { l });
        let cols = Vector6::new(1.0 / l, 1.0 / l, 1.0 / l, 1.0, 1.0, 1.0);
        (rows, cols)
    }

    /// The forward solution at `w` and its effort sensitivity.
    fn forward_at(
        &mut self,
        q: &[f64; LEGS],
        w: &Vector6<f64>,
    ) -> Result<(Solution, Matrix6<f64>), SolveError> {
        let sol = *self.fk.solve(q, &wrench_of(w))?;
        let jac = self.fk.output_jacobian()?;
        let a = jac.fixed_view::<6, 6>(OUT_TAU, IN_F).into_owned();
        Ok((sol, a))
    }

    fn iterate(
        &mut self,
        q: &[f64; LEGS],
        tau: &[f64; LEGS],
        tau_std: Option<&[f64; LEGS]>,
        start: Wrench,
    ) -> Result<WrenchEstimate, SensingError> {
        let s = self.settings;
        let tau_m = Vector6::from_column_slice(tau);
        let (row_scale, _) = self.scales();
        let scaled = |r: &Vector6<f64>| r.component_mul(&row_scale).amax();
        let mut w = wrench_vec(&start);
        let (mut sol, mut a) = self
            .forward_at(q, &w)
            .map_err(|source| SensingError::Solve {
                iteration: 0,
                source,
            })?;
        let mut iterations = 0;
        loop {
            let r = tau_m - Vector6::from_column_slice(&sol.tau);
            let residual = r.amax();
            let lu = a.lu();
            if residual <= s.effort_tolerance {
                return self.estimate(w, sol, a, tau_std, residual, iterations);
            }
            if iterations >= s.max_iterations {
                return Err(SensingError::NotConverged {
                    iterations,
                    residual,
                });
            }
            let Some(step) = lu.solve(&r) else {
                return Err(SensingError::IllConditioned {
                    condition: f64::INFINITY,
                    limit: s.condition_limit,
                });
            };
            iterations += 1;
            // Halve a step whose forward solve fails or whose (scaled)
            // effort residual grows.
            let mut t = 1.0;
            let mut last_error = None;
            let accepted = loop {
                let trial = w + step * t;
                match self.forward_at(q, &trial) {
                    Ok((ts, ta)) => {
                        let tr = tau_m - Vector6::from_column_slice(&ts.tau);
                        if scaled(&tr) < scaled(&r) || tr.amax() <= s.effort_tolerance {
                            break Some((trial, ts, ta));
                        }
                    }
                    Err(e) => last_error = Some(e),
                }
                t *= 0.5;
                if t < 1.0 / 64.0 {
                    break None;
                }
            };
            match accepted {
                Some((trial, ts, ta)) => {
                    w = trial;
                    sol = ts;
                    a = ta;
                }
                None => {
                    return Err(match last_error {
                        Some(source) => SensingError::Solve {
                            iteration: iterations,
                            source,
                        },
                        None => SensingError::NotConverged {
                            iterations,
                            residual,
                        },
                    })
                }
            }
        }
    }

    fn estimate(
        &self,
        w: Vector6<f64>,
        solution: Solution,
        a: Matrix6<f64>,
        tau_std: Option<&[f64; LEGS]>,
        effort_residual: f64,
        iterations: u32,
    ) -> Result<WrenchEstimate, SensingError> {
        let limit = self.settings.condition_limit;
        let condition = condition_number(&a, &self.scales());
        if condition.is_nan() || condition > limit {
            return Err(SensingError::IllConditioned { condition, limit });
        }
        let inv = a.try_inverse().ok_or(SensingError::IllConditioned {
            condition: f64::INFINITY,
            limit,
        })?;
        let covariance = tau_std.map(|sd| {
            let var = Matrix6::from_diagonal(&Vector6::from_fn(|i, _| sd[i] * sd[i]));
            let c = inv * var * inv.transpose();
            (c + c.transpose()) * 0.5
        });
        Ok(WrenchEstimate {
            wrench: wrench_of(&w),
            solution,
            sensitivity: a,
            covariance,
            condition,
            effort_residual,
            iterations,
        })
    }
}

/// 2-norm condition number of `a` with rows and columns scaled by
/// `(rows, cols)` (dimensionless; infinite if singular).
fn condition_number(a: &Matrix6<f64>, (rows, cols): &(Vector6<f64>, Vector6<f64>)) -> f64 {
    let scaled = Matrix6::from_diagonal(rows) * a * Matrix6::from_diagonal(cols);
    let sv = scaled.singular_values();
    let (max, min) = (sv.max(), sv.min());
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

/// One output of a sensing that the solver's output table
/// ([`crate::solver::outputs`]) does not have: the wrench and its quality.
/// The CLI's `pcr wrench`, the C API's `pcr_wrench` and the `PcrWrench`
/// FMU show these rows beside the solver's (pose, leg forces, ...).
#[derive(Debug, Clone, Copy)]
pub struct Sensed {
    /// Name (FMU variable, JSON key, CSV column stem).
    pub name: &'static str,
    /// Base type (Real, Integer or Boolean).
    pub kind: Kind,
    /// Array dimensions, row-major (empty for a scalar).
    pub dims: &'static [usize],
    /// Unit of every element (None: dimensionless or mixed, see the
    /// description).
    pub unit: Option<&'static str>,
    /// Meaning, with units and frames.
    pub description: &'static str,
    /// Write the values of a sensing that ended as given.
    pub read: fn(Result<&WrenchEstimate, &SensingError>, &mut [f64]),
}

impl Sensed {
    /// Number of scalar elements.
    pub const fn len(&self) -> usize {
        match self.dims {
            [] => 1,
            [n] => *n,
            [n, m] => *n * *m,
            _ => panic!("at most two dimensions"),
        }
    }

    /// Whether the output has no elements (never).
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Name of element `k`, 1-based (`W_cov[2,3]`).
    pub fn element_name(&self, k: usize) -> String {
        crate::solver::outputs::element_name(self.name, self.dims, k)
    }
}

fn estimate_or_nan(
    ending: Result<&WrenchEstimate, &SensingError>,
    out: &mut [f64],
    f: impl Fn(&WrenchEstimate, &mut [f64]),
) {
    match ending {
        Ok(e) => f(e, out),
        Err(_) => out.fill(f64::NAN),
    }
}

/// The sensing outputs, in layout order.
pub const SENSED: &[Sensed] = &[
    Sensed {
        name: "F",
        kind: Kind::Real,
        dims: &[3],
        unit: Some("N"),
        description: "sensed external force on the platform at its origin (x, y, z), world frame",
        read: |e, y| estimate_or_nan(e, y, |e, y| y.copy_from_slice(e.wrench.force.as_slice())),
    },
    Sensed {
        name: "M",
        kind: Kind::Real,
        dims: &[3],
        unit: Some("N.m"),
        description: "sensed external moment on the platform about its origin (x, y, z), world \
                      frame",
        read: |e, y| estimate_or_nan(e, y, |e, y| y.copy_from_slice(e.wrench.moment.as_slice())),
    },
    Sensed {
        name: "F_std",
        kind: Kind::Real,
        dims: &[3],
        unit: Some("N"),
        description: "standard deviation of F (x, y, z) propagated from tau_std",
        read: |e, y| {
            estimate_or_nan(e, y, |e, y| {
                let sd = e.std_dev().unwrap_or([f64::NAN; 6]);
                y.copy_from_slice(&sd[..3]);
            })
        },
    },
    Sensed {
        name: "M_std",
        kind: Kind::Real,
        dims: &[3],
        unit: Some("N.m"),
        description: "standard deviation of M (x, y, z) propagated from tau_std",
        read: |e, y| {
            estimate_or_nan(e, y, |e, y| {
                let sd = e.std_dev().unwrap_or([f64::NAN; 6]);
                y.copy_from_slice(&sd[3..]);
            })
        },
    },
    Sensed {
        name: "W_cov",
        kind: Kind::Real,
        dims: &[6, 6],
        unit: None,
        description: "covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, \
                      C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), \
                      N.N.m (off-diagonal blocks), N^2.m^2 (M block)",
        read: |e, y| {
            estimate_or_nan(e, y, |e, y| match e.covariance {
                Some(c) => {
                    for (k, v) in y.iter_mut().enumerate() {
                        *v = c[(k / 6, k % 6)];
                    }
                }
                None => y.fill(f64::NAN),
            })
        },
    },
    Sensed {
        name: "condition",
        kind: Kind::Real,
        dims: &[],
        unit: None,
        description: "condition number of dtau/d(F, M) with efforts in N.m and wrenches as \
                      (F l, M), l the platform radius (dimensionless)",
        read: |e, y| {
            y[0] = match e {
                Ok(e) => e.condition,
                Err(SensingError::IllConditioned { condition, .. }) => *condition,
                Err(_) => f64::NAN,
            }
        },
    },
    Sensed {
        name: "ill_conditioned",
        kind: Kind::Boolean,
        dims: &[],
        unit: None,
        description: "true if the condition number exceeds the limit (the estimate is refused)",
        read: |e, y| y[0] = f64::from(u8::from(e.err().map(SensingError::code) == Some(3))),
    },
    Sensed {
        name: "effort_residual",
        kind: Kind::Real,
        dims: &[],
        unit: None,
        description: "max-norm of tau(F, M) - tau at the estimate (N.m for a crank, N for an \
                      insertion)",
        read: |e, y| estimate_or_nan(e, y, |e, y| y[0] = e.effort_residual),
    },
    Sensed {
        name: "sensing_iterations",
        kind: Kind::Integer,
        dims: &[],
        unit: None,
        description: "Newton iterations on the wrench (forward solves accepted)",
        read: |e, y| estimate_or_nan(e, y, |e, y| y[0] = f64::from(e.iterations)),
    },
    Sensed {
        name: "converged",
        kind: Kind::Boolean,
        dims: &[],
        unit: None,
        description: "true if the wrench was sensed; false: see failure",
        read: |e, y| y[0] = f64::from(u8::from(e.is_ok())),
    },
    Sensed {
        name: "failure",
        kind: Kind::Integer,
        dims: &[],
        unit: None,
        description: "why the last sensing failed, 0 if it converged: 1 not_converged, \
                      2 solve_failed, 3 ill_conditioned, 4 invalid",
        read: |e, y| y[0] = f64::from(e.err().map_or(0, SensingError::code)),
    },
];

/// Number of values of all [`SENSED`] outputs.
pub const SENSED_LEN: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < SENSED.len() {
        n += SENSED[i].len();
        i += 1;
    }
    n
};

/// Offset of the sensing output `name` in the flat layout of [`SENSED`].
pub fn sensed_offset(name: &str) -> Option<usize> {
    let mut at = 0;
    for s in SENSED {
        if s.name == name {
            return Some(at);
        }
        at += s.len();
    }
    None
}

/// The flat values of every [`SENSED`] output of a sensing that ended as
/// `ending`.
pub fn sensed_values(ending: Result<&WrenchEstimate, &SensingError>) -> [f64; SENSED_LEN] {
    let mut y = [0.0; SENSED_LEN];
    let mut at = 0;
    for s in SENSED {
        (s.read)(ending, &mut y[at..at + s.len()]);
        at += s.len();
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_index_the_failure_table() {
        for (i, f) in SENSING_FAILURES.iter().enumerate() {
            assert_eq!(f.code as usize, i);
        }
        let e = SensingError::IllConditioned {
            condition: 1e12,
            limit: 1e8,
        };
        assert_eq!(e.kind().name, "ill_conditioned");
        let bad = SensingError::Solve {
            iteration: 0,
            source: SolveError::NoSolution,
        };
        assert!(!bad.is_convergence_failure());
    }

    #[test]
    fn condition_number_is_scale_aware() {
        let a = Matrix6::from_diagonal(&Vector6::new(0.1, 0.1, 0.1, 1.0, 1.0, 1.0));
        let rows = Vector6::repeat(1.0);
        let cols = Vector6::new(10.0, 10.0, 10.0, 1.0, 1.0, 1.0);
        assert!((condition_number(&a, &(rows, cols)) - 1.0).abs() < 1e-12);
        assert!((condition_number(&a, &(rows, Vector6::repeat(1.0))) - 10.0).abs() < 1e-9);
    }
}
