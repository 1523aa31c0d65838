//! The solves: a warm walk from the last solution or a start from the
//! solution history, continuation where the walk fails, and the cold
//! solves from the rigid-model guess or the home configuration.

use super::commit::Arrival;
use super::kept::KeptBlocks;
use super::state::{Shooting, Warm, QUICK_ITERATIONS};
use crate::model::Wrench;
use crate::solver::continuation;
use crate::solver::error::SolveError;
use crate::solver::guess;
use crate::solver::history::History;
use crate::solver::newton::{self, Factored, Iterate};
use crate::solver::reach;
use crate::solver::solution::{Quality, Solution};
use crate::solver::system::{Mode, Unknowns};
use crate::solver::target::Target;
use crate::solver::two_grid::{self, Track};

/// A joint angle that moves by more than this (rad) within one Newton
/// solve of a walk increment has jumped to another branch.
const JUMP_ANGLE: f64 = 0.5;

impl Shooting {
    /// Newton from `from` (a converged point of other inputs) towards
    /// `target`: the first residual comes from `from`'s rod tips.
    pub(super) fn newton(
        &self,
        from: &Iterate,
        target: &Target,
        h: &mut Option<Factored>,
        max_iterations: u32,
        track: &mut Track,
    ) -> Result<newton::Converged, SolveError> {
        let p = self.robot.settings();
        let sys = self.system(target.wrench());
        let x = target.apply_to(&from.x);
        let tips = sys.shifted_tips(&from.x, &from.tips, &x);
        let start = Iterate {
            r: sys.residual_from_tips(&x, &tips),
            x,
            tips,
        };
        let max = max_iterations.min(p.max_iterations);
        two_grid::solve(&sys, track, start, self.aim().tolerance, max, h)
    }

    /// Warm solve from the last solution. An input jump larger than a safe
    /// step ([`Target::substeps_to`]) is walked in that many increments, so
    /// the solution stays on its branch; if that walk fails, the solution
    /// curve is followed by pseudo-arclength continuation
    /// ([`continuation::follow`]), which either arrives, or proves the
    /// inputs unreachable along the branch (a fold, [`SolveError::Fold`]).
    /// After a fold, only the rigid-model guess is tried afresh; after any
    /// other failure, a full cold solve. Without a last solution, a cold
    /// solve. A pose no rod can span fails at once
    /// ([`SolveError::OutOfReach`]).
    pub fn solve(&mut self, target: Target) -> Result<&Solution, SolveError> {
        target.validate()?;
        self.check_reach(&target)?;
        if self.warm.is_none() {
            return self.solve_cold_marked(target, false, true);
        }
        let first = match self.solve_warm(&target, false) {
            Ok(()) => return self.last().ok_or(SolveError::NoSolution),
            Err(e) => e,
        };
        // The last solution may lie on a branch that does not reach the
        // target (say, after a jump to a crank pointing down): try afresh.
        let by_continuation = !matches!(first, SolveError::Fold { .. });
        let saved = self.warm.take();
        if self
            .solve_cold_marked(target, true, by_continuation)
            .is_err()
        {
            self.warm = saved;
            return Err(first);
        }
        self.last().ok_or(SolveError::NoSolution)
    }

    /// A pose beyond every rod's reach ([`reach::check_pose`]) is refused
    /// before any solve.
    fn check_reach(&self, target: &Target) -> Result<(), SolveError> {
        match target.mode {
            Mode::Inverse => reach::check_pose(&self.robot, &target.pose),
            Mode::Forward => Ok(()),
        }
    }

