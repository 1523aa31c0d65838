//! # pcr-fmu
//!
//! Kinetostatics of six-legged parallel continuum robots with coupled
//! Cosserat rods (the 6-RUS PACOMA, the continuum Stewart–Gough, any robot
//! described in a file), and their FMI interfaces (FMI 2.0 Co-Simulation and
//! Model Exchange, FMI 3.0 Co-Simulation).
//!
//! Layers, each depending only on those above it:
//! - `linalg`: the 6×6 LU factorisation that the rod and the solver share;
//! - [`model`]: robot descriptions, presets, parameters, rotations (no
//!   solver, no FMI);
//! - [`rod`]: one Cosserat rod and its Runge-Kutta integration with sensitivities;
//! - [`rigid`]: the rigid 6-RUS baseline;
//! - [`solver`]: the 42-unknown shooting solver, forward and inverse;
//! - [`estimation`]: the external wrench from the actuators' efforts, and
//!   model parameters fitted to measured samples (calibration);
//! - [`fmi`]: the variable table and the FMI 2.0 / FMI 3.0 C ABI;
//! - [`package`]: the FMU packager (model descriptions and archives);
//! - [`capi`]: the plain C API of `include/pcr.h`, beside the FMI layer.
//!
//! Units are SI (m, N, N·m, kg, Pa, rad); vectors are in the world frame
//! (z up) unless a doc says otherwise.

#![warn(missing_docs)]

pub mod capi;
pub mod estimation;
mod ffi;
pub mod fmi;
mod linalg;
pub mod model;
pub mod package;
pub mod rigid;
pub mod rod;
pub mod solver;

pub use model::{Pose, Robot, RobotParams, Wrench, LEGS};
pub use solver::{ForwardSolver, InverseSolver, Solution, SolveError};
