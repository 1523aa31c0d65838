//! Newton iteration with a reused factorisation and a backtracking line search.
//!
//! The Newton matrix comes from the structured Jacobian (per-leg forward
//! sensitivities on a coarser rod grid, see [`System::jacobian_blocks`]) and is kept
//! factored by its bordered block structure ([`Bordered`]) across iterations
//! and solves (a chord method). Along a path a solver extrapolates it from
//! the sensitivities of its last solutions ([`Origin`],
//! `Shooting::extrapolated_matrix`). It is rebuilt when a step
//! with a reused factorisation fails to reduce the residual or contracts it
//! by less than [`REFRESH_CONTRACTION`]. With a fresh matrix the step is
//! halved until the residual 2-norm decreases (Armijo condition).

use super::error::SolveError;
use arrayvec::ArrayVec;
use nalgebra::{Const, LU};
use serde::{Deserialize, Serialize};

use super::blocks::Blocks;
use super::bordered::Bordered;
#[cfg(doc)]
use super::predictor::{Pattern, PERIOD};
use super::system::{System, Tips, Unknowns, Vec42, DIM};
use crate::model::Wrench;

/// The factorisation of a Newton matrix: by its bordered block structure
/// ([`Bordered`]), or a dense LU where a leg block is singular.
/// Both variants are boxed: a factorisation is built about once every
/// three solves, but moved with the warm state in every one.
#[derive(Clone)]
enum Factorisation {
    Bordered(Box<Bordered>),
    Dense(Box<LU<f64, Const<DIM>, Const<DIM>>>),
}

/// A configuration and load at which the Newton matrix's blocks are
/// evaluated, and the rod grid: [`System::jacobian_blocks`] at `x` under
/// `wrench` with `steps` Runge-Kutta steps per rod.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Basis {
    /// Configuration of the sensitivities.
    pub x: Unknowns,
    /// Load of the system.
    pub wrench: Wrench,
    /// Rod steps of the sensitivities' grid.
    pub steps: u32,
}

/// Where a Newton matrix comes from: the same factorisation is rebuilt from
/// it bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Origin {
    /// The point whose blocks the matrix is built from (the newest one
    /// where they are extrapolated).
    pub at: Basis,
    /// The earlier solutions the blocks are extrapolated from along the
    /// path, if they are.
    pub path: Option<Path>,
}

/// The solutions a Newton matrix's blocks are extrapolated from along the
/// path, with [`Origin::at`] ([`Blocks::extrapolate`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Path {
    /// The solution before `at` that took its blocks.
    pub before: Basis,
    /// The one before that, for a quadratic extrapolation.
    pub earlier: Option<Basis>,
    /// Solves from `at`, `before` and `earlier` (if any) to the solve the
    /// matrix is for.
    pub ages: [u32; 3],
}

impl Origin {
    /// The points of the extrapolation with their ages, newest first
    /// (`at` alone, of age 0, for a matrix at `at`).
    pub fn points(&self) -> ArrayVec<(Basis, u32), 3> {
        let mut p = ArrayVec::new();
        match &self.path {
            None => p.push((self.at, 0)),
            Some(path) => {
                p.push((self.at, path.ages[0]));
                p.push((path.before, path.ages[1]));
                if let Some(e) = path.earlier {
                    p.push((e, path.ages[2]));
                }
            }
        }
        p
    }

    /// Solves between the newest two points of an extrapolated matrix: 1
    /// where every solve takes its sensitivities; where they are taken at
    /// every [`PERIOD`]th, the lag of the matrices, and the first steps' misses,
    /// repeat with that period ([`Pattern::Periodic`]).
    pub fn spacing(&self) -> Option<u32> {
        self.path.map(|p| p.ages[1] - p.ages[0])
    }
}

/// Factored Newton matrix and where it comes from.
#[derive(Clone)]
pub(crate) struct Factored {
    f: Factorisation,
    /// How to rebuild it.
    pub origin: Origin,
}

impl Factored {
    /// Solve `H dx = rhs` with this factorisation.
    pub fn solve(&self, rhs: &Vec42) -> Option<Vec42> {
        match &self.f {
            Factorisation::Bordered(b) => b.solve(rhs),
            Factorisation::Dense(lu) => lu.solve(rhs),
        }
    }
}

/// A reused factorisation is rebuilt after a step with `|r_new| > REFRESH_CONTRACTION |r_old|`.
const REFRESH_CONTRACTION: f64 = 3e-2;
/// Smallest line-search step before giving up.
const MIN_STEP: f64 = 1.0 / 1024.0;

/// A point with its residual and rod tips.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Iterate {
    pub x: Unknowns,
    pub r: Vec42,
    pub tips: Tips,
}

impl Iterate {
    /// Evaluate `x` on `sys`.
    pub fn at(sys: &System, x: Unknowns) -> Self {
        let tips = sys.tips(&x);
        Self {
            r: sys.residual_from_tips(&x, &tips),
            x,
            tips,
        }
    }
}

/// A converged solve.
pub(crate) struct Converged {
    pub point: Iterate,
    pub iterations: u32,
    pub residual: f64,
    /// Max-norm ratio of the residuals across the last step that was not a
    /// predicted one, if any.
    pub contraction: Option<f64>,
}

