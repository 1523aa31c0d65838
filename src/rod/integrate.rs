//! Fixed-step explicit Runge-Kutta (Dormand-Prince, order 5) along one rod, with optional forward
//! sensitivities and centre-line sampling. The orientation is a quaternion,
//! renormalised after every step, so `R` stays on SO(3).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::ode::{Point, PointRate, RodConstants, Tan};
use super::quat::Quat;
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
    /// The rod of `robot` (all six legs share it).
    pub fn of_robot(robot: &Robot) -> Self {
        let p = robot.params();
        Self {
            consts: RodConstants {
                kse_inv: robot.kse_inv,
                kbt_inv: robot.kbt_inv,
                kappa: p.precurvature,
                weight: robot.rod_weight,
            },
            length: p.rod_length,
            steps: p.rod_steps,
        }
    }

    /// A rod from raw constants: inverse stiffness diagonals `kse_inv` (1/N:
    /// shear x, shear y, extension) and `kbt_inv` (1/(N·m²): bending x,
    /// bending y, torsion), precurvature `kappa` about local x (1/m),
    /// distributed load `weight` (world, N/m), `length` (m) and RK4 `steps`.
    pub fn new(
        kse_inv: Vector3<f64>,
        kbt_inv: Vector3<f64>,
        kappa: f64,
        weight: Vector3<f64>,
        length: f64,
        steps: u32,
    ) -> Self {
        Self {
            consts: RodConstants {
                kse_inv,
                kbt_inv,
                kappa,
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

    /// Rod length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Integrate from `base` (s = 0) to the tip (s = L).
    pub fn integrate(&self, base: &RodState) -> RodState {
        self.run::<0>(base, &mut [], |_| {})
    }

    /// Integrate from `base` and carry the tangents `dirs` (given at s = 0,
    /// replaced by their values at s = L) along.
    pub fn integrate_with_tangents<const K: usize>(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; K],
    ) -> RodState {
        self.run(base, dirs, |_| {})
    }

    /// Integrate from `base` and return the centre line at the `steps + 1`
    /// grid points (world frame, m) together with the tip state.
    pub fn centerline(&self, base: &RodState) -> (Vec<Vector3<f64>>, RodState) {
        let mut pts = Vec::with_capacity(self.steps as usize + 1);
        let tip = self.run::<0>(base, &mut [], |p| pts.push(p));
        (pts, tip)
    }

    fn run<const K: usize>(
        &self,
        base: &RodState,
        dirs: &mut [RodTangent; K],
        mut sample: impl FnMut(Vector3<f64>),
    ) -> RodState {
        let c = &self.consts;
        let tab = &TABLEAU;
        let h = self.length / f64::from(self.steps);
        let n0 = base.n;
        let mut y = Point {
            p: base.p,
            q: Quat::from_matrix(&base.r),
            m: base.m,
        };
        let dn: [Vector3<f64>; K] = std::array::from_fn(|k| dirs[k].dn);
        let mut t: [Tan; K] = std::array::from_fn(|k| Tan {
            p: dirs[k].dp,
            th: dirs[k].theta,
            m: dirs[k].dm,
        });
        let zero_rate = PointRate {
            p: Vector3::zeros(),
            q: Quat {
                w: 0.0,
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            m: Vector3::zeros(),
        };
        sample(y.p);
        for i in 0..self.steps {
            let s = f64::from(i) * h;
            let mut ks = [zero_rate; STAGES];
            let mut kt = [[Tan::default(); K]; STAGES];
            for j in 0..STAGES {
                let mut yj = y;
                let mut tj = t;
                for l in 0..j {
                    let w = h * tab.a[j][l];
                    if w != 0.0 {
                        yj = advance(&yj, w, &ks[l]);
                        for k in 0..K {
                            tj[k] = tan_axpy(&tj[k], w, &kt[l][k]);
                        }
                    }
                }
                let (kj, st) = c.rate(s + tab.c[j] * h, &n0, &yj);
                ks[j] = kj;
                for k in 0..K {
                    kt[j][k] = c.tangent_rate(&st, &tj[k], &dn[k]);
                }
            }
            for j in 0..STAGES {
                let w = h * tab.b[j];
                if w != 0.0 {
                    y = advance(&y, w, &ks[j]);
                    for k in 0..K {
                        t[k] = tan_axpy(&t[k], w, &kt[j][k]);
                    }
                }
            }
            y.q = y.q.normalized();
            sample(y.p);
        }
        for k in 0..K {
            dirs[k].dp = t[k].p;
            dirs[k].theta = t[k].th;
            dirs[k].dm = t[k].m;
        }
        RodState {
            p: y.p,
            r: y.q.to_matrix(),
            n: n0 - c.weight * self.length,
            m: y.m,
        }
    }
}

/// Butcher tableau of an explicit Runge-Kutta method.
struct Tableau {
    a: [[f64; STAGES]; STAGES],
    b: [f64; STAGES],
    c: [f64; STAGES],
}

const STAGES: usize = 6;
/// Dormand-Prince 5(4), fifth-order weights (the error estimate is not used:
/// the step is fixed).
const TABLEAU: Tableau = Tableau {
    a: [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
    ],
    b: [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
};

#[inline]
fn advance(y: &Point, h: f64, k: &PointRate) -> Point {
    Point {
        p: y.p + k.p * h,
        q: y.q.axpy(h, k.q),
        m: y.m + k.m * h,
    }
}

#[inline]
fn tan_axpy(t: &Tan, h: f64, d: &Tan) -> Tan {
    Tan {
        p: t.p + d.p * h,
        th: t.th + d.th * h,
        m: t.m + d.m * h,
    }
}
