//! One leg of the shooting problem: from the leg's base unknowns to the rod
//! tip, with the tip's derivatives with respect to those unknowns.
//!
//! What the seven variables of a leg ([`LegVars`]) mean follows from its base
//! joint ([`BaseKind`]); what its six residuals are, from its platform joint
//! ([`TipHold`], `rod/tip.rs`):
//!
//! | base | `mz`, `q2`, `q3` | `q1` (actuator) |
//! |---|---|---|
//! | `revolute_universal` | U-joint moment (N·m), U-joint angles (rad) | crank angle, rad |
//! | `prismatic` | `m(0)` in the hole frame (N·m) | inserted length, m |
//! | `prismatic_free_twist` | `m(0)` x, y in the hole frame (N·m); twist angle ψ (rad, 0 for a twist gauge) | inserted length, m |

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::linalg::Lu6;
use crate::model::rotation::rz;
use crate::model::{BaseKind, Robot, TipKind, LEGS};
use crate::rod::{HeldTip, RodState, RodTangent, Rods, TipHold};

/// Unknowns and joint values of one leg (see the module docs for what
/// they mean for each base joint).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LegVars {
    /// Rod base force `n_i(0)`, world frame, N (force of the rod on its base).
    pub n0: Vector3<f64>,
    /// Revolute: base moment magnitude along the U-joint normal, N·m.
    /// Prismatic: `m(0)` along the hole frame's x axis, N·m.
    pub mz: f64,
    /// The actuator coordinate: crank angle (rad) or inserted length (m).
    pub q1: f64,
    /// Revolute: first universal-joint angle, rad. Prismatic: `m(0)` along
    /// the hole frame's y axis, N·m.
    pub q2: f64,
    /// Revolute: second universal-joint angle, rad. Prismatic: `m(0)`
    /// along the hole's axis, N·m. Free twist: the twist angle ψ, rad
    /// (held at 0 for a twist gauge).
    pub q3: f64,
}

/// Index of each leg variable in [`LegJacobian`] columns.
pub(crate) const N0X: usize = 0;
pub(crate) const MZ: usize = 3;
pub(crate) const Q1: usize = 4;
pub(crate) const Q2: usize = 5;
pub(crate) const Q3: usize = 6;
/// Number of leg variables.
pub(crate) const LEG_VARS: usize = 7;

/// Derivatives of the tip state with respect to the leg variables
/// `[n0x, n0y, n0z, mz, q1, q2, q3]`: the tip tangent of each.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct LegJacobian {
    pub d: [RodTangent; LEG_VARS],
}

/// The constraint of leg `leg`'s platform joint.
pub(crate) fn hold(robot: &Robot, leg: usize) -> TipHold {
    let l = robot.leg(leg);
    match l.tip {
        TipKind::Spherical => TipHold::Ball,
        TipKind::Clamped => TipHold::Clamp,
        TipKind::ClampedFreeTwist if l.twist_gauge => TipHold::FreeTwistGauge,
        TipKind::ClampedFreeTwist => TipHold::FreeTwist,
    }
}

/// Leg `leg`'s held tip at the platform pose `pose`: the hold and the
/// target frame `R_e R_tip` (world).
pub(crate) fn held_tip(robot: &Robot, leg: usize, pose: &crate::model::Pose) -> HeldTip {
    HeldTip {
        hold: hold(robot, leg),
        target: pose.rotation * robot.leg(leg).tip_rot,
    }
}

impl LegVars {
    /// Rod state at s = 0 for these values.
    #[inline(always)]
    pub fn base_state(&self, robot: &Robot, leg: usize) -> RodState {
        match robot.leg(leg).base {
            BaseKind::RevoluteUniversal => {
                let (r, moment_dir) = robot.base_frame(leg, self.q2, self.q3);
                RodState {
                    p: robot.crank_tip(leg, self.q1),
                    r,
                    n: self.n0,
                    m: moment_dir * self.mz,
                }
            }
            BaseKind::Prismatic => RodState {
                p: robot.motor_pos[leg],
                r: robot.motor_rot[leg],
                n: self.n0,
                m: robot.motor_rot[leg] * Vector3::new(self.mz, self.q2, self.q3),
            },
            BaseKind::PrismaticFreeTwist => RodState {
                p: robot.motor_pos[leg],
                r: robot.motor_rot[leg] * rz(self.q3),
                n: self.n0,
                m: robot.motor_rot[leg] * Vector3::new(self.mz, self.q2, 0.0),
            },
        }
    }

    /// Base moment `m_i(0)`, world frame, N·m.
    pub fn base_moment(&self, robot: &Robot, leg: usize) -> Vector3<f64> {
        match robot.leg(leg).base {
            BaseKind::RevoluteUniversal => robot.base_moment_dir(leg, self.q2) * self.mz,
            _ => self.base_state(robot, leg).m,
        }
    }

    /// The rod's length, m: the stress-free length of a revolute leg, the
    /// inserted length `q1` of a prismatic one.
    pub fn rod_length(&self, robot: &Robot, leg: usize) -> f64 {
        if robot.leg(leg).is_revolute() {
            robot.leg(leg).length
        } else {
            self.q1
        }
    }

