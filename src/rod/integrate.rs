//! Fixed-step classical RK4 along one rod, with optional forward
//! sensitivities and centre-line sampling. The orientation is a quaternion,
//! renormalised after every step, so `R` stays on SO(3).

use nalgebra::{Matrix3, Vector3};

use super::ode::{Point, PointRate, RodConstants, Tan};
use super::quat::Quat;
use crate::model::Robot;

/// Full rod state at one arc length, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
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
        sample(y.p);
        for i in 0..self.steps {
            let s = f64::from(i) * h;
            let (k1, st1) = c.rate(s, &n0, &y);
            let t1: [Tan; K] = std::array::from_fn(|k| c.tangent_rate(&st1, &t[k], &dn[k]));
            let y2 = advance(&y, 0.5 * h, &k1);
            let t2_in: [Tan; K] = std::array::from_fn(|k| tan_axpy(&t[k], 0.5 * h, &t1[k]));
            let (k2, st2) = c.rate(s + 0.5 * h, &n0, &y2);
            let t2: [Tan; K] = std::array::from_fn(|k| c.tangent_rate(&st2, &t2_in[k], &dn[k]));
            let y3 = advance(&y, 0.5 * h, &k2);
            let t3_in: [Tan; K] = std::array::from_fn(|k| tan_axpy(&t[k], 0.5 * h, &t2[k]));
            let (k3, st3) = c.rate(s + 0.5 * h, &n0, &y3);
            let t3: [Tan; K] = std::array::from_fn(|k| c.tangent_rate(&st3, &t3_in[k], &dn[k]));
            let y4 = advance(&y, h, &k3);
            let t4_in: [Tan; K] = std::array::from_fn(|k| tan_axpy(&t[k], h, &t3[k]));
            let (k4, st4) = c.rate(s + h, &n0, &y4);
            let h6 = h / 6.0;
            y = Point {
                p: y.p + (k1.p + 2.0 * (k2.p + k3.p) + k4.p) * h6,
                q: y.q
                    .axpy(h6, k1.q)
                    .axpy(2.0 * h6, k2.q)
                    .axpy(2.0 * h6, k3.q)
                    .axpy(h6, k4.q)
                    .normalized(),
                m: y.m + (k1.m + 2.0 * (k2.m + k3.m) + k4.m) * h6,
            };
            for k in 0..K {
                let t4 = c.tangent_rate(&st4, &t4_in[k], &dn[k]);
                let tk = &mut t[k];
                tk.p += (t1[k].p + 2.0 * (t2[k].p + t3[k].p) + t4.p) * h6;
                tk.th += (t1[k].th + 2.0 * (t2[k].th + t3[k].th) + t4.th) * h6;
                tk.m += (t1[k].m + 2.0 * (t2[k].m + t3[k].m) + t4.m) * h6;
            }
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
