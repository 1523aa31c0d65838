//! The rigid 6-RUS baseline of the poster: straight rigid legs of length `L2`
//! from the crank tip to the spherical joint.
//!
//! Closed-form IK per leg ([`RigidRobot::leg_ik`]), FK by Newton on the loop
//! closure equations ([`RigidRobot::fk`]) and statics with leg forces along
//! the legs ([`RigidRobot::statics`]), and its URDF for simulators
//! ([`urdf`]). It is both a model users can compare against and the
//! continuum solver's cold-start guess.

mod fk;
mod ik;
mod robot;
mod statics;
pub mod urdf;

pub use ik::LegAngles;
pub use robot::{RigidError, RigidRobot};
pub use statics::RigidStatics;
