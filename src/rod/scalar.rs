//! The scalar of the rod equations: `f64` for one rod, or a SIMD lane type
//! holding one rod per lane (see `lanes.rs`), and the constructors that put
//! one value in every lane.

use nalgebra::{SimdRealField, Vector3};

/// Scalar of the rod equations: `f64`, or SIMD lanes of `f64`.
pub(crate) trait Real: SimdRealField<Element = f64> + Copy {}
impl<T: SimdRealField<Element = f64> + Copy> Real for T {}

/// `v` in every lane.
#[inline(always)]
pub(crate) fn splat<T: Real>(v: f64) -> T {
    T::splat(v)
}

/// The zero vector (built directly: cheaper than `Vector3::zeros` for lanes).
#[inline(always)]
pub(crate) fn zero3<T: Real>() -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), T::zero())
}
