//! Elastic stability of a converged equilibrium with the motors held, and
//! the platform stiffness `K` (`docs/model.md`, "Stability").
//!
//! With dead loads the equilibrium is stable when the second variation of
//! the total potential energy is positive definite. Split the unknowns of
//! the forward problem into the rod unknowns `y` (per leg `n0`, `mz`, `q2`,
//! `q3`) and the platform pose `z = (p_e, θ)` (θ a world-frame rotation
//! vector about the platform origin). The second variation is positive
//! definite exactly when
//!
//! 1. every rod is stable with the platform held (its base on the fixed
//!    crank tip with the universal joint free, its tip on the fixed ball
//!    joint): no conjugate point on `(0, L]`
//!    ([`crate::rod::Rod::integrate_with_stability`]), and
//! 2. the condensed platform stiffness, the Schur complement of the rod
//!    blocks in the shooting Jacobian, is positive definite.
//!
//! The Schur complement is `S = D - Σ_i C_i A_i⁻¹ B_i`, with `A_i` the
//! 6×6 Jacobi matrix of leg i at `s = L`, `B_i` its derivative with respect
//! to the pose, `C_i` that of the platform balance with respect to the leg
//! unknowns and `D` that of the balance with respect to the pose. Moving the
//! moment rows to the platform origin gives
//! `K = d(F, M)/d(p_e, θ)` (N/m, N/rad, N·m/m, N·m/rad), the change of the
//! external wrench that holds the platform displaced by `(δp, δθ)`.

use nalgebra::{Matrix3, Matrix6};
use serde::{Deserialize, Serialize};

use super::blocks::Blocks;
use super::bordered;
use super::leg::{self, LegVars};
use super::system::{Mode, System, Unknowns};
use crate::model::rotation::skew;
use crate::model::{Robot, Wrench, LEGS};
use crate::rod::{HeldTip, Rods};

/// Stability of one equilibrium with the motors held.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// Stable: no rod has a conjugate point and the platform stiffness
    /// (its symmetric part, scaled as in [`Stability::margin`]) is positive
    /// definite.
    pub stable: bool,
    /// Smallest eigenvalue of the symmetric part of `K` with rotations
    /// scaled by the platform radius `ρ` ([`Robot::platform_radius`];
    /// PACOMA: `t/√3`) (`diag(1, 1, 1, 1/ρ, 1/ρ, 1/ρ) K diag(…)`), N/m
    /// ([`Stability::margin_of`]). Negative: the
    /// platform is unstable. NaN where a rod's Jacobi matrix is singular at
    /// its tip (K does not exist there).
    pub margin: f64,
    /// Platform stiffness `K = d(F, M)/d(p_e, θ)` with the motors held:
    /// rows `(F_x, F_y, F_z, M_x, M_y, M_z)` (N, N·m; moment about the
    /// platform origin), columns `(x, y, z, θx, θy, θz)` (m, rad; θ a
    /// world-frame rotation vector about the platform origin). Symmetric
    /// with the default boundary conditions and no external moment. With
    /// `legacy_bcs` it is the corrected moment balance's stiffness at the
    /// legacy solution (the legacy base moment direction makes it slightly
    /// non-symmetric).
    pub stiffness: Matrix6<f64>,
    /// Per leg, the arc length (m) of the first conjugate point of the rod
    /// with both ends held, if any.
    pub conjugate_points: [Option<f64>; LEGS],
}

/// The Jacobi determinant sign of each stable rod for the base unknowns of
/// its leg (`n0`, `mz`, `q2`, `q3`) under its platform joint, from an
/// unloaded leg at zero joint values
/// ([`crate::rod::Rod::jacobi_reference_sign`]; the same for every state,
/// which `tests/stability.rs` checks). A prismatic leg's rod is taken at
/// its longest inserted length.
pub(crate) fn reference_signs(robot: &Robot, rods: &Rods) -> [f64; LEGS] {
    std::array::from_fn(|i| {
        let leg = robot.leg(i);
        let v = LegVars::default();
        let base = v.base_state(robot, i);
        let rod = if leg.is_revolute() {
            *rods.rod(i)
        } else {
            rods.rod(i).with_length(leg.limits.1)
        };
        let held = HeldTip {
            hold: leg::hold(robot, i),
            target: Matrix3::identity(),
        };
        rod.jacobi_reference_sign(&base, &leg::base_directions(robot, i, &v), &held)
    })
}

/// Rod grid of the stability test and of `K` for a residual grid of
/// `steps` whose half resolves the rods ([`super::accuracy::RESOLVED_BENDING`]):
/// a quarter of it, at least 2 steps (so 2 for the usual 4 to 8). Its
/// tangents are within about 1e-6 (relative) of those of the residual
/// grid (`tests/stability.rs` compares K with finite differences). Where
/// half the grid does not resolve the rods, the test runs on the residual
/// grid itself.
pub(crate) fn stability_steps(steps: u32) -> u32 {
    (steps / 4).max(2)
}

