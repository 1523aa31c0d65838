//! The checks of a converged point: the stability test, the error
//! estimate, an automatic grid refined until the estimate meets its bound
//! (and coarsened again after), and Newton taken on to a requested
//! accuracy.

use super::state::{Shooting, QUICK_ITERATIONS};
use crate::model::Wrench;
use crate::solver::accuracy::{self, Compared, HalfGrid};
use crate::solver::blocks::Blocks;
use crate::solver::error::SolveError;
use crate::solver::leg::Legs;
use crate::solver::newton::{self, Factored, Iterate};
use crate::solver::stability;
use crate::solver::system::{Mode, System, Tips, Unknowns};
use crate::solver::target::Target;
use crate::solver::two_grid::{GridDefect, Track};

/// Most rod steps an automatic grid refines to.
const AUTO_MAX_STEPS: u32 = 1024;

/// With a requested accuracy, the most times a solve goes on with Newton
/// at a tighter tolerance to bring the solver's part of its estimate
/// within its bound (once is the rule: the part scales with the residual).
const MAX_POLISH: u32 = 2;

/// A converged point with what its checks found ([`Shooting::qualify`]).
pub(super) struct Qualified {
    /// The point, on the grid its error estimate was met on.
    pub(super) c: newton::Converged,
    /// The stability test's verdict, if it ran.
    pub(super) stability: Option<stability::Stability>,
    /// The error estimate, if it was computed.
    pub(super) error_estimate: Option<accuracy::Estimate>,
    /// What the stability test's sensitivities give the other checks and
    /// the next solve, if it ran.
    pub(super) tested: Option<Tested>,
    /// The point's rod tips on half the grid, if they were integrated.
    pub(super) half_tips: Option<Tips>,
}

/// The stability test's sensitivities at a converged point, as the error
/// estimate and the next solve's matrix take them.
pub(super) struct Tested {
    /// The Newton matrix's blocks of this solver's problem
    /// ([`Shooting::mode_blocks`]).
    pub(super) blocks: Box<Blocks>,
    /// The rod tips.
    pub(super) tips: Tips,
    /// Rod steps of the grid they are integrated on.
    pub(super) steps: u32,
}

impl Shooting {
    /// The checks of a converged point `c` of `target`: the stability test
    /// and the error estimate as [`Shooting::checks`] asks (the estimate
    /// always with a requested accuracy), on an automatic grid refined (and
    /// `c` solved again on it) until the estimate's discretisation part
    /// meets its bound ([`Aim::discretisation`](accuracy::Aim::discretisation)) or the grid has
    /// [`AUTO_MAX_STEPS`]; with a requested accuracy, `c` is then taken on
    /// by Newton to a tighter tolerance where the solver's part exceeds its
    /// bound ([`Aim::polish_tolerance`](accuracy::Aim::polish_tolerance), at most [`MAX_POLISH`] times).
    /// `defect` is the grid defect that the two-grid iteration took, if
    /// any; `h` the Newton matrix (rebuilt on a refined grid).
    pub(super) fn qualify(
        &mut self,
        mut c: newton::Converged,
        target: &Target,
        h: &mut Option<Factored>,
        defect: Option<&GridDefect>,
    ) -> Result<Qualified, SolveError> {
        let wrench = *target.wrench();
        let aim = self.aim();
        let mut polished = 0;
        loop {
            // A requested accuracy needs the estimate, whatever the checks.
            let estimate = self.checks.error_estimate || aim.solver.is_some();
            // Whether half the grid resolves the rods, for the stability
            // test's grid and the error estimate's comparison.
            let resolved = (self.checks.stability || estimate)
                && accuracy::half_grid_within(
                    &self.system(&wrench),
                    &c.point.x,
                    accuracy::RESOLVED_BENDING,
                );
            let (stability, tested) = match self.checks.stability {
                true => {
                    let (st, found) = self.stability(&wrench, &c.point.x, resolved);
                    let x = &c.point.x;
                    let tested = Tested {
                        tips: found.legs.map(|(tip, _)| tip),
                        blocks: self.mode_blocks(found.forward_blocks, &found.legs, x, &wrench),
                        steps: found.steps,
                    };
                    (Some(st), Some(tested))
                }
                false => (None, None),
            };
            let mut q = Qualified {
                c,
                stability,
                error_estimate: None,
                tested,
                half_tips: None,
            };
            let auto = self.robot.settings().rod_steps == 0;
            // Without the estimate, an automatic grid keeps the rods
            // resolved.
            if !estimate {
                let steps = match auto {
                    true => self.resolving_steps(&wrench, &q.c.point.x),
                    false => self.rod_steps(),
                };
                if steps > self.rod_steps() {
                    c = self.solve_on(q.c, target, steps, h)?;
                    continue;
                }
                return Ok(q);
            }
            let (est, half_tips) = self.estimate_at(&q, &wrench, h, defect, resolved);
            // Only the discretisation part is the grid's to fix; the part
            // left by the solver's residual is reported, or with a requested
            // accuracy taken down by more Newton iterations.
            if auto && est.discretisation > aim.discretisation && self.rod_steps() < AUTO_MAX_STEPS
            {
                let steps = accuracy::refined_steps(
                    self.rod_steps(),
                    est.discretisation,
                    AUTO_MAX_STEPS,
                    aim.discretisation,
                );
                c = self.solve_on(q.c, target, steps, h)?;
                continue;
            }
            let polish = aim.polish_tolerance(&est, q.c.residual);
            if let Some(more) = polish
                .filter(|_| polished < MAX_POLISH)
                .and_then(|tol| self.polish(&q.c, &wrench, tol, h))
            {
                polished += 1;
                c = more;
                continue;
            }
            q.error_estimate = Some(est);
            q.half_tips = half_tips;
            return Ok(q);
        }
    }

