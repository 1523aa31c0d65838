//! A-posteriori estimate of the discretisation error of a converged solve,
//! and the choice of the rod grid (`docs/model.md`, "Error estimate").
//!
//! The rods are integrated with a fixed-step eighth-order Runge-Kutta
//! method on `N` steps. The solution `x_N` differs from the exact one by
//! `e_N ∝ N⁻⁸`, so a solution on fewer steps `M` has an error
//! `(N/M)⁸` times larger, and `e_N ≈ (x_M − x_N) / ((N/M)⁸ − 1)`
//! (Richardson). `x_M` is not solved for: one Newton step on the `M` grid
//! from `x_N`, `δx = −H⁻¹ (r_M(x_N) − r_N(x_N))`, is exact to second order
//! in the difference, even with an approximate Newton matrix `H`. With
//! `M = N/2` the ratio is 256 in the asymptotic regime; measured over
//! random robots it lies between 75 and 370 (`tests/error_estimate.rs`), so
//! the estimate divides by half the ideal ratio, 128: it overestimates by
//! up to 3× and underestimates by at most 1.7× there. The solver's own
//! residual adds `|H⁻¹ r_N(x_N)|`. The estimate is the max-norm of the sum on
//! the primary outputs: the motor angles (rad) for the inverse problem, the
//! platform position (m) and roll, pitch, yaw (rad) for the forward problem.
//! The `M = N/2` tips come free with the stability check, which integrates
//! the rods on that grid.
//!
//! Richardson's ratio holds only where the half grid resolves the rods:
//! on a grid too coarse for a rod's bending, the errors of `M` and `N`
//! steps need not shrink by the method's order and can even be alike, and
//! `x_M − x_N` then says little of `e_N` (on the continuum Stewart–Gough's
//! long, loaded rods, 4 steps against 2 understate the error up to 29 times).
//! Where one step of the half grid spans more than [`RESOLVED_BENDING`]
//! rad of a rod's bending ([`bending_per_step`]), and on a 1-step grid, the
//! solution is compared with twice the steps instead, by one Newton step
//! on `2N` steps with the Jacobian on the `N` grid itself (the solve's
//! Newton matrix, from a coarser grid, does not resolve those rods either,
//! and a step with it can be 10 times off; the stability test integrates
//! the tangents on that grid there, [`Compared::Double`]), and `e_N ≈ |x_N − x_2N|`,
//! which is exact to `1/256` in the asymptotic range and within 2× wherever
//! the finer grid at least halves the error.
//!
//! What a solve aims at is its [`Aim`]: by default an automatic grid keeps
//! the discretisation part at or below [`ERROR_TARGET`] and the Newton
//! iteration stops at the residual `tolerance`; with a requested
//! `accuracy` ([`SolverSettings::accuracy`]) the whole estimate is kept at or
//! below it.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::blocks::Blocks;
use super::leg::{self, Q1};
use super::newton::{self, Basis, Factored, Iterate, Origin};
use super::system::{Mode, System, Tips, Unknowns, Vec42};
use crate::model::description::SolverSettings;
use crate::model::rotation::rpy_rate_matrix;
use crate::model::LEGS;

/// Bound (rad or m) on the discretisation part of the estimate that an
/// automatic grid (`rod_steps = 0`) meets without a requested `accuracy`.
pub const ERROR_TARGET: f64 = 1e-9;
/// An automatic grid is refined to an estimate this far below its bound,
/// so that nearby solves need no refinement.
const REFINE_MARGIN: f64 = 0.25;
/// With a requested accuracy, the share of it left to the discretisation
/// part of the estimate; the rest is the solver's part.
const DISCRETISATION_SHARE: f64 = 0.5;
/// With a requested accuracy `a`, the Newton iteration stops at a residual
/// of at most this times `a` (mixed units m, N, N·m per rad or m): the
/// solver's part of the estimate, `|H⁻¹ r|`, is then about `a / 10` or
/// less (`tests/accuracy.rs`), below its share.
const TOLERANCE_PER_ACCURACY: f64 = 0.1;
/// A solve whose solver part exceeds its share goes on with the tolerance
/// scaled by the share over that part, times this margin.
const POLISH_MARGIN: f64 = 0.25;
/// The Newton tolerance never goes below this (mixed units): the residual
/// of a converged configuration rounds at about 1e-15.
const MIN_TOLERANCE: f64 = 1e-14;