/// What the stability test integrates on its grid besides the verdict.
pub(crate) struct Sensitivities {
    /// Each leg's rod tip and its derivatives ([`leg::LegJacobian`]).
    pub legs: Box<leg::Legs>,
    /// The forward problem's Newton matrix blocks from `legs`
    /// ([`System::blocks_from_legs`]), whose Schur complement gives `K`.
    pub forward_blocks: Box<Blocks>,
    /// Rod steps of the grid they are integrated on.
    pub steps: u32,
}

/// Stability of the configuration `x` of `robot` (integrated with `rod`,
/// whose Jacobi determinants of stable rods have the signs `reference`)
/// under `wrench`, with the motor angles `x.legs[i].q1` held; and the
/// sensitivities on `rod`'s grid that it is computed from.
pub(crate) fn analyse(
    robot: &Robot,
    rod: &Rods,
    reference: &[f64; LEGS],
    wrench: &Wrench,
    x: &Unknowns,
) -> (Stability, Sensitivities) {
    let leg::StableLegs {
        legs,
        conjugate_points,
        leg_blocks,
    } = leg::tips_with_stability(robot, rod, &x.legs, &x.pose, reference);
    let fk = System {
        robot,
        rod,
        jacobian_rod: rod,
        mode: Mode::Forward,
        wrench: *wrench,
    };
    let forward_blocks = fk.blocks_from_legs(x, &legs);
    let schur = bordered::schur_complement(&fk, &forward_blocks, &leg_blocks);
    let found = Sensitivities {
        legs,
        forward_blocks,
        steps: rod.steps(),
    };
    let Some(mut s) = schur else {
        let st = Stability {
            stable: false,
            margin: f64::NAN,
            stiffness: Matrix6::from_element(f64::NAN),
            conjugate_points,
        };
        return (st, found);
    };
    if robot.legacy_bcs() {
        // The corrected moment balance (with p_e × W) also for `legacy_bcs`:
        // there, K is the corrected model's stiffness at the legacy solution.
        let w = robot.total_force(wrench);
        let corrected = s.fixed_view::<3, 3>(3, 0) + skew(&w);
        s.fixed_view_mut::<3, 3>(3, 0).copy_from(&corrected);
    }
    let mut k = s;
    let top = s.fixed_rows::<3>(0).into_owned();
    let shift = skew(&x.pose.position) * top;
    let bottom = s.fixed_rows::<3>(3) - shift;
    k.fixed_rows_mut::<3>(3).copy_from(&bottom);
    let margin = Stability::margin_of(robot, &k);
    let st = Stability {
        stable: margin > 0.0 && conjugate_points.iter().all(Option::is_none),
        margin,
        stiffness: k,
        conjugate_points,
    };
    (st, found)
}

impl Stability {
    /// The stability margin of a platform stiffness `k` of `robot` (rows
    /// and columns as in [`Stability::stiffness`]), N/m: the smallest
    /// eigenvalue of the symmetric part of `K` with rotations scaled by the
    /// robot's [`Robot::platform_radius`] `ρ` (m; PACOMA: `t/√3`), as
    /// [`Stability::margin`] holds it for its `stiffness`. NaN if `k` has a
    /// NaN.
    pub fn margin_of(robot: &Robot, k: &Matrix6<f64>) -> f64 {
        let radius = robot.platform_radius();
        let d = Matrix6::from_diagonal(&nalgebra::Vector6::new(
            1.0,
            1.0,
            1.0,
            1.0 / radius,
            1.0 / radius,
            1.0 / radius,
        ));
        let ks = d * k * d;
        crate::linalg::smallest_symmetric_eigenvalue(&((ks + ks.transpose()) * 0.5))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, RobotParams};
    use crate::solver::{bordered, guess};
    use nalgebra::Vector3;

    #[test]
    fn the_tip_factorisations_of_the_test_are_those_of_the_leg_blocks_and_give_the_inverse_blocks()
    {
        let robot = Robot::new(RobotParams::default()).expect("default robot");
        let rod = Rods::of_robot(&robot).with_steps(2);
        let wrench = Wrench::new(Vector3::new(0.5, -0.3, -2.0), Vector3::zeros());
        let pose = Pose::from_rpy(
            Vector3::new(0.01, -0.02, 0.45),
            Vector3::new(0.05, 0.0, 0.1),
        );
        let x = guess::at_pose(&robot, &pose, &wrench).expect("rigid guess");
        let sign = reference_signs(&robot, &rod);
        let found = leg::tips_with_stability(&robot, &rod, &x.legs, &x.pose, &sign);
        let (legs, at_tips) = (found.legs, found.leg_blocks);
        let fk = System {
            robot: &robot,
            rod: &rod,
            jacobian_rod: &rod,
            mode: Mode::Forward,
            wrench,
        };
        let blocks = fk.blocks_from_legs(&x, &legs);
        assert_eq!(bordered::leg_factors(&blocks), at_tips);
        // The inverse problem's blocks follow from the forward ones.
        let ik = System {
            mode: Mode::Inverse,
            ..fk
        };
        let inverse = ik.blocks_from_legs(&x, &legs);
        assert_ne!(inverse, blocks);
        assert_eq!(ik.inverse_from_forward(blocks, &x, &legs), inverse);
    }
}