    /// `c` taken on by Newton on its grid to the residual tolerance `tol`;
    /// None where rounding stops it first (the estimate then says so).
    fn polish(
        &self,
        c: &newton::Converged,
        wrench: &Wrench,
        tol: f64,
        h: &mut Option<Factored>,
    ) -> Option<newton::Converged> {
        let sys = self.system(wrench);
        let more = newton::solve(&sys, c.point, tol, QUICK_ITERATIONS, h).ok()?;
        Some(newton::Converged {
            iterations: c.iterations + more.iterations,
            ..more
        })
    }

    /// The error estimate of the qualified point `q` and the rod tips on
    /// half the grid it integrated (if any): those of the stability test
    /// where its grid is half the grid; else the grid defect `defect` where
    /// the two-grid iteration took it at this point on this grid, which
    /// stands for the tips on half the grid; else the tips integrated. On
    /// one step, or where half the grid does not resolve the rods (not
    /// `resolved`, [`accuracy::half_grid_within`]), compared with twice the
    /// grid and without tips.
    fn estimate_at(
        &self,
        q: &Qualified,
        wrench: &Wrench,
        h: &mut Option<Factored>,
        defect: Option<&GridDefect>,
        resolved: bool,
    ) -> (accuracy::Estimate, Option<Tips>) {
        let steps = self.rod_steps();
        let x = &q.c.point.x;
        if !resolved {
            let exact = q.tested.as_ref().filter(|t| t.steps == steps);
            let compared = Compared::Double(exact.map(|t| &*t.blocks));
            return (self.error_estimate(&q.c.point, wrench, h, compared), None);
        }
        let shared = stability::stability_steps(steps) == steps / 2;
        let tips = q.tested.as_ref().filter(|_| shared).map(|t| t.tips);
        let fresh = defect.filter(|d| tips.is_none() && d.steps == steps && d.at == *x);
        let half_tips = match fresh {
            Some(_) => None,
            None => tips.or_else(|| self.half_tips(wrench, x)),
        };
        let compared = match (&half_tips, fresh) {
            (Some(t), _) => Compared::Half(HalfGrid::Tips(t)),
            (None, Some(d)) => Compared::Half(HalfGrid::Defect(&d.r)),
            (None, None) => Compared::Double(None),
        };
        (
            self.error_estimate(&q.c.point, wrench, h, compared),
            half_tips,
        )
    }

    /// `c` solved again on a grid of `steps`, from `c` itself; on failure
    /// the grid is restored.
    fn solve_on(
        &mut self,
        c: newton::Converged,
        target: &Target,
        steps: u32,
        h: &mut Option<Factored>,
    ) -> Result<newton::Converged, SolveError> {
        let saved = self.rod_steps();
        *h = None;
        self.set_rod_steps(steps);
        let start = Iterate::at(&self.system(target.wrench()), c.point.x);
        match self.newton(&start, target, h, u32::MAX, &mut Track::default()) {
            Ok(fine) => Ok(newton::Converged {
                iterations: c.iterations + fine.iterations,
                ..fine
            }),
            Err(e) => {
                self.set_rod_steps(saved);
                Err(e)
            }
        }
    }

    /// The Newton matrix blocks of this solver's problem at `x` under
    /// `wrench` from the forward problem's blocks `forward` of the legs
    /// `legs` ([`System::inverse_from_forward`] for the inverse problem).
    fn mode_blocks(
        &self,
        forward: Box<Blocks>,
        legs: &Legs,
        x: &Unknowns,
        wrench: &Wrench,
    ) -> Box<Blocks> {
        match self.mode {
            Mode::Forward => forward,
            Mode::Inverse => self.system(wrench).inverse_from_forward(forward, x, legs),
        }
    }

    /// A grid refined for a hard configuration returns to a coarser one for
    /// the next solve once that one meets the bound by the margin
    /// ([`accuracy::coarser_steps`], the bound of the [`Aim`](accuracy::Aim)), or without
    /// an estimate to the coarsest that resolves the rods at `x`
    /// ([`Shooting::resolving_steps`]); automatic grids only.
    pub(super) fn coarsen_grid(
        &mut self,
        estimate: Option<accuracy::Estimate>,
        wrench: &Wrench,
        x: &Unknowns,
    ) {
        if self.robot.settings().rod_steps != 0 {
            return;
        }
        let coarser = match estimate {
            Some(e) => accuracy::coarser_steps(
                self.rod_steps(),
                e.discretisation,
                self.robot.initial_rod_steps(),
                self.aim().discretisation,
            ),
            None => Some(self.resolving_steps(wrench, x)).filter(|&s| s < self.rod_steps()),
        };
        if let Some(steps) = coarser {
            self.set_rod_steps(steps);
        }
    }