    /// The actuator's effort holding the leg in equilibrium: the motor
    /// torque `tau_i = -a_i · ((p_i(0) - M_i) × n_i(0) + m_i(0))` about the
    /// motor axis `a_i` (N·m), or the insertion force `-d_i · n_i(0)` along
    /// the hole's axis `d_i` (N; positive pushes the rod in).
    pub fn motor_torque(&self, robot: &Robot, leg: usize) -> f64 {
        if robot.leg(leg).is_revolute() {
            let arm = robot.crank_tip(leg, self.q1) - robot.motor_pos[leg];
            -robot
                .motor_axis(leg)
                .dot(&(arm.cross(&self.n0) + self.base_moment(robot, leg)))
        } else {
            -robot.motor_rot[leg].column(2).dot(&self.n0)
        }
    }
}

impl LegVars {
    /// The change of [`LegVars::motor_torque`] (N·m or N) for the changes
    /// `d` of the seven leg variables (indexed as [`LegJacobian`]).
    pub(crate) fn motor_torque_differential(
        &self,
        robot: &Robot,
        leg: usize,
        d: &[f64; LEG_VARS],
    ) -> f64 {
        let dn0 = Vector3::new(d[N0X], d[N0X + 1], d[N0X + 2]);
        if robot.leg(leg).is_revolute() {
            let arm = robot.crank_tip(leg, self.q1) - robot.motor_pos[leg];
            let darm = robot.crank_tip_dq1(leg, self.q1) * d[Q1];
            let (dir, dir_dq2) = robot.base_moment_dirs(leg, self.q2);
            let dm0 = dir * d[MZ] + dir_dq2 * (self.mz * d[Q2]);
            -robot
                .motor_axis(leg)
                .dot(&(darm.cross(&self.n0) + arm.cross(&dn0) + dm0))
        } else {
            -robot.motor_rot[leg].column(2).dot(&dn0)
        }
    }
}

/// The rods of `rods` with the prismatic legs' lengths of `v` (their
/// actuator coordinates).
pub(crate) fn rods_at(robot: &Robot, rods: &Rods, v: &[LegVars; LEGS]) -> Rods {
    rods.with_lengths(|i| (!robot.leg(i).is_revolute()).then_some(v[i].q1))
}

/// Tip states of the six legs (one pass, a rod per SIMD lane).
pub(crate) fn tips(robot: &Robot, rods: &Rods, v: &[LegVars; LEGS]) -> [RodState; LEGS] {
    rods_at(robot, rods, v).integrate_six(&base_states(robot, v))
}

/// The six base tangents of leg `leg` in the order n0x, n0y, n0z, mz, q2,
/// q3 (the actuator `q1` moves the whole rod and needs no integration: a
/// crank translates its base, an insertion lengthens it).
pub(crate) fn base_directions(robot: &Robot, leg: usize, v: &LegVars) -> [RodTangent; 6] {
    let z = Vector3::zeros();
    let e = |k: usize| Vector3::ith(k, 1.0);
    let tan = |th: Vector3<f64>, dn: Vector3<f64>, dm: Vector3<f64>| RodTangent {
        dp: z,
        theta: th,
        dn,
        dm,
    };
    let l = robot.leg(leg);
    match l.base {
        BaseKind::RevoluteUniversal => {
            let (s3, c3) = v.q3.sin_cos();
            let (moment_dir, moment_dir_dq2) = robot.base_moment_dirs(leg, v.q2);
            [
                tan(z, e(0), z),
                tan(z, e(1), z),
                tan(z, e(2), z),
                tan(z, z, moment_dir),
                tan(Vector3::new(0.0, c3, -s3), z, moment_dir_dq2 * v.mz),
                tan(Vector3::x(), z, z),
            ]
        }
        BaseKind::Prismatic | BaseKind::PrismaticFreeTwist => {
            let frame: &Matrix3<f64> = &robot.motor_rot[leg];
            let axis = |k: usize| frame.column(k).into_owned();
            let sixth = match l.base {
                BaseKind::Prismatic => tan(z, z, axis(2)),
                _ if l.twist_gauge => RodTangent::default(),
                _ => tan(Vector3::z(), z, z),
            };
            [
                tan(z, e(0), z),
                tan(z, e(1), z),
                tan(z, e(2), z),
                tan(z, z, axis(0)),
                tan(z, z, axis(1)),
                sixth,
            ]
        }
    }
}

/// The tip tangent of leg `leg`'s actuator `q1` at its tip `tip` on the
/// rods `rods`: a crank turn translates the rod (`δp` only), an insertion
/// lengthens it (the rod's rate at the tip, [`crate::rod::Rod::rate_at`]).
pub(crate) fn actuator_tangent(
    robot: &Robot,
    rods: &Rods,
    leg: usize,
    v: &LegVars,
    tip: &RodState,
) -> RodTangent {
    if robot.leg(leg).is_revolute() {
        RodTangent {
            dp: robot.crank_tip_dq1(leg, v.q1),
            ..RodTangent::default()
        }
    } else {
        rods.rod(leg).rate_at(tip)
    }
}

