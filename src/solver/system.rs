//! The 42×42 shooting system of `model.md` for both problems: unknowns,
//! residual and structured Jacobian.
//!
//! Residual layout (mixed units): for leg i, rows `6i..6i+6` are its platform
//! joint's six equations (`rod/tip.rs`): rows `6i..6i+3` are
//! `p_i(L) - (p_e + R_e C_i)` (m), rows `6i+3..6i+6` are `m_i(L)` (N·m) for a
//! spherical joint, the frame or tangent and twist of a clamped one; rows
//! 36..39 are `Σ n_i(L) - W` (N) and rows 39..42 are
//! `Σ (p_i(L) × n_i(L) + m_i(L)) - p_e × W - M` (N·m; no `p_e × W` with
//! `legacy_bcs`).
//!
//! Unknown layout: inverse, 7 per leg `[n0 (3), mz, q1, q2, q3]` (their
//! meaning per base joint: `leg.rs`); forward, 6 per leg `[n0 (3), mz, q2,
//! q3]` then `p_e` (3) and a world-frame rotation increment `θ_e` (3) with
//! `R_e ← exp([θ_e]×) R_e`.

use nalgebra::{Matrix3, Matrix6, Rotation3, SMatrix, SVector, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::blocks::{Blocks, Layout, INNER};
use super::leg::{self, LegVars, Legs, LEG_VARS, MZ, N0X, Q1, Q2, Q3};
use crate::model::rotation::{exp_so3, skew};
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::rod::{RodState, RodTangent, Rods, TipHold};

/// Number of unknowns and equations.
pub const DIM: usize = 42;
/// Residual or step vector.
pub(crate) type Vec42 = SVector<f64, DIM>;
/// Newton matrix.
pub(crate) type Mat42 = SMatrix<f64, DIM, DIM>;

/// Tip states of the six rods.
pub(crate) type Tips = [RodState; LEGS];

/// Which of the two problems is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Pose + wrench → motor angles.
    Inverse,
    /// Motor angles + wrench → pose.
    Forward,
}

/// The full configuration: every leg's variables and the platform pose.
/// Inputs live here too (the pose for [`Mode::Inverse`], the `q1` for
/// [`Mode::Forward`]), so a warm start is "previous unknowns, new inputs".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unknowns {
    /// Per-leg variables.
    pub legs: [LegVars; LEGS],
    /// Platform pose.
    pub pose: Pose,
}

/// One instance of the shooting system: robot, rod, problem and load.
#[derive(Clone, Copy)]
pub(crate) struct System<'a> {
    pub robot: &'a Robot,
    /// The legs' rods (prismatic legs take their lengths from the unknowns).
    pub rod: &'a Rods,
    /// Coarser rods used for the Newton matrix only.
    pub jacobian_rod: &'a Rods,
    pub mode: Mode,
    pub wrench: Wrench,
}