    /// The walks of [`Shooting::solve`] from the last solution (which must
    /// exist), without the cold fallback.
    fn solve_warm(&mut self, target: &Target, mark_branch: bool) -> Result<(), SolveError> {
        // The warm state stays in place (it holds a 14 KB factorisation);
        // a solve that arrives overwrites it, one that fails leaves it
        // without its matrix and blocks.
        let Some(warm) = self.warm.as_mut() else {
            return Err(SolveError::NoSolution);
        };
        let mut h = warm.h.take();
        let mut track = warm.track;
        let warm = self.warm.as_ref().ok_or(SolveError::NoSolution)?;
        let n0 = warm.target.substeps_to(target);
        let from_history = !two_grid::serves(&self.system(target.wrench()), &warm.point.x);
        let extrapolated = match n0 == 1 && from_history {
            true => self.solve_from_history(warm, target, &mut h),
            false => None,
        };
        let walked = match extrapolated {
            Some(c) => {
                // The two-grid iteration did not run: its miss and the
                // defect's slope are of an older solve.
                track.miss = None;
                if let Some(d) = track.defect.as_mut() {
                    d.slope = None;
                }
                let jumped = joint_jump(&warm.point.x, &c.point.x) > JUMP_ANGLE;
                Ok((c, jumped))
            }
            None => self.walk(warm, target, n0, &mut h, &mut track),
        };
        if let Ok((c, jumped)) = walked {
            let kept = self.warm.as_mut().map(|w| std::mem::take(&mut w.kept));
            let arrival = Arrival::Warm {
                kept: kept.unwrap_or_default(),
                from_history,
            };
            if self
                .commit(c, *target, h, jumped || mark_branch, track, arrival)
                .is_ok()
            {
                return Ok(());
            }
        }
        let warm = self.warm.as_ref().ok_or(SolveError::NoSolution)?;
        let settings = continuation::Settings {
            tol: self.aim().tolerance,
            first_dt: 1.0 / f64::from(n0),
        };
        let followed = continuation::follow(
            |tg| self.system(tg.wrench()),
            &warm.target,
            target,
            &warm.point,
            &settings,
            joint_jump,
            JUMP_ANGLE,
        );
        followed.and_then(|(c, jumped)| {
            self.commit(
                c,
                *target,
                None,
                jumped || mark_branch,
                Track::default(),
                Arrival::Warm {
                    kept: KeptBlocks::default(),
                    from_history,
                },
            )
            .map(|_| ())
        })
    }

    /// Newton on the full grid from the start that the last solutions on
    /// the branch extrapolate to `target` ([`History::start`]), if they do
    /// and it converges within [`QUICK_ITERATIONS`]: along an
    /// equally spaced path one evaluation of the residual at the start and
    /// one after a chord step. Taken only where a two-grid solve does not
    /// serve at the last solution ([`two_grid::serves`]): where it does, it
    /// costs less, its first evaluation on half the grid.
    fn solve_from_history(
        &self,
        warm: &Warm,
        target: &Target,
        h: &mut Option<Factored>,
    ) -> Option<newton::Converged> {
        let sys = self.system(target.wrench());
        let x = warm.history.start(&sys, target)?;
        let tol = self.aim().tolerance;
        newton::solve(&sys, Iterate::at(&sys, x), tol, QUICK_ITERATIONS, h).ok()
    }

    /// Walk from `warm` to `target` in `n` equal increments of the inputs;
    /// also says whether a joint angle jumped by more than [`JUMP_ANGLE`]
    /// within one increment (a change of branch). Each increment updates
    /// the grid defect and the first step's miss in `track`.
    fn walk(
        &self,
        warm: &Warm,
        target: &Target,
        n: u32,
        h: &mut Option<Factored>,
        track: &mut Track,
    ) -> Result<(newton::Converged, bool), SolveError> {
        let mut point = warm.point;
        let mut iterations = 0;
        let mut jumped = false;
        for k in 1..=n {
            let tk = if k == n {
                *target
            } else {
                warm.target.lerp(target, f64::from(k) / f64::from(n))
            };
            let c = self.newton(&point, &tk, h, QUICK_ITERATIONS, track)?;
            iterations += c.iterations;
            jumped |= joint_jump(&point.x, &c.point.x) > JUMP_ANGLE;
            if k == n {
                return Ok((newton::Converged { iterations, ..c }, jumped));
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
        self.check_reach(&target)?;
        self.solve_cold_marked(target, false, true)
    }

    /// [`Shooting::solve_cold`]; `branch_changed` marks the result as a
    /// restart that did not continue the previous solution;
    /// `by_continuation` allows the fallback from the home configuration.
    fn solve_cold_marked(
        &mut self,
        target: Target,
        branch_changed: bool,
        by_continuation: bool,
    ) -> Result<&Solution, SolveError> {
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
                let max = if by_continuation {
                    u32::MAX
                } else {
                    QUICK_ITERATIONS
                };
                match self.newton(&start, &target, &mut h, max, &mut Track::default()) {
                    Ok(c) => {
                        return self.commit(
                            c,
                            target,
                            h,
                            branch_changed,
                            Track::default(),
                            Arrival::Cold,
                        )
                    }
                    Err(e) => e,
                }
            }
            Err(e) => SolveError::NoInitialGuess(e),
        };
        if !by_continuation {
            return Err(first);
        }
        self.cold_by_continuation(target, branch_changed)
            .ok_or(first)
    }

