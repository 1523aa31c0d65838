//! The six rods of the robot integrated at once, one rod per SIMD lane.
//!
//! The rods are laid out as structure-of-arrays in `f64` lanes
//! ([`simba::simd::AutoF64x8`]: lanes 0–5 hold the six rods, lanes 6 and 7
//! repeat rod 0 and are ignored) and run through the same Runge-Kutta loop
//! and the same rod equations as one rod ([`Rod::run_lanes`], generic over
//! the scalar). Every lane performs exactly the operations of the one-rod
//! code in the same order, so each rod's result is bit-identical to
//! [`Rod::integrate`] and [`Rod::integrate_with_tangents`].
//!
//! The kernels are compiled for AVX-512 and AVX2 as well as the baseline
//! target and picked at run time ([`multiversion`]), so one binary runs on
//! any x86-64 CPU (and on other architectures, on the baseline).

use multiversion::multiversion;
use nalgebra::Vector3;
use simba::simd::{AutoF64x8, AutoSimd};

use super::integrate::{Rod, RodState, RodTangent};
use super::ode::{Point, RodConstants, Tan};
use super::quat::Quat;

/// Number of rods integrated together (the robot's legs).
pub const RODS: usize = 6;

type L = AutoF64x8;

/// Observer of six rods' tangents at arc length `s` (m), see
/// [`Rod::integrate_six_with_tangents_observed`].
pub type SixObserver<'a> = dyn FnMut(f64, &[[RodTangent; 6]; RODS]) + 'a;

/// The lane of rod `i`: rods 0–5 in lanes 0–5, lanes 6 and 7 repeat rod 0.
fn rod_of_lane(lane: usize) -> usize {
    if lane < RODS {
        lane
    } else {
        0
    }
}

/// One lane value per rod.
fn pack(f: impl Fn(usize) -> f64) -> L {
    AutoSimd(std::array::from_fn(|lane| f(rod_of_lane(lane))))
}

fn pack3(f: impl Fn(usize) -> Vector3<f64>) -> Vector3<L> {
    Vector3::new(pack(|i| f(i).x), pack(|i| f(i).y), pack(|i| f(i).z))
}

fn unpack3(v: &Vector3<L>, i: usize) -> Vector3<f64> {
    Vector3::new(v.x.0[i], v.y.0[i], v.z.0[i])
}

fn unpack_quat(q: &Quat<L>, i: usize) -> Quat<f64> {
    Quat {
        w: q.w.0[i],
        x: q.x.0[i],
        y: q.y.0[i],
        z: q.z.0[i],
    }
}

/// The base points of the six rods, in lanes.
fn pack_bases(bases: &[RodState; RODS]) -> (Point<L>, Vector3<L>) {
    let q: [Quat<f64>; RODS] = std::array::from_fn(|i| Quat::from_matrix(&bases[i].r));
    let y = Point {
        p: pack3(|i| bases[i].p),
        q: Quat {
            w: pack(|i| q[i].w),
            x: pack(|i| q[i].x),
            y: pack(|i| q[i].y),
            z: pack(|i| q[i].z),
        },
        m: pack3(|i| bases[i].m),
    };
    (y, pack3(|i| bases[i].n))
}

