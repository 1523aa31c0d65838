//! Estimation from measured data: quantities of the model or of its load
//! that the statics solver recovers from what a real robot records.
//!
//! - [`wrench`]: the external wrench on the platform from the actuator
//!   coordinates and the measured actuator efforts (force sensing without a
//!   force–torque sensor), with its covariance and condition number;
//! - [`calibration`]: model parameters fitted to measured samples.
//!
//! Pure Rust on top of [`crate::solver`] and [`crate::model`]; nothing here
//! knows of FMI. Units SI (m, rad, N, N·m, kg, Pa), world frame unless an
//! item says otherwise.

pub mod calibration;
pub mod wrench;
