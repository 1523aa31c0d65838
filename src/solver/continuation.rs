//! Pseudo-arclength continuation of the shooting system from a converged
//! solution towards new inputs, with fold detection.
//!
//! The inputs move along the path `target(t) = from.lerp(to, t)`,
//! `t ∈ [0, 1]`. The solutions `(x, t)` form a curve; it is followed by its
//! arc length `s` in the space of the 42 unknowns and `t` (mixed units,
//! all of order one: N, N·m, rad), so that the walk goes round a turning
//! point instead of stalling before it:
//!
//! - predictor: a step `ds` along the unit tangent `τ = ±(dx/dt, 1)/|…|`,
//!   where `J dx/dt = -∂r/∂t`;
//! - corrector: Newton on `r(x, t) = 0` together with `τ · ((x, t) - base) = ds`,
//!   solved by block elimination with the factored Newton matrix `J`;
//! - the tangent's orientation is carried from step to step (`τ_new · τ_old > 0`).
//!
//! A **fold** (turning point) is where `dt/ds`, the `t` component of the
//! oriented tangent, changes sign: the solution branch turns back before
//! reaching `t = 1`. Along this branch the target is out of reach, and that
//! is reported as [`SolveError::Fold`] with the largest `t` reached: a proof
//! from the path, not a budget that ran out. A walk whose step collapses
//! without such a sign change reports [`SolveError::NotConverged`].

use super::error::SolveError;
use super::newton::{self, Converged, Factored, Iterate};
use super::system::{System, Unknowns, Vec42};
use super::target::Target;

/// Settings of one continuation.
pub(crate) struct Settings {
    /// Residual tolerance (max-norm, mixed units).
    pub tol: f64,
    /// First step, as a fraction of the input path.
    pub first_dt: f64,
}

/// Most continuation steps before the walk gives up (without proof).
const MAX_STEPS: u32 = 200;
/// Most corrector iterations per step.
const MAX_CORRECTOR: u32 = 8;
/// The step may shrink to this fraction of the first one.
const MIN_STEP_FRACTION: f64 = 1.0 / 4096.0;
/// Residual tolerance (max-norm) of the points on the way, which only
/// carry the tangent; the end point meets the solver's tolerance.
const PATH_TOLERANCE: f64 = 1e-6;
/// A corrector iteration must shrink the residual by this factor.
const CORRECTOR_CONTRACTION: f64 = 0.7;
/// Finite-difference increment of `t` for `∂r/∂t` (the inputs enter the
/// residual without integration, so this costs no rod integration).
const DT_FD: f64 = 1e-7;

/// A converged point of the path with its tangent.
struct PathPoint {
    it: Iterate,
    t: f64,
    h: Factored,
    /// `dx/dt` (unknown space).
    dxdt: Vec42,
    /// Unit tangent, unknown part and `t` part.
    tau: (Vec42, f64),
}

/// The system and the unknowns (with the inputs in them) at `t`.
fn at<'a>(
    make: &impl Fn(&Target) -> System<'a>,
    from: &Target,
    to: &Target,
    t: f64,
    x: &Unknowns,
) -> (System<'a>, Unknowns) {
    let tg = if t >= 1.0 { *to } else { from.lerp(to, t) };
    (make(&tg), tg.apply_to(x))
}

/// `∂r/∂t` at the converged point `it` of `t`, by a one-sided difference
/// that needs no integration (the inputs only move rod bases or the
/// platform targets).
fn residual_rate<'a>(
    make: &impl Fn(&Target) -> System<'a>,
    from: &Target,
    to: &Target,
    t: f64,
    it: &Iterate,
) -> Vec42 {
    let (dt, sign) = if t + DT_FD <= 1.0 {
        (DT_FD, 1.0)
    } else {
        (-DT_FD, -1.0)
    };
    let (sys, y) = at(make, from, to, t + dt, &it.x);
    let tips = sys.shifted_tips(&it.x, &it.tips, &y);
    (sys.residual_from_tips(&y, &tips) - it.r) * (sign / DT_FD)
}

/// Tangent data at a converged point: factorisation, `dx/dt` and the unit
/// tangent oriented along `prev` (or towards increasing `t`).
fn path_point<'a>(
    make: &impl Fn(&Target) -> System<'a>,
    from: &Target,
    to: &Target,
    t: f64,
    it: Iterate,
    prev: Option<&(Vec42, f64)>,
) -> Result<PathPoint, SolveError> {
    let (sys, _) = at(make, from, to, t, &it.x);
    let h = newton::factor(&sys, &it.x).ok_or(SolveError::Singular { iteration: 0 })?;
    let rt = residual_rate(make, from, to, t, &it);
    let dxdt = h
        .solve(&(-rt))
        .filter(|v| v.iter().all(|c| c.is_finite()))
        .ok_or(SolveError::Singular { iteration: 0 })?;
    let norm = (dxdt.norm_squared() + 1.0).sqrt();
    let mut tau = (dxdt / norm, 1.0 / norm);
    let flip = match prev {
        Some(p) => p.0.dot(&tau.0) + p.1 * tau.1 < 0.0,
        None => false,
    };
    if flip {
        tau = (-tau.0, -tau.1);
    }
    Ok(PathPoint {
        it,
        t,
        h,
        dxdt,
        tau,
    })
}