impl Rod {
    /// The tips of six rods from their bases: rod `i` of the result is
    /// [`Rod::integrate`] of `bases[i]`, bit for bit, in one pass.
    pub fn integrate_six(&self, bases: &[RodState; RODS]) -> [RodState; RODS] {
        let (y, n0) = pack_bases(bases);
        let consts = self.consts().splat::<L>();
        let tip = run_plain(self, &consts, &n0, y);
        std::array::from_fn(|i| self.tip_of_lane(&tip, &bases[i], i))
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

    /// As [`Rod::integrate_six_with_tangents`], calling `observe(s, dirs)`
    /// at every grid point `s = k L / steps`, `k = 1..=steps` (m), with
    /// every rod's tangents there (as [`Rod::integrate_with_tangents_observed`]
    /// does for one rod).
    pub fn integrate_six_with_tangents_observed(
        &self,
        bases: &[RodState; RODS],
        dirs: &mut [[RodTangent; 6]; RODS],
        observe: Option<&mut SixObserver>,
    ) -> [RodState; RODS] {
        let (y, n0) = pack_bases(bases);
        let consts = self.consts().splat::<L>();
        let t: [Tan<L>; 6] = std::array::from_fn(|k| Tan {
            p: pack3(|i| dirs[i][k].dp),
            th: pack3(|i| dirs[i][k].theta),
            m: pack3(|i| dirs[i][k].dm),
        });
        let dn: [Vector3<L>; 6] = std::array::from_fn(|k| pack3(|i| dirs[i][k].dn));
        let (tip, t) = match observe {
            None => run_tangents(self, &consts, &n0, y, t, &dn, &mut |_, _| {}),
            Some(f) => {
                let start = *dirs;
                let mut sample = |s: f64, t: &[Tan<L>; 6]| {
                    if s > 0.0 {
                        f(s, &unpack_tangents(&start, t));
                    }
                };
                run_tangents(self, &consts, &n0, y, t, &dn, &mut sample)
            }
        };
        *dirs = unpack_tangents(dirs, &t);
        std::array::from_fn(|i| self.tip_of_lane(&tip, &bases[i], i))
    }

    /// Rod `i`'s tip state from the lanes of the integrated point.
    fn tip_of_lane(&self, tip: &Point<L>, base: &RodState, i: usize) -> RodState {
        RodState {
            p: unpack3(&tip.p, i),
            r: unpack_quat(&tip.q, i).to_matrix(),
            n: base.n - self.consts().weight * self.length(),
            m: unpack3(&tip.m, i),
        }
    }
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl", "x86_64+avx2+fma"))]
fn run_plain(rod: &Rod, consts: &RodConstants<L>, n0: &Vector3<L>, y: Point<L>) -> Point<L> {
    rod.run_lanes::<L, 0>(consts, n0, y, [], &[], |_, _, _| {})
        .0
}

#[multiversion(targets("x86_64+avx512f+avx512dq+avx512vl", "x86_64+avx2+fma"))]
fn run_tangents(
    rod: &Rod,
    consts: &RodConstants<L>,
    n0: &Vector3<L>,
    y: Point<L>,
    t: [Tan<L>; 6],
    dn: &[Vector3<L>; 6],
    sample: &mut dyn FnMut(f64, &[Tan<L>; 6]),
) -> (Point<L>, [Tan<L>; 6]) {
    rod.run_lanes::<L, 6>(consts, n0, y, t, dn, |s, _, t| sample(s, t))
}

/// Every rod's tangents from the lanes `t`, with the constant force
/// perturbations `dn` of `like`.
fn unpack_tangents(like: &[[RodTangent; 6]; RODS], t: &[Tan<L>; 6]) -> [[RodTangent; 6]; RODS] {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| RodTangent {
            dp: unpack3(&t[k].p, i),
            theta: unpack3(&t[k].th, i),
            dn: like[i][k].dn,
            dm: unpack3(&t[k].m, i),
        })
    })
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
        let mut dirs: [[RodTangent; 6]; RODS] = std::array::from_fn(|i| {
            std::array::from_fn(|k| RodTangent {
                dp: unit(k + i) * 0.1,
                theta: if k >= 3 { unit(k) } else { Vector3::zeros() },
                dn: if k < 3 { unit(k) } else { Vector3::zeros() },
                dm: unit(k + 1) * (0.01 * i as f64),
            })
        });
        let mut one = dirs;
        let six = rod.integrate_six_with_tangents(&b, &mut dirs);
        for i in 0..RODS {
            let tip = rod.integrate_with_tangents(&b[i], &mut one[i]);
            assert_eq!(six[i], tip, "rod {i}");
            assert_eq!(dirs[i], one[i], "tangents of rod {i}");
        }
    }
}
