//! One leg of the shooting problem: from the leg's base unknowns to the rod
//! tip, with the tip's derivatives with respect to those unknowns.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::linalg::Lu6;
use crate::model::{Robot, LEGS};
use crate::rod::{Rod, RodState, RodTangent};

/// Unknowns and joint values of one leg.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LegVars {
    /// Rod base force `n_i(0)`, world frame, N (force of the rod on the crank).
    pub n0: Vector3<f64>,
    /// Base moment magnitude `mz_i` along the U-joint normal, N·m.
    pub mz: f64,
    /// Motor angle, rad.
    pub q1: f64,
    /// First universal-joint angle, rad.
    pub q2: f64,
    /// Second universal-joint angle, rad.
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

/// Derivatives of the tip position `p(L)` (m) and moment `m(L)` (N·m) with
/// respect to the leg variables `[n0x, n0y, n0z, mz, q1, q2, q3]`; the tip
/// force derivative is `∂n(L)/∂n0 = I` and zero otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct LegJacobian {
    pub dp: [Vector3<f64>; LEG_VARS],
    pub dm: [Vector3<f64>; LEG_VARS],
}

impl LegVars {
    /// Rod state at s = 0 for these values.
    #[inline(always)]
    pub fn base_state(&self, robot: &Robot, leg: usize) -> RodState {
        let (r, moment_dir) = robot.base_frame(leg, self.q2, self.q3);
        RodState {
            p: robot.crank_tip(leg, self.q1),
            r,
            n: self.n0,
            m: moment_dir * self.mz,
        }
    }

    /// Base moment `m_i(0)`, world frame, N·m.
    pub fn base_moment(&self, robot: &Robot, leg: usize) -> Vector3<f64> {
        robot.base_moment_dir(leg, self.q2) * self.mz
    }

    /// Motor torque `tau_i = -a_i · ((p_i(0) - M_i) × n_i(0) + m_i(0))`, N·m.
    pub fn motor_torque(&self, robot: &Robot, leg: usize) -> f64 {
        let arm = robot.crank_tip(leg, self.q1) - robot.motor_pos[leg];
        -robot
            .motor_axis(leg)
            .dot(&(arm.cross(&self.n0) + self.base_moment(robot, leg)))
    }
}

/// Tip states of the six legs (one pass, a rod per SIMD lane).
pub(crate) fn tips(robot: &Robot, rod: &Rod, v: &[LegVars; LEGS]) -> [RodState; LEGS] {
    rod.integrate_six(&base_states(robot, v))
}

/// The six base tangents of leg `leg` in the order n0x, n0y, n0z, mz, q2,
/// q3 (q1 only translates the base and needs no integration).
pub(crate) fn base_directions(robot: &Robot, leg: usize, v: &LegVars) -> [RodTangent; 6] {
    let (s3, c3) = v.q3.sin_cos();
    let (moment_dir, moment_dir_dq2) = robot.base_moment_dirs(leg, v.q2);
    let z = Vector3::zeros();
    let e = |k: usize| Vector3::ith(k, 1.0);
    let tan = |th: Vector3<f64>, dn: Vector3<f64>, dm: Vector3<f64>| RodTangent {
        dp: z,
        theta: th,
        dn,
        dm,
    };
    [
        tan(z, e(0), z),
        tan(z, e(1), z),
        tan(z, e(2), z),
        tan(z, z, moment_dir),
        tan(Vector3::new(0.0, c3, -s3), z, moment_dir_dq2 * v.mz),
        tan(Vector3::x(), z, z),
    ]
}

/// The [`LegJacobian`] of the tip tangents `dirs` of [`base_directions`],
/// into `j`.
fn leg_jacobian(
    robot: &Robot,
    leg: usize,
    v: &LegVars,
    dirs: &[RodTangent; 6],
    j: &mut LegJacobian,
) {
    for (&var, d) in [N0X, N0X + 1, N0X + 2, MZ, Q2, Q3].iter().zip(dirs) {
        j.dp[var] = d.dp;
        j.dm[var] = d.dm;
    }
    j.dp[Q1] = robot.crank_tip_dq1(leg, v.q1);
    j.dm[Q1] = Vector3::zeros();
}

/// Each leg's rod tip and its [`LegJacobian`].
pub(crate) type Legs = [(RodState, LegJacobian); LEGS];

/// Tip states of the six legs and their derivatives (forward
/// sensitivities), in one pass (a rod per SIMD lane).
pub(crate) fn tips_with_jacobians(robot: &Robot, rod: &Rod, v: &[LegVars; LEGS]) -> Box<Legs> {
    let bases = base_states(robot, v);
    let mut dirs = all_base_directions(robot, v);
    let tips = rod.integrate_six_with_tangents(&bases, &mut dirs);
    legs_from(robot, v, |i| tips[i], &dirs)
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

/// As [`tips_with_jacobians`], with the conjugate-point test of each rod
/// held at the crank tip (motor fixed) and at its ball joint (platform
/// fixed) against the stable sign `reference`.
pub(crate) fn tips_with_stability(
    robot: &Robot,
    rod: &Rod,
    v: &[LegVars; LEGS],
    reference: f64,
) -> StableLegs {
    let bases = base_states(robot, v);
    let mut dirs = all_base_directions(robot, v);
    let (scans, leg_blocks) =
        rod.integrate_six_with_stability_at_tips(&bases, &mut dirs, reference);
    StableLegs {
        legs: legs_from(robot, v, |i| scans[i].tip, &dirs),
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
/// `dirs` of [`base_directions`], in a box (2.9 kB, moved as a pointer).
fn legs_from(
    robot: &Robot,
    v: &[LegVars; LEGS],
    tip: impl Fn(usize) -> RodState,
    dirs: &[[RodTangent; 6]; LEGS],
) -> Box<Legs> {
    let mut legs = Box::new([(tip(0), LegJacobian::default()); LEGS]);
    for (i, (t, j)) in legs.iter_mut().enumerate() {
        *t = tip(i);
        leg_jacobian(robot, i, &v[i], &dirs[i], j);
    }
    legs
}
