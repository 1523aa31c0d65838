//! Calibration: the model parameters that best explain measured platform
//! poses, by weighted Levenberg–Marquardt on the forward statics.
//!
//! A [`Sample`] is what a robot records at one configuration: the actuator
//! coordinates `q` (rad for a crank, m for an insertion, as read from the
//! encoders), the measured platform pose (world frame) and the wrench
//! applied to the platform (world frame, at its origin). For parameters `θ`
//! (any of [`Group`]) the residual of sample `k` is
//!
//! ```text
//! r_k(θ) = [ (p_k − p(q_k + δ, W_k; θ)) / σ_p ;  log(R_k R(q_k + δ, W_k; θ)ᵀ) / σ_R ]
//! ```
//!
//! (position in m, orientation as the world-frame rotation vector in rad,
//! `δ` the actuator offsets, `σ_p`, `σ_R` the measurement's standard
//! deviations of [`Weights`]), and [`calibrate`] minimises `½ Σ |r_k|²`.
//! The columns of `∂r/∂θ` for the offsets come from the forward solver's
//! sensitivities `∂pose/∂q`; those of the other parameters from central
//! finite differences ([`JacobianMethod`]). Every forward solve starts from
//! the same sample's solution at the last accepted parameters (the first
//! ones from the previous sample's), with the error estimate on (so an
//! automatic rod grid refines as in any solve) and the stability test off.
//!
//! The covariance of the fit is `s² (JᵀJ)⁻¹` with the residual variance
//! `s² = Σ|r_k|² / (6N − P)` (N samples, P parameters); parameters whose
//! normalised information matrix has a relative eigenvalue below
//! [`Options::identifiability`] are named in a
//! [`CalibrationError::Unidentifiable`] rather than fitted.

mod error;
mod parameters;
mod sample;
mod synthetic;

pub use error::CalibrationError;
pub use parameters::{expand, Group, JacobianMethod, Model, Parameter, GROUP_NAMES};
pub use sample::{ErrorSummary, PoseError, Sample, Weights};
pub use synthetic::{synthesize, Synthesis};

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde::Serialize;

use crate::model::rotation::{rpy_rate_matrix, skew};
use crate::model::{Robot, LEGS};
use crate::solver::{Checks, Snapshot, IN_POSE_OR_Q, OUT_P, OUT_RPY};
use crate::ForwardSolver;

/// Residuals per sample: 3 of position, 3 of orientation.
const PER_SAMPLE: usize = 6;
/// Relative finite-difference step: `1e-4` of [`Parameter`]'s scale.
const FD_STEP: f64 = 1e-4;

/// Settings of [`calibrate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Options {
    /// Standard deviations of the measured poses.
    pub weights: Weights,
    /// Levenberg–Marquardt iteration limit (each iteration one accepted or
    /// rejected step).
    pub max_iterations: u32,
    /// Stop once the Gauss–Newton step would lower the cost `½ Σ |r_k|²`
    /// (dimensionless: residuals in standard deviations) by less than
    /// this. `1e-6` leaves the parameters about `1e-3` of their standard
    /// errors from the minimum.
    pub cost_tolerance: f64,
    /// Smallest accepted relative eigenvalue of the normalised information
    /// matrix (its condition number is at most the inverse).
    pub identifiability: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            weights: Weights::default(),
            max_iterations: 50,
            cost_tolerance: 1e-6,
            identifiability: 1e-8,
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Which parameter.
    #[serde(skip)]
    pub parameter: Parameter,
    /// Its name ([`Parameter::name`]).
    pub name: String,
    /// Its unit ([`Parameter::unit`]).
    pub unit: &'static str,
    /// How its Jacobian column was computed.
    pub jacobian: JacobianMethod,
    /// The starting value, unit.
    pub initial: f64,
    /// The fitted value, unit.
    pub value: f64,
    /// Its standard error, unit.
    pub std_error: f64,
}

/// The result of [`calibrate`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// The fitted parameters, in the order asked for.
    pub estimates: Vec<Estimate>,
    /// Their correlation matrix (rows and columns in the order of
    /// `estimates`), dimensionless.
    pub correlation: Vec<Vec<f64>>,
    /// The fitted model: the description with the fitted values, and the
    /// actuator offsets.
    pub model: Model,
    /// Pose errors of each sample at the initial parameters.
    pub before: Vec<PoseError>,
    /// Pose errors of each sample at the fitted parameters.
    pub after: Vec<PoseError>,
    /// Weighted cost `½ Σ |r_k|²` at the initial parameters.
    pub cost_before: f64,
    /// Weighted cost at the fitted parameters.
    pub cost_after: f64,
    /// Residual variance `s² = Σ |r_k|² / (6N − P)` (1 where the weights
    /// are the true standard deviations and the model fits).
    pub residual_variance: f64,
    /// Degrees of freedom `6N − P`.
    pub dof: usize,
    /// Smallest relative eigenvalue of the normalised information matrix
    /// at the fit.
    pub min_relative_eigenvalue: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: u32,
    /// Whether the test of [`Options::cost_tolerance`] was met (else the
    /// iteration limit or a step that no damping improves ended it).
    pub converged: bool,
}

