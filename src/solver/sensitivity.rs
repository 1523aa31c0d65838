//! Derivatives of the outputs with respect to the inputs at a converged
//! solution, by the implicit function theorem: `dx/du = -J⁻¹ ∂r/∂u`, then
//! the analytic derivatives of the output maps.
//!
//! Input vector `u` (12): inverse `[p (m), rpy (rad), F (N), M (N·m)]`,
//! forward `[q (6; rad for a crank, m for an insertion), F (N), M (N·m)]`. Output vector `y`: the
//! [`MOTION_LEN`] values of the motion outputs, laid out as in
//! [`outputs`] (the `OUT_*` offsets).

use nalgebra::{SMatrix, SVector, Vector3};

use super::error::SolveError;
use super::leg::{self, LEG_VARS, N0X, Q1, Q2, Q3};
use super::outputs::{self, MOTION_LEN};
use super::system::{leg_column, Mode, System, Tips, Unknowns, Vec42};
use crate::model::rotation::rpy_rate_matrix;
use crate::model::{Robot, LEGS};
use crate::rod::{Rods, TipHold};

/// Number of inputs.
pub const INPUTS: usize = 12;
/// Offset of `p[1..3]` (m) in the output vector ([`outputs::offset`]).
pub const OUT_P: usize = outputs::offset("p");
/// Offset of `rpy[1..3]` (rad).
pub const OUT_RPY: usize = outputs::offset("rpy");
/// Offset of `quat[1..4]` (w, x, y, z).
pub const OUT_QUAT: usize = outputs::offset("quat");
/// Offset of `q[1..6]` (rad for a crank, m for an insertion).
pub const OUT_Q: usize = outputs::offset("q");
/// Offset of `tau[1..6]` (N·m for a crank, N for an insertion).
pub const OUT_TAU: usize = outputs::offset("tau");
/// Offset of `f_leg[1..6, 1..3]` (N), row-major by leg.
pub const OUT_F_LEG: usize = outputs::offset("f_leg");
/// Offset of `q_u[1..6, 1..2]` (rad; 0 for a prismatic leg), row-major by
/// leg.
pub const OUT_Q_U: usize = outputs::offset("q_u");
/// Offset of `F[1..3]` in the input vector (both problems).
pub const IN_F: usize = 6;
/// Offset of `M[1..3]` in the input vector (both problems).
pub const IN_M: usize = 9;
/// Offset of `p[1..3]` (inverse) or `q[1..6]` (forward) in the input vector.
pub const IN_POSE_OR_Q: usize = 0;
/// Offset of `rpy[1..3]` in the inverse input vector.
pub const IN_RPY: usize = 3;

/// `∂y/∂u` at a solution: row = output (`OUT_*`), column = input (`IN_*`).
pub type OutputJacobian = SMatrix<f64, MOTION_LEN, INPUTS>;

/// `∂y/∂u` of the converged configuration `x` of `sys`.
pub(crate) fn output_jacobian(sys: &System, x: &Unknowns) -> Result<OutputJacobian, SolveError> {
    let (_, jac) = sys.residual_jacobian(x);
    let lu = jac.lu();
    let tips = sys.tips(x);
    // The rods at the actuators of `x` (prismatic legs' lengths).
    let rods = leg::rods_at(sys.robot, sys.rod, &x.legs);
    let mut out = OutputJacobian::zeros();
    for c in 0..INPUTS {
        let du = SVector::<f64, INPUTS>::ith(c, 1.0);
        let ru = input_column(sys, x, &rods, &tips, c);
        let dx = -lu.solve(&ru).ok_or(SolveError::Singular { iteration: 0 })?;
        out.set_column(c, &output_differential(sys, x, &dx, &du));
    }
    Ok(out)
}

