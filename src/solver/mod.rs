//! The shooting solver of the coupled rods: inverse (pose + wrench → motor
//! angles) and forward (motor angles + wrench → pose) kinetostatics, 42
//! unknowns each, Newton with a line search on a structured Jacobian built
//! from per-leg forward sensitivities.
//!
//! [`InverseSolver`] and [`ForwardSolver`] keep the last converged solution
//! and start the next solve from it (warm start); a failed solve leaves it
//! untouched.

mod accuracy;
mod blocks;
mod bordered;
mod continuation;
mod error;
mod guess;
mod history;
mod leg;
mod newton;
pub mod outputs;
mod predictor;
mod reach;
mod sensitivity;
mod shooting;
mod solution;
mod stability;
mod system;
mod target;
mod two_grid;

pub use accuracy::{Checks, ERROR_TARGET};
pub use error::{FailureKind, SolveError, FAILURES};
pub use leg::LegVars;
pub use outputs::{Output, LEN as OUTPUT_LEN, MOTION_LEN, OUTPUTS};
pub use sensitivity::{
    OutputJacobian, INPUTS, IN_F, IN_M, IN_POSE_OR_Q, IN_RPY, OUT_F_LEG, OUT_P, OUT_Q, OUT_QUAT,
    OUT_Q_U, OUT_RPY, OUT_TAU,
};
pub use solution::{Quality, Solution, CENTERLINE_POINTS};
pub use stability::Stability;
pub use system::{Mode, Unknowns, DIM};

use crate::model::{Pose, Robot, Wrench, LEGS};
use shooting::Shooting;
pub use shooting::Snapshot;
use target::Target;

/// Inverse kinetostatics: platform pose + external wrench → motor angles.
#[derive(Clone)]
pub struct InverseSolver {
    core: Shooting,
}

/// Forward kinetostatics: motor angles + external wrench → platform pose.
#[derive(Clone)]
pub struct ForwardSolver {
    core: Shooting,
}

macro_rules! common_api {
    () => {
        /// The robot being solved.
        pub fn robot(&self) -> &Robot {
            self.core.robot()
        }

        /// The last converged solution, if any.
        pub fn last(&self) -> Option<&Solution> {
            self.core.last()
        }

        /// Which qualities every solve computes (error estimate, stability).
        pub fn checks(&self) -> Checks {
            self.core.checks()
        }

        /// Choose the qualities every solve computes; both are on by
        /// default. With the error estimate off, an automatic grid
        /// (`rod_steps = 0`) stays at its current steps.
        pub fn set_checks(&mut self, checks: Checks) {
            self.core.set_checks(checks)
        }

        /// Runge-Kutta steps per rod of the current grid (an automatic
        /// grid, `rod_steps = 0`, starts at 4 and refines as needed).
        pub fn rod_steps(&self) -> u32 {
            self.core.rod_steps()
        }

        /// Forget the last solution (the next solve is cold).
        pub fn reset(&mut self) {
            self.core.reset()
        }

        /// The warm state as plain, serialisable data (`None` before the
        /// first converged solve). See [`Snapshot`].
        pub fn snapshot(&self) -> Option<Snapshot> {
            self.core.snapshot()
        }

        /// Restore a [`Snapshot`] of a solver of the same problem and robot:
        /// the next solve is then bit-identical to the original's.
        pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), SolveError> {
            self.core.restore(snapshot)
        }

        /// Residual vector (42, mixed units; see the module docs of the
        /// system layout) of `x` under `wrench`.
        pub fn residual(&self, x: &Unknowns, wrench: &Wrench) -> [f64; DIM] {
            self.core.system(wrench).residual(x).into()
        }

        /// Residual and Jacobian (row-major 42×42) of `x` under `wrench`.
        pub fn residual_jacobian(
            &self,
            x: &Unknowns,
            wrench: &Wrench,
        ) -> ([f64; DIM], Vec<[f64; DIM]>) {
            let (r, j) = self.core.system(wrench).residual_jacobian(x);
            let rows = (0..DIM)
                .map(|i| std::array::from_fn(|k| j[(i, k)]))
                .collect();
            (r.into(), rows)
        }

        /// `∂outputs/∂inputs` at the last solution (implicit function
        /// theorem; see [`OutputJacobian`] for the layout).
        pub fn output_jacobian(&self) -> Result<OutputJacobian, SolveError> {
            let sol = self.core.last().ok_or(SolveError::NoSolution)?;
            let wrench = self.last_wrench();
            sensitivity::output_jacobian(&self.core.system(&wrench), &sol.unknowns)
        }
    };
}

impl InverseSolver {
    /// Solver for `robot` with no solution yet.
    pub fn new(robot: Robot) -> Self {
        Self {
            core: Shooting::new(robot, Mode::Inverse),
        }
    }

    /// Solve for `pose` under `wrench`: warm from the last solution (with
    /// continuation on failure), cold if there is none.
    pub fn solve(&mut self, pose: &Pose, wrench: &Wrench) -> Result<&Solution, SolveError> {
        self.core.solve(Target::inverse(*pose, *wrench))
    }

    /// Solve from the rigid-model guess, ignoring the last solution.
    pub fn solve_cold(&mut self, pose: &Pose, wrench: &Wrench) -> Result<&Solution, SolveError> {
        self.core.solve_cold(Target::inverse(*pose, *wrench))
    }

    fn last_wrench(&self) -> Wrench {
        self.core.last_wrench()
    }

    common_api!();
}

impl ForwardSolver {
    /// Solver for `robot` with no solution yet.
    pub fn new(robot: Robot) -> Self {
        Self {
            core: Shooting::new(robot, Mode::Forward),
        }
    }

    /// Solve for motor angles `q` (rad) under `wrench`: warm from the last
    /// solution (with continuation on failure), cold if there is none.
    pub fn solve(&mut self, q: &[f64; LEGS], wrench: &Wrench) -> Result<&Solution, SolveError> {
        self.core.solve(Target::forward(*q, *wrench))
    }

    /// Solve from the rigid-model guess, ignoring the last solution.
    pub fn solve_cold(
        &mut self,
        q: &[f64; LEGS],
        wrench: &Wrench,
    ) -> Result<&Solution, SolveError> {
        self.core.solve_cold(Target::forward(*q, *wrench))
    }

    fn last_wrench(&self) -> Wrench {
        self.core.last_wrench()
    }

    /// [`ForwardSolver::restore`] of a snapshot taken on a robot of the
    /// same legs and joints but other rod or platform parameters (E,
    /// precurvature, lengths, masses): the next solve starts from the
    /// snapshot's configuration and solves this robot's equations.
    pub(crate) fn restore_rebased(&mut self, snapshot: &Snapshot) -> Result<(), SolveError> {
        self.core.restore(snapshot)?;
        self.core.rebase();
        Ok(())
    }

    common_api!();
}

/// Max-norm of the platform force and moment balance of `sol` under `wrench`
/// (N, N·m): `|Σ f_leg + W|` and `|Σ s_i × f_leg_i + p_e × W + M|`.
pub fn equilibrium_error(robot: &Robot, sol: &Solution, wrench: &Wrench) -> (f64, f64) {
    let w = robot.total_force(wrench);
    let mut force = w;
    let mut moment = sol.pose.position.cross(&w) + wrench.moment;
    for i in 0..LEGS {
        let s = robot.joint_world(i, &sol.pose);
        force += sol.f_leg[i];
        moment += s.cross(&sol.f_leg[i]);
    }
    (force.amax(), moment.amax())
}
