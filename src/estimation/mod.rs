//! Estimation from measured data: quantities of the model or of its load
//! that the statics solver recovers from what a real robot records.
//!
//! Pure Rust on top of [`crate::solver`] and [`crate::model`]; nothing here
//! knows of FMI. Units SI (m, rad, N, N·m, kg, Pa), world frame unless an
//! item says otherwise.

pub mod calibration;