/// What every solve of a robot aims at ([`SolverSettings::accuracy`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Aim {
    /// Bound (rad or m) on the discretisation part of the estimate that an
    /// automatic grid refines to meet.
    pub discretisation: f64,
    /// Bound (rad or m) on the solver's part, with a requested accuracy
    /// (None: the part is reported, not bounded).
    pub solver: Option<f64>,
    /// Residual tolerance of the Newton iterations (max-norm, m, N, N·m).
    pub tolerance: f64,
}

impl Aim {
    /// The aim of `p`: [`ERROR_TARGET`] and `tolerance` for `accuracy = 0`;
    /// for `accuracy = a > 0`, half of `a` for each part of the estimate
    /// and a tolerance of at most `a / 10`.
    pub fn of(p: &SolverSettings) -> Self {
        match p.accuracy {
            a if a > 0.0 => Self {
                discretisation: DISCRETISATION_SHARE * a,
                solver: Some((1.0 - DISCRETISATION_SHARE) * a),
                tolerance: p.tolerance.min(TOLERANCE_PER_ACCURACY * a),
            },
            _ => Self {
                discretisation: ERROR_TARGET,
                solver: None,
                tolerance: p.tolerance,
            },
        }
    }

    /// The tolerance that brings the solver's part `est` of a solve that
    /// stopped at the residual `residual` within its bound, if it is above
    /// it and a tighter tolerance is left (the part scales with the
    /// residual).
    pub fn polish_tolerance(&self, est: &Estimate, residual: f64) -> Option<f64> {
        let bound = self.solver?;
        if est.solver <= bound || !residual.is_finite() {
            return None;
        }
        let ratio = match est.solver.is_finite() {
            true => bound / est.solver,
            false => TOLERANCE_PER_ACCURACY,
        };
        let tol = (residual.min(self.tolerance) * ratio * POLISH_MARGIN).max(MIN_TOLERANCE);
        (tol < residual).then_some(tol)
    }
}
/// Convergence order of the Runge-Kutta method.
const ORDER: f64 = 8.0;

/// A grid resolves the rods where none of its steps spans more than this
/// bending (rad; [`bending_per_step`]). The half grids of the 6-RUS robots
/// of `tests/error_estimate.rs`, thin and thick rods under heavy loads
/// included, span at most 2.1 rad, and there Richardson's ratio holds;
/// those of the continuum Stewart–Gough on 4 steps span 3.4 to 17 rad.
pub(crate) const RESOLVED_BENDING: f64 = 2.5;

/// The most bending (rad) that one step of a grid of `steps` spans on any
/// rod of `sys` at `x`: the rod's length times its
/// [`crate::rod::Rod::wavenumber`] at its base, over the steps.
pub(crate) fn bending_per_step(sys: &System, x: &Unknowns, steps: u32) -> f64 {
    let rods = leg::rods_at(sys.robot, sys.rod, &x.legs);
    let most = (0..LEGS)
        .map(|i| {
            let rod = rods.rod(i);
            rod.length() * rod.wavenumber(&x.legs[i].base_state(sys.robot, i))
        })
        .fold(0.0, f64::max);
    most / f64::from(steps.max(1))
}

/// Whether half the grid of `sys` (at least 2 steps) spans at most
/// `bending` rad a step on every rod at `x` ([`bending_per_step`]).
pub(crate) fn half_grid_within(sys: &System, x: &Unknowns, bending: f64) -> bool {
    let steps = sys.rod.steps();
    steps >= 2 && bending_per_step(sys, x, steps / 2) <= bending
}

