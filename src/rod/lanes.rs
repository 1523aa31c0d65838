//! The six rods of the robot integrated at once, one rod per SIMD lane.
//!
//! The rods are laid out as structure-of-arrays in `f64` lanes and run
//! through the same Runge-Kutta loop and the same rod equations as one rod
//! ([`Rod::run_lanes`], generic over the scalar). Every lane performs
//! exactly the operations of the one-rod code in the same order, so each
//! rod's result is bit-identical to [`Rod::integrate`] and
//! [`Rod::integrate_with_tangents`].
//!
//! The rods alone run in one pass of eight lanes
//! ([`simba::simd::AutoF64x8`]): rods 0–5 in lanes 0–5. With tangents the
//! lanes are chosen at run time for the CPU:
//!
//! - with AVX-512, one pass of eight lanes (one register per value);
//! - otherwise (AVX2, ARM64, baseline x86-64), two passes of four lanes
//!   ([`simba::simd::AutoF64x4`]): rods 0–3, then rods 4 and 5. Eight
//!   lanes there take two registers per value and the tangent kernel, with
//!   six tangents live, spills; four lanes run the same instructions with
//!   half the registers live, about a fifth faster on AVX2
//!   (`cargo bench --bench solver -- rod_`). The rods alone have few
//!   values live and stay faster in one pass.
//!
//! Lanes without a rod repeat the pass's last rod and are ignored. The
//! kernels are compiled for AVX-512 and AVX2 as well as the baseline target
//! and picked at run time ([`multiversion`]).

use multiversion::multiversion;
use nalgebra::Vector3;
use simba::simd::{AutoF64x4, AutoF64x8};

use super::integrate::{Rod, RodState, RodTangent};
use super::ode::{Point, RodConstants, Tan};
use super::quat::Quat;
use super::scalar::Real;

/// Number of rods integrated together (the robot's legs).
pub const RODS: usize = 6;

/// Eight lanes, one pass (AVX-512).
type L8 = AutoF64x8;
/// Four lanes, two passes.
type L4 = AutoF64x4;

/// Observer of one rod's tangents at arc length `s` (m): `(s, rod, dirs)`,
/// see [`Rod::integrate_six_with_tangents_observed`].
pub type SixObserver<'a> = dyn FnMut(f64, usize, &[RodTangent; 6]) + 'a;

/// Whether the eight-lane pass is the faster one on this CPU (AVX-512).
fn eight_lanes() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The rod in `lane` of the pass starting at rod `first`.
fn rod_of_lane(first: usize, lane: usize) -> usize {
    (first + lane).min(RODS - 1)
}

/// One lane value per rod of the pass starting at `first`.
fn pack<T: Real>(first: usize, f: impl Fn(usize) -> f64) -> T {
    let mut v = T::splat(0.0);
    for lane in 0..T::LANES {
        v.replace(lane, f(rod_of_lane(first, lane)));
    }
    v
}

fn pack3<T: Real>(first: usize, f: impl Fn(usize) -> Vector3<f64>) -> Vector3<T> {
    Vector3::new(
        pack(first, |i| f(i).x),
        pack(first, |i| f(i).y),
        pack(first, |i| f(i).z),
    )
}

fn unpack3<T: Real>(v: &Vector3<T>, lane: usize) -> Vector3<f64> {
    Vector3::new(v.x.extract(lane), v.y.extract(lane), v.z.extract(lane))
}

fn unpack_quat<T: Real>(q: &Quat<T>, lane: usize) -> Quat<f64> {
    Quat {
        w: q.w.extract(lane),
        x: q.x.extract(lane),
        y: q.y.extract(lane),
        z: q.z.extract(lane),
    }
}

/// The rods of a pass starting at `first`: `(lane, rod)`.
fn rods_of_pass<T: Real>(first: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..T::LANES)
        .map(move |lane| (lane, first + lane))
        .filter(|(_, i)| *i < RODS)
}

/// The base points of the pass starting at `first`, in lanes.
fn pack_bases<T: Real>(
    first: usize,
    bases: &[RodState; RODS],
    q: &[Quat<f64>; RODS],
) -> (Point<T>, Vector3<T>) {
    let y = Point {
        p: pack3(first, |i| bases[i].p),
        q: Quat {
            w: pack(first, |i| q[i].w),
            x: pack(first, |i| q[i].x),
            y: pack(first, |i| q[i].y),
            z: pack(first, |i| q[i].z),
        },
        m: pack3(first, |i| bases[i].m),
    };
    (y, pack3(first, |i| bases[i].n))
}

/// The base tangents of the pass starting at `first`, in lanes.
fn pack_tangents<T: Real>(
    first: usize,
    dirs: &[[RodTangent; 6]; RODS],
) -> ([Tan<T>; 6], [Vector3<T>; 6]) {
    let t = std::array::from_fn(|k| Tan {
        p: pack3(first, |i| dirs[i][k].dp),
        th: pack3(first, |i| dirs[i][k].theta),
        m: pack3(first, |i| dirs[i][k].dm),
    });
    let dn = std::array::from_fn(|k| pack3(first, |i| dirs[i][k].dn));
    (t, dn)
}

