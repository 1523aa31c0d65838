//! Right-hand side of the Cosserat rod ODE and of its variational
//! (tangent) equations.
//!
//! Rod ODE (`model.md`), all vectors world frame except `v`, `u` (rod frame):
//! `p' = R v`, `R' = R û`, `m' = -p' × n`, `n(s) = n0 - f s`, with
//! `v = Kse⁻¹ Rᵀ n + (0, 0, 1)` and `u = Kbt⁻¹ Rᵀ m + u*` (`u*` the
//! precurvature, rod frame).
//!
//! Tangents perturb the state as `p + δp`, `R exp([θ]×)` (θ in the rod frame),
//! `m + δm`, `n + δn` (δn constant along s). Linearising gives
//! `δv = Kse⁻¹ (Rᵀ δn - θ × Rᵀ n)`, `δu = Kbt⁻¹ (Rᵀ δm - θ × Rᵀ m)`,
//! `δp' = R (θ × v + δv)`, `θ' = θ × u + δu`, `δm' = -(δp' × n + p' × δn)`.
//!
//! Everything is generic over the scalar [`Real`]: `f64` for one rod, or a
//! SIMD lane type holding one rod per lane (see `lanes.rs`). The same
//! formulas, in the same order, run in both, so a lane's result is
//! bit-identical to the one-rod result.

use nalgebra::{Matrix3, Vector3};

use super::quat::Quat;
use super::scalar::{zero3, Real};

/// `r v`, written out so that it inlines into the SIMD kernels (nalgebra's
/// generic product does not, and costs a call per stage).
#[inline(always)]
fn mul<T: Real>(r: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        r.m11 * v.x + r.m12 * v.y + r.m13 * v.z,
        r.m21 * v.x + r.m22 * v.y + r.m23 * v.z,
        r.m31 * v.x + r.m32 * v.y + r.m33 * v.z,
    )
}

/// `rᵀ v`, written out as [`mul`].
#[inline(always)]
fn tr_mul<T: Real>(r: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        r.m11 * v.x + r.m21 * v.y + r.m31 * v.z,
        r.m12 * v.x + r.m22 * v.y + r.m32 * v.z,
        r.m13 * v.x + r.m23 * v.y + r.m33 * v.z,
    )
}

/// Material and load constants of one rod (in lanes: one rod per lane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RodConstants<T: Real = f64> {
    /// `Kse⁻¹` diagonal, 1/N.
    pub kse_inv: Vector3<T>,
    /// `Kbt⁻¹` diagonal, 1/(N·m²).
    pub kbt_inv: Vector3<T>,
    /// Precurvature `u*`, rod frame, 1/m.
    pub ustar: Vector3<T>,
    /// Distributed load per unit length `f`, world frame, N/m.
    pub weight: Vector3<T>,
}

/// Integrated part of the state at one arc length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point<T: Real = f64> {
    pub p: Vector3<T>,
    pub q: Quat<T>,
    pub m: Vector3<T>,
}

/// Derivative of a [`Point`] with respect to arc length.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointRate<T: Real = f64> {
    pub p: Vector3<T>,
    pub q: Quat<T>,
    pub m: Vector3<T>,
}

/// Tangent (perturbation) of the integrated state; `δn` is kept apart
/// because it is constant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tan<T: Real = f64> {
    pub p: Vector3<T>,
    pub th: Vector3<T>,
    pub m: Vector3<T>,
}

impl<T: Real> Tan<T> {
    /// The zero tangent.
    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            p: zero3(),
            th: zero3(),
            m: zero3(),
        }
    }
}

/// Quantities of one evaluation that the tangent equations reuse.
///
/// [`Stage::curvature`] is the curvature `u` (rod frame, 1/m).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stage<T: Real = f64> {
    r: Matrix3<T>,
    n: Vector3<T>,
    rt_n: Vector3<T>,
    rt_m: Vector3<T>,
    v: Vector3<T>,
    u: Vector3<T>,
    p_s: Vector3<T>,
}

impl<T: Real> Stage<T> {
    /// The curvature `u = Kbt⁻¹ Rᵀ m + u*` of this evaluation, rod frame, 1/m.
    #[inline(always)]
    pub fn curvature(&self) -> Vector3<T> {
        self.u
    }
}

