//! An accepted answer kept as the warm start of the next solve: its
//! quality, the Newton matrix's blocks at it, the next solve's
//! extrapolated matrix, the grid defect and the solution history.

use super::checks::{Qualified, Tested};
use super::kept::{KeptBlocks, SolutionBlocks};
use super::state::{Shooting, Warm};
use crate::model::Wrench;
use crate::solver::blocks::Blocks;
use crate::solver::error::SolveError;
use crate::solver::history::{Entry, History};
use crate::solver::newton::{self, Basis, Factored, Iterate};
#[cfg(doc)]
use crate::solver::predictor::Pattern;
use crate::solver::predictor::PERIOD;
use crate::solver::solution::{Quality, Solution};
use crate::solver::system::{System, Unknowns, Vec42};
use crate::solver::target::Target;
use crate::solver::two_grid::{GridDefect, Track};

/// Without the stability test, a warm answer of a two-grid solve takes the
/// Newton matrix's blocks (sensitivities on a quarter of the grid) if the
/// newest kept ones are this many solves old: along a path the matrix is
/// extrapolated quadratically from blocks this many solves apart, and the
/// first steps' misses repeat with this period ([`Pattern::Periodic`]).
pub(super) const BLOCKS_EVERY: u32 = PERIOD;

/// [`BLOCKS_EVERY`] where the solves start from the solution history
/// ([`Shooting::solve_from_history`]): there the matrix serves the chord
/// step that takes each answer on for the history, and the iterations
/// after a turn of the path. Blocks four solves apart, extrapolated
/// quadratically, still contract that step's residual by far more than
/// the history's extrapolation amplifies it (63 times).
pub(super) const HISTORY_BLOCKS_EVERY: u32 = 4;

/// How a solve arrived at its answer, for what [`Shooting::commit`] keeps.
// Built once per solve and moved once: not worth a box.
#[allow(clippy::large_enum_variant)]
pub(super) enum Arrival {
    /// From the rigid-model guess: no path behind it, and often another
    /// cold solve after it.
    Cold,
    /// From the last solution, by a walk or continuation, or from the
    /// solution history.
    Warm {
        /// The Newton matrix's blocks at the last solutions that took them
        /// (none after a continuation).
        kept: KeptBlocks,
        /// Whether the solves here start from the solution history (half
        /// the grid does not serve a two-grid solve at the last solution,
        /// [`two_grid::serves`](crate::solver::two_grid::serves)), which is then read at the next one too.
        from_history: bool,
    },
}

impl Shooting {
    /// Accept a converged point: qualify it ([`Shooting::qualify`]: error
    /// estimate, stability, an automatic grid refined and with a requested
    /// accuracy Newton taken further to meet the [`Aim`](crate::solver::accuracy::Aim)) and keep it as the
    /// warm start, with the Newton matrix's blocks at the answer
    /// ([`Shooting::fresh_blocks`]) and the next solve's matrix
    /// ([`Shooting::extrapolated_matrix`]).
    pub(super) fn commit(
        &mut self,
        c: newton::Converged,
        target: Target,
        mut h: Option<Factored>,
        branch_changed: bool,
        track: Track,
        arrival: Arrival,
    ) -> Result<&Solution, SolveError> {
        let Track { defect, miss } = track;
        // A cold answer starts the history, which the next solve may read.
        let (warm, kept, from_history) = match arrival {
            Arrival::Cold => (false, KeptBlocks::default(), true),
            Arrival::Warm { kept, from_history } => (true, kept, from_history),
        };
        let wrench = *target.wrench();
        let q = self.qualify(c, &target, &mut h, defect.as_ref())?;
        let quality = Quality {
            error_estimate: q.error_estimate.map_or(f64::NAN, |e| e.total()),
            rod_steps: self.rod_steps(),
            branch_changed,
            stability: q.stability,
        };
        let x = q.c.point.x;
        let solution = Solution::new(&self.robot, &x, q.c.iterations, q.c.residual, quality);
        let defect = self.next_defect(defect, &q, &wrench);
        // Without the stability test a warm answer takes its blocks at every
        // `BLOCKS_EVERY`th solve (`HISTORY_BLOCKS_EVERY`th from the
        // history); a cold one does not, as the next solve is often cold
        // too.
        let every = match from_history {
            true => HISTORY_BLOCKS_EVERY,
            false => BLOCKS_EVERY,
        };
        let take = warm && !kept.skip_next(every);
        // Where the next solve reads the history, it keeps the answer taken
        // one chord step on with the solve's own matrix and last residual (a
        // back-substitution): its extrapolation would amplify the answer's
        // own error ([`crate::solver::history`]).
        let polished = h
            .as_ref()
            .filter(|_| from_history)
            .and_then(|hm| self.history_step(&wrench, &q.c.point.r, hm, &kept))
            .map_or(x, |dx| self.system(&wrench).apply(&x, &dx, 1.0));
        let (fresh, keep) = self.fresh_blocks(q.tested, take, &x, &wrench);
        let kept = kept.push(fresh, keep);
        // From the history, a solve that met the tolerance at its start
        // keeps its matrix, factored for an earlier solve from the same
        // blocks, and the next history step makes up the lag
        // (`history_step`). The matrix is factored afresh where blocks are
        // taken, and where the solve iterated (as after a turn of the
        // path, where a lagging matrix slows the iterations, and the
        // answers of the next solves stay further from the history's
        // start).
        let keep_h = from_history
            && q.c.iterations == 0
            && h.as_ref().is_some_and(|hm| kept.lags(&hm.origin));
        if !keep_h {
            if let Some(next) = self.extrapolated_matrix(&kept) {
                h = Some(next);
            }
        }
        let solved_on = self.rod_steps();
        self.coarsen_grid(q.error_estimate, &wrench, &x);
        let track = Track { defect, miss };
        let same_branch = warm && !branch_changed;
        let entry = Entry {
            target,
            x: polished,
        };
        self.keep_warm(
            h,
            q.c.point,
            entry,
            solved_on,
            solution,
            track,
            kept,
            same_branch,
        );
        self.last().ok_or(SolveError::NoSolution)
    }