    /// Fallback of a cold solve: reach the target from the unloaded home
    /// configuration by continuation.
    fn cold_by_continuation(&mut self, target: Target, branch_changed: bool) -> Option<&Solution> {
        let home_pose = self.robot.home();
        let wrench = Wrench::default();
        let home_ik = Target::inverse(home_pose, wrench);
        let x_home = guess::at_pose(&self.robot, &home_pose, &wrench).ok()?;
        let mut ik = Shooting::new(self.robot.clone(), Mode::Inverse);
        ik.set_rod_steps(self.rod_steps());
        let c = ik
            .newton(
                &Iterate::at(&ik.system(&wrench), x_home),
                &home_ik,
                &mut None,
                u32::MAX,
                &mut Track::default(),
            )
            .ok()?;
        let start = match self.mode {
            Mode::Inverse => home_ik,
            Mode::Forward => Target::forward(c.point.x.motor_angles(), wrench),
        };
        let saved = self.warm.take();
        let quality = Quality {
            error_estimate: f64::NAN,
            rod_steps: self.rod_steps(),
            branch_changed,
            stability: None,
        };
        self.warm = Some(Warm {
            target: start,
            h: None,
            solution: Solution::new(&self.robot, &c.point.x, c.iterations, c.residual, quality),
            point: c.point,
            track: Track::default(),
            kept: KeptBlocks::default(),
            history: History::default(),
        });
        if self.solve_warm(&target, branch_changed).is_err() {
            self.warm = saved;
            return None;
        }
        self.last()
    }
}

/// Largest change of a joint angle (`q1`, `q2`, `q3`, rad) between `a` and `b`.
fn joint_jump(a: &Unknowns, b: &Unknowns) -> f64 {
    a.legs
        .iter()
        .zip(&b.legs)
        .map(|(u, v)| {
            (u.q1 - v.q1)
                .abs()
                .max((u.q2 - v.q2).abs())
                .max((u.q3 - v.q3).abs())
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot, RobotParams};
    use crate::solver::accuracy::Checks;
    use nalgebra::Vector3;

    /// Along a path of equal steps, a warm solve (checks on or off)
    /// predicts its first step from the misses of the last solves: one
    /// evaluation on half the grid and one on the full grid. Its answers
    /// are those of cold solves, which do not predict, within 1e-9 rad.
    #[test]
    fn warm_solves_along_a_path_take_a_predicted_first_step() {
        let checks_off = Checks::NONE;
        for checks in [Checks::default(), checks_off] {
            walk_with_predicted_first_steps(checks);
        }
    }

    fn walk_with_predicted_first_steps(checks: Checks) {
        let robot = Robot::new(RobotParams::default()).expect("default robot");
        let mut warm = Shooting::new(robot.clone(), Mode::Inverse);
        warm.set_checks(checks);
        let mut cold = Shooting::new(robot, Mode::Inverse);
        for k in 0..16 {
            let s = f64::from(k) * 0.003;
            let pose = Pose::from_rpy(
                Vector3::new(0.1 + s, 0.05 - 0.5 * s, 0.45 + 0.3 * s),
                Vector3::new(0.0, 0.0, 0.5 * s),
            );
            let target = Target::inverse(pose, Wrench::default());
            let a = *warm.solve(target).expect("warm IK");
            let b = cold.solve_cold(target).expect("cold IK");
            let dq =
                a.q.iter()
                    .zip(&b.q)
                    .map(|(u, v)| (u - v).abs())
                    .fold(0.0, f64::max);
            assert!(
                dq <= 1e-9,
                "{checks:?}, sample {k}: motor angles {dq:e} apart"
            );
            let miss = warm.warm.as_ref().and_then(|w| w.track.miss);
            // The matrix is extrapolated from the third solve on, which
            // records the first miss; the next solve predicts from one miss,
            // the one after from two. With the checks off the cold first
            // answer takes no blocks, and the warm ones take them at every
            // third solve after the first two: the matrices' lag repeats
            // with that period from the sixth solve on, and the seven misses
            // its prediction needs are there from the fourteenth.
            let predicting = if checks.stability { 4 } else { 13 };
            if k >= predicting {
                let m = miss.is_some_and(|m| m.before[0].is_some());
                assert!(m, "{checks:?}, sample {k}: no miss before");
                assert_eq!(a.iterations, 2, "{checks:?}, sample {k}");
            }
        }
    }
}