impl<T: Real> RodConstants<T> {
    /// Rate of the state `y` at arc length `s` (m) for base force `n0` (N).
    #[inline(always)]
    pub fn rate(&self, s: T, n0: &Vector3<T>, y: &Point<T>) -> (PointRate<T>, Stage<T>) {
        let r = y.q.to_matrix();
        let n = n0 - self.weight * s;
        let rt_n = tr_mul(&r, &n);
        let rt_m = tr_mul(&r, &y.m);
        let v = self.kse_inv.component_mul(&rt_n) + Vector3::z();
        let u = self.kbt_inv.component_mul(&rt_m) + self.ustar;
        let p_s = mul(&r, &v);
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

    /// Rate of a tangent `t` (with constant force perturbation `dn`, of the
    /// form `kind`) at the stage `st` returned by [`RodConstants::rate`].
    /// The special forms skip products with zeros and ones: the result
    /// equals the general formula's (up to the sign of zero terms).
    #[inline(always)]
    pub fn tangent_rate(
        &self,
        st: &Stage<T>,
        t: &Tan<T>,
        dn: &Vector3<T>,
        kind: ForcePerturbation,
    ) -> Tan<T> {
        let th_rt_n = t.th.cross(&st.rt_n);
        let r = &st.r;
        let force = match kind {
            ForcePerturbation::Zero => -th_rt_n,
            // `Rᵀ e_a` is row `a` of `R`.
            ForcePerturbation::Unit(a) => Vector3::new(r[(a, 0)], r[(a, 1)], r[(a, 2)]) - th_rt_n,
            ForcePerturbation::General => tr_mul(r, dn) - th_rt_n,
        };
        let dv = self.kse_inv.component_mul(&force);
        let du = self
            .kbt_inv
            .component_mul(&(tr_mul(r, &t.m) - t.th.cross(&st.rt_m)));
        let dp = mul(r, &(t.th.cross(&st.v) + dv));
        let dp_n = dp.cross(&st.n);
        let m = match kind {
            ForcePerturbation::Zero => -dp_n,
            ForcePerturbation::Unit(a) => -(dp_n + cross_unit(&st.p_s, a)),
            ForcePerturbation::General => -(dp_n + st.p_s.cross(dn)),
        };
        Tan {
            p: dp,
            th: t.th.cross(&st.u) + du,
            m,
        }
    }
}

/// `v × e_a` for the unit vector `e_a` of axis `a`.
#[inline(always)]
fn cross_unit<T: Real>(v: &Vector3<T>, a: usize) -> Vector3<T> {
    let z = T::zero();
    match a {
        0 => Vector3::new(z, v.z, -v.y),
        1 => Vector3::new(-v.z, z, v.x),
        _ => Vector3::new(v.y, -v.x, z),
    }
}

/// The form of a tangent's constant force perturbation `δn` in every lane:
/// the base tangents of a leg perturb `n(0)` along one axis or not at all,
/// so their rates need no products with `δn`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ForcePerturbation {
    /// `δn = 0`.
    Zero,
    /// `δn = e_a`, the unit vector of axis `a` (0, 1, 2 for x, y, z).
    Unit(usize),
    /// Anything else.
    General,
}

impl ForcePerturbation {
    /// The form of `dn` (the same in every lane, or [`Self::General`]).
    pub fn of<T: Real>(dn: &Vector3<T>) -> Self {
        let is = |c: usize, v: f64| (0..T::LANES).all(|l| dn[c].extract(l) == v);
        if (0..3).all(|c| is(c, 0.0)) {
            return Self::Zero;
        }
        (0..3)
            .find(|&a| (0..3).all(|c| is(c, if c == a { 1.0 } else { 0.0 })))
            .map_or(Self::General, Self::Unit)
    }
}

#[cfg(test)]
mod tests {
    use super::super::scalar::splat;
    use super::*;
    use simba::simd::AutoF64x4;

    #[test]
    fn force_perturbations_are_classified_in_every_lane() {
        assert_eq!(
            ForcePerturbation::of(&Vector3::<f64>::zeros()),
            ForcePerturbation::Zero
        );
        for a in 0..3 {
            let e = Vector3::<f64>::ith(a, 1.0);
            assert_eq!(ForcePerturbation::of(&e), ForcePerturbation::Unit(a));
            assert_eq!(
                ForcePerturbation::of(&(e * 2.0)),
                ForcePerturbation::General
            );
        }
        let lanes = |x: [f64; 4]| Vector3::new(simba::simd::AutoSimd(x), splat(0.0), splat(0.0));
        let same: Vector3<AutoF64x4> = lanes([1.0; 4]);
        assert_eq!(ForcePerturbation::of(&same), ForcePerturbation::Unit(0));
        let mixed: Vector3<AutoF64x4> = lanes([1.0, 1.0, 0.0, 1.0]);
        assert_eq!(ForcePerturbation::of(&mixed), ForcePerturbation::General);
    }

    #[test]
    fn special_forms_equal_the_general_formula() {
        let c = RodConstants {
            kse_inv: Vector3::new(1e-5, 1.2e-5, 5e-6),
            kbt_inv: Vector3::new(2.0, 2.5, 1.5),
            ustar: Vector3::new(1.3, 0.0, 0.0),
            weight: Vector3::new(0.0, 0.0, -0.2),
        };
        let q = Quat {
            w: 0.9,
            x: 0.1,
            y: -0.3,
            z: 0.2,
        };
        let y = Point {
            p: Vector3::new(0.1, 0.2, 0.3),
            q,
            m: Vector3::new(0.01, -0.02, 0.005),
        };
        let (_, st) = c.rate(0.2, &Vector3::new(0.5, -0.3, 1.0), &y);
        let t = Tan {
            p: Vector3::new(0.3, 0.1, -0.2),
            th: Vector3::new(-0.4, 0.7, 0.2),
            m: Vector3::new(0.02, 0.01, -0.03),
        };
        let zero = Vector3::zeros();
        let general = |dn: &Vector3<f64>| c.tangent_rate(&st, &t, dn, ForcePerturbation::General);
        let same = |a: &Tan, b: &Tan| a.p == b.p && a.th == b.th && a.m == b.m;
        assert!(same(
            &c.tangent_rate(&st, &t, &zero, ForcePerturbation::Zero),
            &general(&zero)
        ));
        for a in 0..3 {
            let e = Vector3::ith(a, 1.0);
            let unit = c.tangent_rate(&st, &t, &e, ForcePerturbation::Unit(a));
            assert!(same(&unit, &general(&e)), "axis {a}");
        }
    }
}