impl System<'_> {
    /// Column of leg variable `var` of leg `leg`, if it is an unknown.
    pub fn column(&self, leg: usize, var: usize) -> Option<usize> {
        match self.mode {
            Mode::Inverse => Some(LEG_VARS * leg + var),
            Mode::Forward => match var {
                Q1 => None,
                Q2 | Q3 => Some(6 * leg + var - 1),
                _ => Some(6 * leg + var),
            },
        }
    }

    /// Where the blocks of the Newton matrix sit ([`Layout`]).
    pub fn layout(&self) -> Option<Layout> {
        Layout::of(|leg, var| self.column(leg, var))
    }

    /// Integrate all rods.
    pub fn tips(&self, x: &Unknowns) -> Tips {
        leg::tips(self.robot, self.rod, &x.legs)
    }

    /// Residual of `x` from its rod tips.
    pub fn residual_from_tips(&self, x: &Unknowns, tips: &[RodState; LEGS]) -> Vec42 {
        let mut r = Vec42::zeros();
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for (i, tip) in tips.iter().enumerate() {
            let held = leg::held_tip(self.robot, i, &x.pose);
            let target = self.robot.joint_world(i, &x.pose);
            let mut rows = held.hold.residual(tip, &target, &held.target);
            if held.hold == TipHold::FreeTwistGauge {
                rows[5] = x.legs[i].q3;
            }
            r.fixed_rows_mut::<6>(6 * i).copy_from(&rows);
            force += tip.n;
            moment += tip.p.cross(&tip.n) + tip.m;
        }
        let w = self.robot.total_force(&self.wrench);
        r.fixed_rows_mut::<3>(36).copy_from(&(force - w));
        let mut m_ext = self.wrench.moment;
        if !self.robot.legacy_bcs() {
            m_ext += x.pose.position.cross(&w);
        }
        r.fixed_rows_mut::<3>(39).copy_from(&(moment - m_ext));
        r
    }

    /// Residual of `x`.
    pub fn residual(&self, x: &Unknowns) -> Vec42 {
        self.residual_from_tips(x, &self.tips(x))
    }

    /// Rod tips of `to`, derived without integration from the tips of
    /// `from`, where the two differ only in the actuator coordinates: a
    /// crank turn translates the rod base, and nothing in the rod depends on
    /// position. A leg whose actuator is the same (every leg of an inverse
    /// problem's new pose) keeps its tip. A changed insertion changes the
    /// rod: then every rod is integrated afresh.
    pub fn shifted_tips(&self, from: &Unknowns, tips: &Tips, to: &Unknowns) -> Tips {
        let lengthened =
            (0..LEGS).any(|i| !self.robot.leg(i).is_revolute() && from.legs[i].q1 != to.legs[i].q1);
        if lengthened {
            return self.tips(to);
        }
        let mut shifted = *tips;
        for (i, tip) in shifted.iter_mut().enumerate() {
            let (a, b) = (from.legs[i].q1, to.legs[i].q1);
            if a != b {
                tip.p += self.robot.crank_tip(i, b) - self.robot.crank_tip(i, a);
            }
        }
        shifted
    }

    /// Newton matrix at `x` from the coarser [`System::jacobian_rod`], in
    /// blocks.
    pub fn jacobian_blocks(&self, x: &Unknowns) -> Box<Blocks> {
        let legs = leg::tips_with_jacobians(self.robot, self.jacobian_rod, &x.legs);
        self.blocks_from_legs(x, &legs)
    }

    /// Residual and exact Jacobian of `x` (forward sensitivities per leg).
    pub fn residual_jacobian(&self, x: &Unknowns) -> (Vec42, Mat42) {
        let legs = leg::tips_with_jacobians(self.robot, self.rod, &x.legs);
        let tips = legs.map(|l| l.0);
        (
            self.residual_from_tips(x, &tips),
            self.jacobian_from_legs(x, &legs),
        )
    }

    /// The Jacobian of `x` from each leg's tip and tip derivatives.
    pub fn jacobian_from_legs(&self, x: &Unknowns, legs: &Legs) -> Mat42 {
        let layout = self.layout().expect("every problem has a block layout");
        self.blocks_from_legs(x, legs).to_matrix(&layout)
    }

    /// The Jacobian of `x` in blocks ([`Blocks`]) from each leg's tip and
    /// tip derivatives: per leg variable, the tip position and moment rows
    /// `(δp, δm)`, the force balance rows `δn` and the moment balance rows
    /// `δp × n + p × δn + δm`; for the forward problem also the platform
    /// pose columns.
    pub fn blocks_from_legs(&self, x: &Unknowns, legs: &Legs) -> Box<Blocks> {
        // Filled in its box: the blocks (5.5 kB) are not moved.
        let mut m = Box::new(Blocks::zeros());
        for (i, (tip, lj)) in legs.iter().enumerate() {
            let held = leg::held_tip(self.robot, i, &x.pose);
            for (k, &var) in INNER.iter().enumerate() {
                let (mut top, bottom) = leg_column(held.hold, &held.target, tip, &lj.d[var]);
                if held.hold == TipHold::FreeTwistGauge && var == Q3 {
                    top[5] = 1.0;
                }
                m.a[i].set_column(k, &top);
                m.c[i].set_column(k, &bottom);
            }
        }
        match self.mode {
            Mode::Inverse => self.inverse_border(&mut m, x, legs),
            Mode::Forward => self.forward_border(&mut m, x, legs),
        }
        m
    }

    /// The inverse problem's blocks from the forward problem's `forward`
    /// of the same legs ([`System::blocks_from_legs`] of both): the inner
    /// blocks `A_i`, `C_i` are the same, the border blocks `B_i`, `D` are
    /// those of the motor angles. Bit for bit those of
    /// `blocks_from_legs` for this (inverse) system.
    pub fn inverse_from_forward(
        &self,
        mut forward: Box<Blocks>,
        x: &Unknowns,
        legs: &Legs,
    ) -> Box<Blocks> {
        debug_assert_eq!(self.mode, Mode::Inverse);
        forward.b = [Matrix6::zeros(); LEGS];
        forward.d = Matrix6::zeros();
        self.inverse_border(&mut forward, x, legs);
        forward
    }

    /// The inverse problem's border blocks into zero `B_i` and `D`: column
    /// `i` is leg i's actuator `q1`.
    fn inverse_border(&self, m: &mut Blocks, x: &Unknowns, legs: &Legs) {
        for (i, (tip, lj)) in legs.iter().enumerate() {
            let held = leg::held_tip(self.robot, i, &x.pose);
            let (top, bottom) = leg_column(held.hold, &held.target, tip, &lj.d[Q1]);
            m.b[i].set_column(i, &top);
            m.d.set_column(i, &bottom);
        }
    }

    /// The forward problem's border blocks into zero `B_i` and `D`: the
    /// platform pose columns.
    fn forward_border(&self, m: &mut Blocks, x: &Unknowns, legs: &Legs) {
        for (i, (tip, _)) in legs.iter().enumerate() {
            let arm = x.pose.rotation * self.robot.joint_pos[i];
            m.b[i]
                .fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(-Matrix3::identity()));
            m.b[i].fixed_view_mut::<3, 3>(0, 3).copy_from(&skew(&arm));
            let held = leg::held_tip(self.robot, i, &x.pose);
            if held.hold != TipHold::Ball {
                let frame = held.hold.frame_rows(tip, &held.target);
                m.b[i].fixed_view_mut::<3, 3>(3, 3).copy_from(&frame);
            }
        }
        if !self.robot.legacy_bcs() {
            let w = self.robot.total_force(&self.wrench);
            m.d.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&w));
        }
    }

    /// `x + alpha · dx` on the unknowns of this problem.
    pub fn apply(&self, x: &Unknowns, dx: &Vec42, alpha: f64) -> Unknowns {
        let mut y = *x;
        for (i, lv) in y.legs.iter_mut().enumerate() {
            let at = |var: usize| self.column(i, var).map_or(0.0, |c| alpha * dx[c]);
            lv.n0 += Vector3::new(at(N0X), at(N0X + 1), at(N0X + 2));
            lv.mz += at(MZ);
            lv.q1 += at(Q1);
            lv.q2 += at(Q2);
            lv.q3 += at(Q3);
        }
        if self.mode == Mode::Forward {
            y.pose.position += dx.fixed_rows::<3>(36) * alpha;
            let rot = dx.fixed_rows::<3>(39) * alpha;
            y.pose.rotation = exp_so3(&rot) * y.pose.rotation;
        }
        y
    }
}

