//! How a rod's tip is held, as six equations: the residual of the tip's
//! constraint and its linearisation in a tangent. The same rows form the
//! shooting Jacobian's leg block and the Jacobi matrix of the rod's
//! conjugate-point test (`stability.rs`), so both see the same constraint.
//!
//! Rows (target position `p_t`, world, m; target frame `R_t`, tip frame →
//! world; `E = R_tᵀ R(L)`):
//!
//! | hold | rows 0–2 (m) | rows 3–5 |
//! |---|---|---|
//! | [`TipHold::Ball`] | `p(L) − p_t` | `m(L)` (N·m, world) |
//! | [`TipHold::Clamp`] | `p(L) − p_t` | `½ vee(E − Eᵀ)` (rad) |
//! | [`TipHold::FreeTwist`] | `p(L) − p_t` | `(E e_z)_x`, `(E e_z)_y` (rad), `m(L) · R(L) e_z` (N·m) |
//! | [`TipHold::FreeTwistGauge`] | `p(L) − p_t` | `(E e_z)_x`, `(E e_z)_y` (rad), 0 |
//!
//! [`TipHold::FreeTwistGauge`] is a tip free to twist on a rod whose twist
//! is free at the base too and undetermined: the solver adds the twist
//! gauge's unknown itself as row 5 (the leg's sixth base tangent is zero;
//! [`jacobi_matrix`] puts the one in that row).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::{RodState, RodTangent};
use crate::model::rotation::skew;

/// The constraint at a rod's tip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TipHold {
    /// Position held, no moment (a spherical joint).
    Ball,
    /// Position and frame held (clamped).
    Clamp,
    /// Position and tangent held, twisting moment zero.
    FreeTwist,
    /// Position and tangent held; the twist is a gauge (see the module
    /// docs).
    FreeTwistGauge,
}

/// `vee` of the skew part of `a`: `½ (a₃₂ − a₂₃, a₁₃ − a₃₁, a₂₁ − a₁₂)`.
fn skew_part(a: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        a[(2, 1)] - a[(1, 2)],
        a[(0, 2)] - a[(2, 0)],
        a[(1, 0)] - a[(0, 1)],
    )
}

