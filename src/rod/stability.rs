//! Elastic stability of one rod under its own end constraints: the
//! conjugate-point (Jacobi) test of Till & Rucker, "Elastic stability of
//! Cosserat rods and parallel continuum robots" (IEEE T-RO 2017).
//!
//! The rod's base is held in position, with six free base unknowns (in the
//! robot: `n(0)` (3), the constrained moment `mz` and the two universal-joint
//! angles). Its tip is held in position with the moment prescribed (a ball
//! joint: `m(L) = 0`). The six tangents of those unknowns, integrated along
//! the rod, give the Jacobi matrix
//!
//! `J(s) = ∂(p(s), m(s)) / ∂(unknowns)`  (6×6, world frame, m and N·m),
//!
//! the shooting Jacobian of the same rod cut at `s`. A short rod is stable,
//! and the equilibrium of `[0, s]` loses stability exactly where `det J(s)`
//! first vanishes (a conjugate point). So the rod is stable when `det J(s)`
//! keeps, on `(0, L]`, the sign it has on a very short piece of the rod.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::tip::{self, TipHold};
use super::{Rod, RodState, RodTangent, Rods, RODS};
use crate::linalg::Lu6;

/// Most grid steps of a conjugate-point scan. It resolves the Jacobi fields
/// up to forces of about `EI (1024 / L)²` (5·10⁶ N for PACOMA's rods),
/// far beyond any load a solve converges at.
const MAX_SCAN_STEPS: u32 = 1024;

/// Fraction of the rod length of the short piece whose Jacobi determinant
/// gives the reference (stable) sign.
const REFERENCE_FRACTION: f64 = 1e-4;

/// The Jacobi matrix `[δp; δm]` (rows) of six tangents (columns): that of
/// a ball-jointed tip ([`tip::jacobi_matrix`] of [`TipHold::Ball`]).
pub fn jacobi_matrix(dirs: &[RodTangent; 6]) -> Matrix6<f64> {
    Matrix6::from_fn(|r, c| {
        if r < 3 {
            dirs[c].dp[r]
        } else {
            dirs[c].dm[r - 3]
        }
    })
}

/// How the tip of a rod under test is held, and where: the hold and the
/// target frame at the tip (tip frame → world). Inside the rod the
/// Jacobi matrix takes the rod's own frame there as the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldTip {
    /// The constraint.
    pub hold: TipHold,
    /// The target frame at `s = L`.
    pub target: Matrix3<f64>,
}

impl HeldTip {
    /// A ball joint (the target frame does not enter).
    pub const BALL: Self = Self {
        hold: TipHold::Ball,
        target: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
    };

    /// The Jacobi matrix of `dirs` at `state`, with the rod's own frame as
    /// the target unless `at_tip`.
    fn jacobi(&self, state: &RodState, dirs: &[RodTangent; 6], at_tip: bool) -> Matrix6<f64> {
        match self.hold {
            TipHold::Ball => jacobi_matrix(dirs),
            hold => {
                let target = if at_tip { self.target } else { state.r };
                tip::jacobi_matrix(hold, state, &target, dirs)
            }
        }
    }
}

/// Result of [`Rod::integrate_with_stability`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodStability {
    /// Tip state, s = L.
    pub tip: RodState,
    /// Arc length (m) of the first conjugate point in `(0, L]`, linearly
    /// interpolated between grid points; `None` if there is none (stable).
    pub conjugate_point: Option<f64>,
}

