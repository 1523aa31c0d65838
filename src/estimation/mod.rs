//! Estimation from measured data: what a robot's sensors tell about the
//! model's unknowns.
//!
//! - [`wrench`]: the external wrench on the platform from the actuator
//!   coordinates and the measured actuator efforts (force sensing without a
//!   force–torque sensor), with its covariance and condition number.
//!
//! Pure Rust on top of [`crate::solver`]: no FMI, no CLI. Units are SI and
//! vectors are in the world frame, as in the solver.

pub mod wrench;
