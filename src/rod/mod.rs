//! One Cosserat rod: the ODE of `model.md` and its fixed-step Runge-Kutta integration
//! with forward sensitivities (tangents), and the rod's elastic stability
//! under its end constraints (conjugate points, [`Rod::integrate_with_stability`]).
//!
//! State along arc length `s ∈ [0, L]` (m): position `p` (world, m),
//! orientation `R` (rod frame → world, stored as a quaternion so it stays on
//! SO(3)), internal moment `m` (world, N·m). The internal force `n` (world, N)
//! is `n(s) = n(0) - f s` in closed form, because the distributed load
//! `f = rho A g` is constant.

mod integrate;
mod lanes;
mod ode;
mod quat;
mod scalar;
mod stability;
mod tip;

pub use integrate::{Rod, RodState, RodTangent};
pub use lanes::{Rods, SixObserver, RODS};
pub use stability::{jacobi_matrix, HeldTip, RodStability};
pub use tip::{jacobi_matrix as held_jacobi_matrix, TipHold};
