//! The robot description: parameters, derived geometry, rotations.
//!
//! Pure Rust, no FMI, no solver. Frames: world frame with z up; motor frames
//! `Rm_i`; the platform frame with origin `p_e` and orientation `R_e`.

pub mod description;
mod error;
mod params;
pub mod presets;
mod robot;
pub mod rotation;

pub use description::DEFAULT_ROD_STEPS;
pub use description::{BaseKind, RobotDescription, TipKind, LEGS, MAX_ACCURACY, MIN_ACCURACY};
pub use error::{DescriptionError, ParamError};
pub use params::{RobotParams, AUTO_START_STEPS};
pub use presets::MOTOR_LIMITS;
pub use robot::{Leg, Pose, Robot, Wrench};
