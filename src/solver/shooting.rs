//! The stateful shooting solver shared by [`super::InverseSolver`] and
//! [`super::ForwardSolver`]: warm starts, continuation, cold starts.

use super::error::SolveError;
use super::guess;
use super::newton::{self, Factored, Iterate};
use super::solution::Solution;
use super::system::{Mode, System, Unknowns};
use super::target::Target;
use crate::model::{Pose, Robot, Wrench};
use crate::rod::Rod;
use serde::{Deserialize, Serialize};

/// Continuation doublings after a failed walk: up to 2^6 = 64 times the
/// first number of increments.
const MAX_CONTINUATION_DEPTH: u32 = 6;
/// No retry walks in more increments than this (bounds the cost of an
/// unreachable target).
const MAX_INCREMENTS: u32 = 256;

/// Last converged state, the warm start of the next solve.
#[derive(Clone)]
struct Warm {
    target: Target,
    h: Option<Factored>,
    point: Iterate,
    solution: Solution,
}

/// Everything a solver carries from one solve to the next, as plain data
/// (no pointers): restoring it with `restore` makes the next solve
/// bit-identical to the one the original solver would have made. The Newton
/// matrix is stored as the configuration and load it was built at and is
/// rebuilt on restore.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    mode: Mode,
    target: Target,
    point: Iterate,
    solution: Solution,
    jacobian_at: Option<(Unknowns, Wrench)>,
}

/// Solver core: robot, rod and the last converged solution.
#[derive(Clone)]
pub(crate) struct Shooting {
    robot: Robot,
    rod: Rod,
    jacobian_rod: Rod,
    mode: Mode,
    warm: Option<Warm>,
}

