//! The bridge from the FMU's flat input vector to the core solvers.
//!
//! Inputs are the solver's 12-vector (`IN_*` layout: PcrInverse `[p (m),
//! rpy (rad), F (N), M (N·m)]`, PcrForward `[q (rad, 6), F, M]`, PcrWrench
//! `[q (rad or m, 6), tau (N·m or N, 6)]`). The solvers keep the warm
//! start.

use nalgebra::Vector3;

use super::status;
use super::table::{Model, IN_TAU};
use crate::estimation::wrench::{
    sensed_offset, sensed_values, SensingError, WrenchSensor, SENSED_LEN,
};
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::solver::{
    ForwardSolver, InverseSolver, OutputJacobian, Snapshot, Solution, SolveError, INPUTS, IN_F,
    IN_M, IN_POSE_OR_Q, IN_RPY,
};

/// The solver of one model, with its warm start.
#[derive(Clone)]
pub(crate) enum ModelSolver {
    /// PcrForward.
    Forward(ForwardSolver),
    /// PcrInverse.
    Inverse(InverseSolver),
    /// PcrWrench, with how its last sensing ended.
    Wrench(Box<WrenchSolver>),
}

/// The wrench sensor of PcrWrench and how its last sensing ended.
#[derive(Clone)]
pub(crate) struct WrenchSolver {
    /// The sensor with its warm start.
    pub(crate) sensor: WrenchSensor,
    /// The error of the last sensing, if it failed.
    pub(crate) error: Option<SensingError>,
    /// The sensing values of the last sensing ([`sensed_values`]).
    pub(crate) sensed: [f64; SENSED_LEN],
}

fn vec3(u: &[f64; INPUTS], at: usize) -> Vector3<f64> {
    Vector3::new(u[at], u[at + 1], u[at + 2])
}

impl ModelSolver {
    /// A solver for `model` on `robot`, without a solution yet.
    pub(crate) fn new(model: Model, robot: Robot) -> Self {
        match model {
            Model::Forward => ModelSolver::Forward(ForwardSolver::new(robot)),
            Model::Inverse => ModelSolver::Inverse(InverseSolver::new(robot)),
            Model::Wrench => ModelSolver::Wrench(Box::new(WrenchSolver {
                sensor: WrenchSensor::new(robot),
                error: None,
                sensed: [f64::NAN; SENSED_LEN],
            })),
        }
    }

    /// Solve for the inputs `u` (warm start, continuation on failure);
    /// PcrWrench with the efforts' standard deviations `tau_std`. A failed
    /// sensing is the [`SolveError`] of [`status::sensing_as_solve`]; the
    /// sensing error itself is kept ([`WrenchSolver::error`]).
    pub(crate) fn solve(
        &mut self,
        u: &[f64; INPUTS],
        tau_std: &[f64; LEGS],
    ) -> Result<Solution, SolveError> {
        let wrench = Wrench::new(vec3(u, IN_F), vec3(u, IN_M));
        let sol = match self {
            ModelSolver::Wrench(w) => {
                let q: [f64; LEGS] = std::array::from_fn(|i| u[IN_POSE_OR_Q + i]);
                let tau: [f64; LEGS] = std::array::from_fn(|i| u[IN_TAU + i]);
                let ending = w.sensor.sense(&q, &tau, Some(tau_std)).copied();
                w.sensed = sensed_values(ending.as_ref());
                w.error = ending.err();
                return match ending {
                    Ok(e) => Ok(e.solution),
                    Err(e) => Err(status::sensing_as_solve(&e)),
                };
            }
            ModelSolver::Forward(s) => {
                let q: [f64; LEGS] = std::array::from_fn(|i| u[IN_POSE_OR_Q + i]);
                s.solve(&q, &wrench)?
            }
            ModelSolver::Inverse(s) => {
                let pose = Pose::from_rpy(vec3(u, IN_POSE_OR_Q), vec3(u, IN_RPY));
                s.solve(&pose, &wrench)?
            }
        };
        Ok(*sol)
    }

    /// The solver's warm state as plain data (None before the first solve).
    pub(crate) fn snapshot(&self) -> Option<Snapshot> {
        match self {
            ModelSolver::Forward(s) => s.snapshot(),
            ModelSolver::Inverse(s) => s.snapshot(),
            ModelSolver::Wrench(w) => w.sensor.forward().snapshot(),
        }
    }

    /// Restore a warm state of [`ModelSolver::snapshot`]: the next solve is then
    /// bit-identical to the original solver's.
    pub(crate) fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        match self {
            ModelSolver::Forward(s) => s.restore(snap),
            ModelSolver::Inverse(s) => s.restore(snap),
            ModelSolver::Wrench(w) => w.sensor.forward_solver().restore(snap),
        }
    }

    /// PcrWrench: start the next sensing from the wrench in the sensing
    /// values `sensed` (a restored state's last estimate).
    pub(crate) fn restore_warm_wrench(&mut self, sensed: &[f64; SENSED_LEN]) {
        if let ModelSolver::Wrench(w) = self {
            let at = |name: &str| sensed_offset(name).expect("a sensing output");
            let (f, m) = (at("F"), at("M"));
            let v = |k: usize| Vector3::new(sensed[k], sensed[k + 1], sensed[k + 2]);
            if v(f).iter().chain(v(m).iter()).all(|x| x.is_finite()) {
                w.sensor.set_warm_wrench(Wrench::new(v(f), v(m)));
            }
            w.sensed = *sensed;
        }
    }

    /// PcrWrench: the sensing values of the last sensing and its error.
    pub(crate) fn sensing(&self) -> Option<(&[f64; SENSED_LEN], Option<&SensingError>)> {
        match self {
            ModelSolver::Wrench(w) => Some((&w.sensed, w.error.as_ref())),
            _ => None,
        }
    }

    /// `∂outputs/∂inputs` (motion outputs × 12) at the last converged solution.
    pub(crate) fn jacobian(&self) -> Result<OutputJacobian, SolveError> {
        match self {
            ModelSolver::Forward(s) => s.output_jacobian(),
            ModelSolver::Inverse(s) => s.output_jacobian(),
            // PcrWrench declares no directional derivatives.
            ModelSolver::Wrench(_) => Err(SolveError::NoSolution),
        }
    }
}