/// `[a; b]` of two 3-vectors.
pub(crate) fn stacked(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl TipHold {
    /// The six residuals of `tip` against the target position `p_t` and
    /// frame `r_t` (see the module docs).
    pub fn residual(self, tip: &RodState, p_t: &Vector3<f64>, r_t: &Matrix3<f64>) -> Vector6<f64> {
        let e = tip.p - p_t;
        let rows = match self {
            Self::Ball => tip.m,
            Self::Clamp => skew_part(&(r_t.transpose() * tip.r)),
            Self::FreeTwist | Self::FreeTwistGauge => {
                let z = tip.r.column(2).into_owned();
                let local = r_t.tr_mul(&z);
                let twist = if self == Self::FreeTwist {
                    tip.m.dot(&z)
                } else {
                    0.0
                };
                Vector3::new(local.x, local.y, twist)
            }
        };
        stacked(&e, &rows)
    }

    /// The change of [`TipHold::residual`] along the tangent `d` at `tip`
    /// (target frame `r_t` fixed).
    pub fn rows(self, tip: &RodState, r_t: &Matrix3<f64>, d: &RodTangent) -> Vector6<f64> {
        let rows = match self {
            Self::Ball => d.dm,
            Self::Clamp => {
                let e = r_t.transpose() * tip.r;
                skew_part(&(e * skew(&d.theta)))
            }
            Self::FreeTwist | Self::FreeTwistGauge => {
                let z = tip.r.column(2).into_owned();
                let dz = tip.r * d.theta.cross(&Vector3::z());
                let local = r_t.tr_mul(&dz);
                let twist = if self == Self::FreeTwist {
                    d.dm.dot(&z) + tip.m.dot(&dz)
                } else {
                    0.0
                };
                Vector3::new(local.x, local.y, twist)
            }
        };
        stacked(&d.dp, &rows)
    }

    /// The change of rows 3–5 of [`TipHold::residual`] with a turn `δθ`
    /// (world frame, rad) of the target frame, `r_t ← exp([δθ]×) r_t`:
    /// column `k` for `δθ = e_k`.
    pub fn frame_rows(self, tip: &RodState, r_t: &Matrix3<f64>) -> Matrix3<f64> {
        let mut out = Matrix3::zeros();
        for k in 0..3 {
            let w = Vector3::ith(k, 1.0);
            let col = match self {
                Self::Ball => Vector3::zeros(),
                Self::Clamp => {
                    // δE = −R_tᵀ [w]× R(L).
                    let de = -(r_t.transpose() * skew(&w) * tip.r);
                    skew_part(&de)
                }
                Self::FreeTwist | Self::FreeTwistGauge => {
                    let z = tip.r.column(2).into_owned();
                    let local = -r_t.tr_mul(&w.cross(&z));
                    Vector3::new(local.x, local.y, 0.0)
                }
            };
            out.set_column(k, &col);
        }
        out
    }
}

/// The Jacobi matrix of six tangents `dirs` (columns) under the hold
/// `hold` at `state` with the target frame `r_t`: column `k` is
/// [`TipHold::rows`] of `dirs[k]`; for [`TipHold::FreeTwistGauge`] the
/// gauge's row 5 is `e_5` (its unknown is the sixth).
pub fn jacobi_matrix(
    hold: TipHold,
    state: &RodState,
    r_t: &Matrix3<f64>,
    dirs: &[RodTangent; 6],
) -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    for (k, d) in dirs.iter().enumerate() {
        j.set_column(k, &hold.rows(state, r_t, d));
    }
    if hold == TipHold::FreeTwistGauge {
        j[(5, 5)] = 1.0;
    }
    j
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotation::exp_so3;

    fn state() -> RodState {
        RodState {
            p: Vector3::new(0.1, -0.2, 0.4),
            r: exp_so3(&Vector3::new(0.2, -0.1, 0.3)),
            n: Vector3::new(0.5, 0.2, -1.0),
            m: Vector3::new(0.02, -0.01, 0.03),
        }
    }

    #[test]
    fn rows_are_the_derivatives_of_the_residuals() {
        let (tip, p_t) = (state(), Vector3::new(0.09, -0.19, 0.41));
        let r_t = exp_so3(&Vector3::new(0.15, -0.05, 0.25));
        let d = RodTangent {
            dp: Vector3::new(0.3, -0.1, 0.2),
            theta: Vector3::new(-0.4, 0.7, 0.2),
            dn: Vector3::zeros(),
            dm: Vector3::new(0.02, 0.01, -0.03),
        };
        let h = 1e-6;
        for hold in [
            TipHold::Ball,
            TipHold::Clamp,
            TipHold::FreeTwist,
            TipHold::FreeTwistGauge,
        ] {
            let moved = |t: f64| RodState {
                p: tip.p + d.dp * t,
                r: tip.r * exp_so3(&(d.theta * t)),
                n: tip.n,
                m: tip.m + d.dm * t,
            };
            let fd = (hold.residual(&moved(h), &p_t, &r_t) - hold.residual(&moved(-h), &p_t, &r_t))
                / (2.0 * h);
            let rows = hold.rows(&tip, &r_t, &d);
            assert!((fd - rows).amax() < 1e-8, "{hold:?}: {fd} vs {rows}");
            let frame = hold.frame_rows(&tip, &r_t);
            for k in 0..3 {
                let w = Vector3::ith(k, 1.0);
                let turned = |t: f64| exp_so3(&(w * t)) * r_t;
                let fd = (hold.residual(&tip, &p_t, &turned(h))
                    - hold.residual(&tip, &p_t, &turned(-h)))
                    / (2.0 * h);
                let col = frame.column(k);
                let diff = (fd.fixed_rows::<3>(3) - col).amax();
                assert!(diff < 1e-8, "{hold:?} frame column {k}: {diff}");
            }
        }
    }
}
