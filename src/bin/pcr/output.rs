//! The outputs of one solve under the FMU variable names
//! (`fmu-interface.md`): as a JSON object (single solve) or as one CSV row
//! with FMI structured column names, 1-based (batch mode).

use std::io::Write;

use pcr_fmu::{Robot, Solution, LEGS};
use serde::Serialize;

use crate::problem::Failure;

/// Outputs of one solve, SI units, world frame. Field order = JSON key order
/// = CSV column order.
#[derive(Debug, Clone, Serialize)]
pub struct Outputs {
    /// Motor angles q1 of legs 1–6, rad.
    pub q: [f64; LEGS],
    /// Platform position, m.
    pub p: [f64; 3],
    /// Platform roll, pitch, yaw (ZYX), rad.
    pub rpy: [f64; 3],
    /// Platform orientation, unit quaternion (w, x, y, z).
    pub quat: [f64; 4],
    /// Motor torques about the motor axes, N·m.
    pub tau: [f64; LEGS],
    /// Force of leg i on the platform, N.
    pub f_leg: [[f64; 3]; LEGS],
    /// Universal-joint angles q2, q3 of leg i, rad.
    pub q_u: [[f64; 2]; LEGS],
    /// The solve met the tolerance.
    pub converged: bool,
    /// Newton iterations of the solve.
    pub iterations: u32,
    /// Max-norm of the final residual (mixed units m, N, N·m).
    pub residual_norm: f64,
    /// The solution is a stable equilibrium with the motors held.
    pub stable: bool,
    /// Smallest eigenvalue of the symmetric part of the platform stiffness,
    /// rotations scaled by the platform radius t/√3, N/m (negative: unstable).
    pub stability_margin: f64,
    /// Estimated discretisation error of the primary outputs (q for IK; p
    /// and rpy for FK), max-norm, rad or m.
    pub error_estimate: f64,
    /// The solve did not continue the previous solution's branch.
    pub branch_changed: bool,
    /// Platform stiffness with the motors held, `K[i][j] = d(F, M)_i /
    /// d(p, θ)_j` (N/m, N/rad, N·m/m, N·m/rad; world frame, moment about
    /// the platform origin, θ a world-frame rotation vector).
    #[serde(rename = "K")]
    pub stiffness: [[f64; 6]; 6],
    /// Base force of rod i, `n_i(0)` (force of the rod on its crank tip), N.
    pub n0: [[f64; 3]; LEGS],
    /// Base moment magnitude of rod i, `m_i(0) = mz_i Rm_i Ry(q2) e_z`, N·m.
    pub mz: [f64; LEGS],
    /// Rod centre lines, `[leg][point][xyz]`, m (only on request).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub centerlines: Option<Vec<Vec<[f64; 3]>>>,
}

impl Outputs {
    /// Outputs of a converged solution.
    pub fn of(sol: &Solution) -> Self {
        let st = sol.quality.stability;
        let p = sol.pose.position;
        let rpy = sol.rpy();
        Self {
            q: unsigned_zero(sol.q),
            p: unsigned_zero([p.x, p.y, p.z]),
            rpy: unsigned_zero([rpy.x, rpy.y, rpy.z]),
            quat: unsigned_zero(sol.quat()),
            tau: unsigned_zero(sol.tau),
            f_leg: sol.f_leg.map(|f| unsigned_zero([f.x, f.y, f.z])),
            q_u: sol.q_u.map(unsigned_zero),
            converged: true,
            iterations: sol.iterations,
            residual_norm: sol.residual_norm,
            stable: sol.stable().unwrap_or(false),
            stability_margin: st.map_or(f64::NAN, |s| s.margin),
            error_estimate: sol.quality.error_estimate,
            branch_changed: sol.quality.branch_changed,
            stiffness: st.map_or([[f64::NAN; 6]; 6], |s| {
                std::array::from_fn(|i| unsigned_zero(std::array::from_fn(|j| s.stiffness[(i, j)])))
            }),
            n0: sol.base_force.map(|f| unsigned_zero([f.x, f.y, f.z])),
            mz: unsigned_zero(sol.legs().map(|l| l.mz)),
            centerlines: None,
        }
    }

