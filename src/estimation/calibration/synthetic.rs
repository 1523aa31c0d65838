//! Synthetic samples: what a robot whose true model is known would record,
//! for tests and studies of [`super::calibrate`].

use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use super::error::CalibrationError;
use super::parameters::Model;
use super::sample::{Sample, Weights};
use crate::model::rotation::exp_so3;
use crate::model::{Pose, Robot, Wrench, LEGS};
use crate::InverseSolver;

/// How to draw synthetic samples around the robot's home pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Synthesis {
    /// Number of samples.
    pub samples: usize,
    /// Half-width of the uniform spread of each position coordinate about
    /// the home position, m.
    pub position_spread: f64,
    /// Half-width of the uniform spread of roll, pitch and yaw about the
    /// home orientation, rad.
    pub rotation_spread: f64,
    /// Half-width of the uniform spread of each component of the applied
    /// force, N (0: no applied force).
    pub force_spread: f64,
    /// Half-width of the uniform spread of each component of the applied
    /// moment, N·m.
    pub moment_spread: f64,
    /// Standard deviations of the Gaussian noise on the measured position
    /// (each coordinate, m) and orientation (each component of a rotation
    /// vector applied on the world side, rad).
    pub noise: Weights,
    /// Seed of the random generator (the same seed, the same samples).
    pub seed: u64,
}

impl Default for Synthesis {
    /// 40 samples within ±20 mm and ±0.1 rad of home, no applied load,
    /// noise 0.1 mm and 1 mrad, seed 1.
    fn default() -> Self {
        Self {
            samples: 40,
            position_spread: 0.02,
            rotation_spread: 0.1,
            force_spread: 0.0,
            moment_spread: 0.0,
            noise: Weights::default(),
            seed: 1,
        }
    }
}

/// Samples that the robot `truth` records: poses drawn about its home pose,
/// the actuators of its inverse solution as read by encoders whose zero is
/// off by `truth.offsets` (`q_read = q_true − offsets`), the pose measured
/// with noise. A drawn pose without an inverse solution is drawn again (up
/// to 20 draws per sample).
pub fn synthesize(truth: &Model, spec: &Synthesis) -> Result<Vec<Sample>, CalibrationError> {
    let robot = Robot::from_description(truth.description.clone()).map_err(|source| {
        CalibrationError::Description {
            values: "the true model".into(),
            source,
        }
    })?;
    let home = robot.home();
    let home_rpy = home.rpy();
    let mut solver = InverseSolver::new(robot);
    let mut rng = StdRng::seed_from_u64(spec.seed);
    let normal = |name: &'static str, value: f64| {
        if value.is_finite() && value >= 0.0 {
            Normal::new(0.0, value).map_err(|_| CalibrationError::BadWeight { name, value })
        } else {
            Err(CalibrationError::BadWeight { name, value })
        }
    };
    let noise_p = normal("position", spec.noise.position)?;
    let noise_r = normal("rotation", spec.noise.rotation)?;
    let mut uniform = |half: f64| -> Vector3<f64> {
        if half > 0.0 {
            Vector3::from_fn(|_, _| rng.random_range(-half..=half))
        } else {
            Vector3::zeros()
        }
    };
    let mut drawn = 0;
    let limit = 20 * spec.samples.max(1);
    let mut out = Vec::with_capacity(spec.samples);
    for _ in 0..limit {
        if out.len() == spec.samples {
            break;
        }
        let position = home.position + uniform(spec.position_spread);
        let rpy = home_rpy + uniform(spec.rotation_spread);
        let wrench = Wrench::new(uniform(spec.force_spread), uniform(spec.moment_spread));
        drawn += 1;
        let pose = Pose::from_rpy(position, rpy);
        let Ok(sol) = solver.solve(&pose, &wrench) else {
            continue;
        };
        let q: [f64; LEGS] = std::array::from_fn(|i| sol.q[i] - truth.offsets[i]);
        out.push((q, pose, wrench));
    }
    if out.len() < spec.samples {
        return Err(CalibrationError::Synthesis {
            drawn,
            solved: out.len(),
            wanted: spec.samples,
        });
    }
    let mut rng = StdRng::seed_from_u64(spec.seed.wrapping_add(1));
    Ok(out
        .into_iter()
        .map(|(q, pose, wrench)| {
            let dp = Vector3::from_fn(|_, _| noise_p.sample(&mut rng));
            let dr = Vector3::from_fn(|_, _| noise_r.sample(&mut rng));
            Sample {
                q,
                pose: Pose {
                    position: pose.position + dp,
                    rotation: exp_so3(&dr) * pose.rotation,
                },
                wrench,
            }
        })
        .collect())
}
