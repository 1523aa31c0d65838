//! One leg of the shooting problem: from the leg's base unknowns to the rod
//! tip, with the tip's derivatives with respect to those unknowns.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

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
    pub fn base_state(&self, robot: &Robot, leg: usize) -> RodState {
        RodState {
            p: robot.crank_tip(leg, self.q1),
            r: robot.base_rotation(leg, self.q2, self.q3),
            n: self.n0,
            m: robot.base_moment_dir(leg, self.q2) * self.mz,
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
    rod.integrate_six(&std::array::from_fn(|i| v[i].base_state(robot, i)))
}

/// The six base tangents of leg `leg` in the order n0x, n0y, n0z, mz, q2,
/// q3 (q1 only translates the base and needs no integration).
pub(crate) fn base_directions(robot: &Robot, leg: usize, v: &LegVars) -> [RodTangent; 6] {
    let (s3, c3) = v.q3.sin_cos();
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
        tan(z, z, robot.base_moment_dir(leg, v.q2)),
        tan(
            Vector3::new(0.0, c3, -s3),
            z,
            robot.base_moment_dir_dq2(leg, v.q2) * v.mz,
        ),
        tan(Vector3::x(), z, z),
    ]
}

/// The [`LegJacobian`] of the tip tangents `dirs` of [`base_directions`].
fn leg_jacobian(robot: &Robot, leg: usize, v: &LegVars, dirs: &[RodTangent; 6]) -> LegJacobian {
    let z = Vector3::zeros();
    let dq1 = robot.crank_tip_dq1(leg, v.q1);
    let pick = |f: &dyn Fn(&RodTangent) -> Vector3<f64>, q1: Vector3<f64>| {
        [
            f(&dirs[0]),
            f(&dirs[1]),
            f(&dirs[2]),
            f(&dirs[3]),
            q1,
            f(&dirs[4]),
            f(&dirs[5]),
        ]
    };
    LegJacobian {
        dp: pick(&|d| d.dp, dq1),
        dm: pick(&|d| d.dm, z),
    }
}

/// Tip states of the six legs and their derivatives (forward
/// sensitivities), in one pass (a rod per SIMD lane).
pub(crate) fn tips_with_jacobians(
    robot: &Robot,
    rod: &Rod,
    v: &[LegVars; LEGS],
) -> [(RodState, LegJacobian); LEGS] {
    let bases = std::array::from_fn(|i| v[i].base_state(robot, i));
    let mut dirs = std::array::from_fn(|i| base_directions(robot, i, &v[i]));
    let tips = rod.integrate_six_with_tangents(&bases, &mut dirs);
    std::array::from_fn(|i| (tips[i], leg_jacobian(robot, i, &v[i], &dirs[i])))
}

/// As [`tips_with_jacobians`], with the conjugate-point test of each rod
/// held at the crank tip (motor fixed) and at its ball joint (platform
/// fixed) against the stable sign `reference`: the arc length of each rod's
/// first conjugate point, if any (m).
pub(crate) fn tips_with_stability(
    robot: &Robot,
    rod: &Rod,
    v: &[LegVars; LEGS],
    reference: f64,
) -> [(RodState, LegJacobian, Option<f64>); LEGS] {
    let bases = std::array::from_fn(|i| v[i].base_state(robot, i));
    let mut dirs = std::array::from_fn(|i| base_directions(robot, i, &v[i]));
    let scans = rod.integrate_six_with_stability(&bases, &mut dirs, reference);
    std::array::from_fn(|i| {
        (
            scans[i].tip,
            leg_jacobian(robot, i, &v[i], &dirs[i]),
            scans[i].conjugate_point,
        )
    })
}