impl Rod {
    /// Bound (1/m) on how fast the state of this rod can change along its
    /// length from `base`: the larger of the wavenumber of a Jacobi field
    /// `√(|n|/EI)` and the curvature `|u*| + |m(0)|/EI + |n| L / EI`, with
    /// the largest force `|n| = |n(0)| + |f| L` (`EI` the smaller bending
    /// stiffness). A grid step of `φ / wavenumber` spans at most about `φ`
    /// rad of bending.
    pub(crate) fn wavenumber(&self, base: &RodState) -> f64 {
        let (_, kbt_inv, ustar, weight) = self.constants();
        let flex = kbt_inv.x.max(kbt_inv.y);
        let n = base.n.norm() + weight.norm() * self.length();
        let u = ustar.norm() + (base.m.norm() + n * self.length()) * flex;
        (n * flex).sqrt().max(u).max(1e-12)
    }

    /// Sign of the Jacobi determinant of a very short piece of this rod
    /// (a ten-thousandth of its length) from `base` with the base tangents
    /// `dirs`: the sign of a stable rod. A short piece is stable whatever
    /// its state, and its determinant never vanishes, so for a given choice
    /// of base unknowns this sign is the same for every state.
    pub fn jacobi_reference_sign(
        &self,
        base: &RodState,
        dirs: &[RodTangent; 6],
        held: &HeldTip,
    ) -> f64 {
        let mut short_dirs = *dirs;
        let short = self.truncated(REFERENCE_FRACTION * self.length(), 1);
        let state = short.integrate_with_tangents(base, &mut short_dirs);
        Lu6::new(&held.jacobi(&state, &short_dirs, false))
            .determinant()
            .signum()
    }

    /// Integrate from `base` with the six base tangents `dirs` (replaced by
    /// their values at s = L) and look for a conjugate point, where the
    /// Jacobi determinant ([`jacobi_matrix`]) vanishes:
    ///
    /// - a grid point where it has lost the sign `reference` of a stable
    ///   rod ([`Rod::jacobi_reference_sign`]): a conjugate point of odd
    ///   multiplicity in the interval before it;
    /// - a dip of its determinant between grid
    ///   points that a golden-section search drives to zero: a conjugate
    ///   point of even multiplicity, where the determinant touches zero
    ///   without changing sign (two buckling modes at once, as in a straight
    ///   rod of circular section).
    ///
    /// The scan runs on this rod's grid for as long as its steps resolve
    /// the Jacobi fields (an eighth wave a step, from the
    /// moments at the grid points). Past a step that does not, a conjugate
    /// point not yet found is looked for again on a grid that resolves every
    /// step; the tip and tangents come from the rod's own grid either way.
    pub fn integrate_with_stability(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; 6],
        held: &HeldTip,
        reference: f64,
    ) -> RodStability {
        let steps = self.steps();
        let h = self.length() / f64::from(steps);
        let start = *dirs;
        let mut scan = Scan::new(reference, *held);
        let mut resolution = Resolution::new(self, base, steps);
        let tip = self.integrate_with_tangents_observed(base, dirs, |s, y, d| {
            let at_tip = s == f64::from(steps) * h;
            if resolution.step(&y.m) {
                scan.sample(self, base, &start, h, s, || det(&held.jacobi(y, d, at_tip)));
            }
        });
        let conjugate_point = match resolution.finer_steps(self) {
            Some(fine) if scan.found.is_none() => {
                self.fine_scan(base, &start, held, reference, fine)
            }
            _ => {
                scan.finish(self, base, &start, h);
                scan.found
            }
        };
        RodStability {
            tip,
            conjugate_point,
        }
    }

    /// The conjugate-point scan of [`Rod::integrate_with_stability`] on a
    /// grid of `scan_steps`, finer than the rod's own, from `base` with
    /// the base tangents `dirs`: the first conjugate point, if any (m).
    fn fine_scan(
        &self,
        base: &RodState,
        dirs: &[RodTangent; 6],
        held: &HeldTip,
        reference: f64,
        scan_steps: u32,
    ) -> Option<f64> {
        let h = self.length() / f64::from(scan_steps);
        let mut scan = Scan::new(reference, *held);
        let mut fine_dirs = *dirs;
        self.with_steps(scan_steps)
            .integrate_with_tangents_observed(base, &mut fine_dirs, |s, y, d| {
                let at_tip = s == f64::from(scan_steps) * h;
                scan.sample(self, base, dirs, h, s, || det(&held.jacobi(y, d, at_tip)))
            });
        scan.finish(self, base, dirs, h);
        scan.found
    }
}

