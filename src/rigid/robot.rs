//! The rigid robot and the failures of its computations.

use thiserror::Error;

use crate::model::{ParamError, Robot};

/// Failure of a rigid-model computation.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum RigidError {
    /// The crank-tip circle of `leg` cannot reach its joint: the cosine-law
    /// ratio `|cos(q1 - φ)|` would be `ratio` > 1.
    #[error("rigid leg {leg} cannot reach its joint (cosine ratio {ratio})")]
    Unreachable {
        /// 1-based leg number.
        leg: usize,
        /// Required cosine of the crank angle offset (> 1 means unreachable).
        ratio: f64,
    },
    /// Newton on the loop equations stopped without convergence.
    #[error("rigid FK did not converge: {iterations} iterations, residual {residual:e} m")]
    NotConverged {
        /// Iterations done.
        iterations: u32,
        /// Max-norm of the leg-length residual, m.
        residual: f64,
    },
    /// The 6×6 system (loop Jacobian or force balance) is singular.
    #[error("rigid model is singular at this configuration")]
    Singular,
}

/// The rigid 6-RUS robot: the layout of a [`Robot`] with straight legs.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidRobot {
    pub(super) robot: Robot,
    pub(super) leg_length: f64,
}

impl RigidRobot {
    /// Rigid robot with legs as chords of the stress-free rods
    /// (`L2 = 2 sin(kappa L / 2) / kappa`, of leg 1's rod: the rigid model
    /// has one leg length). Meant for 6-RUS robots ([`Robot::is_rus`]).
    pub fn new(robot: &Robot) -> Self {
        Self {
            leg_length: robot.chord_length(0),
            robot: robot.clone(),
        }
    }

    /// Rigid robot with legs of length `leg_length` (m, > 0).
    pub fn with_leg_length(robot: &Robot, leg_length: f64) -> Result<Self, ParamError> {
        if !leg_length.is_finite() || leg_length <= 0.0 {
            return Err(ParamError::NotPositive {
                name: "L2",
                value: leg_length,
            });
        }
        Ok(Self {
            robot: robot.clone(),
            leg_length,
        })
    }

    /// Leg length `L2`, m.
    pub fn leg_length(&self) -> f64 {
        self.leg_length
    }

    /// The layout this rigid robot uses.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
}