/// The pose errors of `samples` under `model` (forward solves warm from
/// sample to sample).
pub fn pose_errors(model: &Model, samples: &[Sample]) -> Result<Vec<PoseError>, CalibrationError> {
    let eval = Evaluator::new(samples, Weights::default()).evaluate(model, &[], false)?;
    Ok(eval.errors)
}

/// Fit the parameters of `groups` of `initial` to `samples`.
pub fn calibrate(
    initial: &Model,
    groups: &[Group],
    samples: &[Sample],
    options: &Options,
) -> Result<Calibration, CalibrationError> {
    let params = expand(groups, &initial.description)?;
    check_inputs(&params, samples, options)?;
    let mut ev = Evaluator::new(samples, options.weights);
    let mut theta: Vec<f64> = params.iter().map(|&p| initial.get(p)).collect();
    let first = ev.evaluate(initial, &params, true)?;
    ev.warm.clone_from(&first.snapshots);
    let before = first.errors.clone();
    let cost_before = 0.5 * first.r.norm_squared();
    let mut current = first;
    let mut jac = ev.jacobian(initial, &params, &theta, &current)?;
    identifiable(&jac, &params, options.identifiability, "initial")?;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    let dof = samples.len() * PER_SAMPLE - params.len();
    while iterations < options.max_iterations {
        iterations += 1;
        let a = jac.transpose() * &jac;
        let g = jac.transpose() * &current.r;
        // The decrease of the cost that the Gauss–Newton step predicts.
        let predicted = a.clone().cholesky().map(|c| 0.5 * g.dot(&c.solve(&g)));
        if predicted.is_some_and(|d| d < options.cost_tolerance) {
            converged = true;
            break;
        }
        let mut damped = a.clone();
        for k in 0..params.len() {
            damped[(k, k)] += lambda * a[(k, k)].max(f64::MIN_POSITIVE);
        }
        let Some(step) = damped.cholesky().map(|c| -c.solve(&g)) else {
            lambda *= 10.0;
            continue;
        };
        let trial_theta: Vec<f64> = theta.iter().zip(step.iter()).map(|(t, s)| t + s).collect();
        let trial_model = initial.with(&params, &trial_theta);
        let cost = 0.5 * current.r.norm_squared();
        let trial = ev.evaluate(&trial_model, &params, true);
        match trial {
            Ok(t) if 0.5 * t.r.norm_squared() <= cost => {
                theta = trial_theta;
                ev.warm.clone_from(&t.snapshots);
                current = t;
                jac = ev.jacobian(&trial_model, &params, &theta, &current)?;
                lambda = (lambda / 10.0).max(1e-12);
            }
            Ok(_)
            | Err(CalibrationError::Solve { .. })
            | Err(CalibrationError::Description { .. }) => {
                lambda *= 10.0;
                if lambda > 1e12 {
                    break;
                }
            }
            Err(e) => return Err(e),
        }
    }
    let min_relative_eigenvalue = identifiable(&jac, &params, options.identifiability, "fitted")?;
    let a = jac.transpose() * &jac;
    let s2 = current.r.norm_squared() / dof as f64;
    let cov =
        a.try_inverse()
            .map(|inv| inv * s2)
            .ok_or_else(|| CalibrationError::Unidentifiable {
                parameters: params.iter().map(Parameter::name).collect(),
                ratio: 0.0,
                threshold: options.identifiability,
                at: "fitted",
            })?;
    let se: Vec<f64> = (0..params.len()).map(|k| cov[(k, k)].sqrt()).collect();
    let correlation = (0..params.len())
        .map(|i| {
            (0..params.len())
                .map(|j| cov[(i, j)] / (se[i] * se[j]))
                .collect()
        })
        .collect();
    let model = initial.with(&params, &theta);
    let estimates = params
        .iter()
        .enumerate()
        .map(|(k, &p)| Estimate {
            parameter: p,
            name: p.name(),
            unit: p.unit(&initial.description),
            jacobian: p.method(),
            initial: initial.get(p),
            value: theta[k],
            std_error: se[k],
        })
        .collect();
    Ok(Calibration {
        estimates,
        correlation,
        model,
        before,
        after: current.errors,
        cost_before,
        cost_after: 0.5 * current.r.norm_squared(),
        residual_variance: s2,
        dof,
        min_relative_eigenvalue,
        iterations,
        converged,
    })
}

