//! Fixed-step explicit Runge-Kutta (Dormand-Prince, order 8) along one rod, with optional forward
//! sensitivities and centre-line sampling. The orientation is a quaternion,
//! renormalised after every step, so `R` stays on SO(3).

use arrayvec::ArrayVec;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::ode::{ForcePerturbation, Point, PointRate, RodConstants, Stage, Tan};
use super::quat::Quat;
use super::scalar::{splat, Real};
use crate::model::Robot;

/// Full rod state at one arc length, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RodState {
    /// Centre-line position, m.
    pub p: Vector3<f64>,
    /// Orientation, rod frame → world.
    pub r: Matrix3<f64>,
    /// Internal force (material beyond `s` on material before), N.
    pub n: Vector3<f64>,
    /// Internal moment, N·m.
    pub m: Vector3<f64>,
}

/// Perturbation of a [`RodState`]: `δp` (m), rotation `θ` in the rod frame
/// (`R → R exp([θ]×)`, rad), `δn` (N), `δm` (N·m), all per unit of the
/// perturbed parameter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RodTangent {
    /// Position perturbation, world frame.
    pub dp: Vector3<f64>,
    /// Orientation perturbation, rod frame.
    pub theta: Vector3<f64>,
    /// Force perturbation, world frame (constant along the rod).
    pub dn: Vector3<f64>,
    /// Moment perturbation, world frame.
    pub dm: Vector3<f64>,
}

/// One rod with its constants and discretisation, ready to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rod {
    consts: RodConstants,
    length: f64,
    steps: u32,
}

impl Rod {
    /// The rod of leg `leg` of `robot`, on the robot's fixed grid, or on
    /// [`crate::model::AUTO_START_STEPS`] steps for an automatic grid
    /// (`rod_steps = 0`). A prismatic leg's length is its actuator
    /// coordinate: NaN here until [`Rod::with_length`] sets it.
    pub fn of_leg(robot: &Robot, leg: usize) -> Self {
        let l = robot.leg(leg);
        Self {
            consts: RodConstants {
                kse_inv: l.kse_inv,
                kbt_inv: l.kbt_inv,
                ustar: l.precurvature,
                weight: l.rod_weight,
            },
            length: l.length,
            steps: robot.initial_rod_steps(),
        }
    }

    /// A rod from raw constants: inverse stiffness diagonals `kse_inv` (1/N:
    /// shear x, shear y, extension) and `kbt_inv` (1/(N·m²): bending x,
    /// bending y, torsion), precurvature `ustar` (rod frame, 1/m),
    /// distributed load `weight` (world, N/m), `length` (m) and Runge-Kutta
    /// `steps`.
    pub fn new(
        kse_inv: Vector3<f64>,
        kbt_inv: Vector3<f64>,
        ustar: Vector3<f64>,
        weight: Vector3<f64>,
        length: f64,
        steps: u32,
    ) -> Self {
        Self {
            consts: RodConstants {
                kse_inv,
                kbt_inv,
                ustar,
                weight,
            },
            length,
            steps: steps.max(1),
        }
    }

    /// The same rod with another step count.
    pub fn with_steps(mut self, steps: u32) -> Self {
        self.steps = steps.max(1);
        self
    }

    /// The same rod with another length (m), on the same number of steps.
    pub fn with_length(mut self, length: f64) -> Self {
        self.length = length;
        self
    }

    /// The material and load constants.
    pub(crate) fn consts(&self) -> &RodConstants {
        &self.consts
    }

    /// Rod length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of Runge-Kutta steps along the rod.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The material and load constants: inverse stiffness diagonals
    /// `Kse⁻¹` (1/N) and `Kbt⁻¹` (1/(N·m²)), precurvature `u*` (rod frame,
    /// 1/m) and distributed load (world frame, N/m).
    pub fn constants(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let c = &self.consts;
        (c.kse_inv, c.kbt_inv, c.ustar, c.weight)
    }

