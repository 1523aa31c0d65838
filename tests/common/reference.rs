//! The reference paths of the studies (the paper's helix, the circles),
//! read from their one definition, `python/pcr_studies/reference_paths.json`
//! (also read by the Python package): for s in [0, 1], p(s) = (R cos 2π n s,
//! R sin 2π n s, z_start + (z_end − z_start) s) in m, world frame, zero
//! orientation. Shared by the tests and the benches (`#[path]`).

use serde::Deserialize;

const PATHS: &str = include_str!("../../python/pcr_studies/reference_paths.json");

/// One reference path.
#[derive(Debug, Clone, Copy, Deserialize)]
pub struct ReferencePath {
    /// Radius R, m.
    pub radius: f64,
    /// Height at s = 0, m.
    pub z_start: f64,
    /// Height at s = 1, m.
    pub z_end: f64,
    /// Turns n.
    pub turns: f64,
}

impl ReferencePath {
    /// The path named `name` (`helix`, `circle`, ...).
    pub fn named(name: &str) -> Self {
        let all: serde_json::Value = serde_json::from_str(PATHS).expect("reference_paths.json");
        serde_json::from_value(all["paths"][name].clone())
            .unwrap_or_else(|e| panic!("reference path {name}: {e}"))
    }

    /// The position at `s` in [0, 1], m.
    pub fn at(&self, s: f64) -> [f64; 3] {
        let a = 2.0 * std::f64::consts::PI * self.turns * s;
        [
            self.radius * a.cos(),
            self.radius * a.sin(),
            self.z_start + (self.z_end - self.z_start) * s,
        ]
    }
}
