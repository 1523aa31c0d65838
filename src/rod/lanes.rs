//! The six rods of the robot integrated at once, one rod per SIMD lane.
//!
//! The rods ([`Rods`]: six rods of their own constants and lengths on one
//! number of steps) are laid out as structure-of-arrays in `f64` lanes and
//! run through the same Runge-Kutta loop and the same rod equations as one
//! rod (`run_lanes`, generic over the scalar). Every lane performs exactly
//! the operations of the one-rod code in the same order, so each rod's
//! result is bit-identical to [`Rod::integrate`] and
//! [`Rod::integrate_with_tangents`].
//!
//! The rods alone run in one pass of eight lanes
//! ([`simba::simd::AutoF64x8`]): rods 0–5 in lanes 0–5. With tangents the
//! lanes are chosen at run time for the CPU:
//!
//! - with AVX-512, one pass of eight lanes (one register per value);
//! - otherwise (AVX2, ARM64, baseline x86-64), two passes of four lanes
//!   ([`simba::simd::AutoF64x4`]): rods 0–3 with their six tangents, then
//!   rods 4 and 5 twice, each lane with three of its rod's tangents
//!   (`LaneMap::Split`), so that no lane repeats a rod's work. Eight lanes
//!   there take two registers per value and the tangent kernel, with six
//!   tangents live, spills; four lanes run the same instructions with half
//!   the registers live, about a fifth faster on AVX2 (`cargo bench
//!   --bench solver -- rod_`). The rods alone have few values live and
//!   stay faster in one pass.
//!
//! Lanes without a rod repeat the pass's last rod and are ignored. The
//! kernels are compiled for AVX-512 and AVX2 as well as the baseline target
//! and picked at run time ([`multiversion`](mod@multiversion)). Built with `--cfg
//! pcr_no_avx512` (in `RUSTFLAGS`), they leave AVX-512 out and run as on a
//! CPU without it: the AVX2 kernels and their lanes, measured or tested
//! on an AVX-512 machine.

use multiversion::multiversion;
use nalgebra::Vector3;
use simba::simd::{AutoF64x4, AutoF64x8};

use super::integrate::{run_lanes, Grid, Rod, RodState, RodTangent};
use super::ode::{Point, RodConstants, Tan};
use super::quat::Quat;
use super::scalar::Real;

/// Number of rods integrated together (the robot's legs).
pub const RODS: usize = 6;

/// Eight lanes, one pass (AVX-512).
type L8 = AutoF64x8;
/// Four lanes, two passes.
type L4 = AutoF64x4;

/// Observer of one rod's state and tangents at arc length `s` (m): `(s,
/// rod, state, dirs)`, see [`Rods::integrate_six_with_tangents_observed`].
pub type SixObserver<'a> = dyn FnMut(f64, usize, &RodState, &[RodTangent; 6]) + 'a;

/// Six rods, each with its own constants and length, on one number of
/// Runge-Kutta steps: the legs of a robot, integrated a rod per SIMD lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rods {
    rods: [Rod; RODS],
}

impl Rods {
    /// Six rods on the steps of the first.
    pub fn new(rods: [Rod; RODS]) -> Self {
        let steps = rods[0].steps();
        Self {
            rods: rods.map(|r| r.with_steps(steps)),
        }
    }

    /// Six copies of `rod`.
    pub fn same(rod: Rod) -> Self {
        Self { rods: [rod; RODS] }
    }

    /// The legs' rods of `robot` ([`Rod::of_leg`]).
    pub fn of_robot(robot: &crate::model::Robot) -> Self {
        Self::new(std::array::from_fn(|i| Rod::of_leg(robot, i)))
    }

    /// Rod `i`.
    pub fn rod(&self, i: usize) -> &Rod {
        &self.rods[i]
    }

    /// Number of Runge-Kutta steps along each rod.
    pub fn steps(&self) -> u32 {
        self.rods[0].steps()
    }

    /// The same rods on `steps` steps.
    pub fn with_steps(mut self, steps: u32) -> Self {
        for r in &mut self.rods {
            *r = r.with_steps(steps);
        }
        self
    }