/// Weights finite and positive, samples finite, more residuals than
/// parameters.
fn check_inputs(
    params: &[Parameter],
    samples: &[Sample],
    options: &Options,
) -> Result<(), CalibrationError> {
    let w = options.weights;
    for (name, value) in [("position", w.position), ("rotation", w.rotation)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CalibrationError::BadWeight { name, value });
        }
    }
    for (k, s) in samples.iter().enumerate() {
        let values =
            s.q.iter()
                .chain(s.pose.position.iter())
                .chain(s.pose.rotation.iter())
                .chain(s.wrench.force.iter())
                .chain(s.wrench.moment.iter());
        if values.into_iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NonFiniteSample { sample: k + 1 });
        }
    }
    let residuals = samples.len() * PER_SAMPLE;
    if residuals <= params.len() {
        return Err(CalibrationError::TooFewResiduals {
            residuals,
            parameters: params.len(),
        });
    }
    Ok(())
}

/// The smallest relative eigenvalue of the normalised information matrix
/// of `jac`, or the error naming the parameters of the weak directions.
fn identifiable(
    jac: &DMatrix<f64>,
    params: &[Parameter],
    threshold: f64,
    at: &'static str,
) -> Result<f64, CalibrationError> {
    let norms: Vec<f64> = jac.column_iter().map(|c| c.norm()).collect();
    let zero: Vec<String> = params
        .iter()
        .zip(&norms)
        .filter(|(_, &n)| !(n > 0.0 && n.is_finite()))
        .map(|(p, _)| p.name())
        .collect();
    if !zero.is_empty() {
        return Err(CalibrationError::Unidentifiable {
            parameters: zero,
            ratio: 0.0,
            threshold,
            at,
        });
    }
    let mut scaled = jac.clone();
    for (k, mut c) in scaled.column_iter_mut().enumerate() {
        c /= norms[k];
    }
    let eig = (scaled.transpose() * &scaled).symmetric_eigen();
    let largest = eig.eigenvalues.max();
    let ratio = eig.eigenvalues.min() / largest;
    if ratio >= threshold {
        return Ok(ratio);
    }
    let mut weak = Vec::new();
    for (k, &v) in eig.eigenvalues.iter().enumerate() {
        if v < threshold * largest {
            for (i, c) in eig.eigenvectors.column(k).iter().enumerate() {
                let name = params[i].name();
                if c.abs() >= 0.2 && !weak.contains(&name) {
                    weak.push(name);
                }
            }
        }
    }
    Err(CalibrationError::Unidentifiable {
        parameters: weak,
        ratio: ratio.max(0.0),
        threshold,
        at,
    })
}

/// `J_r⁻¹(φ)`, the inverse right Jacobian of SO(3) at the rotation vector
/// `φ`: `log(exp(φ) exp(δ)) = φ + J_r⁻¹(φ) δ + O(δ²)`.
fn inverse_right_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t = phi.norm();
    let k = skew(phi);
    let c = if t < 1e-6 {
        1.0 / 12.0
    } else {
        1.0 / (t * t) - (1.0 + t.cos()) / (2.0 * t * t.sin())
    };
    Matrix3::identity() + 0.5 * k + c * k * k
}

/// Everything one pass over the samples yields.
struct Evaluation {
    /// Weighted residuals, 6 per sample.
    r: DVector<f64>,
    /// Unweighted pose errors.
    errors: Vec<PoseError>,
    /// Columns of the offsets (in the order of [`Parameter::Offset`]
    /// indices 0..6), 6 rows per sample, when asked for.
    offset_columns: Option<DMatrix<f64>>,
    /// Each sample's warm state.
    snapshots: Vec<Option<Snapshot>>,
}

/// The forward solves of the samples, warm-started from the last accepted
/// parameters' solutions.
struct Evaluator<'a> {
    samples: &'a [Sample],
    weights: Weights,
    warm: Vec<Option<Snapshot>>,
}

/// `name = value` of each parameter, for messages.
fn values(params: &[Parameter], model: &Model) -> String {
    if params.is_empty() {
        return "the initial parameters".into();
    }
    params
        .iter()
        .map(|&p| format!("{} = {:.6e}", p.name(), model.get(p)))
        .collect::<Vec<_>>()
        .join(", ")
}

