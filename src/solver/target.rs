//! Inputs of one solve and their checks and interpolation (for continuation).

use nalgebra::{Rotation3, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::error::SolveError;
use super::system::{Mode, Unknowns};
use crate::model::{Pose, Wrench, LEGS};

/// The inputs of one solve. A plain struct rather than an enum, so that
/// every byte is initialised whatever the problem (the unused input keeps a
/// neutral value): `pose` is used by [`Mode::Inverse`], `q` by
/// [`Mode::Forward`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Target {
    pub mode: Mode,
    /// Platform pose (inverse problem).
    pub pose: Pose,
    /// Motor angles, rad (forward problem).
    pub q: [f64; LEGS],
    /// External wrench.
    pub wrench: Wrench,
}

/// The inputs of one target relative to another's ([`Target::offset_from`]),
/// dimensionless.
pub(crate) type InputOffset = SVector<f64, 12>;

/// Safe platform travel per increment, m.
const MAX_TRAVEL_STEP: f64 = 0.02;
/// Safe rotation (platform or motor) per increment, rad.
const MAX_ANGLE_STEP: f64 = 0.1;
/// Safe force change per increment, N.
const MAX_FORCE_STEP: f64 = 10.0;
/// Safe moment change per increment, N·m.
const MAX_MOMENT_STEP: f64 = 1.0;
/// Most increments of a first walk.
const MAX_SUBSTEPS: u32 = 256;

const Q_NAMES: [&str; LEGS] = ["q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]"];
const P_NAMES: [&str; 3] = ["p[1]", "p[2]", "p[3]"];
const R_NAMES: [&str; 9] = [
    "R[1,1]", "R[2,1]", "R[3,1]", "R[1,2]", "R[2,2]", "R[3,2]", "R[1,3]", "R[2,3]", "R[3,3]",
];
const F_NAMES: [&str; 3] = ["F[1]", "F[2]", "F[3]"];
const M_NAMES: [&str; 3] = ["M[1]", "M[2]", "M[3]"];

fn check<'a>(
    names: &[&'static str],
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), SolveError> {
    for (name, v) in names.iter().zip(values) {
        if !v.is_finite() {
            return Err(SolveError::NonFiniteInput { name, value: *v });
        }
    }
    Ok(())
}

impl Target {
    /// Inverse problem: platform pose and external wrench.
    pub fn inverse(pose: Pose, wrench: Wrench) -> Self {
        Self {
            mode: Mode::Inverse,
            pose,
            q: [0.0; LEGS],
            wrench,
        }
    }

    /// Forward problem: motor angles (rad) and external wrench.
    pub fn forward(q: [f64; LEGS], wrench: Wrench) -> Self {
        Self {
            mode: Mode::Forward,
            pose: Pose::home(),
            q,
            wrench,
        }
    }

    /// External wrench.
    pub fn wrench(&self) -> &Wrench {
        &self.wrench
    }

    /// Every input must be finite.
    pub fn validate(&self) -> Result<(), SolveError> {
        check(&F_NAMES, self.wrench.force.iter())?;
        check(&M_NAMES, self.wrench.moment.iter())?;
        match self.mode {
            Mode::Inverse => {
                check(&P_NAMES, self.pose.position.iter())?;
                check(&R_NAMES, self.pose.rotation.iter())
            }
            Mode::Forward => check(&Q_NAMES, self.q.iter()),
        }
    }

    /// Put these inputs into `x` (pose for IK, motor angles for FK).
    pub fn apply_to(&self, x: &Unknowns) -> Unknowns {
        let mut y = *x;
        match self.mode {
            Mode::Inverse => y.pose = self.pose,
            Mode::Forward => {
                for (lv, qi) in y.legs.iter_mut().zip(&self.q) {
                    lv.q1 = *qi;
                }
            }
        }
        y
    }

    /// Number of increments in which to walk from `self` to `to` so that
    /// no increment exceeds a safe step: 0.02 m of platform travel, 0.1 rad
    /// of platform or motor rotation, 10 N of force, 1 N·m of moment. A warm
    /// Newton solve over such a step stays on the solution branch.
    pub fn substeps_to(&self, to: &Target) -> u32 {
        let d = to.offset_from(self);
        let norm = |from: usize| d.fixed_rows::<3>(from).norm();
        let travel = match self.mode {
            Mode::Inverse => norm(0).max(norm(3)),
            Mode::Forward => d.rows(0, LEGS).amax(),
        };
        let d = travel.max(norm(6)).max(norm(9));
        if d.is_finite() {
            (d.ceil() as u32).clamp(1, MAX_SUBSTEPS)
        } else {
            MAX_SUBSTEPS
        }
    }

    /// The inputs of `self` relative to those of `base` (same mode), each
    /// in units of its safe increment ([`Target::substeps_to`]), so that
    /// the norm is dimensionless: the position change (m) over 0.02 m,
    /// the rotation vector from `base`'s orientation to `self`'s in the
    /// world frame (rad) or the motor angle changes (rad) over 0.1 rad,
    /// then the force (N) over 10 N and the moment (N·m) over 1 N·m.
    pub fn offset_from(&self, base: &Target) -> InputOffset {
        let mut d = InputOffset::zeros();
        match self.mode {
            Mode::Inverse => {
                let (a, b) = (&base.pose, &self.pose);
                let turn = Rotation3::from_matrix_unchecked(b.rotation * a.rotation.transpose());
                let moved = (b.position - a.position) / MAX_TRAVEL_STEP;
                d.fixed_rows_mut::<3>(0).copy_from(&moved);
                let turned = turn.scaled_axis() / MAX_ANGLE_STEP;
                d.fixed_rows_mut::<3>(3).copy_from(&turned);
            }
            Mode::Forward => {
                for (i, (x, y)) in base.q.iter().zip(&self.q).enumerate() {
                    d[i] = (y - x) / MAX_ANGLE_STEP;
                }
            }
        }
        let (wa, wb) = (base.wrench(), self.wrench());
        let force = (wb.force - wa.force) / MAX_FORCE_STEP;
        d.fixed_rows_mut::<3>(6).copy_from(&force);
        let moment = (wb.moment - wa.moment) / MAX_MOMENT_STEP;
        d.fixed_rows_mut::<3>(9).copy_from(&moment);
        d
    }

    /// Point at fraction `t ∈ [0, 1]` from `self` to `to` (same mode):
    /// linear in position, motor angles and wrench, geodesic in rotation.
    pub fn lerp(&self, to: &Target, t: f64) -> Target {
        let lin = |a: &Vector3<f64>, b: &Vector3<f64>| a + (b - a) * t;
        let wrench = Wrench::new(
            lin(&self.wrench.force, &to.wrench.force),
            lin(&self.wrench.moment, &to.wrench.moment),
        );
        match self.mode {
            Mode::Inverse => {
                let (a, b) = (&self.pose, &to.pose);
                let qa = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                    a.rotation,
                ));
                let qb = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                    b.rotation,
                ));
                let q = qa.try_slerp(&qb, t, 1e-12).unwrap_or(qb);
                let pose = Pose {
                    position: lin(&a.position, &b.position),
                    rotation: q.to_rotation_matrix().into_inner(),
                };
                Target::inverse(pose, wrench)
            }
            Mode::Forward => Target::forward(
                std::array::from_fn(|i| self.q[i] + (to.q[i] - self.q[i]) * t),
                wrench,
            ),
        }
    }
}