/// One predictor-corrector step from `base`: of arc length `ds`, or, with
/// `land`, onto `t = 1` (the end of the path, with `t` held there). The
/// converged point and its `t`, or `None` if the corrector does not converge.
fn step<'a>(
    make: &impl Fn(&Target) -> System<'a>,
    from: &Target,
    to: &Target,
    base: &PathPoint,
    ds: f64,
    land: bool,
    tol: f64,
) -> Option<(Iterate, f64, u32)> {
    let (tau_x, tau_t) = &base.tau;
    let (sys0, _) = at(make, from, to, base.t, &base.it.x);
    let (mut x, mut t) = if land {
        let dt = 1.0 - base.t;
        (sys0.apply(&base.it.x, &(base.dxdt * dt), 1.0), 1.0)
    } else {
        (
            sys0.apply(&base.it.x, &(tau_x * ds), 1.0),
            base.t + tau_t * ds,
        )
    };
    // Offsets from the predicted point, for the arclength condition.
    let mut disp = Vec42::zeros();
    let mut dt_acc = 0.0;
    let mut last = f64::INFINITY;
    // `J b = -∂r/∂t` at the base serves every corrector iteration (chord).
    let b = base.dxdt;
    let denom = tau_x.dot(&b) + tau_t;
    for k in 0..MAX_CORRECTOR {
        if !(0.0..=1.0).contains(&t) {
            return None;
        }
        let (sys, y) = at(make, from, to, t, &x);
        let it = Iterate::at(&sys, y);
        let size = it.r.amax();
        if !size.is_finite() || (last.is_finite() && size > CORRECTOR_CONTRACTION * last) {
            return None;
        }
        if size <= tol {
            return Some((it, t, k + 1));
        }
        last = size;
        let a = base.h.solve(&(-it.r))?;
        let (dx, dt) = if land {
            (a, 0.0)
        } else {
            let g = tau_x.dot(&disp) + tau_t * dt_acc;
            let dt = (-g - tau_x.dot(&a)) / denom;
            (a + b * dt, dt)
        };
        if !dt.is_finite() || !dx.iter().all(|v| v.is_finite()) {
            return None;
        }
        x = sys.apply(&it.x, &dx, 1.0);
        t = (t + dt).min(1.0);
        disp += dx;
        dt_acc += dt;
    }
    None
}

/// Follow the solution curve from the converged `start` (inputs `from`) to
/// `to`. Returns the converged solution at `to` and whether a joint angle
/// jumped by more than `jump_angle` (rad) between consecutive path points
/// (a change of branch); [`SolveError::Fold`] if the branch turns back
/// first; [`SolveError::NotConverged`] if the step collapses without a fold.
pub(crate) fn follow<'a>(
    make: impl Fn(&Target) -> System<'a>,
    from: &Target,
    to: &Target,
    start: &Iterate,
    settings: &Settings,
    joint_jump: impl Fn(&Unknowns, &Unknowns) -> f64,
    jump_angle: f64,
) -> Result<(Converged, bool), SolveError> {
    let mut base = path_point(&make, from, to, 0.0, *start, None)?;
    let ds0 = settings.first_dt / base.tau.1.abs().max(1e-12);
    let mut ds = ds0;
    let mut t_max: f64 = 0.0;
    let mut jumped = false;
    let mut iterations = 0;
    let mut best = f64::INFINITY;
    for _ in 0..MAX_STEPS {
        // A step that would pass the end of the path lands on it instead.
        let land = base.tau.1 > 0.0 && base.t + base.tau.1 * ds >= 1.0;
        // Points on the way only carry the tangent: a looser tolerance.
        let tol = if land {
            settings.tol
        } else {
            settings.tol.max(PATH_TOLERANCE)
        };
        match step(&make, from, to, &base, ds, land, tol) {
            Some((it, t, k)) => {
                iterations += k;
                best = best.min(it.r.amax());
                jumped |= joint_jump(&base.it.x, &it.x) > jump_angle;
                if land {
                    let residual = it.r.amax();
                    let point = Converged {
                        point: it,
                        iterations,
                        residual,
                        contraction: None,
                    };
                    return Ok((point, jumped));
                }
                let next = path_point(&make, from, to, t, it, Some(&base.tau))?;
                t_max = t_max.max(t);
                if next.tau.1 < 0.0 && base.tau.1 > 0.0 {
                    return Err(SolveError::Fold { fraction: t_max });
                }
                base = next;
                // Grow after an easy corrector, shrink after a hard one.
                ds *= match k {
                    0..=3 => 2.0,
                    4..=5 => 1.0,
                    _ => 0.7,
                };
            }
            None if land => ds = 0.5 * (1.0 - base.t) / base.tau.1,
            None => {
                ds *= 0.5;
                if ds < ds0 * MIN_STEP_FRACTION {
                    break;
                }
            }
        }
    }
    Err(SolveError::NotConverged {
        iterations,
        residual: best.min(start.r.amax()),
    })
}