    /// The chord step `H⁻¹(−r)` that takes an answer of residual `r` under
    /// `wrench` on for the history, `H` the `kept` blocks extrapolated to
    /// this solve. Where `h` is the matrix of the same extrapolation to an
    /// earlier solve (from the history between the solves that take
    /// blocks, [`Shooting::commit`]), the step `dx = h⁻¹(−r)` is refined
    /// once with `H` itself (not factored): `dx + h⁻¹(−r − H dx)`, whose
    /// error is that of `dx` times `h⁻¹ (H − h)` once more.
    fn history_step(
        &self,
        wrench: &Wrench,
        r: &Vec42,
        h: &Factored,
        kept: &KeptBlocks,
    ) -> Option<Vec42> {
        let rhs = -r;
        let dx = h.solve(&rhs)?;
        if !kept.lags(&h.origin) {
            return Some(dx);
        }
        let layout = self.system(wrench).layout()?;
        let h_dx = Blocks::extrapolated_product(&kept.next_points(), &layout, &dx);
        Some(dx + h.solve(&(rhs - h_dx))?)
    }

    /// The grid defect for the next warm solve: `defect` if it is of this
    /// grid, else the one at the qualified point `q` from its rod tips on
    /// half the grid (integrated if `q` has none).
    fn next_defect(
        &self,
        defect: Option<GridDefect>,
        q: &Qualified,
        wrench: &Wrench,
    ) -> Option<GridDefect> {
        let steps = self.rod_steps();
        let x = &q.c.point.x;
        defect.filter(|d| d.steps == steps).or_else(|| {
            let half = q.half_tips.or_else(|| self.half_tips(wrench, x))?;
            let coarse = self.system(wrench).residual_from_tips(x, &half);
            Some(GridDefect::at_point(*x, &q.c.point.r, &coarse, steps))
        })
    }

    /// The Newton matrix's blocks at the answer `x` under `wrench`, and how
    /// many kept blocks they join: from the stability test's, two kept;
    /// without them, if `take`, on the Newton matrix's grid, three kept.
    fn fresh_blocks(
        &self,
        tested: Option<Tested>,
        take: bool,
        x: &Unknowns,
        wrench: &Wrench,
    ) -> (Option<SolutionBlocks>, usize) {
        let fresh = |blocks, steps| SolutionBlocks {
            blocks,
            basis: Basis {
                x: *x,
                wrench: *wrench,
                steps,
            },
            age: 0,
        };
        match tested {
            Some(t) => (Some(fresh(t.blocks, t.steps)), 2),
            None if take => {
                let blocks = self.system(wrench).jacobian_blocks(x);
                (Some(fresh(blocks, self.jacobian_rod.steps())), 3)
            }
            None => (None, 3),
        }
    }