impl Rods {
    /// [`Rod::integrate_with_stability`] of the six rods at once (a rod per
    /// SIMD lane, [`Rods::integrate_six_with_tangents_observed`]), rod `i`
    /// held as `held[i]` with the stable sign `reference[i]`: the same tips
    /// and tangents bit for bit. The rods whose grid is too coarse for
    /// their scan are scanned again together, in the lanes, on the finest
    /// grid any of them needs (a rod alone would take its own, so where a
    /// conjugate point is found its arc length may differ in the digits
    /// that the interpolation between grid points sets).
    pub fn integrate_six_with_stability(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        held: &[HeldTip; RODS],
        reference: &[f64; RODS],
    ) -> [RodStability; RODS] {
        self.integrate_six_with_stability_at_tips(bases, dirs, held, reference)
            .0
    }

    /// [`Rods::integrate_six_with_stability`], and the factorisations of the
    /// six rods' Jacobi matrices at the tip (s = L), interleaved, from
    /// which the scans take their last determinant. A rod's Jacobi matrix
    /// at the tip is the leg block `A_i` of the Newton matrix of the leg
    /// (the same rows of the same tangents in the same order), so its
    /// factorisation serves the Schur complement too.
    pub(crate) fn integrate_six_with_stability_at_tips(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        held: &[HeldTip; RODS],
        reference: &[f64; RODS],
    ) -> ([RodStability; RODS], [Lu6; RODS]) {
        let start = *dirs;
        let steps = self.steps();
        let rod = |i: usize| self.rod(i);
        let h = |i: usize| rod(i).length() / f64::from(steps);
        let mut scans: [Scan; RODS] = std::array::from_fn(|i| Scan::new(reference[i], held[i]));
        let mut resolution: [Resolution; RODS] =
            std::array::from_fn(|i| Resolution::new(rod(i), &bases[i], steps));
        // A rod is scanned on this grid for as long as its steps resolve
        // its Jacobi fields.
        let mut observe = |s: f64, i: usize, y: &RodState, d: &[RodTangent; 6]| {
            if resolution[i].step(&y.m) {
                let det = || det(&held[i].jacobi(y, d, false));
                scans[i].sample(rod(i), &bases[i], &start[i], h(i), s, det);
            }
        };
        let tips = self.integrate_six_with_tangents_observed(bases, dirs, Some(&mut observe));
        let jacobi: [Matrix6<f64>; RODS] =
            std::array::from_fn(|i| held[i].jacobi(&tips[i], &dirs[i], true));
        let at_tips = Lu6::new_many(jacobi.each_ref());
        // The rods that an unresolved step leaves without a verdict are
        // scanned again on a grid that resolves them all.
        let resolved: [bool; RODS] = std::array::from_fn(|i| resolution[i].step(&tips[i].m));
        let finer: [Option<u32>; RODS] = std::array::from_fn(|i| {
            resolution[i]
                .finer_steps(rod(i))
                .filter(|_| scans[i].found.is_none())
        });
        let fine = finer.map(|n| n.is_some());
        let finest = finer.iter().flatten().copied().max();
        let fine_found =
            finest.map(|steps| self.fine_scans(bases, &start, held, reference, fine, steps));
        let stability = std::array::from_fn(|i| {
            let conjugate_point = match fine_found.filter(|_| fine[i]) {
                Some(found) => found[i],
                None if !resolved[i] => scans[i].found,
                None => {
                    let det = || at_tips[i].determinant();
                    scans[i].at_tip(rod(i), &bases[i], &start[i], steps, det)
                }
            };
            RodStability {
                tip: tips[i],
                conjugate_point,
            }
        });
        (stability, at_tips)
    }
}

