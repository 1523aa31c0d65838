//! The robot description: parameters, derived geometry, rotations.
//!
//! Pure Rust, no FMI, no solver. Frames: world frame with z up; motor frames
//! `Rm_i`; the platform frame with origin `p_e` and orientation `R_e`.

mod error;
mod params;
mod robot;
pub mod rotation;

pub use error::ParamError;
pub use params::{RobotParams, AUTO_START_STEPS, DEFAULT_ROD_STEPS};
pub use robot::{Pose, Robot, Wrench, LEGS, MOTOR_LIMITS};