impl Shooting {
    pub fn new(robot: Robot, mode: Mode) -> Self {
        let rod = Rod::of_robot(&robot);
        Self {
            jacobian_rod: rod.with_steps(jacobian_steps(robot.params().rod_steps)),
            rod,
            robot,
            mode,
            warm: None,
        }
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    pub fn last(&self) -> Option<&Solution> {
        self.warm.as_ref().map(|w| &w.solution)
    }

    pub fn reset(&mut self) {
        self.warm = None;
    }

    /// The warm state as plain data (`None` before the first solve).
    pub fn snapshot(&self) -> Option<Snapshot> {
        self.warm.as_ref().map(|w| Snapshot {
            mode: self.mode,
            target: w.target,
            point: w.point,
            solution: w.solution,
            jacobian_at: w.h.as_ref().map(|h| (h.at, h.wrench)),
        })
    }

    /// Restore a [`Snapshot`] taken from a solver of the same problem and
    /// robot; a snapshot of the other problem is refused.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        if snap.mode != self.mode {
            return Err(SolveError::WrongSnapshot);
        }
        let h = match &snap.jacobian_at {
            Some((at, wrench)) => Some(
                newton::factor(&self.system(wrench), at)
                    .ok_or(SolveError::Singular { iteration: 0 })?,
            ),
            None => None,
        };
        self.warm = Some(Warm {
            target: snap.target,
            h,
            point: snap.point,
            solution: snap.solution,
        });
        Ok(())
    }

    pub(crate) fn system(&self, wrench: &Wrench) -> System<'_> {
        System {
            robot: &self.robot,
            rod: &self.rod,
            jacobian_rod: &self.jacobian_rod,
            mode: self.mode,
            wrench: *wrench,
        }
    }

    /// Newton from `from` (a converged point of other inputs) towards
    /// `target`: the first residual comes from `from`'s rod tips.
    fn newton(
        &self,
        from: &Iterate,
        target: &Target,
        h: &mut Option<Factored>,
    ) -> Result<newton::Converged, SolveError> {
        let p = self.robot.params();
        let sys = self.system(target.wrench());
        let x = target.apply_to(&from.x);
        let tips = sys.shifted_tips(&from.x, &from.tips, &x);
        let start = Iterate {
            r: sys.residual_from_tips(&x, &tips),
            x,
            tips,
        };
        newton::solve(&sys, start, p.tolerance, p.max_iterations, h)
    }

    fn commit(&mut self, c: newton::Converged, target: Target, h: Option<Factored>) -> &Solution {
        let solution = Solution::new(&self.robot, &c.point.x, c.iterations, c.residual);
        &self
            .warm
            .insert(Warm {
                target,
                h,
                point: c.point,
                solution,
            })
            .solution
    }

    /// Warm solve from the last solution. An input jump larger than a safe
    /// step ([`Target::substeps_to`]) is walked in that many increments, so
    /// the solution stays on its branch; on failure the walk is retried with
    /// 2, 4, … times as many increments ([`MAX_CONTINUATION_DEPTH`]
    /// doublings, at most [`MAX_INCREMENTS`]); if no walk arrives, a cold
    /// solve. Without a last solution, a cold solve.
    pub fn solve(&mut self, target: Target) -> Result<&Solution, SolveError> {
        target.validate()?;
        if self.warm.is_none() {
            return self.solve_cold(target);
        }
        let first = match self.solve_warm(&target) {
            Ok(()) => return self.last().ok_or(SolveError::NoSolution),
            Err(e) => e,
        };
        // The last solution may lie on a branch that does not reach the
        // target (say, after a jump to a crank pointing down): try afresh.
        let saved = self.warm.take();
        if self.solve_cold(target).is_err() {
            self.warm = saved;
            return Err(first);
        }
        self.last().ok_or(SolveError::NoSolution)
    }

    /// The walks of [`Shooting::solve`] from the last solution (which must
    /// exist), without the cold fallback.
    fn solve_warm(&mut self, target: &Target) -> Result<(), SolveError> {
        let Some(warm) = self.warm.clone() else {
            return Err(SolveError::NoSolution);
        };
        let n0 = warm.target.substeps_to(target);
        let mut first = None;
        for depth in 0..=MAX_CONTINUATION_DEPTH {
            let n = n0.saturating_mul(1 << depth);
            if depth > 0 && n > MAX_INCREMENTS {
                break;
            }
            let mut h = if depth == 0 { warm.h.clone() } else { None };
            match self.walk(&warm, target, n, &mut h) {
                Ok(c) => {
                    self.commit(c, *target, h);
                    return Ok(());
                }
                Err(e) => {
                    first.get_or_insert(e);
                }
            }
        }
        Err(first.unwrap_or(SolveError::NoSolution))
    }

    /// Walk from `warm` to `target` in `n` equal increments of the inputs.
    fn walk(
        &self,
        warm: &Warm,
        target: &Target,
        n: u32,
        h: &mut Option<Factored>,
    ) -> Result<newton::Converged, SolveError> {
        let mut point = warm.point;
        let mut iterations = 0;
        for k in 1..=n {
            let tk = if k == n {
                *target
            } else {
                warm.target.lerp(target, f64::from(k) / f64::from(n))
            };
            let c = self.newton(&point, &tk, h)?;
            iterations += c.iterations;
            if k == n {
                return Ok(newton::Converged { iterations, ..c });
            }
            point = c.point;
        }
        unreachable!("n >= 1 increments")
    }

    /// Solve from the rigid-model guess, ignoring the last solution; where
    /// that guess does not exist or does not converge, by continuation from
    /// the unloaded home configuration.
    pub fn solve_cold(&mut self, target: Target) -> Result<&Solution, SolveError> {
        target.validate()?;
        let guess = match &target {
            Target {
                mode: Mode::Inverse,
                pose,
                wrench,
                ..
            } => guess::at_pose(&self.robot, pose, wrench),
            Target { q, wrench, .. } => guess::at_motor_angles(&self.robot, q, wrench),
        };
        let first = match guess {
            Ok(x0) => {
                let start = Iterate::at(&self.system(target.wrench()), x0);
                let mut h = None;
                match self.newton(&start, &target, &mut h) {
                    Ok(c) => return Ok(self.commit(c, target, h)),
                    Err(e) => e,
                }
            }
            Err(e) => SolveError::NoInitialGuess(e),
        };
        self.cold_by_continuation(target).ok_or(first)
    }

    /// Fallback of a cold solve: reach the target from the unloaded home
    /// configuration by continuation.
    fn cold_by_continuation(&mut self, target: Target) -> Option<&Solution> {
        let home_pose = Pose::home();
        let wrench = Wrench::default();
        let home_ik = Target::inverse(home_pose, wrench);
        let x_home = guess::at_pose(&self.robot, &home_pose, &wrench).ok()?;
        let ik = Shooting::new(self.robot.clone(), Mode::Inverse);
        let c = ik
            .newton(
                &Iterate::at(&ik.system(&wrench), x_home),
                &home_ik,
                &mut None,
            )
            .ok()?;
        let start = match self.mode {
            Mode::Inverse => home_ik,
            Mode::Forward => Target::forward(c.point.x.motor_angles(), wrench),
        };
        let saved = self.warm.take();
        self.warm = Some(Warm {
            target: start,
            h: None,
            solution: Solution::new(&self.robot, &c.point.x, c.iterations, c.residual),
            point: c.point,
        });
        if self.solve_warm(&target).is_err() {
            self.warm = saved;
            return None;
        }
        self.last()
    }
}

impl Shooting {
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