    /// The rate of the state with arc length at `state` (the tip, say), as
    /// a tangent: `δp = p'` (m/m), `θ = u` (rod frame, 1/m),
    /// `δm = m'` (N·m/m) and `δn = -f` (N/m): the change of the tip with
    /// the rod's length.
    pub fn rate_at(&self, state: &RodState) -> RodTangent {
        let y = Point {
            p: state.p,
            q: Quat::from_matrix(&state.r),
            m: state.m,
        };
        let (rate, stage) = self.consts.rate(0.0, &state.n, &y);
        RodTangent {
            dp: rate.p,
            theta: stage.curvature(),
            dn: -self.consts.weight,
            dm: rate.m,
        }
    }

    /// The same rod cut to `length` (m), with `steps` steps: the first
    /// `length` of the arc.
    pub fn truncated(mut self, length: f64, steps: u32) -> Self {
        self.length = length;
        self.steps = steps.max(1);
        self
    }

    /// Integrate from `base` (s = 0) to the tip (s = L).
    pub fn integrate(&self, base: &RodState) -> RodState {
        self.run::<0>(base, &mut [], |_, _, _| {})
    }

    /// Integrate from `base` and carry the tangents `dirs` (given at s = 0,
    /// replaced by their values at s = L) along.
    pub fn integrate_with_tangents<const K: usize>(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; K],
    ) -> RodState {
        self.run(base, dirs, |_, _, _| {})
    }

    /// As [`Rod::integrate_with_tangents`], calling `observe(s, state,
    /// dirs)` at every grid point `s = k L / steps` for `k = 1..=steps`
    /// with the rod's state and the tangents there (`dn` is the constant
    /// force perturbation).
    pub fn integrate_with_tangents_observed<const K: usize>(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; K],
        mut observe: impl FnMut(f64, &RodState, &[RodTangent; K]),
    ) -> RodState {
        let dn: [Vector3<f64>; K] = std::array::from_fn(|k| dirs[k].dn);
        let h = self.length / f64::from(self.steps);
        let weight = self.consts.weight;
        self.run(base, dirs, |k, y, t| {
            if k > 0 {
                let s = f64::from(k) * h;
                let state = RodState {
                    p: y.p,
                    r: y.q.to_matrix(),
                    n: base.n - weight * s,
                    m: y.m,
                };
                let d = std::array::from_fn(|k| RodTangent {
                    dp: t[k].p,
                    theta: t[k].th,
                    dn: dn[k],
                    dm: t[k].m,
                });
                observe(s, &state, &d);
            }
        })
    }

    /// Integrate from `base` and return the centre line at the `steps + 1`
    /// grid points (world frame, m) together with the tip state.
    pub fn centerline(&self, base: &RodState) -> (Vec<Vector3<f64>>, RodState) {
        let mut pts = Vec::with_capacity(self.steps as usize + 1);
        let tip = self.run::<0>(base, &mut [], |_, y, _| pts.push(y.p));
        (pts, tip)
    }

    fn run<const K: usize>(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; K],
        mut sample: impl FnMut(u32, &Point, &[Tan; K]),
    ) -> RodState {
        let y = Point {
            p: base.p,
            q: Quat::from_matrix(&base.r),
            m: base.m,
        };
        let dn: [Vector3<f64>; K] = std::array::from_fn(|k| dirs[k].dn);
        let t: [Tan; K] = std::array::from_fn(|k| Tan {
            p: dirs[k].dp,
            th: dirs[k].theta,
            m: dirs[k].dm,
        });
        let grid = Grid {
            consts: self.consts,
            h: self.length / f64::from(self.steps),
            steps: self.steps,
        };
        let (y, t) = run_lanes(&grid, &base.n, y, t, &dn, &mut sample);
        for k in 0..K {
            dirs[k].dp = t[k].p;
            dirs[k].theta = t[k].th;
            dirs[k].dm = t[k].m;
        }
        RodState {
            p: y.p,
            r: y.q.to_matrix(),
            n: base.n - self.consts.weight * self.length,
            m: y.m,
        }
    }
}

/// Rods on their grid, on scalar `T` (one rod, or one rod per lane): the
/// constants, the step `h` (m) and the number of steps.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid<T: Real> {
    pub consts: RodConstants<T>,
    pub h: T,
    pub steps: u32,
}