    /// The same rods, rod `i` with the length `length(i)` (m) where that is
    /// `Some`.
    pub fn with_lengths(mut self, length: impl Fn(usize) -> Option<f64>) -> Self {
        for (i, r) in self.rods.iter_mut().enumerate() {
            if let Some(l) = length(i) {
                *r = r.with_length(l);
            }
        }
        self
    }

    /// The rods of the pass `map` on their grid, a rod per lane.
    fn grid<T: Real>(&self, map: LaneMap) -> Grid<T> {
        let c = |i: usize| self.rods[i].consts();
        let n = f64::from(self.steps());
        Grid {
            consts: RodConstants {
                kse_inv: pack3(map, |i| c(i).kse_inv),
                kbt_inv: pack3(map, |i| c(i).kbt_inv),
                ustar: pack3(map, |i| c(i).ustar),
                weight: pack3(map, |i| c(i).weight),
            },
            h: pack(map, |i| self.rods[i].length() / n),
            steps: self.steps(),
        }
    }
}

/// Whether the eight-lane pass is the faster one on this CPU (AVX-512,
/// unless built with `--cfg pcr_no_avx512`).
fn eight_lanes() -> bool {
    #[cfg(all(target_arch = "x86_64", not(pcr_no_avx512)))]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
    }
    #[cfg(any(not(target_arch = "x86_64"), pcr_no_avx512))]
    {
        false
    }
}

/// Which rod, and which of its six tangents, each lane of a pass carries.
#[derive(Clone, Copy, Debug)]
enum LaneMap {
    /// Rods `first`, `first + 1`, … in lanes 0, 1, …, with all their
    /// tangents; lanes beyond the last rod repeat it.
    From(usize),
    /// Rods 4 and 5 in four lanes, twice: lanes 0 and 1 with tangents 0–2,
    /// lanes 2 and 3 with tangents 3–5.
    Split,
}

impl LaneMap {
    /// The rod in `lane`.
    fn rod(self, lane: usize) -> usize {
        match self {
            Self::From(first) => (first + lane).min(RODS - 1),
            Self::Split => 4 + lane % 2,
        }
    }

    /// Index among its rod's six of the first tangent in `lane`.
    fn first_tangent(self, lane: usize) -> usize {
        match self {
            Self::From(_) => 0,
            Self::Split => 3 * (lane / 2),
        }
    }

    /// The lane of rod `rod`'s tangent `k` (0–5) in this pass, which must
    /// carry the rod; for `k = 0` also the lane of its tip.
    fn lane_of(self, rod: usize, k: usize) -> usize {
        match self {
            Self::From(first) => rod - first,
            Self::Split => rod - 4 + 2 * (k / 3),
        }
    }

    /// The rods of this pass when it has `lanes` lanes.
    fn rods(self, lanes: usize) -> std::ops::Range<usize> {
        match self {
            Self::From(first) => first..(first + lanes).min(RODS),
            Self::Split => 4..RODS,
        }
    }
}

/// One lane value per rod of the pass `map`.
fn pack<T: Real>(map: LaneMap, f: impl Fn(usize) -> f64) -> T {
    let mut v = T::splat(0.0);
    for lane in 0..T::LANES {
        v.replace(lane, f(map.rod(lane)));
    }
    v
}

