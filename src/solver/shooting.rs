//! The stateful shooting solver shared by [`super::InverseSolver`] and
//! [`super::ForwardSolver`]: warm starts, continuation, cold starts.

use super::accuracy::{self, Aim, Checks, Compared, HalfGrid};
use super::blocks::Blocks;
use super::continuation;
use super::error::SolveError;
use super::guess;
use super::history::{Entry, History};
use super::newton::{self, Basis, Factored, Iterate, Origin, Path};
#[cfg(doc)]
use super::predictor::Pattern;
use super::predictor::{Miss, PERIOD};
use super::reach;
use super::solution::{Quality, Solution};
use super::stability;
use super::system::{Mode, System, Tips, Unknowns, Vec42};
use super::target::Target;
use super::two_grid::{self, GridDefect, Track};
use crate::model::{Robot, Wrench, LEGS};
use crate::rod::Rods;
use arrayvec::ArrayVec;
use serde::{Deserialize, Serialize};

/// Newton iterations of a walk increment and of a quick cold retry: a
/// good start converges in 3 to 5; one that needs more than 8 hands over to
/// continuation (or, for the retry, fails) rather than wander.
const QUICK_ITERATIONS: u32 = 8;
/// Most rod steps an automatic grid refines to.
const AUTO_MAX_STEPS: u32 = 1024;
/// With a requested accuracy, the most times a solve goes on with Newton
/// at a tighter tolerance to bring the solver's part of its estimate
/// within its bound (once is the rule: the part scales with the residual).
const MAX_POLISH: u32 = 2;
/// Without the stability test, a warm answer of a two-grid solve takes the
/// Newton matrix's blocks (sensitivities on a quarter of the grid) if the
/// newest kept ones are this many solves old: along a path the matrix is
/// extrapolated quadratically from blocks this many solves apart, and the
/// first steps' misses repeat with this period ([`Pattern::Periodic`]).
const BLOCKS_EVERY: u32 = PERIOD;
/// [`BLOCKS_EVERY`] where the solves start from the solution history
/// ([`Shooting::solve_from_history`]): there the matrix serves the chord
/// step that takes each answer on for the history, and the iterations
/// after a turn of the path. Blocks four solves apart, extrapolated
/// quadratically, still contract that step's residual by far more than
/// the history's extrapolation amplifies it (63 times).
const HISTORY_BLOCKS_EVERY: u32 = 4;
/// A joint angle that moves by more than this (rad) within one Newton
/// solve of a walk increment has jumped to another branch.
const JUMP_ANGLE: f64 = 0.5;

/// Last converged state, the warm start of the next solve.
#[derive(Clone)]
struct Warm {
    target: Target,
    h: Option<Factored>,
    point: Iterate,
    solution: Solution,
    /// Grid defect at `point` and the last first step's miss, for the next
    /// two-grid warm solve ([`two_grid`]).
    track: Track,
    /// The Newton matrix's blocks at the last solutions that took them.
    kept: KeptBlocks,
    /// The last solutions on this branch, for an extrapolated start.
    history: History,
}

/// The Newton matrix's blocks at a solution, for the next solves'
/// extrapolated matrices: from the tangents of its stability test (no
/// integration of their own), or with the test off from the sensitivities
/// on the Newton matrix's grid ([`System::jacobian_blocks`]).
///
/// [`System::jacobian_blocks`]: super::system::System::jacobian_blocks
#[derive(Clone)]
struct SolutionBlocks {
    blocks: Box<Blocks>,
    /// Where they were evaluated: [`System::jacobian_blocks`] there gives
    /// them bit for bit.
    basis: Basis,
    /// Solves from the one that took them to the last one (0: the last
    /// answer's own).
    age: u32,
}

/// The blocks of the last solutions that took them, newest first, all on
/// one grid: with the stability test, which takes them at every solve, the
/// last two, extrapolated linearly; without it, where a warm solve takes
/// them at every [`BLOCKS_EVERY`]th answer (every
/// [`HISTORY_BLOCKS_EVERY`]th from the solution history,
/// [`Shooting::commit`]), the last three, extrapolated quadratically
/// ([`Blocks::extrapolate`]).
#[derive(Clone, Default)]
struct KeptBlocks(ArrayVec<SolutionBlocks, 3>);

