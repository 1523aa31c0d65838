//! Robot parameters: every symbol of the model contract (`model.md`), the
//! solver settings and the `legacy_bcs` switch, with PACOMA defaults.
//!
//! [`RobotParams`] is plain data (serde, JSON field names = the spec's
//! symbols). [`RobotParams::validate`] checks it and is called by
//! [`crate::model::Robot::new`], so a [`crate::model::Robot`] is always valid.

use serde::{Deserialize, Serialize};

use super::description::{SolverSettings, DEFAULT_ROD_STEPS};
use super::error::ParamError;

/// All parameters of the 6-RUS parallel continuum robot and of its solver.
///
/// SI units throughout (m, kg, Pa, rad, m/s²). The serialised field names are
/// the symbols of `model.md` (`b`, `D`, `t`, `d`, `l1`, `L`, `r`, `E`, `nu`,
/// `rho`, `kappa`) plus `m_platform`, `gravity`, `legacy_bcs`, `tolerance`,
/// `max_iterations`, `rod_steps` and `accuracy`; missing fields take the
/// PACOMA default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    /// `b`: edge of the base triangle, m.
    #[serde(rename = "b")]
    pub base_edge: f64,
    /// `D`: half spacing of a motor pair, m.
    #[serde(rename = "D")]
    pub motor_half_spacing: f64,
    /// `t`: edge of the end-effector (platform) triangle, m.
    #[serde(rename = "t")]
    pub platform_edge: f64,
    /// `d`: half spacing of a spherical-joint pair on the platform, m.
    #[serde(rename = "d")]
    pub joint_half_spacing: f64,
    /// `l1`: crank length (rigid), m.
    #[serde(rename = "l1")]
    pub crank_length: f64,
    /// `L`: rod length (stress-free arc length), m.
    #[serde(rename = "L")]
    pub rod_length: f64,
    /// `r`: rod radius (solid circular section), m.
    #[serde(rename = "r")]
    pub rod_radius: f64,
    /// `E`: Young's modulus of the rod material, Pa.
    #[serde(rename = "E")]
    pub youngs_modulus: f64,
    /// `nu`: Poisson's ratio (dimensionless); `G = E / (2 (1 + nu))`.
    #[serde(rename = "nu")]
    pub poisson_ratio: f64,
    /// `rho`: rod density, kg/m³.
    #[serde(rename = "rho")]
    pub density: f64,
    /// `kappa`: rod precurvature about the rod's local x axis, 1/m.
    #[serde(rename = "kappa")]
    pub precurvature: f64,
    /// `m_e`: platform mass acting at the platform origin, kg.
    #[serde(rename = "m_platform", alias = "m_e")]
    pub platform_mass: f64,
    /// Gravitational acceleration, world frame, m/s².
    pub gravity: [f64; 3],
    /// Use the authors' script boundary conditions (see `model.md`).
    pub legacy_bcs: bool,
    /// Convergence bound on the max-norm of the residual (mixed units: m, N, N·m).
    pub tolerance: f64,
    /// Iteration limit of one Newton solve.
    pub max_iterations: u32,
    /// Runge-Kutta (Dormand-Prince 8) steps along each rod: 0 (the
    /// default) chooses them automatically so that the error estimate of
    /// every solve stays at or below 1e-9 (rad or m); any other value is a
    /// fixed grid.
    pub rod_steps: u32,
    /// Requested accuracy of the primary outputs, rad or m
    /// ([`SolverSettings::accuracy`]); 0 (the default): none.
    pub accuracy: f64,
}

/// Rod steps an automatic grid (`rod_steps = 0`) starts from.
pub const AUTO_START_STEPS: u32 = 4;

impl Default for RobotParams {
    /// The PACOMA robot of `model.md`, tolerance 1e-10.
    fn default() -> Self {
        Self {
            base_edge: 0.21841,
            motor_half_spacing: 0.0675,
            platform_edge: 0.29711,
            joint_half_spacing: 0.05374,
            crank_length: 0.23164,
            rod_length: 0.53,
            rod_radius: 0.002,
            youngs_modulus: 110.3e9,
            poisson_ratio: 0.31,
            density: 4428.8,
            precurvature: 1.0 / 0.3,
            platform_mass: 0.0,
            gravity: [0.0, 0.0, -9.81],
            legacy_bcs: false,
            tolerance: 1e-10,
            max_iterations: 50,
            rod_steps: DEFAULT_ROD_STEPS,
            accuracy: 0.0,
        }
    }
}

impl RobotParams {
    /// Steps of the first solve: `rod_steps`, or [`AUTO_START_STEPS`] for
    /// an automatic grid.
    pub fn initial_rod_steps(&self) -> u32 {
        match self.rod_steps {
            0 => AUTO_START_STEPS,
            n => n,
        }
    }