impl Rods {
    /// The conjugate-point scans of the rods marked `fine` (the first
    /// conjugate point of each, if any, m) on a grid of `steps` for every
    /// rod, in the SIMD lanes, from `bases` with the base tangents `start`:
    /// [`Rod::fine_scan`] of each on that grid.
    fn fine_scans(
        &self,
        bases: &[RodState; RODS],
        start: &[[RodTangent; 6]; RODS],
        held: &[HeldTip; RODS],
        reference: &[f64; RODS],
        fine: [bool; RODS],
        steps: u32,
    ) -> [Option<f64>; RODS] {
        let grid = self.with_steps(steps);
        let rod = |i: usize| self.rod(i);
        let h = |i: usize| rod(i).length() / f64::from(steps);
        let mut scans: [Scan; RODS] = std::array::from_fn(|i| Scan::new(reference[i], held[i]));
        let mut observe = |s: f64, i: usize, y: &RodState, d: &[RodTangent; 6]| {
            if fine[i] {
                let det = || det(&held[i].jacobi(y, d, false));
                scans[i].sample(rod(i), &bases[i], &start[i], h(i), s, det);
            }
        };
        let mut dirs = *start;
        let tips = grid.integrate_six_with_tangents_observed(bases, &mut dirs, Some(&mut observe));
        std::array::from_fn(|i| {
            if !fine[i] {
                return None;
            }
            let det = || det(&held[i].jacobi(&tips[i], &dirs[i], true));
            scans[i].at_tip(rod(i), &bases[i], &start[i], steps, det)
        })
    }
}

/// The most phase (rad) of a Jacobi field that a step of a grid spans where
/// it resolves the field by the bound from the grid's moments: an eighth
/// wave. Where two buckling modes coincide (a straight rod of circular
/// section), the determinant goes as the square of a Jacobi field and
/// touches zero every half wave; on quarter-wave steps three samples around
/// such a double root can be equal, and the dip test would miss it.
const RESOLVED_PHASE: f64 = 0.25 * std::f64::consts::PI;

/// The most phase (rad) that a step spans by the bound at the base,
/// [`Rod::wavenumber`], where it resolves the field: a quarter wave. That
/// bound exceeds the force's wavenumber `√(|n|/EI)` by the force's phase
/// along the rod, `L √(|n|/EI)` (its term `|n| L / EI`), which is at least
/// about π/2 wherever the force can make a conjugate point at all, so a
/// quarter wave of it is at most about an eighth wave of the force's.
const BASE_PHASE: f64 = 0.5 * std::f64::consts::PI;

/// Whether the steps of a rod's grid resolve its Jacobi fields, grid
/// point by grid point from the moments found there: a step resolves them
/// where it spans at most [`RESOLVED_PHASE`] over the wavenumber of a
/// Jacobi field, or every step does by the bound at the base (at most
/// [`BASE_PHASE`] over [`Rod::wavenumber`]), so that no two conjugate points
/// fall between two grid points. On a step of length `h` that wavenumber
/// is at most the larger of `√(|n|/EI)` and the curvature `|u*| + M / EI`,
/// with `M` the largest moment on the step: between grid moments `m_a` and
/// `m_b` it is at most `(|m_a| + |m_b| + c h) / 2`, as `|m'| = |p' × n| ≤ c`
/// with `c = |n| (|v*| + |n| max Kse⁻¹)` (`|n|` the largest force along the
/// rod, `EI` the smaller bending stiffness).
struct Resolution {
    /// Step length (m).
    h: f64,
    /// `1 / EI` (1/(N·m²)).
    flex: f64,
    /// `|u*|` (1/m).
    ustar: f64,
    /// `√(|n| / EI)` (1/m).
    force_wave: f64,
    /// `c h` (N·m): how far the moment can change over one step.
    moment_step: f64,
    /// [`Rod::wavenumber`] at the base (1/m), a bound on every step.
    bound: f64,
    /// `|m|` at the last grid point (N·m).
    last: f64,
    /// The largest wavenumber bound of the steps so far (1/m).
    peak: f64,
    /// Whether every step so far resolves the Jacobi fields.
    resolved: bool,
}