fn pack3<T: Real>(map: LaneMap, f: impl Fn(usize) -> Vector3<f64>) -> Vector3<T> {
    Vector3::new(
        pack(map, |i| f(i).x),
        pack(map, |i| f(i).y),
        pack(map, |i| f(i).z),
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

/// The base points of the pass `map`, in lanes.
fn pack_bases<T: Real>(
    map: LaneMap,
    bases: &[RodState; RODS],
    q: &[Quat<f64>; RODS],
) -> (Point<T>, Vector3<T>) {
    let y = Point {
        p: pack3(map, |i| bases[i].p),
        q: Quat {
            w: pack(map, |i| q[i].w),
            x: pack(map, |i| q[i].x),
            y: pack(map, |i| q[i].y),
            z: pack(map, |i| q[i].z),
        },
        m: pack3(map, |i| bases[i].m),
    };
    (y, pack3(map, |i| bases[i].n))
}

/// The `K` base tangents of each lane of the pass `map`.
fn pack_tangents<T: Real, const K: usize>(
    map: LaneMap,
    dirs: &[[RodTangent; 6]; RODS],
) -> ([Tan<T>; K], [Vector3<T>; K]) {
    let mut t = [Tan::zero(); K];
    let mut dn = [Vector3::from_element(T::splat(0.0)); K];
    for lane in 0..T::LANES {
        let d = &dirs[map.rod(lane)][map.first_tangent(lane)..];
        for k in 0..K {
            let set = |v: &mut Vector3<T>, x: Vector3<f64>| {
                for c in 0..3 {
                    v[c].replace(lane, x[c]);
                }
            };
            set(&mut t[k].p, d[k].dp);
            set(&mut t[k].th, d[k].theta);
            set(&mut t[k].m, d[k].dm);
            set(&mut dn[k], d[k].dn);
        }
    }
    (t, dn)
}

/// Rod `rod`'s six tangents from the lanes `t` of the pass `map` into
/// `out`, with the constant force perturbations of `like`.
fn unpack_tangents<T: Real, const K: usize>(
    map: LaneMap,
    rod: usize,
    like: &[RodTangent; 6],
    t: &[Tan<T>; K],
    out: &mut [RodTangent; 6],
) {
    for (k, o) in out.iter_mut().enumerate() {
        let lane = map.lane_of(rod, k);
        let j = k - map.first_tangent(lane);
        o.dp = unpack3(&t[j].p, lane);
        o.theta = unpack3(&t[j].th, lane);
        o.dn = like[k].dn;
        o.dm = unpack3(&t[j].m, lane);
    }
}

/// Base orientations as quaternions.
fn base_quats(bases: &[RodState; RODS]) -> [Quat<f64>; RODS] {
    std::array::from_fn(|i| Quat::from_matrix(&bases[i].r))
}

impl Rods {
    /// The tips of the six rods from their bases: rod `i` of the result is
    /// [`Rod::integrate`] of rod `i` from `bases[i]`, bit for bit.
    pub fn integrate_six(&self, bases: &[RodState; RODS]) -> [RodState; RODS] {
        let q = base_quats(bases);
        let mut tips = *bases;
        let all = LaneMap::From(0);
        let (y, n0) = pack_bases::<L8>(all, bases, &q);
        let tip = run_plain(&self.grid(all), &n0, y);
        self.store_tips(all, &tip, bases, &mut tips);
        tips
    }

    /// As [`Rods::integrate_six`], carrying six tangents per rod
    /// (`dirs[i]` for rod `i`, replaced by their tip values): each rod is
    /// [`Rod::integrate_with_tangents`], bit for bit.
    pub fn integrate_six_with_tangents(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
    ) -> [RodState; RODS] {
        self.integrate_six_with_tangents_observed(bases, dirs, None)
    }

    /// As [`Rods::integrate_six_with_tangents`], calling `observe(s, i,
    /// state, dirs)` at every interior grid point `s = k L_i / steps`,
    /// `k = 1..steps` (m), with rod `i`'s state and tangents there (as
    /// [`Rod::integrate_with_tangents_observed`] does for one rod, but for
    /// the tip, whose tangents the call returns in `dirs`). Each rod's
    /// calls come in order of `s`; the rods may interleave.
    pub fn integrate_six_with_tangents_observed(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: Option<&mut SixObserver>,
    ) -> [RodState; RODS] {
        self.six_with_tangents(eight_lanes(), bases, dirs, observe)
    }

    /// [`Rods::integrate_six_with_tangents_observed`] in one pass of eight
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
        let pass = |map| Pass {
            map,
            bases,
            q: &q,
            start: &start,
        };
        if eight {
            pass(LaneMap::From(0)).run(self, run_tangents8, &mut tips, dirs, &mut observe);
        } else {
            pass(LaneMap::From(0)).run(self, run_tangents4, &mut tips, dirs, &mut observe);
            pass(LaneMap::Split).run(self, run_tangents4_split, &mut tips, dirs, &mut observe);
        }
        tips
    }

    /// Store the tips of the pass `map` into `tips`.
    fn store_tips<T: Real>(
        &self,
        map: LaneMap,
        tip: &Point<T>,
        bases: &[RodState; RODS],
        tips: &mut [RodState; RODS],
    ) {
        for i in map.rods(T::LANES) {
            let lane = map.lane_of(i, 0);
            let rod = &self.rods[i];
            tips[i] = RodState {
                p: unpack3(&tip.p, lane),
                r: unpack_quat(&tip.q, lane).to_matrix(),
                n: bases[i].n - rod.consts().weight * rod.length(),
                m: unpack3(&tip.m, lane),
            };
        }
    }
}

/// A tangent kernel of `K` tangents per lane: `run_tangents8`,
/// `run_tangents4` or `run_tangents4_split`.
type TangentKernel<T, const K: usize> = fn(
    &Grid<T>,
    &Vector3<T>,
    Point<T>,
    [Tan<T>; K],
    &[Vector3<T>; K],
    &mut Sampler<T, K>,
) -> (Point<T>, [Tan<T>; K]);

/// What a tangent kernel calls at each grid point `k` with the state and
/// the tangents there.
type Sampler<'a, T, const K: usize> = dyn FnMut(u32, &Point<T>, &[Tan<T>; K]) + 'a;

/// One pass of [`Rods::integrate_six_with_tangents_observed`]: the rods
/// and tangents of `map` in the lanes of one kernel call.
struct Pass<'a> {
    map: LaneMap,
    bases: &'a [RodState; RODS],
    q: &'a [Quat<f64>; RODS],
    /// The base tangents of every rod.
    start: &'a [[RodTangent; 6]; RODS],
}