/// Steps (at least `steps`, at most `max`) on which no step of a grid
/// spans more than [`RESOLVED_BENDING`] at `x`.
pub(crate) fn resolving_steps(sys: &System, x: &Unknowns, steps: u32, max: u32) -> u32 {
    let needed = (bending_per_step(sys, x, 1) / RESOLVED_BENDING).ceil();
    (needed.min(f64::from(max)) as u32).max(steps)
}

/// Which qualities every solve computes (both by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Checks {
    /// Compute [`crate::solver::Quality::error_estimate`] (and refine an
    /// automatic grid).
    pub error_estimate: bool,
    /// Compute [`crate::solver::Quality::stability`].
    pub stability: bool,
}

impl Checks {
    /// Neither quality: the solve alone.
    pub const NONE: Self = Self {
        error_estimate: false,
        stability: false,
    };
}

impl Default for Checks {
    fn default() -> Self {
        Self {
            error_estimate: true,
            stability: true,
        }
    }
}

/// The two parts of an error estimate (rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Estimate {
    /// Discretisation error: what a finer grid removes.
    pub discretisation: f64,
    /// Error left by the solver's residual: what a finer grid cannot remove.
    pub solver: f64,
}

impl Estimate {
    /// The reported estimate, the sum of both parts.
    pub fn total(&self) -> f64 {
        self.discretisation + self.solver
    }
}