impl Resolution {
    /// Before the first step of `rod` on a grid of `steps` from `base`.
    fn new(rod: &Rod, base: &RodState, steps: u32) -> Self {
        let (kse_inv, kbt_inv, ustar, weight) = rod.constants();
        let flex = kbt_inv.x.max(kbt_inv.y);
        let n = base.n.norm() + weight.norm() * rod.length();
        let h = rod.length() / f64::from(steps);
        let stretch = 1.0 + n * kse_inv.amax();
        Self {
            h,
            flex,
            ustar: ustar.norm(),
            force_wave: (n * flex).sqrt(),
            moment_step: n * stretch * h,
            bound: rod.wavenumber(base),
            last: base.m.norm(),
            peak: 0.0,
            resolved: true,
        }
    }

    /// The step to the next grid point, with the moment `m` (N·m) there:
    /// whether it and every step before it resolve the Jacobi fields.
    fn step(&mut self, m: &Vector3<f64>) -> bool {
        let next = m.norm();
        let moment = 0.5 * (self.last + next + self.moment_step);
        let wave = self
            .force_wave
            .max(self.ustar + moment * self.flex)
            .max(1e-12);
        self.last = next;
        self.peak = self.peak.max(wave);
        self.resolved &= self.h * wave <= RESOLVED_PHASE || self.h * self.bound <= BASE_PHASE;
        self.resolved
    }

    /// After the last step of `rod`: None where every step resolves the
    /// Jacobi fields, else the steps of a grid of `rod` that resolves them,
    /// the fewer of [`RESOLVED_PHASE`] over the largest wavenumber bound of
    /// a step and [`BASE_PHASE`] over the bound at the base (at most
    /// [`MAX_SCAN_STEPS`]).
    fn finer_steps(&self, rod: &Rod) -> Option<u32> {
        let by_moments = rod.length() * self.peak / RESOLVED_PHASE;
        let by_base = rod.length() * self.bound / BASE_PHASE;
        let needed = by_moments
            .min(by_base)
            .ceil()
            .min(f64::from(MAX_SCAN_STEPS));
        (!self.resolved).then_some(needed as u32)
    }
}

impl Rod {
    /// The Jacobi matrix at arc length `s` (m) under `held` (inside the
    /// rod), integrated afresh from `base` with steps of at most `h`.
    fn jacobi_at(
        &self,
        base: &RodState,
        dirs: &[RodTangent; 6],
        held: &HeldTip,
        s: f64,
        h: f64,
    ) -> Matrix6<f64> {
        let steps = (s / h).ceil().max(1.0) as u32;
        let mut d = *dirs;
        let state = self
            .truncated(s, steps)
            .integrate_with_tangents(base, &mut d);
        held.jacobi(&state, &d, false)
    }
}

/// A local minimum of the signed determinant below this fraction of its larger
/// neighbour is searched for a double root. A determinant that touches zero
/// quadratically between grid points always dips below 1/9 of it.
const DIP: f64 = 0.25;
/// A searched minimum below this fraction of its bracket's values is a
/// zero (a conjugate point of even multiplicity).
const DOUBLE_ROOT: f64 = 1e-6;
/// Golden-section iterations of that search (bracket shrinks by 0.618 each).
const GOLDEN_ITERATIONS: usize = 48;

/// `det J` times the stable sign (positive while the rod is stable).
fn signed_det(j: &Matrix6<f64>, reference: f64) -> f64 {
    det(j) * reference
}