impl KeptBlocks {
    /// The blocks one solve older, with `fresh` (of age 0) in front, the
    /// oldest dropped beyond `len` and any on another grid than `fresh`.
    fn push(mut self, fresh: Option<SolutionBlocks>, len: usize) -> Self {
        for b in &mut self.0 {
            b.age += 1;
        }
        if let Some(f) = fresh {
            self.0.retain(|b| b.basis.steps == f.basis.steps);
            self.0.truncate(len - 1);
            self.0.insert(0, f);
        }
        self.0.truncate(len);
        self
    }

    /// Whether the newest blocks are less than `every` solves older than
    /// the next answer, and there are enough to extrapolate from without
    /// that one's.
    fn skip_next(&self, every: u32) -> bool {
        self.0.len() >= 2 && self.0[0].age + 1 < every
    }

    /// Where the next solve's matrix comes from: the blocks extrapolated
    /// to it (none from fewer than two).
    fn origin(&self) -> Option<Origin> {
        let [at, before, rest @ ..] = &self.0[..] else {
            return None;
        };
        let earlier = rest.first();
        Some(Origin {
            at: at.basis,
            path: Some(Path {
                before: before.basis,
                earlier: earlier.map(|e| e.basis),
                ages: [at.age + 1, before.age + 1, earlier.map_or(0, |e| e.age + 1)],
            }),
        })
    }

    /// The kept blocks with their ages at the next solve: the points of
    /// its extrapolation ([`KeptBlocks::origin`]).
    fn next_points(&self) -> ArrayVec<(&Blocks, u32), 3> {
        self.0.iter().map(|b| (&*b.blocks, b.age + 1)).collect()
    }

    /// Whether `h` is the extrapolation of the same blocks as the next
    /// solve's ([`KeptBlocks::origin`]) to an earlier solve.
    fn lags(&self, h: &Origin) -> bool {
        let (Some(path), [at, before, rest @ ..]) = (&h.path, &self.0[..]) else {
            return false;
        };
        at.basis == h.at
            && before.basis == path.before
            && rest.first().map(|e| e.basis) == path.earlier
            && at.age + 1 != path.ages[0]
    }

    /// The kept blocks at `basis`, if any.
    fn at(&self, basis: &Basis) -> Option<&Blocks> {
        self.0
            .iter()
            .find(|b| b.basis == *basis)
            .map(|b| &*b.blocks)
    }
}

/// How a solve arrived at its answer, for what [`Shooting::commit`] keeps.
// Built once per solve and moved once: not worth a box.
#[allow(clippy::large_enum_variant)]
enum Arrival {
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
        /// [`two_grid::serves`]), which is then read at the next one too.
        from_history: bool,
    },
}

/// A converged point with what its checks found ([`Shooting::qualify`]).
struct Qualified {
    /// The point, on the grid its error estimate was met on.
    c: newton::Converged,
    /// The stability test's verdict, if it ran.
    stability: Option<stability::Stability>,
    /// The error estimate, if it was computed.
    error_estimate: Option<accuracy::Estimate>,
    /// What the stability test's sensitivities give the other checks and
    /// the next solve, if it ran.
    tested: Option<Tested>,
    /// The point's rod tips on half the grid, if they were integrated.
    half_tips: Option<Tips>,
}

/// The stability test's sensitivities at a converged point, as the error
/// estimate and the next solve's matrix take them.
struct Tested {
    /// The Newton matrix's blocks of this solver's problem
    /// ([`Shooting::mode_blocks`]).
    blocks: Box<Blocks>,
    /// The rod tips.
    tips: Tips,
    /// Rod steps of the grid they are integrated on.
    steps: u32,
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
    /// Where the kept Newton matrix comes from.
    jacobian: Option<Origin>,
    /// Where the kept blocks of the last solutions were evaluated, newest
    /// first, with the solves from each to `point`.
    #[serde(default)]
    kept: Vec<(Basis, u32)>,
    /// Rod steps of the grid the next solve starts on.
    rod_steps: u32,
    /// Grid defect of the next warm solve ([`two_grid`]), if known.
    #[serde(default)]
    defect: Option<GridDefect>,
    /// The last first step's miss, for the next warm solve's predictor.
    #[serde(default)]
    miss: Option<Miss>,
    /// The last solutions on the branch, for the next start.
    #[serde(default)]
    history: History,
}