    /// Check every field; the first offending one is reported by its
    /// serialised name and value.
    pub fn validate(&self) -> Result<(), ParamError> {
        let positive = [
            ("b", self.base_edge),
            ("t", self.platform_edge),
            ("l1", self.crank_length),
            ("L", self.rod_length),
            ("r", self.rod_radius),
            ("E", self.youngs_modulus),
            ("rho", self.density),
            ("tolerance", self.tolerance),
        ];
        for (name, value) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(ParamError::NotPositive { name, value });
            }
        }
        let non_negative = [
            ("D", self.motor_half_spacing),
            ("d", self.joint_half_spacing),
            ("kappa", self.precurvature),
            ("m_platform", self.platform_mass),
        ];
        for (name, value) in non_negative {
            if !value.is_finite() || value < 0.0 {
                return Err(ParamError::Negative { name, value });
            }
        }
        for (k, g) in self.gravity.iter().enumerate() {
            if !g.is_finite() {
                return Err(ParamError::NotFinite {
                    name: GRAVITY_NAMES[k],
                    value: *g,
                });
            }
        }
        if !(self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5) {
            return Err(ParamError::OutOfRange {
                name: "nu",
                value: self.poisson_ratio,
                min: -1.0,
                max: 0.5,
            });
        }
        self.validate_magnitudes()?;
        self.validate_layout()?;
        self.validate_solver()
    }

    /// Upper (and for the radius, lower) bounds far outside any real robot,
    /// so that every derived constant is finite.
    fn validate_magnitudes(&self) -> Result<(), ParamError> {
        let bounds = [
            ("b", self.base_edge, 0.0, MAX_LENGTH),
            ("t", self.platform_edge, 0.0, MAX_LENGTH),
            ("l1", self.crank_length, 0.0, MAX_LENGTH),
            ("L", self.rod_length, 0.0, MAX_LENGTH),
            ("r", self.rod_radius, MIN_RADIUS, MAX_LENGTH),
            ("E", self.youngs_modulus, MIN_MODULUS, MAX_MODULUS),
            ("rho", self.density, 0.0, MAX_DENSITY),
            ("m_platform", self.platform_mass, 0.0, MAX_MASS),
            ("gravity[1]", self.gravity[0], -MAX_GRAVITY, MAX_GRAVITY),
            ("gravity[2]", self.gravity[1], -MAX_GRAVITY, MAX_GRAVITY),
            ("gravity[3]", self.gravity[2], -MAX_GRAVITY, MAX_GRAVITY),
        ];
        for (name, value, min, max) in bounds {
            if value < min || value > max {
                return Err(ParamError::OutOfRange {
                    name,
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }

    fn validate_layout(&self) -> Result<(), ParamError> {
        // A motor pair must sit inside its triangle edge, and so must a joint pair.
        if self.motor_half_spacing >= self.base_edge {
            return Err(ParamError::OutOfRange {
                name: "D",
                value: self.motor_half_spacing,
                min: 0.0,
                max: self.base_edge,
            });
        }
        if self.joint_half_spacing >= self.platform_edge {
            return Err(ParamError::OutOfRange {
                name: "d",
                value: self.joint_half_spacing,
                min: 0.0,
                max: self.platform_edge,
            });
        }
        // A rod longer than ten times the whole layout cannot be meant.
        let span = self.base_edge + self.platform_edge + self.crank_length;
        if self.rod_length > 10.0 * span {
            return Err(ParamError::OutOfRange {
                name: "L",
                value: self.rod_length,
                min: 0.0,
                max: 10.0 * span,
            });
        }
        // A crank longer than ten times the triangles cannot be meant either.
        if self.crank_length > 10.0 * (self.base_edge + self.platform_edge) {
            return Err(ParamError::OutOfRange {
                name: "l1",
                value: self.crank_length,
                min: 0.0,
                max: 10.0 * (self.base_edge + self.platform_edge),
            });
        }
        // The stress-free arc must not close on itself (kappa L < 2 pi), and a
        // slender rod is what the Cosserat model describes (L > 10 r).
        if self.precurvature * self.rod_length >= 2.0 * std::f64::consts::PI {
            return Err(ParamError::OutOfRange {
                name: "kappa",
                value: self.precurvature,
                min: 0.0,
                max: 2.0 * std::f64::consts::PI / self.rod_length,
            });
        }
        if self.rod_radius * 10.0 > self.rod_length {
            return Err(ParamError::OutOfRange {
                name: "r",
                value: self.rod_radius,
                min: 0.0,
                max: self.rod_length / 10.0,
            });
        }
        Ok(())
    }

    fn validate_solver(&self) -> Result<(), ParamError> {
        if self.tolerance < 1e-14 || self.tolerance > 1e-2 {
            return Err(ParamError::OutOfRange {
                name: "tolerance",
                value: self.tolerance,
                min: 1e-14,
                max: 1e-2,
            });
        }
        if self.max_iterations == 0 || self.max_iterations > 10_000 {
            return Err(ParamError::OutOfRange {
                name: "max_iterations",
                value: f64::from(self.max_iterations),
                min: 1.0,
                max: 10_000.0,
            });
        }
        if self.rod_steps > 100_000 {
            return Err(ParamError::OutOfRange {
                name: "rod_steps",
                value: f64::from(self.rod_steps),
                min: 0.0,
                max: 100_000.0,
            });
        }
        self.solver_settings().check_accuracy("accuracy")
    }

    /// The solver settings of these parameters (`tolerance`,
    /// `max_iterations`, `rod_steps`, `accuracy`).
    pub fn solver_settings(&self) -> SolverSettings {
        SolverSettings {
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
            rod_steps: self.rod_steps,
            accuracy: self.accuracy,
        }
    }
}

const GRAVITY_NAMES: [&str; 3] = ["gravity[1]", "gravity[2]", "gravity[3]"];
/// Largest accepted length (`b`, `t`, `l1`, `L`, `r`), m.
const MAX_LENGTH: f64 = 100.0;
/// Smallest accepted rod radius, m.
const MIN_RADIUS: f64 = 1e-6;
/// Accepted range of Young's modulus, Pa (rubber to far beyond diamond, so
/// that "rigid" test rods fit).
const MIN_MODULUS: f64 = 1e3;
const MAX_MODULUS: f64 = 1e16;
/// Largest accepted density, kg/m³.
const MAX_DENSITY: f64 = 1e6;
/// Largest accepted platform mass, kg.
const MAX_MASS: f64 = 1e6;
/// Largest accepted gravity component, m/s².
const MAX_GRAVITY: f64 = 1e3;