impl<'a> Evaluator<'a> {
    fn new(samples: &'a [Sample], weights: Weights) -> Self {
        Self {
            samples,
            weights,
            warm: vec![None; samples.len()],
        }
    }

    /// Solve every sample under `model`; with `offsets`, also the offsets'
    /// Jacobian columns from the solver's sensitivities.
    fn evaluate(
        &self,
        model: &Model,
        params: &[Parameter],
        offsets: bool,
    ) -> Result<Evaluation, CalibrationError> {
        let robot = Robot::from_description(model.description.clone()).map_err(|source| {
            CalibrationError::Description {
                values: values(params, model),
                source,
            }
        })?;
        let mut solver = ForwardSolver::new(robot);
        solver.set_checks(Checks {
            error_estimate: true,
            stability: false,
        });
        let n = self.samples.len();
        let mut r = DVector::zeros(PER_SAMPLE * n);
        let mut cols = offsets.then(|| DMatrix::zeros(PER_SAMPLE * n, LEGS));
        let mut errors = Vec::with_capacity(n);
        let mut snapshots = Vec::with_capacity(n);
        let (sp, sr) = (self.weights.position, self.weights.rotation);
        for (k, s) in self.samples.iter().enumerate() {
            if let Some(snap) = &self.warm[k] {
                // A refused snapshot leaves the previous sample's state.
                let _ = solver.restore_rebased(snap);
            }
            let q: [f64; LEGS] = std::array::from_fn(|i| s.q[i] + model.offsets[i]);
            let failed = |source| CalibrationError::Solve {
                sample: k + 1,
                values: values(params, model),
                source,
            };
            let pose = solver.solve(&q, &s.wrench).map_err(failed)?.pose;
            let e = PoseError::between(&s.pose, &pose);
            for j in 0..3 {
                r[PER_SAMPLE * k + j] = e.position[j] / sp;
                r[PER_SAMPLE * k + 3 + j] = e.rotation[j] / sr;
            }
            if let Some(cols) = cols.as_mut() {
                let dy = solver.output_jacobian().map_err(failed)?;
                let jr = inverse_right_jacobian(&Vector3::from(e.rotation));
                let rates = rpy_rate_matrix(&pose.rpy());
                for i in 0..LEGS {
                    let c = IN_POSE_OR_Q + i;
                    let dp = dy.fixed_view::<3, 1>(OUT_P, c).into_owned();
                    let omega = rates * dy.fixed_view::<3, 1>(OUT_RPY, c).into_owned();
                    let drot = -(jr * omega);
                    for j in 0..3 {
                        cols[(PER_SAMPLE * k + j, i)] = -dp[j] / sp;
                        cols[(PER_SAMPLE * k + 3 + j, i)] = drot[j] / sr;
                    }
                }
            }
            errors.push(e);
            snapshots.push(solver.snapshot());
        }
        Ok(Evaluation {
            r,
            errors,
            offset_columns: cols,
            snapshots,
        })
    }

    /// `∂r/∂θ` at `theta` (the model `model`), whose residuals are `at`.
    fn jacobian(
        &self,
        model: &Model,
        params: &[Parameter],
        theta: &[f64],
        at: &Evaluation,
    ) -> Result<DMatrix<f64>, CalibrationError> {
        let rows = at.r.len();
        let mut jac = DMatrix::zeros(rows, params.len());
        for (k, &p) in params.iter().enumerate() {
            if let Parameter::Offset(i) = p {
                let cols = at
                    .offset_columns
                    .as_ref()
                    .expect("offset columns are evaluated with the residuals");
                jac.set_column(k, &cols.column(i));
                continue;
            }
            let h = FD_STEP * p.scale(theta[k]);
            let side = |sign: f64| -> Result<Option<DVector<f64>>, CalibrationError> {
                let mut m = model.clone();
                m.set(p, theta[k] + sign * h);
                match self.evaluate(&m, params, false) {
                    Ok(e) => Ok(Some(e.r)),
                    Err(CalibrationError::Description { .. }) => Ok(None),
                    Err(e) => Err(e),
                }
            };
            let column = match (side(1.0)?, side(-1.0)?) {
                (Some(up), Some(down)) => (up - down) / (2.0 * h),
                (Some(up), None) => (up - &at.r) / h,
                (None, Some(down)) => (&at.r - down) / h,
                (None, None) => {
                    return Err(CalibrationError::NotApplicable {
                        parameter: p.name(),
                        reason: format!(
                            "the model is invalid at both {:e} and {:e}",
                            theta[k] - h,
                            theta[k] + h
                        ),
                    })
                }
            };
            jac.set_column(k, &column);
        }
        Ok(jac)
    }
}