/// The Runge-Kutta loop on scalar `T` (one rod, or one rod per lane): from
/// the base point `y` with base force `n0` and tangents `t` (constant force
/// perturbations `dn`) to the tip on `grid`, calling `sample(k, y, t)` at
/// the grid point `k` (`s = k h`): at the base (`k = 0`) and after every
/// step.
#[inline(always)]
pub(crate) fn run_lanes<T: Real, const K: usize>(
    grid: &Grid<T>,
    n0: &Vector3<T>,
    mut y: Point<T>,
    mut t: [Tan<T>; K],
    dn: &[Vector3<T>; K],
    mut sample: impl FnMut(u32, &Point<T>, &[Tan<T>; K]),
) -> (Point<T>, [Tan<T>; K]) {
    let (c, h, steps) = (&grid.consts, grid.h, grid.steps);
    let tab = &TABLEAU;
    sample(0, &y, &t);
    let kinds: [ForcePerturbation; K] = std::array::from_fn(|k| ForcePerturbation::of(&dn[k]));
    // Stage buffers: stage `j` reads only the stages before it, written
    // earlier in the same step, so the buffers are filled in the first
    // step (never zeroed) and overwritten in the later ones.
    let mut ks = ArrayVec::<PointRate<T>, STAGES>::new();
    let mut stages = ArrayVec::<Stage<T>, STAGES>::new();
    let mut kt = ArrayVec::<Tan<T>, STAGES>::new();
    for i in 0..steps {
        let s = splat::<T>(f64::from(i)) * h;
        for (j, nonzero) in A_NONZERO.iter().enumerate() {
            let mut yj = y;
            for &l in *nonzero {
                yj = advance(&yj, h * splat(tab.a[j][l]), &ks[l]);
            }
            let (kj, st) = c.rate(s + splat::<T>(tab.c[j]) * h, n0, &yj);
            put(&mut ks, j, kj);
            if K > 0 {
                put(&mut stages, j, st);
            }
        }
        // The tangent equations are linear in the tangent and see the
        // rod only through the stages: one tangent at a time over the
        // stored stages keeps the working set small.
        for k in 0..K {
            let kind = kinds[k];
            for j in 0..STAGES {
                let mut tj = t[k];
                for &l in A_NONZERO[j] {
                    tj = tan_axpy(&tj, h * splat(tab.a[j][l]), &kt[l]);
                }
                put(&mut kt, j, c.tangent_rate(&stages[j], &tj, &dn[k], kind));
            }
            for &l in B_NONZERO {
                t[k] = tan_axpy(&t[k], h * splat(tab.b[l]), &kt[l]);
            }
        }
        for &l in B_NONZERO {
            y = advance(&y, h * splat(tab.b[l]), &ks[l]);
        }
        y.q = y.q.normalized();
        sample(i + 1, &y, &t);
    }
    (y, t)
}

/// Butcher tableau of an explicit Runge-Kutta method.
struct Tableau {
    a: [[f64; STAGES]; STAGES],
    b: [f64; STAGES],
    c: [f64; STAGES],
}

