//! Newton's method with Jacobian reuse and a backtracking line search.
//!
//! The Newton matrix is kept factored between iterations and between solves
//! (a warm start's first steps reuse it as a chord method). It is refreshed
//! when a reused matrix contracts the residual by less than
//! [`REFRESH_CONTRACTION`], or when it fails to reduce it at all; with a
//! fresh matrix the step is halved until the residual 2-norm decreases
//! (Armijo condition).

use nalgebra::{Const, LU};

use super::error::SolveError;
use super::system::{System, Unknowns, Vec42, DIM};

/// Factored Newton matrix.
pub(crate) type Lu = LU<f64, Const<DIM>, Const<DIM>>;

/// A reused factorisation is refreshed when `|r_new| > REFRESH_CONTRACTION |r_old|`.
const REFRESH_CONTRACTION: f64 = 0.2;
/// Smallest line-search step before giving up.
const MIN_STEP: f64 = 1.0 / 1024.0;

/// A converged Newton solve.
pub(crate) struct Converged {
    pub x: Unknowns,
    pub iterations: u32,
    pub residual: f64,
}

/// Solve `sys` from `x0` until the residual max-norm is ≤ `tol`, reusing and
/// updating the factorisation in `lu`.
pub(crate) fn solve(
    sys: &System,
    x0: Unknowns,
    tol: f64,
    max_iter: u32,
    lu: &mut Option<Lu>,
) -> Result<Converged, SolveError> {
    let mut x = x0;
    let mut r = sys.residual(&x);
    let mut best = r.amax();
    if !best.is_finite() {
        *lu = None;
        return Err(SolveError::NotConverged {
            iterations: 0,
            residual: best,
        });
    }
    let mut iterations = 0;
    while best > tol {
        if iterations >= max_iter {
            return Err(SolveError::NotConverged {
                iterations,
                residual: best,
            });
        }
        iterations += 1;
        let fresh = lu.is_none();
        if fresh {
            let (r_new, jac) = sys.residual_jacobian(&x);
            r = r_new;
            let f = jac.lu();
            if !f.is_invertible() {
                return Err(SolveError::Singular {
                    iteration: iterations,
                });
            }
            *lu = Some(f);
        }
        let Some(dx) = lu.as_ref().and_then(|f| f.solve(&r)) else {
            *lu = None;
            return Err(SolveError::Singular {
                iteration: iterations,
            });
        };
        match line_search(sys, &x, &r, &dx, fresh) {
            Some((x_new, r_new, ratio)) => {
                if ratio > REFRESH_CONTRACTION {
                    *lu = None;
                }
                x = x_new;
                r = r_new;
                best = r.amax();
            }
            None if fresh => {
                return Err(SolveError::NotConverged {
                    iterations,
                    residual: best,
                });
            }
            None => *lu = None,
        }
    }
    Ok(Converged {
        x,
        iterations,
        residual: best,
    })
}

/// Try `x - α dx`; returns the accepted point, its residual and the
/// contraction ratio `|r_new| / |r|` (2-norms).
fn line_search(
    sys: &System,
    x: &Unknowns,
    r: &Vec42,
    dx: &Vec42,
    fresh: bool,
) -> Option<(Unknowns, Vec42, f64)> {
    let phi0 = r.norm();
    let mut alpha = 1.0;
    while alpha >= MIN_STEP {
        let xt = sys.apply(x, dx, -alpha);
        let rt = sys.residual(&xt);
        let phi = rt.norm();
        if phi.is_finite() && phi <= (1.0 - 1e-4 * alpha) * phi0 {
            return Some((xt, rt, phi / phi0));
        }
        if !fresh {
            return None;
        }
        alpha *= 0.5;
    }
    None
}