impl Pass<'_> {
    /// Integrate this pass's rods with `kernel`, store their tips and tip
    /// tangents, and call `observe` with each rod's tangents at every
    /// grid point between the base and the tip.
    fn run<T: Real, const K: usize>(
        &self,
        rods: &Rods,
        kernel: TangentKernel<T, K>,
        tips: &mut [RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: &mut Option<&mut SixObserver>,
    ) {
        let map = self.map;
        let (y, n0) = pack_bases::<T>(map, self.bases, self.q);
        let (t, dn) = pack_tangents::<T, K>(map, self.start);
        let steps = rods.steps();
        let mut sample = |k: u32, y: &Point<T>, t: &[Tan<T>; K]| {
            if let Some(f) = observe.as_deref_mut().filter(|_| k > 0 && k != steps) {
                for i in map.rods(T::LANES) {
                    let rod = rods.rod(i);
                    // The arc length as the Runge-Kutta loop computes it.
                    let s = f64::from(k) * (rod.length() / f64::from(steps));
                    let lane = map.lane_of(i, 0);
                    let state = RodState {
                        p: unpack3(&y.p, lane),
                        r: unpack_quat(&y.q, lane).to_matrix(),
                        n: self.bases[i].n - rod.constants().3 * s,
                        m: unpack3(&y.m, lane),
                    };
                    let mut d = [RodTangent::default(); 6];
                    unpack_tangents(map, i, &self.start[i], t, &mut d);
                    f(s, i, &state, &d);
                }
            }
        };
        let (tip, t) = kernel(&rods.grid(map), &n0, y, t, &dn, &mut sample);
        rods.store_tips(map, &tip, self.bases, tips);
        for i in map.rods(T::LANES) {
            unpack_tangents(map, i, &self.start[i], &t, &mut dirs[i]);
        }
    }
}

/// A SIMD kernel compiled for AVX-512 and AVX2 (AVX2 alone with `--cfg
/// pcr_no_avx512`) as well as the baseline target, picked at run time.
macro_rules! simd_kernel {
    ($kernel:item) => {
        #[cfg_attr(
            not(pcr_no_avx512),
            multiversion(targets("x86_64+avx512f+avx512dq+avx512vl", "x86_64+avx2+fma"))
        )]
        #[cfg_attr(pcr_no_avx512, multiversion(targets("x86_64+avx2+fma")))]
        $kernel
    };
}