const STAGES: usize = 12;
/// The stages `l` with `a[j][l] != 0`, for each stage `j` of [`TABLEAU`]
/// (the tests check them against the tableau).
const A_NONZERO: [&[usize]; STAGES] = [
    &[],
    &[0],
    &[0, 1],
    &[0, 2],
    &[0, 2, 3],
    &[0, 3, 4],
    &[0, 3, 4, 5],
    &[0, 3, 4, 5, 6],
    &[0, 3, 4, 5, 6, 7],
    &[0, 3, 4, 5, 6, 7, 8],
    &[0, 3, 4, 5, 6, 7, 8, 9],
    &[0, 3, 4, 5, 6, 7, 8, 9, 10],
];
/// The stages `l` with `b[l] != 0`.
const B_NONZERO: &[usize] = &[0, 5, 6, 7, 8, 9, 10, 11];
/// Dormand-Prince 8(5,3) ("DOP853"), eighth-order weights, coefficients of
/// Hairer, Nørsett and Wanner, Solving ODEs I (the error estimators are not
/// used: the step is fixed).
#[allow(clippy::excessive_precision)]
const TABLEAU: Tableau = Tableau {
    a: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            5.26001519587677318785587544488e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            1.97250569845378994544595329183e-2,
            5.91751709536136983633785987549e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            2.95875854768068491816892993775e-2,
            0.0,
            8.87627564304205475450678981324e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            2.41365134159266685502369798665e-1,
            0.0,
            -8.84549479328286085344864962717e-1,
            9.24834003261792003115737966543e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            3.7037037037037037037037037037e-2,
            0.0,
            0.0,
            1.70828608729473871279604482173e-1,
            1.25467687566822425016691814123e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            3.7109375e-2,
            0.0,
            0.0,
            1.70252211019544039314978060272e-1,
            6.02165389804559606850219397283e-2,
            -1.7578125e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            3.70920001185047927108779319836e-2,
            0.0,
            0.0,
            1.70383925712239993810214054705e-1,
            1.07262030446373284651809199168e-1,
            -1.53194377486244017527936158236e-2,
            8.27378916381402288758473766002e-3,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            6.24110958716075717114429577812e-1,
            0.0,
            0.0,
            -3.36089262944694129406857109825,
            -8.68219346841726006818189891453e-1,
            2.75920996994467083049415600797e1,
            2.01540675504778934086186788979e1,
            -4.34898841810699588477366255144e1,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            4.77662536438264365890433908527e-1,
            0.0,
            0.0,
            -2.48811461997166764192642586468,
            -5.90290826836842996371446475743e-1,
            2.12300514481811942347288949897e1,
            1.52792336328824235832596922938e1,
            -3.32882109689848629194453265587e1,
            -2.03312017085086261358222928593e-2,
            0.0,
            0.0,
            0.0,
        ],
        [
            -9.3714243008598732571704021658e-1,
            0.0,
            0.0,
            5.18637242884406370830023853209,
            1.09143734899672957818500254654,
            -8.14978701074692612513997267357,
            -1.85200656599969598641566180701e1,
            2.27394870993505042818970056734e1,
            2.49360555267965238987089396762,
            -3.0467644718982195003823669022,
            0.0,
            0.0,
        ],
        [
            2.27331014751653820792359768449,
            0.0,
            0.0,
            -1.05344954667372501984066689879e1,
            -2.00087205822486249909675718444,
            -1.79589318631187989172765950534e1,
            2.79488845294199600508499808837e1,
            -2.85899827713502369474065508674,
            -8.87285693353062954433549289258,
            1.23605671757943030647266201528e1,
            6.43392746015763530355970484046e-1,
            0.0,
        ],
    ],
    b: [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
    ],
    c: [
        0.0,
        0.526001519587677318785587544488e-01,
        0.789002279381515978178381316732e-01,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        0.333333333333333333333333333333,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
    ],
};

#[inline(always)]
fn advance<T: Real>(y: &Point<T>, h: T, k: &PointRate<T>) -> Point<T> {
    Point {
        p: y.p + k.p * h,
        q: y.q.axpy(h, k.q),
        m: y.m + k.m * h,
    }
}

#[inline(always)]
fn tan_axpy<T: Real>(t: &Tan<T>, h: T, d: &Tan<T>) -> Tan<T> {
    Tan {
        p: t.p + d.p * h,
        th: t.th + d.th * h,
        m: t.m + d.m * h,
    }
}

/// Store `v` as stage `j` of `buf`, whose stages before `j` are filled.
#[inline(always)]
fn put<V, const N: usize>(buf: &mut ArrayVec<V, N>, j: usize, v: V) {
    match buf.get_mut(j) {
        Some(slot) => *slot = v,
        None => buf.push(v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nonzero_lists_are_those_of_the_tableau() {
        for (j, row) in TABLEAU.a.iter().enumerate() {
            let nonzero: Vec<usize> = (0..STAGES).filter(|&l| row[l] != 0.0).collect();
            assert_eq!(nonzero, A_NONZERO[j], "stage {j}");
            assert!(nonzero.iter().all(|&l| l < j), "stage {j} is explicit");
        }
        let nonzero: Vec<usize> = (0..STAGES).filter(|&l| TABLEAU.b[l] != 0.0).collect();
        assert_eq!(nonzero, B_NONZERO);
    }
}