/// Fresh factored Newton matrix at `x` (on the coarser Jacobian grid).
pub(crate) fn factor(sys: &System, x: &Unknowns) -> Option<Factored> {
    let origin = Origin {
        at: Basis {
            x: *x,
            wrench: sys.wrench,
            steps: sys.jacobian_rod.steps(),
        },
        path: None,
    };
    factor_blocks(sys, &sys.jacobian_blocks(x), origin)
}

/// The factored Newton matrix `blocks` of `sys`, built as `origin` says;
/// None if a block is not finite or the matrix is singular.
pub(crate) fn factor_blocks(sys: &System, blocks: &Blocks, origin: Origin) -> Option<Factored> {
    let finite = |m: &[nalgebra::Matrix6<f64>]| m.iter().all(|b| b.iter().all(|v| v.is_finite()));
    if !(finite(&blocks.a) && finite(&blocks.b) && finite(&blocks.c) && finite(&[blocks.d])) {
        return None;
    }
    let f = match Bordered::factor(sys, blocks) {
        Some(b) => Factorisation::Bordered(b),
        None => {
            let lu = blocks.to_matrix(&sys.layout()?).lu();
            if !lu.is_invertible() {
                return None;
            }
            Factorisation::Dense(Box::new(lu))
        }
    };
    Some(Factored { f, origin })
}

/// Iterate from `start` until the residual max-norm is ≤ `tol`, reusing
/// and updating the factorisation `h` (`None`: start with a fresh one).
pub(crate) fn solve(
    sys: &System,
    start: Iterate,
    tol: f64,
    max_iter: u32,
    h: &mut Option<Factored>,
) -> Result<Converged, SolveError> {
    iterate(
        sys,
        &|x| Iterate::at(sys, x),
        start,
        tol,
        max_iter,
        h,
        false,
        None,
    )
}

/// Newton iteration from `start` with the residual `eval`, until the
/// residual max-norm is ≤ `tol`; with `predict`, until the residual
/// predicted after the next step is: the residual times the last step's
/// contraction (at first [`REFRESH_CONTRACTION`]). A predicted `first`
/// step `(dx, c)` is tried before the first chord step (with a reused
/// factorisation `h`), and `c` is the contraction expected of the chord
/// steps after it; where it does not reduce the residual, the chord step
/// follows.
#[allow(clippy::too_many_arguments)]
pub(crate) fn iterate(
    sys: &System,
    eval: &dyn Fn(Unknowns) -> Iterate,
    start: Iterate,
    tol: f64,
    max_iter: u32,
    h: &mut Option<Factored>,
    predict: bool,
    mut first: Option<(Vec42, f64)>,
) -> Result<Converged, SolveError> {
    let mut it = start;
    let mut rate = if predict { REFRESH_CONTRACTION } else { 1.0 };
    let mut best = it.r.amax();
    if !best.is_finite() {
        *h = None;
        return Err(SolveError::NotConverged {
            iterations: 0,
            residual: best,
        });
    }
    let mut iterations = 0;
    let mut stepped = false;
    let mut contraction = None;
    while best * rate > tol {
        if iterations >= max_iter {
            return Err(SolveError::NotConverged {
                iterations,
                residual: best,
            });
        }
        iterations += 1;
        let fresh = h.is_none();
        let hm = match h {
            Some(hm) => hm,
            None => h.insert(factor(sys, &it.x).ok_or(SolveError::Singular {
                iteration: iterations,
            })?),
        };
        // The first step of a warm solve moves the unknowns by a whole
        // input step, and its contraction is set by the system's curvature
        // over that step rather than by the matrix: an extrapolated matrix
        // is not rebuilt for it.
        let lenient = predict && !stepped && hm.origin.path.is_some();
        let tried = first.take().filter(|_| !fresh);
        let Some(dx) = tried.map(|(dx, _)| dx).or_else(|| hm.solve(&(-it.r))) else {
            *h = None;
            return Err(SolveError::Singular {
                iteration: iterations,
            });
        };
        match line_search(sys, eval, &it, &dx, fresh) {
            Some((next, _)) => {
                let ratio = next.r.norm() / it.r.norm();
                if ratio > REFRESH_CONTRACTION && !lenient {
                    *h = None;
                }
                let step_rate = (next.r.amax() / best).min(1.0);
                if tried.is_none() {
                    contraction = Some(step_rate);
                }
                if predict {
                    rate = tried.map_or(step_rate, |(_, expected)| expected.min(1.0));
                }
                it = next;
                best = it.r.amax();
                stepped = true;
            }
            None if tried.is_some() => {}
            None if fresh => {
                *h = None;
                return Err(SolveError::NotConverged {
                    iterations,
                    residual: best,
                });
            }
            None => *h = None,
        }
    }
    Ok(Converged {
        point: it,
        iterations,
        residual: best,
        contraction,
    })
}

/// Try `x + α dx` for α = 1, ½, ¼, … (only α = 1 with a reused factorisation).
fn line_search(
    sys: &System,
    eval: &dyn Fn(Unknowns) -> Iterate,
    it: &Iterate,
    dx: &Vec42,
    fresh: bool,
) -> Option<(Iterate, f64)> {
    let phi0 = it.r.norm();
    let mut alpha = 1.0;
    while alpha >= MIN_STEP {
        let next = eval(sys.apply(&it.x, dx, alpha));
        let phi = next.r.norm();
        if phi.is_finite() && phi <= (1.0 - 1e-4 * alpha) * phi0 {
            return Some((next, alpha));
        }
        if !fresh {
            return None;
        }
        alpha *= 0.5;
    }
    None
}
