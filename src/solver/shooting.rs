//! The stateful shooting solver shared by [`super::InverseSolver`] and
//! [`super::ForwardSolver`]: warm starts, continuation, cold starts.

use super::error::SolveError;
use super::guess;
use super::newton::{self, InverseJacobian};
use super::solution::Solution;
use super::system::{Mode, System, Unknowns};
use super::target::Target;
use crate::model::{Pose, Robot, Wrench};
use crate::rod::Rod;

/// Deepest continuation: the input jump is split into up to 2^6 = 64 steps.
const MAX_CONTINUATION_DEPTH: u32 = 6;

/// Last converged state, the warm start of the next solve.
#[derive(Clone)]
struct Warm {
    target: Target,
    h: Option<InverseJacobian>,
    solution: Solution,
}

/// Solver core: robot, rod and the last converged solution.
#[derive(Clone)]
pub(crate) struct Shooting {
    robot: Robot,
    rod: Rod,
    mode: Mode,
    warm: Option<Warm>,
}

impl Shooting {
    pub fn new(robot: Robot, mode: Mode) -> Self {
        Self {
            rod: Rod::of_robot(&robot),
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

    pub(crate) fn system(&self, wrench: &Wrench) -> System<'_> {
        System {
            robot: &self.robot,
            rod: &self.rod,
            mode: self.mode,
            wrench: *wrench,
        }
    }

    fn newton(
        &self,
        x0: &Unknowns,
        target: &Target,
        lu: &mut Option<InverseJacobian>,
    ) -> Result<newton::Converged, SolveError> {
        let p = self.robot.params();
        let sys = self.system(target.wrench());
        newton::solve(
            &sys,
            target.apply_to(x0),
            None,
            p.tolerance,
            p.max_iterations,
            lu,
        )
    }

    fn commit(
        &mut self,
        c: newton::Converged,
        target: Target,
        lu: Option<InverseJacobian>,
    ) -> &Solution {
        let solution = Solution::new(&self.robot, &c.x, c.iterations, c.residual);
        &self
            .warm
            .insert(Warm {
                target,
                h: lu,
                solution,
            })
            .solution
    }

    /// Warm solve from the last solution; on failure, continuation from the
    /// last converged inputs; without a last solution, a cold solve.
    pub fn solve(&mut self, target: Target) -> Result<&Solution, SolveError> {
        target.validate()?;
        let Some(warm) = self.warm.clone() else {
            return self.solve_cold(target);
        };
        let mut lu = warm.h.clone();
        let first = match self.newton(&warm.solution.unknowns, &target, &mut lu) {
            Ok(c) => return Ok(self.commit(c, target, lu)),
            Err(e) => e,
        };
        let mut iterations = 0;
        for depth in 1..=MAX_CONTINUATION_DEPTH {
            let n = 1u32 << depth;
            let mut x = warm.solution.unknowns;
            let mut lu = warm.h.clone();
            let mut last = None;
            for k in 1..=n {
                let tk = warm.target.lerp(&target, f64::from(k) / f64::from(n));
                match self.newton(&x, &tk, &mut lu) {
                    Ok(c) => {
                        iterations += c.iterations;
                        x = c.x;
                        last = Some(c);
                    }
                    Err(_) => {
                        last = None;
                        break;
                    }
                }
            }
            if let Some(mut c) = last {
                c.iterations = iterations;
                return Ok(self.commit(c, target, lu));
            }
        }
        Err(first)
    }

    /// Solve from the rigid-model guess, ignoring the last solution.
    pub fn solve_cold(&mut self, target: Target) -> Result<&Solution, SolveError> {
        target.validate()?;
        let x0 = match &target {
            Target::Inverse { pose, wrench } => guess::at_pose(&self.robot, pose, wrench)?,
            Target::Forward { q, wrench } => guess::at_motor_angles(&self.robot, q, wrench)?,
        };
        let mut lu = None;
        match self.newton(&x0, &target, &mut lu) {
            Ok(c) => Ok(self.commit(c, target, lu)),
            Err(e) => self.cold_by_continuation(target).ok_or(e),
        }
    }

    /// Fallback of a cold solve: reach the target from the unloaded home
    /// configuration by continuation.
    fn cold_by_continuation(&mut self, target: Target) -> Option<&Solution> {
        let home_pose = Pose::home();
        let wrench = Wrench::default();
        let home_ik = Target::Inverse {
            pose: home_pose,
            wrench,
        };
        let x_home = guess::at_pose(&self.robot, &home_pose, &wrench).ok()?;
        let ik = Shooting::new(self.robot.clone(), Mode::Inverse);
        let mut lu = None;
        let c = ik.newton(&x_home, &home_ik, &mut lu).ok()?;
        let start = match self.mode {
            Mode::Inverse => home_ik,
            Mode::Forward => Target::Forward {
                q: c.x.motor_angles(),
                wrench,
            },
        };
        let saved = self.warm.take();
        self.warm = Some(Warm {
            target: start,
            h: None,
            solution: Solution::new(&self.robot, &c.x, c.iterations, c.residual),
        });
        if self.solve(target).is_err() {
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