    /// Keep the answer as the warm start: the fields of an existing warm
    /// state are overwritten one by one (its 14 KB matrix is not rebuilt and
    /// moved in).
    /// The answer, `entry` solved on a grid of `steps`, joins the history
    /// of its branch, carried over to that grid if it is another
    /// ([`History::carry_to`]); a cold one, or one on another branch,
    /// starts it afresh.
    #[allow(clippy::too_many_arguments)]
    fn keep_warm(
        &mut self,
        h: Option<Factored>,
        point: Iterate,
        entry: Entry,
        steps: u32,
        solution: Solution,
        track: Track,
        kept: KeptBlocks,
        same_branch: bool,
    ) {
        // The fields apart, as the warm state is borrowed mutably below.
        let sys = System {
            robot: &self.robot,
            rod: &self.rod,
            jacobian_rod: &self.jacobian_rod,
            mode: self.mode,
            wrench: *entry.target.wrench(),
        };
        let target = entry.target;
        match &mut self.warm {
            Some(w) => {
                w.target = target;
                w.h = h;
                w.point = point;
                w.solution = solution;
                w.track = track;
                w.kept = kept;
                if !same_branch {
                    w.history.clear();
                }
                w.history.carry_to(&sys, &entry, steps);
                w.history.push(entry, steps);
            }
            None => {
                let mut history = History::default();
                history.push(entry, steps);
                self.warm = Some(Warm {
                    target,
                    h,
                    point,
                    solution,
                    track,
                    kept,
                    history,
                })
            }
        }
    }

    /// The Newton matrix for the next solve: the `kept` blocks of this
    /// solution and the last ones (each from its stability test, or with the
    /// checks off on the Newton matrix's grid) extrapolated to it. A path of
    /// equal steps then starts the next solve with a matrix that lags its
    /// answer by the square of a step (the cube, quadratically from blocks
    /// three solves apart), where a matrix kept from an earlier point lags by
    /// a step or more: along the paper's helix a chord step contracts the
    /// residual by about 1e-4 instead of 1e-2. None (keep the matrix of this
    /// solve) with fewer than two kept.
    fn extrapolated_matrix(&self, kept: &KeptBlocks) -> Option<Factored> {
        let origin = kept.origin()?;
        let mut blocks = Blocks::zeros();
        blocks.extrapolate(&kept.next_points());
        newton::factor_blocks(&self.system(&origin.at.wrench), &blocks, origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot};
    use crate::solver::accuracy::Checks;
    use crate::solver::system::Mode;
    use nalgebra::Vector3;

    /// Along the first rise of Till's zigzag (checks off, 8 steps), where
    /// the solves start from the history, the Newton matrix stays factored
    /// for an earlier solve between the answers that take blocks, and the
    /// history's chord step refined once with the blocks extrapolated to
    /// the next solve comes within 1e-2 of the step with that matrix
    /// factored, where the lagging matrix's own step is further off.
    #[test]
    fn the_refined_history_step_is_that_of_the_matrix_it_stands_for() {
        let mut d = crate::model::presets::preset("csg_benchmark").expect("a preset");
        d.solver.rod_steps = 8;
        let robot = Robot::from_description(d).expect("a valid description");
        let mut ik = Shooting::new(robot, Mode::Inverse);
        ik.set_checks(Checks::NONE);
        let mut lagging = 0;
        for k in 0..40 {
            let step = 1e-3 * f64::from(k);
            let position = Vector3::new(0.0, 0.02 + step, 0.48 + step);
            let pose = Pose::from_rpy(position, Vector3::zeros());
            ik.solve(Target::inverse(pose, Wrench::default()))
                .expect("IK along the zigzag");
            let warm = ik.warm.as_ref().expect("a solution");
            let Some(h) = warm.h.as_ref().filter(|h| warm.kept.lags(&h.origin)) else {
                continue;
            };
            lagging += 1;
            let r = Vec42::from_fn(|i, _| 1e-11 * (0.7 * i as f64).sin());
            let wrench = Wrench::default();
            let refined = ik.history_step(&wrench, &r, h, &warm.kept).expect("a step");
            let fresh = ik.extrapolated_matrix(&warm.kept).expect("a matrix");
            let exact = fresh.solve(&(-r)).expect("a step");
            let plain = h.solve(&(-r)).expect("a step");
            let (err, lag) = ((refined - exact).amax(), (plain - exact).amax());
            assert!(
                err <= 1e-2 * exact.amax() && err < lag,
                "row {k}: refined {err:e}, lagging {lag:e} off a step of {:e}",
                exact.amax()
            );
        }
        assert!(lagging >= 15, "{lagging} of 40 rows kept a lagging matrix");
    }
}