/// The solution on half the grid, for [`estimate`] where the half grid
/// resolves the rods.
pub(crate) enum HalfGrid<'a> {
    /// The rod tips of the solution on half the grid.
    Tips(&'a Tips),
    /// The grid defect `r_N − r_M` at the solution, from the two-grid
    /// iteration that reached it ([`super::two_grid::GridDefect`]).
    Defect(&'a Vec42),
}

/// What a solution is compared with for its error estimate.
pub(crate) enum Compared<'a> {
    /// The solution on half the grid, where half the grid resolves the rods.
    Half(HalfGrid<'a>),
    /// Twice the steps ([`against_double`]: on a one-step grid, and where
    /// the half grid does not resolve the rods, [`bending_per_step`]), with
    /// the Jacobian blocks on the grid itself if at hand (the stability
    /// test's, [`super::stability::Sensitivities`]), else integrated.
    Double(Option<&'a Blocks>),
}

/// Error estimate (rad or m) of the primary outputs of the converged
/// `point` of `sys`, with the Newton matrix `h`, compared with `compared`.
pub(crate) fn estimate(
    sys: &System,
    point: &Iterate,
    h: &Factored,
    compared: Compared,
) -> Estimate {
    let x = &point.x;
    let n = sys.rod.steps();
    let solver = primary(sys, x, h.solve(&point.r));
    let discretisation = match compared {
        Compared::Half(half) => {
            debug_assert!(n >= 2, "half-grid solution of {n} steps");
            let ratio = (f64::from(n) / f64::from(n / 2)).powf(ORDER);
            // `r_M − r_N` at x: the half grid's residual less this one's.
            let difference = match half {
                HalfGrid::Tips(tips) => sys.residual_from_tips(x, tips) - point.r,
                HalfGrid::Defect(d) => -d,
            };
            primary(sys, x, h.solve(&difference)) / (0.5 * (ratio - 1.0))
        }
        Compared::Double(exact) => against_double(sys, point, exact),
    };
    Estimate {
        discretisation,
        solver,
    }
}

/// `|x_2N − x_N|` on the primary outputs (rad or m): one Newton step on
/// twice the steps of `sys` from `point`, `J⁻¹ (r_2N(x_N) − r_N(x_N))`,
/// with the Jacobian `J` on the grid of `sys` itself (not the coarser
/// Newton matrix of the solve, which need not resolve the rods either):
/// the blocks `exact` of it at `point`, or integrated there without them;
/// infinite where `J` is singular.
fn against_double(sys: &System, point: &Iterate, exact: Option<&Blocks>) -> f64 {
    let double = sys.rod.with_steps(2 * sys.rod.steps());
    let fine = System {
        rod: &double,
        ..*sys
    };
    let on_grid = System {
        jacobian_rod: sys.rod,
        ..*sys
    };
    let difference = fine.residual(&point.x) - point.r;
    let j = match exact {
        Some(blocks) => {
            let origin = Origin {
                at: Basis {
                    x: point.x,
                    wrench: sys.wrench,
                    steps: sys.rod.steps(),
                },
                path: None,
            };
            newton::factor_blocks(&on_grid, blocks, origin)
        }
        None => newton::factor(&on_grid, &point.x),
    };
    j.map_or(f64::INFINITY, |j| {
        primary(sys, &point.x, j.solve(&difference))
    })
}

/// Max-norm of the primary outputs of the unknown step `dx` (infinite if
/// there is none or it is not finite).
fn primary(sys: &System, x: &Unknowns, dx: Option<Vec42>) -> f64 {
    let Some(dx) = dx.filter(|d| d.iter().all(|v| v.is_finite())) else {
        return f64::INFINITY;
    };
    match sys.mode {
        Mode::Inverse => (0..LEGS)
            .filter_map(|i| sys.column(i, Q1))
            .map(|c| dx[c].abs())
            .fold(0.0, f64::max),
        Mode::Forward => {
            let dp = dx.fixed_rows::<3>(36).amax();
            let dth: Vector3<f64> = dx.fixed_rows::<3>(39).into_owned();
            let drpy = rpy_rate_matrix(&x.pose.rpy())
                .try_inverse()
                .map_or(f64::INFINITY, |e| (e * dth).amax());
            dp.max(drpy)
        }
    }
}

/// The coarser grid that an automatic grid of `steps` with the
/// discretisation error `est` returns to: half the steps, but not below the
/// start grid `min`, if that grid still meets the bound `target` by the
/// refinement margin (its error grows by the step ratio to the method's
/// order, 256 times for half the steps).
pub(crate) fn coarser_steps(steps: u32, est: f64, min: u32, target: f64) -> Option<u32> {
    let coarse = (steps / 2).max(min);
    let growth = (f64::from(steps) / f64::from(coarse)).powf(ORDER);
    (coarse < steps && est * growth < REFINE_MARGIN * target).then_some(coarse)
}

/// A refined grid has at least this many times the steps (its error is
/// 1.5⁸ ≈ 26 times smaller): the smallest grid that meets the margin, and
/// still far enough from the bound that a slowly growing error (a load
/// ramp) does not refine again at every solve.
const MIN_REFINEMENT: f64 = 1.5;

/// Steps that bring the estimate `est` of a grid of `steps` to
/// [`REFINE_MARGIN`] × `target` at the method's order, at least
/// [`MIN_REFINEMENT`] times the steps (4 times for an estimate that is not
/// finite) and at most `max`.
pub(crate) fn refined_steps(steps: u32, est: f64, max: u32, target: f64) -> u32 {
    let factor = if est.is_finite() {
        let ratio = (est / (REFINE_MARGIN * target)).max(1.0);
        ratio.powf(1.0 / ORDER).max(MIN_REFINEMENT)
    } else {
        4.0
    };
    let n = (f64::from(steps) * factor).ceil();
    (n.min(f64::from(max)) as u32).max(steps + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_aims_at_the_error_target_and_the_tolerance() {
        let p = SolverSettings::default();
        let aim = Aim {
            discretisation: ERROR_TARGET,
            solver: None,
            tolerance: p.tolerance,
        };
        assert_eq!(Aim::of(&p), aim);
        let asked = Aim::of(&SolverSettings {
            accuracy: 1e-11,
            ..p
        });
        assert_eq!(asked.discretisation + asked.solver.unwrap(), 1e-11);
        assert!(asked.tolerance <= 1e-12, "{asked:?}");
        // A loose accuracy keeps the tighter tolerance of the parameters.
        let loose = Aim::of(&SolverSettings {
            accuracy: 1e-6,
            ..p
        });
        assert_eq!(loose.tolerance, p.tolerance);
    }

    #[test]
    fn polishing_scales_the_tolerance_by_the_excess_of_the_solver_part() {
        let aim = Aim::of(&SolverSettings {
            accuracy: 1e-11,
            ..SolverSettings::default()
        });
        let est = |solver| Estimate {
            discretisation: 0.0,
            solver,
        };
        // Within its half of 1e-11: nothing to do.
        assert_eq!(aim.polish_tolerance(&est(4e-12), 1e-12), None);
        // Four times its bound: the residual divided by 4, with the margin.
        let tol = aim.polish_tolerance(&est(2e-11), 8e-13).unwrap();
        assert!((tol - 8e-13 / 4.0 * POLISH_MARGIN).abs() < 1e-27, "{tol:e}");
        // Never below rounding, and not at all where the residual is there.
        assert_eq!(aim.polish_tolerance(&est(1.0), 1e-12), Some(MIN_TOLERANCE));
        assert_eq!(aim.polish_tolerance(&est(1e-10), MIN_TOLERANCE), None);
        assert_eq!(aim.polish_tolerance(&est(f64::NAN), f64::NAN), None);
        // The default reports the solver part, never polishes.
        let default = Aim::of(&SolverSettings::default());
        assert_eq!(default.polish_tolerance(&est(1.0), 1e-10), None);
    }

    #[test]
    fn refinement_takes_the_smallest_grid_that_meets_the_margin() {
        // 4 steps leaving 3e-9: the error must shrink 12 times, 12^(1/8) =
        // 1.36, so 1.5 times the steps.
        assert_eq!(refined_steps(4, 3e-9, 1024, ERROR_TARGET), 6);
        // 1e-6: 4000 times, 4000^(1/8) = 2.82, 11.3 steps.
        assert_eq!(refined_steps(4, 1e-6, 1024, ERROR_TARGET), 12);
        // Just above the bound: still at least 1.5 times.
        assert_eq!(refined_steps(8, 1.01e-9, 1024, ERROR_TARGET), 12);
        assert_eq!(refined_steps(4, f64::INFINITY, 1024, ERROR_TARGET), 16);
        assert_eq!(refined_steps(4, f64::NAN, 1024, ERROR_TARGET), 16);
        assert_eq!(refined_steps(600, 1e-6, 1024, ERROR_TARGET), 1024);
        // A one-step grid still gains a step.
        assert_eq!(refined_steps(1, 2e-9, 1024, ERROR_TARGET), 2);
    }

    #[test]
    fn coarsening_returns_towards_the_start_grid_with_the_margin() {
        // 6 back to 4 multiplies the error by 1.5^8 = 25.6.
        assert_eq!(coarser_steps(6, 9e-12, 4, ERROR_TARGET), Some(4));
        assert_eq!(coarser_steps(6, 1.1e-11, 4, ERROR_TARGET), None);
        // 16 to 8: 256 times.
        assert_eq!(coarser_steps(16, 9e-13, 4, ERROR_TARGET), Some(8));
        assert_eq!(coarser_steps(16, 1e-12, 4, ERROR_TARGET), None);
        assert_eq!(coarser_steps(4, 0.0, 4, ERROR_TARGET), None);
        assert_eq!(coarser_steps(5, f64::NAN, 4, ERROR_TARGET), None);
    }

    #[test]
    fn a_refined_grid_is_not_coarsened_at_once() {
        // After a refinement the estimate is near the margin; the coarser
        // grid it came from would exceed it, so the grid stays.
        for est in [1.01e-9, 3e-9, 1e-7, 1e-5] {
            let fine = refined_steps(4, est, 1024, ERROR_TARGET);
            let est_fine = est * (4.0 / f64::from(fine)).powf(ORDER);
            assert!(
                est_fine <= REFINE_MARGIN * ERROR_TARGET * 1.0001,
                "{est}: {fine} steps"
            );
            assert_eq!(
                coarser_steps(fine, est_fine, 4, ERROR_TARGET),
                None,
                "{est}: {fine} steps"
            );
        }
    }
}