    /// The fewest steps, from the start grid up to [`AUTO_MAX_STEPS`], on
    /// which no step spans more than [`accuracy::RESOLVED_BENDING`] of the
    /// rods' bending at `x`: an automatic grid without the error estimate.
    fn resolving_steps(&self, wrench: &Wrench, x: &Unknowns) -> u32 {
        let start = self.robot.initial_rod_steps();
        accuracy::resolving_steps(&self.system(wrench), x, start, AUTO_MAX_STEPS)
    }

    /// The rod tips of `x` on half the grid (none for a one-step grid).
    pub(super) fn half_tips(&self, wrench: &Wrench, x: &Unknowns) -> Option<Tips> {
        let n = self.rod_steps();
        (n >= 2).then(|| {
            let half = self.rod.with_steps(n / 2);
            System {
                rod: &half,
                ..self.system(wrench)
            }
            .tips(x)
        })
    }

    /// Stability of the configuration `x` under `wrench` with the motors
    /// held, and the sensitivities on the stability grid: a quarter of the
    /// grid ([`stability::stability_steps`]) where half the grid resolves
    /// the rods at `x` (`resolved`, [`accuracy::half_grid_within`]), else
    /// the grid itself (whose Jacobian the error estimate then takes,
    /// [`accuracy::Compared::Double`]).
    fn stability(
        &self,
        wrench: &Wrench,
        x: &Unknowns,
        resolved: bool,
    ) -> (stability::Stability, stability::Sensitivities) {
        let rod = match resolved || self.rod.steps() <= self.stability_rod.steps() {
            true => &self.stability_rod,
            false => &self.rod,
        };
        stability::analyse(&self.robot, rod, &self.stable_sign, wrench, x)
    }

    /// Error estimate of the primary outputs at the converged `point`
    /// ([`accuracy::estimate`]) with the Newton matrix `h` (built at the
    /// point when there is none), compared with `compared`.
    fn error_estimate(
        &self,
        point: &Iterate,
        wrench: &Wrench,
        h: &mut Option<Factored>,
        compared: Compared,
    ) -> accuracy::Estimate {
        let sys = self.system(wrench);
        if h.is_none() {
            *h = newton::factor(&sys, &point.x);
        }
        match h {
            Some(hm) => accuracy::estimate(&sys, point, hm, compared),
            None => accuracy::Estimate {
                discretisation: f64::INFINITY,
                solver: f64::INFINITY,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot, RobotParams};
    use nalgebra::Vector3;

    /// On 6 steps, whose half (3) is not the stability test's grid (2), a
    /// warm solve estimates its error from the grid defect of its two-grid
    /// iteration: the same estimate, within 1e-2, as from the rod tips on
    /// half the grid at its answer.
    #[test]
    fn estimates_from_the_grid_defect_match_those_from_half_the_grid() {
        let params = RobotParams {
            rod_steps: 6,
            ..RobotParams::default()
        };
        let robot = Robot::new(params).expect("robot on 6 steps");
        let mut ik = Shooting::new(robot.clone(), Mode::Inverse);
        let mut fk = Shooting::new(robot, Mode::Forward);
        let load = Wrench::new(Vector3::new(0.0, 0.0, -5.0), Vector3::zeros());
        let mut compared = 0;
        for k in 0..20 {
            let s = f64::from(k) * 0.003;
            let pose = Pose::from_rpy(
                Vector3::new(0.1 + s, 0.05 - 0.5 * s, 0.45),
                Vector3::zeros(),
            );
            let q = ik
                .solve(Target::inverse(pose, Wrench::default()))
                .expect("IK")
                .q;
            fk.solve(Target::forward(q, load)).expect("FK under load");
            let warm = fk.warm.as_ref().expect("a solution");
            let Some(d) = warm.track.defect.as_ref().filter(|d| d.at == warm.point.x) else {
                continue;
            };
            assert_eq!(fk.rod_steps(), 6);
            let h = warm.h.as_ref().expect("a Newton matrix");
            let sys = fk.system(&load);
            let tips = fk
                .half_tips(&load, &warm.point.x)
                .expect("6 steps have a half");
            let half = |g| Compared::Half(g);
            let from_tips = accuracy::estimate(&sys, &warm.point, h, half(HalfGrid::Tips(&tips)));
            let from_defect =
                accuracy::estimate(&sys, &warm.point, h, half(HalfGrid::Defect(&d.r)));
            let (a, b) = (from_defect.discretisation, from_tips.discretisation);
            assert!(
                (a - b).abs() <= 1e-2 * b,
                "sample {k}: {a:e} from the defect, {b:e} from the tips"
            );
            compared += 1;
        }
        assert!(
            compared >= 15,
            "{compared} warm solves had a defect at their answer"
        );
    }
}
