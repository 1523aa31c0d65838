//! The solver's state: the robot and its rods, the checks every solve
//! makes, and the warm start that the last answer leaves.

use super::kept::KeptBlocks;
use crate::model::{Robot, Wrench, LEGS};
use crate::rod::Rods;
use crate::solver::accuracy::{Aim, Checks};
use crate::solver::history::History;
use crate::solver::newton::{Factored, Iterate};
use crate::solver::solution::Solution;
use crate::solver::stability;
use crate::solver::system::{Mode, System};
use crate::solver::target::Target;
use crate::solver::two_grid::Track;

/// Newton iterations of a walk increment and of a quick cold retry: a
/// good start converges in 3 to 5; one that needs more than 8 hands over to
/// continuation (or, for the retry, fails) rather than wander.
pub(super) const QUICK_ITERATIONS: u32 = 8;

/// Last converged state, the warm start of the next solve.
#[derive(Clone)]
pub(super) struct Warm {
    /// The inputs it solves.
    pub(super) target: Target,
    /// The factored Newton matrix the next solve starts with, if any.
    pub(super) h: Option<Factored>,
    /// The converged unknowns, with their rod tips and residual.
    pub(super) point: Iterate,
    /// The answer as the solver returned it.
    pub(super) solution: Solution,
    /// Grid defect at `point` and the last first step's miss, for the next
    /// two-grid warm solve ([`two_grid`](crate::solver::two_grid)).
    pub(super) track: Track,
    /// The Newton matrix's blocks at the last solutions that took them.
    pub(super) kept: KeptBlocks,
    /// The last solutions on this branch, for an extrapolated start.
    pub(super) history: History,
}

/// Solver core: robot, rod and the last converged solution.
#[derive(Clone)]
pub(crate) struct Shooting {
    pub(super) robot: Robot,
    /// The rods on the residual's grid (the current grid).
    pub(super) rod: Rods,
    /// The coarser rods that build the Newton matrix ([`jacobian_steps`]).
    pub(super) jacobian_rod: Rods,
    /// Coarser rods of the stability test and `K`.
    pub(super) stability_rod: Rods,
    /// Jacobi determinant sign of each stable rod.
    pub(super) stable_sign: [f64; LEGS],
    /// The problem solved: forward or inverse.
    pub(super) mode: Mode,
    /// Which qualities every solve computes.
    pub(super) checks: Checks,
    /// The last answer's warm start (none before the first solve, after a
    /// reset, and after a failed solve that had none).
    pub(super) warm: Option<Warm>,
}

impl Shooting {
    /// A solver of `mode` for `robot`, with the default checks, on the
    /// robot's start grid, with no warm start.
    pub fn new(robot: Robot, mode: Mode) -> Self {
        let steps = robot.initial_rod_steps();
        let rod = Rods::of_robot(&robot).with_steps(steps);
        Self {
            jacobian_rod: rod.with_steps(jacobian_steps(steps)),
            stability_rod: rod.with_steps(stability::stability_steps(steps)),
            stable_sign: stability::reference_signs(&robot, &rod),
            rod,
            robot,
            mode,
            checks: Checks::default(),
            warm: None,
        }
    }

    /// Which qualities every solve computes.
    pub fn checks(&self) -> Checks {
        self.checks
    }

    /// Choose the qualities every solve computes.
    pub fn set_checks(&mut self, checks: Checks) {
        self.checks = checks;
    }

    /// Runge-Kutta steps per rod of the current grid.
    pub fn rod_steps(&self) -> u32 {
        self.rod.steps()
    }

    /// Move to a grid of `steps` Runge-Kutta steps per rod (with the
    /// Newton matrix's and the stability test's grids that follow from it).
    pub(super) fn set_rod_steps(&mut self, steps: u32) {
        self.rod = self.rod.with_steps(steps);
        self.jacobian_rod = self.rod.with_steps(jacobian_steps(steps));
        self.stability_rod = self.rod.with_steps(stability::stability_steps(steps));
    }

    /// The robot solved.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The last answer, if any.
    pub fn last(&self) -> Option<&Solution> {
        self.warm.as_ref().map(|w| &w.solution)
    }

    /// Forget the warm start: the next solve is cold.
    pub fn reset(&mut self) {
        self.warm = None;
    }

    /// The shooting system of this solver's robot, grids and problem under
    /// `wrench` (on the platform at its origin, world frame).
    pub(crate) fn system(&self, wrench: &Wrench) -> System<'_> {
        System {
            robot: &self.robot,
            rod: &self.rod,
            jacobian_rod: &self.jacobian_rod,
            mode: self.mode,
            wrench: *wrench,
        }
    }

    /// What every solve aims at ([`Aim::of`] the robot's solver settings).
    pub(super) fn aim(&self) -> Aim {
        Aim::of(self.robot.settings())
    }

    /// Wrench of the last converged solve (zero if none).
    pub fn last_wrench(&self) -> Wrench {
        self.warm
            .as_ref()
            .map_or(Wrench::default(), |w| *w.target.wrench())
    }
}

/// Steps of the coarser rod that builds the Newton matrix: a quarter of the
/// residual's grid (at least 1). At the default (4 steps → 1) its Jacobian
/// is accurate to about 1e-4 relative: that costs no Newton iterations and
/// saves three quarters of the sensitivity work.
fn jacobian_steps(rod_steps: u32) -> u32 {
    (rod_steps / 4).max(1)
}