impl System<'_> {
    /// The Newton step from `from` to `to` on the unknowns of this problem
    /// (the inverse of [`System::apply`] with `alpha = 1`): leg variables
    /// as differences; for the forward problem the platform position
    /// difference (m) and the world-frame rotation vector from `from`'s
    /// orientation to `to`'s (rad).
    pub fn delta(&self, from: &Unknowns, to: &Unknowns) -> Vec42 {
        let mut dx = Vec42::zeros();
        for (i, (a, b)) in from.legs.iter().zip(&to.legs).enumerate() {
            let dn = b.n0 - a.n0;
            let diff = [
                dn.x,
                dn.y,
                dn.z,
                b.mz - a.mz,
                b.q1 - a.q1,
                b.q2 - a.q2,
                b.q3 - a.q3,
            ];
            for (var, v) in diff.into_iter().enumerate() {
                if let Some(c) = self.column(i, var) {
                    dx[c] = v;
                }
            }
        }
        if self.mode == Mode::Forward {
            dx.fixed_rows_mut::<3>(36)
                .copy_from(&(to.pose.position - from.pose.position));
            let turn = to.pose.rotation * from.pose.rotation.transpose();
            dx.fixed_rows_mut::<3>(39)
                .copy_from(&Rotation3::from_matrix_unchecked(turn).scaled_axis());
        }
        dx
    }
}

impl Unknowns {
    /// Motor angles `q1` of the six legs, rad.
    pub fn motor_angles(&self) -> [f64; LEGS] {
        self.legs.map(|l| l.q1)
    }
}

/// The column of a leg variable in a leg's rows of the Newton matrix, from
/// the leg's rod tip `tip` and the variable's tip tangent `d`: the platform
/// joint's rows ([`TipHold::rows`] against the target frame `target`; per
/// unit of the variable) and the balance rows `(δn, δp × n + p × δn + δm)`
/// (N, N·m).
pub(crate) fn leg_column(
    hold: TipHold,
    target: &Matrix3<f64>,
    tip: &RodState,
    d: &RodTangent,
) -> (Vector6<f64>, Vector6<f64>) {
    let dmom = d.dp.cross(&tip.n) + tip.p.cross(&d.dn) + d.dm;
    (
        hold.rows(tip, target, d),
        Vector6::new(d.dn.x, d.dn.y, d.dn.z, dmom.x, dmom.y, dmom.z),
    )
}