/// The determinant of a Jacobi matrix.
fn det(j: &Matrix6<f64>) -> f64 {
    Lu6::new(j).determinant()
}

/// Streaming scan of the Jacobi determinant along the grid.
struct Scan {
    reference: f64,
    held: HeldTip,
    /// The last two samples `(s, signed determinant)`.
    prev: [Option<(f64, f64)>; 2],
    found: Option<f64>,
}

impl Scan {
    fn new(reference: f64, held: HeldTip) -> Self {
        Self {
            reference,
            held,
            prev: [None, None],
            found: None,
        }
    }

    /// The grid point `s` (m) with the Jacobi determinant `det()` there
    /// (not evaluated once a conjugate point is found).
    fn sample(
        &mut self,
        rod: &Rod,
        base: &RodState,
        start: &[RodTangent; 6],
        h: f64,
        s: f64,
        det: impl FnOnce() -> f64,
    ) {
        if self.found.is_some() {
            return;
        }
        let g = det() * self.reference;
        if !g.is_finite() || g <= 0.0 {
            let s0 = self.prev[1].map_or(0.0, |p| p.0);
            self.found = Some(match self.prev[1] {
                Some((_, g0)) if g.is_finite() && g0 > 0.0 => {
                    (s0 + (s - s0) * g0 / (g0 - g)).clamp(s0, s)
                }
                _ => s,
            });
            return;
        }
        if let [Some((s0, g0)), Some((_, g1))] = self.prev {
            if g1 <= g0 && g1 <= g && g1 < DIP * g0.max(g) {
                self.found = rod.double_root(base, start, &self.held, h, (s0, s), self.reference);
            }
        }
        self.prev = [self.prev[1], Some((s, g))];
    }

    /// The last sample, at the tip of `rod`'s grid of `steps` with the
    /// Jacobi determinant `det()` there, and [`Scan::finish`]: the first
    /// conjugate point, if any (m).
    fn at_tip(
        &mut self,
        rod: &Rod,
        base: &RodState,
        start: &[RodTangent; 6],
        steps: u32,
        det: impl FnOnce() -> f64,
    ) -> Option<f64> {
        let h = rod.length() / f64::from(steps);
        // The last grid point, as the Runge-Kutta loop computes it.
        let tip_s = f64::from(steps) * h;
        self.sample(rod, base, start, h, tip_s, det);
        self.finish(rod, base, start, h);
        self.found
    }

    /// A dip towards the tip: the ratio fell steeply over the last interval.
    fn finish(&mut self, rod: &Rod, base: &RodState, start: &[RodTangent; 6], h: f64) {
        if self.found.is_some() {
            return;
        }
        if let [Some((s0, g0)), Some((s1, g1))] = self.prev {
            if g1 < DIP * g0 {
                self.found = rod
                    .double_root(base, start, &self.held, h, (s0, s1), self.reference)
                    .filter(|s| *s < s1 - 1e-9 * s1);
            }
        }
    }
}