/// Solver core: robot, rod and the last converged solution.
#[derive(Clone)]
pub(crate) struct Shooting {
    robot: Robot,
    rod: Rods,
    jacobian_rod: Rods,
    /// Coarser rods of the stability test and `K`.
    stability_rod: Rods,
    /// Jacobi determinant sign of each stable rod.
    stable_sign: [f64; LEGS],
    mode: Mode,
    checks: Checks,
    warm: Option<Warm>,
}

impl Shooting {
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

    fn set_rod_steps(&mut self, steps: u32) {
        self.rod = self.rod.with_steps(steps);
        self.jacobian_rod = self.rod.with_steps(jacobian_steps(steps));
        self.stability_rod = self.rod.with_steps(stability::stability_steps(steps));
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
            jacobian: w.h.as_ref().map(|h| h.origin),
            kept: w.kept.0.iter().map(|b| (b.basis, b.age)).collect(),
            rod_steps: self.rod_steps(),
            defect: w.track.defect,
            miss: w.track.miss,
            history: w.history.clone(),
        })
    }

    /// Re-evaluate the warm point's rod tips and residual on this solver's
    /// robot and forget the grid defect's prediction: after a restore of a
    /// snapshot taken on a robot with other rod or platform parameters,
    /// the next warm solve then starts from the old configuration but
    /// solves the new robot's equations.
    pub(crate) fn rebase(&mut self) {
        let Some(warm) = self.warm.as_ref() else {
            return;
        };
        let point = Iterate::at(&self.system(warm.target.wrench()), warm.point.x);
        if let Some(warm) = self.warm.as_mut() {
            warm.point = point;
            warm.track = Track::default();
            warm.history.clear();
        }
    }

    /// Restore a [`Snapshot`] taken from a solver of the same problem and
    /// robot; a snapshot of the other problem is refused.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), SolveError> {
        if snap.mode != self.mode {
            return Err(SolveError::WrongSnapshot);
        }
        let steps = snap.rod_steps;
        let fixed = self.robot.settings().rod_steps;
        if steps == 0 || steps > 100_000 || (fixed != 0 && steps != fixed) {
            return Err(SolveError::WrongSnapshot);
        }
        self.set_rod_steps(steps);
        // Blocks of one solve twice would make the extrapolation divide by
        // zero.
        let origin_ages = snap.jacobian.iter().flat_map(|o| o.points());
        if snap.kept.len() > 3
            || !increasing(snap.kept.iter().map(|&(_, age)| age))
            || !increasing(origin_ages.map(|(_, age)| age))
        {
            return Err(SolveError::WrongSnapshot);
        }
        let mut kept = KeptBlocks::default();
        for &(basis, age) in &snap.kept {
            kept.0.push(SolutionBlocks {
                blocks: self.blocks_at(&basis)?,
                basis,
                age,
            });
        }
        let h = match &snap.jacobian {
            Some(origin) => Some(self.refactor(origin, &kept)?),
            None => None,
        };
        self.warm = Some(Warm {
            target: snap.target,
            h,
            point: snap.point,
            solution: snap.solution,
            track: Track {
                defect: snap.defect,
                miss: snap.miss,
            },
            kept,
            history: snap.history.clone(),
        });
        Ok(())
    }

    /// The Newton matrix's blocks at `basis` ([`System::jacobian_blocks`]);
    /// a grid of no or absurdly many steps is refused.
    fn blocks_at(&self, basis: &Basis) -> Result<Box<Blocks>, SolveError> {
        if basis.steps == 0 || basis.steps > 100_000 {
            return Err(SolveError::WrongSnapshot);
        }
        let sys = System {
            jacobian_rod: &self.rod.with_steps(basis.steps),
            ..self.system(&basis.wrench)
        };
        Ok(sys.jacobian_blocks(&basis.x))
    }

    /// The factored Newton matrix that `origin` describes, bit for bit,
    /// from the `kept` blocks where they were taken at its points.
    fn refactor(&self, origin: &Origin, kept: &KeptBlocks) -> Result<Factored, SolveError> {
        let wanted = origin.points();
        let mut own = ArrayVec::<Box<Blocks>, 3>::new();
        for (basis, _) in wanted.iter().filter(|(b, _)| kept.at(b).is_none()) {
            own.push(self.blocks_at(basis)?);
        }
        let mut own = own.iter();
        let points: ArrayVec<(&Blocks, u32), 3> = wanted
            .iter()
            .filter_map(|(basis, age)| {
                Some((kept.at(basis).or_else(|| own.next().map(|b| &**b))?, *age))
            })
            .collect();
        let mut blocks = Blocks::zeros();
        blocks.extrapolate(&points);
        newton::factor_blocks(&self.system(&origin.at.wrench), &blocks, *origin)
            .ok_or(SolveError::Singular { iteration: 0 })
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

    /// What every solve aims at ([`Aim::of`] the robot's solver settings).
    fn aim(&self) -> Aim {
        Aim::of(self.robot.settings())
    }

    /// Accept a converged point: qualify it ([`Shooting::qualify`]: error
    /// estimate, stability, an automatic grid refined and with a requested
    /// accuracy Newton taken further to meet the [`Aim`]) and keep it as the
    /// warm start, with the Newton matrix's blocks at the answer
    /// ([`Shooting::fresh_blocks`]) and the next solve's matrix
    /// ([`Shooting::extrapolated_matrix`]).
    fn commit(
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
        // own error ([`super::history`]).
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

    /// The checks of a converged point `c` of `target`: the stability test
    /// and the error estimate as [`Shooting::checks`] asks (the estimate
    /// always with a requested accuracy), on an automatic grid refined (and
    /// `c` solved again on it) until the estimate's discretisation part
    /// meets its bound ([`Aim::discretisation`]) or the grid has
    /// [`AUTO_MAX_STEPS`]; with a requested accuracy, `c` is then taken on
    /// by Newton to a tighter tolerance where the solver's part exceeds its
    /// bound ([`Aim::polish_tolerance`], at most [`MAX_POLISH`] times).
    /// `defect` is the grid defect that the two-grid iteration took, if
    /// any; `h` the Newton matrix (rebuilt on a refined grid).
    fn qualify(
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

    /// The Newton matrix blocks of this solver's problem at `x` under
    /// `wrench` from the forward problem's blocks `forward` of the legs
    /// `legs` ([`System::inverse_from_forward`] for the inverse problem).
    fn mode_blocks(
        &self,
        forward: Box<Blocks>,
        legs: &super::leg::Legs,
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
    /// ([`accuracy::coarser_steps`], the bound of the [`Aim`]), or without
    /// an estimate to the coarsest that resolves the rods at `x`
    /// ([`Shooting::resolving_steps`]); automatic grids only.
    fn coarsen_grid(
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

    /// The rod tips of `x` on half the grid (none for a one-step grid).
    fn half_tips(&self, wrench: &Wrench, x: &Unknowns) -> Option<Tips> {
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

/// Whether `ages` increase strictly.
fn increasing(mut ages: impl Iterator<Item = u32>) -> bool {
    let Some(mut last) = ages.next() else {
        return true;
    };
    ages.all(|age| {
        let up = age > last;
        last = age;
        up
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, RobotParams};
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

    /// A snapshot whose kept blocks or whose matrix's points repeat a solve
    /// is refused: the extrapolation through them would divide by zero.
    #[test]
    fn a_snapshot_with_repeated_ages_is_refused() {
        let robot = Robot::new(RobotParams::default()).expect("default robot");
        let mut a = Shooting::new(robot.clone(), Mode::Inverse);
        a.set_checks(Checks::NONE);
        for k in 0..8 {
            let pose = Pose::from_rpy(
                Vector3::new(0.003 * f64::from(k), 0.0, 0.45),
                Vector3::zeros(),
            );
            a.solve(Target::inverse(pose, Wrench::default()))
                .expect("IK");
        }
        let snap = a.snapshot().expect("a snapshot");
        assert_eq!(snap.kept.len(), 3);
        let mut b = Shooting::new(robot, Mode::Inverse);
        assert_eq!(b.restore(&snap), Ok(()));
        let mut kept = snap.clone();
        kept.kept[1].1 = kept.kept[0].1;
        assert_eq!(b.restore(&kept), Err(SolveError::WrongSnapshot));
        let mut matrix = snap;
        let path = matrix.jacobian.as_mut().and_then(|o| o.path.as_mut());
        let path = path.expect("an extrapolated matrix");
        path.ages[1] = path.ages[0];
        assert_eq!(b.restore(&matrix), Err(SolveError::WrongSnapshot));
    }
}