    /// Outputs of a failed solve: the values of `last_good` (NaN without
    /// one), `converged = false`, and the failed attempt's diagnostics.
    /// The quality fields (stability, error estimate) stay those of
    /// `last_good`.
    pub fn failed(last_good: Option<&Solution>, iterations: u32, residual_norm: f64) -> Self {
        let mut out = match last_good {
            Some(sol) => Self::of(sol),
            None => Self::nan(),
        };
        out.converged = false;
        out.iterations = iterations;
        out.residual_norm = residual_norm;
        out
    }

    fn nan() -> Self {
        let n = f64::NAN;
        Self {
            q: [n; LEGS],
            p: [n; 3],
            rpy: [n; 3],
            quat: [n; 4],
            tau: [n; LEGS],
            f_leg: [[n; 3]; LEGS],
            q_u: [[n; 2]; LEGS],
            converged: false,
            iterations: 0,
            residual_norm: n,
            stable: false,
            stability_margin: n,
            error_estimate: n,
            branch_changed: false,
            stiffness: [[n; 6]; 6],
            n0: [[n; 3]; LEGS],
            mz: [n; LEGS],
            centerlines: None,
        }
    }

    /// Add the six rods' centre lines of `sol` (m, world).
    pub fn with_centerlines(mut self, sol: &Solution, robot: &Robot) -> Self {
        let lines = sol.centerlines(robot);
        self.centerlines = Some(
            lines
                .iter()
                .map(|l| l.iter().map(|p| [p.x, p.y, p.z]).collect())
                .collect(),
        );
        self
    }

    /// CSV column names: `q[1]`..`q[6]`, `p[1]`.., `rpy[1]`.., `quat[1]`..,
    /// `tau[1]`.., `f_leg[1,1]`..`f_leg[6,3]`, `q_u[1,1]`..`q_u[6,2]`,
    /// `converged`, `iterations`, `residual_norm`, `stable`,
    /// `stability_margin`, `error_estimate`, `branch_changed`,
    /// `K[1,1]`..`K[6,6]`, `n0[1,1]`..`n0[6,3]`, `mz[1]`..`mz[6]`.
    pub fn csv_header() -> Vec<String> {
        let mut h = Vec::with_capacity(COLUMNS);
        let vector = |h: &mut Vec<String>, name: &str, n: usize| {
            h.extend((1..=n).map(|i| format!("{name}[{i}]")));
        };
        let matrix = |h: &mut Vec<String>, name: &str, cols: usize| {
            for i in 1..=LEGS {
                h.extend((1..=cols).map(|j| format!("{name}[{i},{j}]")));
            }
        };
        vector(&mut h, "q", LEGS);
        vector(&mut h, "p", 3);
        vector(&mut h, "rpy", 3);
        vector(&mut h, "quat", 4);
        vector(&mut h, "tau", LEGS);
        matrix(&mut h, "f_leg", 3);
        matrix(&mut h, "q_u", 2);
        h.extend(["converged", "iterations", "residual_norm"].map(String::from));
        h.extend(
            [
                "stable",
                "stability_margin",
                "error_estimate",
                "branch_changed",
            ]
            .map(String::from),
        );
        for i in 1..=6 {
            h.extend((1..=6).map(|j| format!("K[{i},{j}]")));
        }
        matrix(&mut h, "n0", 3);
        vector(&mut h, "mz", LEGS);
        h
    }

    /// The CSV row matching [`Outputs::csv_header`]; `converged` is 1 or 0,
    /// numbers are written so that they parse back to the same f64.
    pub fn csv_record(&self) -> Vec<String> {
        let mut r: Vec<String> = Vec::with_capacity(COLUMNS);
        r.extend(self.head_numbers().map(|x| number(*x)));
        let flag = |b: bool| if b { "1" } else { "0" }.to_owned();
        r.push(flag(self.converged));
        r.push(self.iterations.to_string());
        r.push(number(self.residual_norm));
        r.push(flag(self.stable));
        r.push(number(self.stability_margin));
        r.push(number(self.error_estimate));
        r.push(flag(self.branch_changed));
        r.extend(self.tail_numbers().map(|x| number(*x)));
        r
    }
}