/// Rod `lane`'s tangents from the lanes `t`, with the constant force
/// perturbations `dn` of `like`.
fn unpack_tangents<T: Real>(
    like: &[RodTangent; 6],
    t: &[Tan<T>; 6],
    lane: usize,
) -> [RodTangent; 6] {
    std::array::from_fn(|k| RodTangent {
        dp: unpack3(&t[k].p, lane),
        theta: unpack3(&t[k].th, lane),
        dn: like[k].dn,
        dm: unpack3(&t[k].m, lane),
    })
}

/// Base orientations as quaternions.
fn base_quats(bases: &[RodState; RODS]) -> [Quat<f64>; RODS] {
    std::array::from_fn(|i| Quat::from_matrix(&bases[i].r))
}

impl Rod {
    /// The tips of six rods from their bases: rod `i` of the result is
    /// [`Rod::integrate`] of `bases[i]`, bit for bit.
    pub fn integrate_six(&self, bases: &[RodState; RODS]) -> [RodState; RODS] {
        let q = base_quats(bases);
        let mut tips = *bases;
        let (y, n0) = pack_bases::<L8>(0, bases, &q);
        let tip = run_plain(self, &self.consts().splat(), &n0, y);
        self.store_tips(0, &tip, bases, &mut tips);
        tips
    }

    /// As [`Rod::integrate_six`], carrying six tangents per rod
    /// (`dirs[i]` for rod `i`, replaced by their tip values): each rod is
    /// [`Rod::integrate_with_tangents`], bit for bit.
    pub fn integrate_six_with_tangents(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
    ) -> [RodState; RODS] {
        self.integrate_six_with_tangents_observed(bases, dirs, None)
    }

    /// As [`Rod::integrate_six_with_tangents`], calling `observe(s, i,
    /// dirs)` at every grid point `s = k L / steps`, `k = 1..=steps` (m),
    /// with rod `i`'s tangents there (as
    /// [`Rod::integrate_with_tangents_observed`] does for one rod). Each
    /// rod's calls come in order of `s`; the rods may interleave.
    pub fn integrate_six_with_tangents_observed(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: Option<&mut SixObserver>,
    ) -> [RodState; RODS] {
        self.six_with_tangents(eight_lanes(), bases, dirs, observe)
    }

    /// [`Rod::integrate_six_with_tangents_observed`] in one pass of eight
    /// lanes (`eight`) or two of four.
    fn six_with_tangents(
        &self,
        eight: bool,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: Option<&mut SixObserver>,
    ) -> [RodState; RODS] {
        let q = base_quats(bases);
        let start = *dirs;
        let mut tips = *bases;
        let mut observe = observe;
        let pass = |first| Pass {
            first,
            bases,
            q: &q,
            start: &start,
        };
        if eight {
            pass(0).run(self, run_tangents8, &mut tips, dirs, &mut observe);
        } else {
            for first in [0, 4] {
                pass(first).run(self, run_tangents4, &mut tips, dirs, &mut observe);
            }
        }
        tips
    }

    /// Store the tips of the pass starting at `first` into `tips`.
    fn store_tips<T: Real>(
        &self,
        first: usize,
        tip: &Point<T>,
        bases: &[RodState; RODS],
        tips: &mut [RodState; RODS],
    ) {
        for (lane, i) in rods_of_pass::<T>(first) {
            tips[i] = RodState {
                p: unpack3(&tip.p, lane),
                r: unpack_quat(&tip.q, lane).to_matrix(),
                n: bases[i].n - self.consts().weight * self.length(),
                m: unpack3(&tip.m, lane),
            };
        }
    }
}

/// A tangent kernel: `run_tangents8` or `run_tangents4`.
type TangentKernel<T> = fn(
    &Rod,
    &RodConstants<T>,
    &Vector3<T>,
    Point<T>,
    [Tan<T>; 6],
    &[Vector3<T>; 6],
    &mut dyn FnMut(f64, &[Tan<T>; 6]),
) -> (Point<T>, [Tan<T>; 6]);

/// One pass of [`Rod::integrate_six_with_tangents_observed`]: the rods
/// from `first` in the lanes of one kernel call.
struct Pass<'a> {
    first: usize,
    bases: &'a [RodState; RODS],
    q: &'a [Quat<f64>; RODS],
    /// The base tangents of every rod.
    start: &'a [[RodTangent; 6]; RODS],
}

impl Pass<'_> {
    /// Integrate this pass's rods with `kernel`, store their tips and tip
    /// tangents, and call `observe` with each rod's tangents at every
    /// grid point after the base.
    fn run<T: Real>(
        &self,
        rod: &Rod,
        kernel: TangentKernel<T>,
        tips: &mut [RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: &mut Option<&mut SixObserver>,
    ) {
        let (y, n0) = pack_bases::<T>(self.first, self.bases, self.q);
        let (t, dn) = pack_tangents::<T>(self.first, self.start);
        let mut sample = |s: f64, t: &[Tan<T>; 6]| {
            if let Some(f) = observe.as_deref_mut().filter(|_| s > 0.0) {
                for (lane, i) in rods_of_pass::<T>(self.first) {
                    f(s, i, &unpack_tangents(&self.start[i], t, lane));
                }
            }
        };
        let (tip, t) = kernel(rod, &rod.consts().splat(), &n0, y, t, &dn, &mut sample);
        rod.store_tips(self.first, &tip, self.bases, tips);
        store_tangents(self.first, &t, self.start, dirs);
    }
}