/// Column `c` of `∂r/∂u` at the rod tips `tips` of `x` on its rods `rods`.
fn input_column(sys: &System, x: &Unknowns, rods: &Rods, tips: &Tips, c: usize) -> Vec42 {
    let robot = sys.robot;
    let legacy = robot.legacy_bcs();
    let w = robot.total_force(&sys.wrench);
    let mut r = Vec42::zeros();
    let moment = |r: &mut Vec42, v: Vector3<f64>| {
        let cur = r.fixed_rows::<3>(39).into_owned();
        r.fixed_rows_mut::<3>(39).copy_from(&(cur + v));
    };
    if c >= IN_F {
        let e = Vector3::ith((c - IN_F) % 3, 1.0);
        if c < IN_M {
            r.fixed_rows_mut::<3>(36).copy_from(&(-e));
            if !legacy {
                moment(&mut r, -x.pose.position.cross(&e));
            }
        } else {
            moment(&mut r, -e);
        }
        return r;
    }
    match sys.mode {
        Mode::Inverse if c < IN_RPY => {
            let e = Vector3::ith(c, 1.0);
            for i in 0..LEGS {
                r.fixed_rows_mut::<3>(6 * i).copy_from(&(-e));
            }
            if !legacy {
                moment(&mut r, w.cross(&e));
            }
        }
        Mode::Inverse => {
            let omega = rpy_rate_matrix(&x.pose.rpy())
                .column(c - IN_RPY)
                .into_owned();
            for (i, tip) in tips.iter().enumerate() {
                let arm = x.pose.rotation * robot.joint_pos[i];
                r.fixed_rows_mut::<3>(6 * i)
                    .copy_from(&(-omega.cross(&arm)));
                let held = leg::held_tip(robot, i, &x.pose);
                if held.hold != TipHold::Ball {
                    let turn = held.hold.frame_rows(tip, &held.target) * omega;
                    r.fixed_rows_mut::<3>(6 * i + 3).copy_from(&turn);
                }
            }
        }
        Mode::Forward => {
            let i = c;
            let d = leg::actuator_tangent(robot, rods, i, &x.legs[i], &tips[i]);
            let held = leg::held_tip(robot, i, &x.pose);
            let (top, bottom) = leg_column(held.hold, &held.target, &tips[i], &d);
            r.fixed_rows_mut::<6>(6 * i).copy_from(&top);
            r.fixed_rows_mut::<6>(36).copy_from(&bottom);
        }
    }
    r
}

/// Output differential for the unknown step `dx` and input step `du`.
fn output_differential(
    sys: &System,
    x: &Unknowns,
    dx: &Vec42,
    du: &SVector<f64, INPUTS>,
) -> SVector<f64, MOTION_LEN> {
    let robot: &Robot = sys.robot;
    let mut y = SVector::<f64, MOTION_LEN>::zeros();
    let rpy = x.pose.rpy();
    let e = rpy_rate_matrix(&rpy);
    let (dp, omega, drpy) = match sys.mode {
        Mode::Inverse => {
            let drpy = du.fixed_rows::<3>(IN_RPY).into_owned();
            (du.fixed_rows::<3>(0).into_owned(), e * drpy, drpy)
        }
        Mode::Forward => {
            let om = dx.fixed_rows::<3>(39).into_owned();
            let drpy = e.try_inverse().map_or(Vector3::zeros(), |ei| ei * om);
            (dx.fixed_rows::<3>(36).into_owned(), om, drpy)
        }
    };
    y.fixed_rows_mut::<3>(OUT_P).copy_from(&dp);
    y.fixed_rows_mut::<3>(OUT_RPY).copy_from(&drpy);
    let q = x.pose.quat();
    let v = Vector3::new(q[1], q[2], q[3]);
    let dv = (omega * q[0] + omega.cross(&v)) * 0.5;
    y[OUT_QUAT] = -0.5 * omega.dot(&v);
    y.fixed_rows_mut::<3>(OUT_QUAT + 1).copy_from(&dv);
    for i in 0..LEGS {
        let lv = &x.legs[i];
        let d = |var: usize| match sys.column(i, var) {
            Some(col) => dx[col],
            None => du[IN_POSE_OR_Q + i],
        };
        let dvars: [f64; LEG_VARS] = std::array::from_fn(d);
        let dn0 = Vector3::new(dvars[N0X], dvars[N0X + 1], dvars[N0X + 2]);
        let revolute = robot.leg(i).is_revolute();
        let dtau = lv.motor_torque_differential(robot, i, &dvars);
        y[OUT_Q + i] = dvars[Q1];
        y[OUT_TAU + i] = dtau;
        // `f_leg = w L − n(0)`: a prismatic leg's weight grows with its
        // inserted length.
        let dweight = if revolute {
            Vector3::zeros()
        } else {
            robot.leg(i).rod_weight * dvars[Q1]
        };
        y.fixed_rows_mut::<3>(OUT_F_LEG + 3 * i)
            .copy_from(&(dweight - dn0));
        if revolute {
            y[OUT_Q_U + 2 * i] = dvars[Q2];
            y[OUT_Q_U + 2 * i + 1] = dvars[Q3];
        }
    }
    y
}