simd_kernel! {
    fn run_plain(grid: &Grid<L8>, n0: &Vector3<L8>, y: Point<L8>) -> Point<L8> {
        run_lanes::<L8, 0>(grid, n0, y, [], &[], |_, _, _| {}).0
    }
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl"))]
fn run_tangents8(
    grid: &Grid<L8>,
    n0: &Vector3<L8>,
    y: Point<L8>,
    t: [Tan<L8>; 6],
    dn: &[Vector3<L8>; 6],
    sample: &mut Sampler<L8, 6>,
) -> (Point<L8>, [Tan<L8>; 6]) {
    run_lanes::<L8, 6>(grid, n0, y, t, dn, sample)
}

simd_kernel! {
    fn run_tangents4(
        grid: &Grid<L4>,
        n0: &Vector3<L4>,
        y: Point<L4>,
        t: [Tan<L4>; 6],
        dn: &[Vector3<L4>; 6],
        sample: &mut Sampler<L4, 6>,
    ) -> (Point<L4>, [Tan<L4>; 6]) {
        run_lanes::<L4, 6>(grid, n0, y, t, dn, sample)
    }
}

simd_kernel! {
    /// Rods 4 and 5 with three tangents per lane ([`LaneMap::Split`]): half
    /// the tangent work of a pass of six tangents, where two of its four lanes
    /// would repeat rod 5.
    fn run_tangents4_split(
        grid: &Grid<L4>,
        n0: &Vector3<L4>,
        y: Point<L4>,
        t: [Tan<L4>; 3],
        dn: &[Vector3<L4>; 3],
        sample: &mut Sampler<L4, 3>,
    ) -> (Point<L4>, [Tan<L4>; 3]) {
        run_lanes::<L4, 3>(grid, n0, y, t, dn, sample)
    }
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

    /// Six rods of different constants and lengths.
    fn rods() -> Rods {
        Rods::new(std::array::from_fn(|i| {
            let a = i as f64;
            Rod::new(
                Vector3::new(1e-5, 1e-5, 5e-6) * (1.0 + 0.1 * a),
                Vector3::new(2.0, 2.0, 1.5) * (1.0 - 0.05 * a),
                Vector3::new(1.3 - 0.2 * a, 0.1 * a, -0.05 * a),
                Vector3::new(0.0, 0.01 * a, -0.2),
                0.6 - 0.03 * a,
                5,
            )
        }))
    }

    #[test]
    fn six_rods_match_one_rod_bit_for_bit() {
        let (rods, b) = (rods(), bases());
        let six = rods.integrate_six(&b);
        for i in 0..RODS {
            assert_eq!(six[i], rods.rod(i).integrate(&b[i]), "rod {i}");
        }
    }

    #[test]
    fn six_rods_with_tangents_match_one_rod_bit_for_bit() {
        let (rods, b) = (rods(), bases());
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
            let tip = rods.rod(i).integrate_with_tangents(&b[i], &mut one[i]);
            for eight in [true, false] {
                let mut six_dirs = dirs;
                let six = rods.six_with_tangents(eight, &b, &mut six_dirs, None);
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
            let mut count = |s: f64, i: usize, y: &RodState, t: &[RodTangent; 6]| {
                assert!(s > 0.0 && t.iter().all(|v| v.dp.iter().all(|x| x.is_finite())));
                // The state is the one-rod integration's at the same s.
                let h = rods.rod(i).length() / f64::from(rods.steps());
                let k = (s / h).round() as u32;
                let cut = rods.rod(i).truncated(s, k).integrate(&b[i]);
                assert!((cut.p - y.p).amax() < 1e-12 && (cut.m - y.m).amax() < 1e-12);
                observed[pass][i] += 1;
            };
            rods.six_with_tangents(eight, &b, &mut d, Some(&mut count));
        }
        assert!(rods.steps() >= 2);
        assert_eq!(
            observed,
            [[rods.steps() as usize - 1; 6]; 2],
            "one call per rod and interior grid point"
        );
    }
}