/// The [`LegJacobian`] of the tip tangents `dirs` of [`base_directions`]
/// and the actuator's [`actuator_tangent`], into `j`.
fn leg_jacobian(dirs: &[RodTangent; 6], actuator: RodTangent, j: &mut LegJacobian) {
    for (&var, d) in [N0X, N0X + 1, N0X + 2, MZ, Q2, Q3].iter().zip(dirs) {
        j.d[var] = *d;
    }
    j.d[Q1] = actuator;
}

/// Each leg's rod tip and its [`LegJacobian`].
pub(crate) type Legs = [(RodState, LegJacobian); LEGS];

/// Tip states of the six legs and their derivatives (forward
/// sensitivities), in one pass (a rod per SIMD lane).
pub(crate) fn tips_with_jacobians(robot: &Robot, rods: &Rods, v: &[LegVars; LEGS]) -> Box<Legs> {
    let rods = rods_at(robot, rods, v);
    let bases = base_states(robot, v);
    let mut dirs = all_base_directions(robot, v);
    let tips = rods.integrate_six_with_tangents(&bases, &mut dirs);
    legs_from(robot, &rods, v, |i| tips[i], &dirs)
}

/// The legs with their stability: what [`tips_with_stability`] finds.
pub(crate) struct StableLegs {
    /// Each leg's rod tip and its [`LegJacobian`].
    pub legs: Box<Legs>,
    /// Arc length of each rod's first conjugate point, if any (m).
    pub conjugate_points: [Option<f64>; LEGS],
    /// The factorisations of the leg blocks `A_i` of the legs' Jacobian
    /// ([`System::blocks_from_legs`]), which the test factors for its last
    /// determinants.
    ///
    /// [`System::blocks_from_legs`]: super::system::System::blocks_from_legs
    pub leg_blocks: [Lu6; LEGS],
}

/// As [`tips_with_jacobians`] at the platform pose `pose`, with the
/// conjugate-point test of each rod held at its base (actuator fixed) and
/// at its platform joint (platform fixed) against the stable signs
/// `reference` ([`super::stability::reference_signs`]).
pub(crate) fn tips_with_stability(
    robot: &Robot,
    rods: &Rods,
    v: &[LegVars; LEGS],
    pose: &crate::model::Pose,
    reference: &[f64; LEGS],
) -> StableLegs {
    let rods = rods_at(robot, rods, v);
    let bases = base_states(robot, v);
    let mut dirs = all_base_directions(robot, v);
    let held = std::array::from_fn(|i| held_tip(robot, i, pose));
    let (scans, leg_blocks) =
        rods.integrate_six_with_stability_at_tips(&bases, &mut dirs, &held, reference);
    StableLegs {
        legs: legs_from(robot, &rods, v, |i| scans[i].tip, &dirs),
        conjugate_points: scans.each_ref().map(|s| s.conjugate_point),
        leg_blocks,
    }
}

// The arrays of rod states, tangents and Jacobians below are filled in
// place: built with `std::array::from_fn` or `map`, each element (over 128
// bytes) would be moved through temporaries by a call of `memcpy`, a
// hundred and more per solve.

/// Rod states at s = 0 of the six legs.
fn base_states(robot: &Robot, v: &[LegVars; LEGS]) -> [RodState; LEGS] {
    let mut bases = [RodState {
        p: Vector3::zeros(),
        r: Matrix3::zeros(),
        n: Vector3::zeros(),
        m: Vector3::zeros(),
    }; LEGS];
    for (i, (b, vi)) in bases.iter_mut().zip(v).enumerate() {
        *b = vi.base_state(robot, i);
    }
    bases
}

/// [`base_directions`] of the six legs.
fn all_base_directions(robot: &Robot, v: &[LegVars; LEGS]) -> [[RodTangent; 6]; LEGS] {
    let mut dirs = [[RodTangent::default(); 6]; LEGS];
    for (i, (d, vi)) in dirs.iter_mut().zip(v).enumerate() {
        *d = base_directions(robot, i, vi);
    }
    dirs
}

/// Each leg's tip `tip(i)` with its [`LegJacobian`] from the tip tangents
/// `dirs` of [`base_directions`] on `rods`, in a box (moved as a pointer).
fn legs_from(
    robot: &Robot,
    rods: &Rods,
    v: &[LegVars; LEGS],
    tip: impl Fn(usize) -> RodState,
    dirs: &[[RodTangent; 6]; LEGS],
) -> Box<Legs> {
    let mut legs = Box::new([(tip(0), LegJacobian::default()); LEGS]);
    for (i, (t, j)) in legs.iter_mut().enumerate() {
        *t = tip(i);
        let actuator = actuator_tangent(robot, rods, i, &v[i], t);
        leg_jacobian(&dirs[i], actuator, j);
    }
    legs
}