impl Rod {
    /// Golden-section search of the signed determinant on `[a, b]` (m) for a
    /// zero: the arc length of a conjugate point, or None if the minimum
    /// stays clear of zero.
    fn double_root(
        &self,
        base: &RodState,
        dirs: &[RodTangent; 6],
        held: &HeldTip,
        h: f64,
        (a, b): (f64, f64),
        reference: f64,
    ) -> Option<f64> {
        let g = |s: f64| signed_det(&self.jacobi_at(base, dirs, held, s, h), reference);
        let scale = g(a).max(g(b));
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (a, b);
        let mut x1 = hi - phi * (hi - lo);
        let mut x2 = lo + phi * (hi - lo);
        let mut g1 = g(x1);
        let mut g2 = g(x2);
        for _ in 0..GOLDEN_ITERATIONS {
            if g1.is_nan() || g1 <= 0.0 {
                return Some(x1);
            }
            if g2.is_nan() || g2 <= 0.0 {
                return Some(x2);
            }
            if g1 < g2 {
                hi = x2;
                (x2, g2) = (x1, g1);
                x1 = hi - phi * (hi - lo);
                g1 = g(x1);
            } else {
                lo = x1;
                (x1, g1) = (x2, g2);
                x2 = lo + phi * (hi - lo);
                g2 = g(x2);
            }
        }
        let (x, gm) = if g1 < g2 { (x1, g1) } else { (x2, g2) };
        (gm < DOUBLE_ROOT * scale).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A precurved rod of `steps` with a weight, and a base state whose
    /// moment bends it more than its force.
    fn loaded(steps: u32) -> (Rod, RodState) {
        let rod = Rod::new(
            Vector3::new(2e-6, 2e-6, 1e-6),
            Vector3::new(20.0, 25.0, 15.0),
            Vector3::new(1.5, -0.5, 0.2),
            Vector3::new(0.0, 0.0, -0.3),
            0.5,
            steps,
        );
        let base = RodState {
            p: Vector3::zeros(),
            r: Matrix3::identity(),
            n: Vector3::new(0.1, -0.05, -0.2),
            m: Vector3::new(0.15, 0.1, -0.05),
        };
        (rod, base)
    }

    /// The bound of a grid of `steps` from the moments at its grid points.
    fn resolution(rod: &Rod, base: &RodState) -> Resolution {
        let mut r = Resolution::new(rod, base, rod.steps());
        let mut dirs: [RodTangent; 0] = [];
        rod.integrate_with_tangents_observed(base, &mut dirs, |_, y, _| {
            r.step(&y.m);
        });
        r
    }

    #[test]
    fn the_wavenumber_bound_from_four_grid_points_bounds_the_curvature_between_them() {
        let (rod, base) = loaded(4);
        let bound = resolution(&rod, &base).peak;
        let (_, kbt_inv, ustar, _) = rod.constants();
        // The curvature |u| at 400 points along the rod.
        let mut largest: f64 = 0.0;
        let mut dirs: [RodTangent; 0] = [];
        rod.with_steps(400)
            .integrate_with_tangents_observed(&base, &mut dirs, |_, y, _| {
                let u = ustar + kbt_inv.component_mul(&(y.r.transpose() * y.m));
                largest = largest.max(u.norm());
            });
        assert!(
            largest <= bound,
            "curvature {largest} above the bound {bound}"
        );
        assert!(
            bound < rod.wavenumber(&base),
            "no tighter than the base bound"
        );
    }

    #[test]
    fn a_grid_resolves_a_straight_column_while_its_steps_span_an_eighth_wave() {
        // Under an axial load P alone the moments stay zero: the bound is
        // the larger of √(P/EI) and P h / (2 EI), here the first.
        let load = 40.0;
        let ei = 1.0 / 20.0;
        let column = |steps| {
            Rod::new(
                Vector3::new(1e-7, 1e-7, 1e-7),
                Vector3::new(20.0, 20.0, 15.0),
                Vector3::zeros(),
                Vector3::zeros(),
                0.5,
                steps,
            )
        };
        let base = RodState {
            p: Vector3::zeros(),
            r: Matrix3::identity(),
            n: Vector3::new(0.0, 0.0, -load),
            m: Vector3::zeros(),
        };
        let wave = (load / ei).sqrt();
        let needed = (0.5 * wave / (0.25 * std::f64::consts::PI)).ceil() as u32;
        for steps in [needed - 1, needed] {
            let rod = column(steps);
            let r = resolution(&rod, &base);
            assert!(
                (r.peak - wave).abs() <= 1e-9 * wave,
                "{steps} steps: {}",
                r.peak
            );
            let finer = r.finer_steps(&rod);
            match steps == needed {
                true => assert_eq!(finer, None, "{steps} steps"),
                false => assert_eq!(finer, Some(needed), "{steps} steps"),
            }
        }
    }
}
