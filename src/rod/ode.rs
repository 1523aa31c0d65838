//! Right-hand side of the Cosserat rod ODE and of its variational
//! (tangent) equations.
//!
//! Rod ODE (`model.md`), all vectors world frame except `v`, `u` (rod frame):
//! `p' = R v`, `R' = R û`, `m' = -p' × n`, `n(s) = n0 - f s`, with
//! `v = Kse⁻¹ Rᵀ n + (0, 0, 1)` and `u = Kbt⁻¹ Rᵀ m + (kappa, 0, 0)`.
//!
//! Tangents perturb the state as `p + δp`, `R exp([θ]×)` (θ in the rod frame),
//! `m + δm`, `n + δn` (δn constant along s). Linearising gives
//! `δv = Kse⁻¹ (Rᵀ δn - θ × Rᵀ n)`, `δu = Kbt⁻¹ (Rᵀ δm - θ × Rᵀ m)`,
//! `δp' = R (θ × v + δv)`, `θ' = θ × u + δu`, `δm' = -(δp' × n + p' × δn)`.

use nalgebra::{Matrix3, Vector3};

use super::quat::Quat;

/// Material and load constants of one rod.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RodConstants {
    /// `Kse⁻¹` diagonal, 1/N.
    pub kse_inv: Vector3<f64>,
    /// `Kbt⁻¹` diagonal, 1/(N·m²).
    pub kbt_inv: Vector3<f64>,
    /// Precurvature about the local x axis, 1/m.
    pub kappa: f64,
    /// Distributed load per unit length `f`, world frame, N/m.
    pub weight: Vector3<f64>,
}

/// Integrated part of the state at one arc length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point {
    pub p: Vector3<f64>,
    pub q: Quat,
    pub m: Vector3<f64>,
}

/// Derivative of a [`Point`] with respect to arc length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointRate {
    pub p: Vector3<f64>,
    pub q: Quat,
    pub m: Vector3<f64>,
}

/// Tangent (perturbation) of the integrated state; `δn` is kept apart
/// because it is constant.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Tan {
    pub p: Vector3<f64>,
    pub th: Vector3<f64>,
    pub m: Vector3<f64>,
}

/// Quantities of one evaluation that the tangent equations reuse.
pub(crate) struct Stage {
    r: Matrix3<f64>,
    n: Vector3<f64>,
    rt_n: Vector3<f64>,
    rt_m: Vector3<f64>,
    v: Vector3<f64>,
    u: Vector3<f64>,
    p_s: Vector3<f64>,
}

impl RodConstants {
    /// Rate of the state `y` at arc length `s` (m) for base force `n0` (N).
    #[inline]
    pub fn rate(&self, s: f64, n0: &Vector3<f64>, y: &Point) -> (PointRate, Stage) {
        let r = y.q.to_matrix();
        let n = n0 - self.weight * s;
        let rt_n = r.tr_mul(&n);
        let rt_m = r.tr_mul(&y.m);
        let v = self.kse_inv.component_mul(&rt_n) + Vector3::z();
        let u = self.kbt_inv.component_mul(&rt_m) + Vector3::new(self.kappa, 0.0, 0.0);
        let p_s = r * v;
        let rate = PointRate {
            p: p_s,
            q: y.q.derivative(&u),
            m: -p_s.cross(&n),
        };
        let stage = Stage {
            r,
            n,
            rt_n,
            rt_m,
            v,
            u,
            p_s,
        };
        (rate, stage)
    }

    /// Rate of a tangent `t` (with constant force perturbation `dn`) at the
    /// stage `st` returned by [`RodConstants::rate`].
    #[inline]
    pub fn tangent_rate(&self, st: &Stage, t: &Tan, dn: &Vector3<f64>) -> Tan {
        let dv = self
            .kse_inv
            .component_mul(&(st.r.tr_mul(dn) - t.th.cross(&st.rt_n)));
        let du = self
            .kbt_inv
            .component_mul(&(st.r.tr_mul(&t.m) - t.th.cross(&st.rt_m)));
        let dp = st.r * (t.th.cross(&st.v) + dv);
        Tan {
            p: dp,
            th: t.th.cross(&st.u) + du,
            m: -(dp.cross(&st.n) + st.p_s.cross(dn)),
        }
    }
}