#[cfg(test)]
mod tests {
    use super::sample::rotation_vector;
    use super::*;
    use crate::model::rotation::exp_so3;

    #[test]
    fn inverse_right_jacobian_is_the_derivative_of_the_log() {
        let phi = Vector3::new(0.3, -0.2, 0.5);
        let d = Vector3::new(1e-7, 2e-7, -1.5e-7);
        let lhs = rotation_vector(&(exp_so3(&phi) * exp_so3(&d)));
        let rhs = phi + inverse_right_jacobian(&phi) * d;
        assert!((lhs - rhs).amax() < 1e-13, "{}", (lhs - rhs).amax());
    }

    #[test]
    fn rotation_vectors_are_accurate_near_the_identity() {
        for phi in [
            Vector3::new(3e-9, -1e-9, 2e-9),
            Vector3::new(0.4, 1.1, -0.7),
        ] {
            let back = rotation_vector(&exp_so3(&phi));
            assert!(
                (back - phi).amax() < 1e-15 * (1.0 + phi.norm()) * 10.0,
                "{back}"
            );
        }
    }

    #[test]
    fn the_offsets_columns_are_the_finite_differences_of_the_residuals() {
        let robot = Robot::preset("pacoma").unwrap();
        let truth = Model::new(robot.description().clone());
        let spec = Synthesis {
            samples: 3,
            ..Synthesis::default()
        };
        let samples = synthesize(&truth, &spec).unwrap();
        let mut model = truth.clone();
        model.offsets = [0.01, -0.02, 0.0, 0.015, 0.0, -0.01];
        let ev = Evaluator::new(&samples, spec.noise);
        let at = ev.evaluate(&model, &[], true).unwrap();
        let cols = at.offset_columns.as_ref().unwrap();
        let h = 1e-6;
        for i in 0..LEGS {
            let p = Parameter::Offset(i);
            let side = |sign: f64| {
                let mut m = model.clone();
                m.set(p, model.get(p) + sign * h);
                ev.evaluate(&m, &[], false).unwrap().r
            };
            let fd = (side(1.0) - side(-1.0)) / (2.0 * h);
            let scale = fd.amax();
            let diff = (fd - cols.column(i)).amax();
            assert!(
                scale > 1.0 && diff < 1e-5 * scale,
                "offset {i}: {diff} of {scale}"
            );
        }
    }

    #[test]
    fn a_rebased_warm_start_solves_the_new_robot() {
        let old = Model::new(Robot::preset("pacoma").unwrap().description().clone());
        let mut new = old.clone();
        new.set(
            Parameter::YoungsModulus,
            1.05 * old.get(Parameter::YoungsModulus),
        );
        new.set(Parameter::Length(2), old.get(Parameter::Length(2)) + 2e-3);
        let robot = |m: &Model| Robot::from_description(m.description.clone()).unwrap();
        let q = [0.4, 0.35, 0.45, 0.4, 0.3, 0.42];
        let w = crate::Wrench::default();
        let mut first = ForwardSolver::new(robot(&old));
        let before = first.solve(&q, &w).unwrap().pose;
        let snap = first.snapshot().unwrap();
        let mut warm = ForwardSolver::new(robot(&new));
        // Without the checks nothing but the residual decides convergence
        // (a restored snapshot's rod tips are the old robot's, whose
        // residual at the old configuration is zero but for the platform's
        // balance, which the rods' parameters do not enter).
        warm.set_checks(Checks::NONE);
        warm.restore_rebased(&snap).unwrap();
        let rebased = warm.solve(&q, &w).unwrap().pose;
        let cold = ForwardSolver::new(robot(&new)).solve(&q, &w).unwrap().pose;
        assert!((rebased.position - cold.position).amax() < 1e-9);
        assert!((rebased.rotation - cold.rotation).amax() < 1e-9);
        // The parameters move the pose by far more than that.
        assert!((before.position - cold.position).amax() > 1e-4);
    }

    #[test]
    fn group_names_parse_and_unknown_ones_are_refused() {
        assert_eq!(
            Group::parse_list("E, lengths,offsets,E").unwrap(),
            vec![Group::YoungsModulus, Group::Lengths, Group::Offsets]
        );
        assert!(matches!(
            Group::parse_list("E,stiffness"),
            Err(CalibrationError::UnknownGroup(g)) if g == "stiffness"
        ));
        assert_eq!(
            Group::parse_list(" , "),
            Err(CalibrationError::NoParameters)
        );
    }
}
