//! Quasi-Newton iteration with a backtracking line search.
//!
//! The solver keeps an approximation `H ≈ J⁻¹` of the inverse Newton
//! matrix between iterations and between solves. A fresh `H` comes from the
//! structured Jacobian (per-leg forward sensitivities) and an LU
//! factorisation; every accepted step then improves it by Broyden's "good"
//! rank-one update, so a warm start converges superlinearly without new
//! Jacobians. `H` is rebuilt when a step with a reused `H` fails to reduce the
//! residual or contracts it by less than [`REFRESH_CONTRACTION`]. With a fresh
//! `H` the step is halved until the residual 2-norm decreases (Armijo).

use super::error::SolveError;
use super::system::{Mat42, System, Unknowns, Vec42};

/// Approximate inverse Newton matrix, carried between solves.
pub(crate) type InverseJacobian = Mat42;

/// A reused `H` is rebuilt after a step with `|r_new| > REFRESH_CONTRACTION |r_old|`.
const REFRESH_CONTRACTION: f64 = 0.5;
/// Smallest line-search step before giving up.
const MIN_STEP: f64 = 1.0 / 1024.0;

/// A converged solve.
pub(crate) struct Converged {
    pub x: Unknowns,
    pub iterations: u32,
    pub residual: f64,
}

/// Fresh `H = J(x)⁻¹` and the residual at `x`.
pub(crate) fn fresh_inverse(sys: &System, x: &Unknowns) -> Option<(Vec42, InverseJacobian)> {
    let (r, jac) = sys.residual_jacobian(x);
    let h = jac.lu().try_inverse()?;
    h.iter().all(|v| v.is_finite()).then_some((r, h))
}

/// Solve `sys` from `x0` (residual `r0` there, if already known) until the
/// residual max-norm is ≤ `tol`, reusing and updating `h`.
pub(crate) fn solve(
    sys: &System,
    x0: Unknowns,
    r0: Option<Vec42>,
    tol: f64,
    max_iter: u32,
    h: &mut Option<InverseJacobian>,
) -> Result<Converged, SolveError> {
    let mut x = x0;
    let mut r = r0.unwrap_or_else(|| sys.residual(&x));
    let mut best = r.amax();
    if !best.is_finite() {
        *h = None;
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
        let fresh = h.is_none();
        if fresh {
            let (r_new, inv) = fresh_inverse(sys, &x).ok_or(SolveError::Singular {
                iteration: iterations,
            })?;
            r = r_new;
            *h = Some(inv);
        }
        let Some(hm) = h.as_mut() else {
            unreachable!("H was just set")
        };
        let dx = -(*hm * r);
        match line_search(sys, &x, &r, &dx, fresh) {
            Some((x_new, r_new, alpha)) => {
                let ratio = r_new.norm() / r.norm();
                broyden_update(hm, &(dx * alpha), &(r_new - r));
                if ratio > REFRESH_CONTRACTION {
                    *h = None;
                }
                x = x_new;
                r = r_new;
                best = r.amax();
            }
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
        x,
        iterations,
        residual: best,
    })
}

/// Broyden's good update of the inverse: `H += (s - H y) sᵀ H / (sᵀ H y)`.
fn broyden_update(h: &mut InverseJacobian, s: &Vec42, y: &Vec42) {
    let hy = *h * y;
    let denom = s.dot(&hy);
    if denom.abs() <= 1e-300 || !denom.is_finite() {
        return;
    }
    let sth = h.tr_mul(s); // (sᵀ H)ᵀ
    h.ger(1.0 / denom, &(s - hy), &sth, 1.0);
}

/// Try `x + α dx` for α = 1, ½, ¼, … (only α = 1 with a reused `H`);
/// returns the accepted point, its residual and α.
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
        let xt = sys.apply(x, dx, alpha);
        let rt = sys.residual(&xt);
        let phi = rt.norm();
        if phi.is_finite() && phi <= (1.0 - 1e-4 * alpha) * phi0 {
            return Some((xt, rt, alpha));
        }
        if !fresh {
            return None;
        }
        alpha *= 0.5;
    }
    None
}