impl Outputs {
    /// The CSV row as numbers, in the order of [`Outputs::csv_header`]:
    /// flags as 1 or 0, `iterations` as a number (for comparing rows).
    pub fn values(&self) -> Vec<f64> {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let mut v: Vec<f64> = Vec::with_capacity(COLUMNS);
        v.extend(self.head_numbers());
        v.extend([
            flag(self.converged),
            f64::from(self.iterations),
            self.residual_norm,
            flag(self.stable),
            self.stability_margin,
            self.error_estimate,
            flag(self.branch_changed),
        ]);
        v.extend(self.tail_numbers());
        v
    }

    /// The numbers before the flags, in CSV order: q, p, rpy, quat, tau,
    /// f_leg, q_u.
    fn head_numbers(&self) -> impl Iterator<Item = &f64> + '_ {
        self.q
            .iter()
            .chain(&self.p)
            .chain(&self.rpy)
            .chain(&self.quat)
            .chain(&self.tau)
            .chain(self.f_leg.iter().flatten())
            .chain(self.q_u.iter().flatten())
    }

    /// The numbers after the flags, in CSV order: K, n0, mz.
    fn tail_numbers(&self) -> impl Iterator<Item = &f64> + '_ {
        self.stiffness
            .iter()
            .flatten()
            .chain(self.n0.iter().flatten())
            .chain(&self.mz)
    }
}

/// Write `value` to stdout as one line of JSON (or pretty-printed).
pub fn print_json<T: Serialize>(value: &T, pretty: bool) -> Result<(), Failure> {
    let json = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    }
    .map_err(|e| Failure::Run(format!("serialising the output: {e}")))?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{json}").and_then(|()| stdout.flush())?;
    Ok(())
}

/// The warnings of a converged solution for stderr: unstable, branch
/// changed, motor limits (none if all is well).
pub fn warnings(sol: &Solution) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(st) = sol.quality.stability.filter(|s| !s.stable) {
        let rods: Vec<String> = st
            .conjugate_points
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.map(|s| format!("rod {} at s = {s:.4} m", i + 1)))
            .collect();
        let rods = if rods.is_empty() {
            String::new()
        } else {
            format!(" (conjugate points: {})", rods.join(", "))
        };
        w.push(format!(
            "unstable equilibrium with the motors held: stability margin {:.4} N/m{rods}",
            st.margin
        ));
    }
    if sol.quality.branch_changed {
        w.push(
            "the solve did not continue the previous solution's branch (cold restart or jump)"
                .into(),
        );
    }
    if !sol.within_motor_limits() {
        w.push(format!(
            "motor angles outside the limits -20°..90° (model.md): {:?} rad",
            sol.q
        ));
    }
    w
}

/// The values with `-0` turned into `0` (cosmetic; `x + 0.0` changes nothing else).
fn unsigned_zero<const N: usize>(a: [f64; N]) -> [f64; N] {
    a.map(|x| x + 0.0)
}

/// Number of CSV columns.
const COLUMNS: usize = 6 + 3 + 3 + 4 + 6 + 18 + 12 + 3 + 4 + 36 + 18 + 6;

/// Shortest round-trip decimal of `x`; exponent form for very small or large
/// magnitudes, `NaN` for NaN.
pub fn number(x: f64) -> String {
    let x = x + 0.0; // -0 -> 0
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_record_have_the_same_width() {
        let out = Outputs::nan();
        assert_eq!(Outputs::csv_header().len(), COLUMNS);
        assert_eq!(out.csv_record().len(), COLUMNS);
        assert_eq!(Outputs::csv_header()[24], "f_leg[1,3]");
    }

    #[test]
    fn values_are_the_csv_record_as_numbers() {
        let mut out = Outputs::nan();
        out.q[2] = 0.25;
        out.iterations = 7;
        out.stable = true;
        out.mz[5] = -1.5e-7;
        let parsed: Vec<f64> = out
            .csv_record()
            .iter()
            .map(|f| f.parse().unwrap())
            .collect();
        let values = out.values();
        assert_eq!(values.len(), parsed.len());
        for (k, (a, b)) in values.iter().zip(&parsed).enumerate() {
            assert!(
                a == b || (a.is_nan() && b.is_nan()),
                "column {k}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            1.0,
            -0.48785652,
            1e-12,
            3.5e-7,
            1e20,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x, "{}", number(x));
        }
        assert_eq!(number(f64::NAN), "NaN");
    }
}