/// Store the tangents of the pass starting at `first` into `dirs`.
fn store_tangents<T: Real>(
    first: usize,
    t: &[Tan<T>; 6],
    start: &[[RodTangent; 6]; RODS],
    dirs: &mut [[RodTangent; 6]; RODS],
) {
    for (lane, i) in rods_of_pass::<T>(first) {
        dirs[i] = unpack_tangents(&start[i], t, lane);
    }
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl", "x86_64+avx2+fma"))]
fn run_plain(rod: &Rod, consts: &RodConstants<L8>, n0: &Vector3<L8>, y: Point<L8>) -> Point<L8> {
    rod.run_lanes::<L8, 0>(consts, n0, y, [], &[], |_, _, _| {})
        .0
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl"))]
fn run_tangents8(
    rod: &Rod,
    consts: &RodConstants<L8>,
    n0: &Vector3<L8>,
    y: Point<L8>,
    t: [Tan<L8>; 6],
    dn: &[Vector3<L8>; 6],
    sample: &mut dyn FnMut(f64, &[Tan<L8>; 6]),
) -> (Point<L8>, [Tan<L8>; 6]) {
    rod.run_lanes::<L8, 6>(consts, n0, y, t, dn, |s, _, t| sample(s, t))
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl", "x86_64+avx2+fma"))]
fn run_tangents4(
    rod: &Rod,
    consts: &RodConstants<L4>,
    n0: &Vector3<L4>,
    y: Point<L4>,
    t: [Tan<L4>; 6],
    dn: &[Vector3<L4>; 6],
    sample: &mut dyn FnMut(f64, &[Tan<L4>; 6]),
) -> (Point<L4>, [Tan<L4>; 6]) {
    rod.run_lanes::<L4, 6>(consts, n0, y, t, dn, |s, _, t| sample(s, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bases() -> [RodState; RODS] {
        std::array::from_fn(|i| {
            let a = i as f64;
            RodState {
                p: Vector3::new(0.1 * a, -0.05 * a, 0.02),
                r: nalgebra::Rotation3::from_euler_angles(0.3 * a, -0.2, 0.1 * a).into_inner(),
                n: Vector3::new(0.5 - 0.2 * a, 0.1 * a, -1.0 + 0.3 * a),
                m: Vector3::new(0.01 * a, -0.02, 0.005 * a),
            }
        })
    }

    fn rod() -> Rod {
        Rod::new(
            Vector3::new(1e-5, 1e-5, 5e-6),
            Vector3::new(2.0, 2.0, 1.5),
            1.3,
            Vector3::new(0.0, 0.0, -0.2),
            0.6,
            5,
        )
    }

    #[test]
    fn six_rods_match_one_rod_bit_for_bit() {
        let (rod, b) = (rod(), bases());
        let six = rod.integrate_six(&b);
        for i in 0..RODS {
            assert_eq!(six[i], rod.integrate(&b[i]), "rod {i}");
        }
    }

    #[test]
    fn six_rods_with_tangents_match_one_rod_bit_for_bit() {
        let (rod, b) = (rod(), bases());
        let unit = |k: usize| Vector3::ith(k % 3, 1.0);
        let dirs: [[RodTangent; 6]; RODS] = std::array::from_fn(|i| {
            std::array::from_fn(|k| RodTangent {
                dp: unit(k + i) * 0.1,
                theta: if k >= 3 { unit(k) } else { Vector3::zeros() },
                dn: if k < 3 { unit(k) } else { Vector3::zeros() },
                dm: unit(k + 1) * (0.01 * i as f64),
            })
        });
        let mut one = dirs;
        for i in 0..RODS {
            let tip = rod.integrate_with_tangents(&b[i], &mut one[i]);
            for eight in [true, false] {
                let mut six_dirs = dirs;
                let six = rod.six_with_tangents(eight, &b, &mut six_dirs, None);
                assert_eq!(six[i], tip, "rod {i}, eight lanes {eight}");
                assert_eq!(
                    six_dirs[i], one[i],
                    "tangents of rod {i}, eight lanes {eight}"
                );
            }
        }
        let mut observed = [[0usize; 6]; 2];
        for (pass, eight) in [true, false].into_iter().enumerate() {
            let mut d = dirs;
            let mut count = |s: f64, i: usize, t: &[RodTangent; 6]| {
                assert!(s > 0.0 && t.iter().all(|v| v.dp.iter().all(|x| x.is_finite())));
                observed[pass][i] += 1;
            };
            rod.six_with_tangents(eight, &b, &mut d, Some(&mut count));
        }
        assert_eq!(
            observed,
            [[rod.steps() as usize; 6]; 2],
            "one call per rod and grid point"
        );
    }
}
