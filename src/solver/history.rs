//! The last solutions along a path, and the start they extrapolate for the
//! next solve.
//!
//! Along a path of equally spaced inputs (a trajectory sampled at a fixed
//! rate, a sweep, Till's zigzag), the solutions are samples `x_k` of a
//! smooth curve. The polynomial of degree [`ORDER`] through the last
//! `ORDER + 1` of them gives the next one,
//!
//! ```text
//! x_{k+1} ≈ Σ_{j=0}^{ORDER} (−1)^j C(ORDER + 1, j + 1) x_{k−j},
//! ```
//!
//! off by the curve's difference of order `ORDER + 1` (for steps `h` along
//! the path, `O(h^(ORDER+1))`), and by the solutions' own errors amplified
//! by at most `2^(ORDER+1) − 1`. So the history keeps each answer taken one
//! chord step on, with its solve's Newton matrix and the residual that
//! solve ended on (no evaluation more): converged to a fraction of the
//! tolerance, where the answer itself may sit just under it. A solve takes
//! the extrapolation as its start where the same polynomial through the
//! inputs gives the new input, to [`UNIFORM`] of the input step: the path
//! is then equally spaced and smooth; after a turn of the path, a
//! polynomial of lower degree through the solutions since. Along Till's
//! zigzag the start of degree 5 is off by a residual of 1e-12 to 1e-11
//! and meets the tolerance with no iteration (`docs/model.md`, "Warm solves
//! from the solution history").

use serde::{Deserialize, Serialize};

use super::system::{System, Unknowns, Vec42};
use super::target::{InputOffset, Target};

/// Degree of the extrapolating polynomial.
pub(crate) const ORDER: usize = 5;
/// Lowest degree a start is extrapolated with: a straight line from the
/// last two solutions is no better than a chord step from the last one.
const LOWEST_ORDER: usize = 1;
/// Solutions it passes through.
const POINTS: usize = ORDER + 1;
/// Largest mismatch between the new input and the one the polynomial
/// through the last inputs gives, relative to the input step, for which
/// the path counts as equally spaced.
const UNIFORM: f64 = 1e-3;

/// One solution on the path: its inputs and its configuration (the
/// answer taken one chord step on, as the module says).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Entry {
    pub target: Target,
    pub x: Unknowns,
}

/// The last [`ORDER`]` + 1` solutions on one rod grid, kept in a ring (a
/// solve overwrites the oldest in place). Serialized as the grid and the
/// solutions, newest first.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(try_from = "Saved", into = "Saved")]
pub(crate) struct History {
    ring: Vec<Entry>,
    /// Index of the newest entry in `ring`.
    newest: usize,
    /// Rod steps of the grid the solutions were solved on.
    steps: u32,
}

/// Two histories are equal where they hold the same solutions in the same
/// order on the same grid, wherever their rings start.
impl PartialEq for History {
    fn eq(&self, other: &Self) -> bool {
        let n = self.ring.len();
        self.steps == other.steps
            && n == other.ring.len()
            && (0..n).all(|j| self.get(j) == other.get(j))
    }
}

/// [`History`] as plain data: the rod grid and the solutions, newest first.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Saved {
    steps: u32,
    newest_first: Vec<Entry>,
}

/// A saved history with more solutions than [`ORDER`]` + 1`.
#[derive(Debug, thiserror::Error)]
#[error("a solution history of {0} points, more than {POINTS}")]
pub(crate) struct TooLong(usize);

impl TryFrom<Saved> for History {
    type Error = TooLong;
    fn try_from(saved: Saved) -> Result<Self, TooLong> {
        if saved.newest_first.len() > POINTS {
            return Err(TooLong(saved.newest_first.len()));
        }
        let mut h = History::default();
        for e in saved.newest_first.iter().rev() {
            h.push(*e, saved.steps);
        }
        Ok(h)
    }
}

impl From<History> for Saved {
    fn from(h: History) -> Self {
        Saved {
            steps: h.steps,
            newest_first: (0..h.ring.len()).map(|j| *h.get(j)).collect(),
        }
    }
}

/// Weight of the solution `j` solves back (0: the newest) in the
/// extrapolation by the polynomial of degree `degree`:
/// `(−1)^j C(degree + 1, j + 1)`.
fn weight(j: usize, degree: usize) -> f64 {
    let k = j + 1;
    let binomial = (0..k).fold(1.0, |c, i| c * (degree + 1 - i) as f64 / (i + 1) as f64);
    if j.is_multiple_of(2) {
        binomial
    } else {
        -binomial
    }
}

impl History {
    /// The solution `j` solves back (0: the newest); `j` < the length.
    fn get(&self, j: usize) -> &Entry {
        let n = self.ring.len();
        &self.ring[(self.newest + n - j) % n]
    }

    /// Forget every solution.
    pub fn clear(&mut self) {
        self.ring.clear();
        self.newest = 0;
    }

    /// Add the newest solution, solved on a grid of `steps`: a solution of
    /// another grid starts the history afresh, unless the history was
    /// carried over to that grid first ([`History::carry_to`]).
    pub fn push(&mut self, entry: Entry, steps: u32) {
        if steps != self.steps {
            self.clear();
            self.steps = steps;
        }
        if self.ring.len() < POINTS {
            self.ring.push(entry);
            self.newest = self.ring.len() - 1;
        } else {
            self.newest = (self.newest + 1) % POINTS;
            self.ring[self.newest] = entry;
        }
    }

    /// The start for `target` that the last solutions extrapolate to, with
    /// `target`'s inputs put in: by the polynomial of the highest degree,
    /// from [`ORDER`] down to [`LOWEST_ORDER`], through solutions whose
    /// inputs and `target`'s are equally spaced along a smooth path
    /// ([`UNIFORM`]); after a turn of the path, the points since. None where
    /// there is no such degree (too few solutions, a path that is not
    /// equally spaced) or the inputs do not change. On another grid than
    /// the history's, the start is off by the grids' discretisation
    /// difference, which the next [`History::carry_to`] takes up.
    pub fn start(&self, sys: &System, target: &Target) -> Option<Unknowns> {
        let top = self.ring.len().checked_sub(1)?.min(ORDER);
        if top < LOWEST_ORDER {
            return None;
        }
        let base = self.get(0);
        let step = target.offset_from(&base.target);
        let size = step.norm();
        if size.is_nan() || size <= 0.0 {
            return None;
        }
        let inputs: [InputOffset; POINTS] = std::array::from_fn(|j| match j {
            1.. if j <= top => self.get(j).target.offset_from(&base.target),
            _ => InputOffset::zeros(),
        });
        let uniform = |degree: usize| {
            let predicted: InputOffset = (1..=degree).map(|j| inputs[j] * weight(j, degree)).sum();
            (predicted - step).norm() <= UNIFORM * size
        };
        let degree = (LOWEST_ORDER..=top).rev().find(|&d| uniform(d))?;
        let dx: Vec42 = (1..=degree)
            .map(|j| sys.delta(&base.x, &self.get(j).x) * weight(j, degree))
            .sum();
        dx.iter()
            .all(|v| v.is_finite())
            .then(|| target.apply_to(&sys.apply(&base.x, &dx, 1.0)))
    }

    /// Carry the history over to the grid of `steps`, on which `entry` was
    /// solved, before it is pushed: where that is another grid, every
    /// solution is moved by the difference between `entry` and their
    /// extrapolation to its inputs ([`History::start`]), the two grids'
    /// discretisation difference there. That difference changes along the
    /// path by far less from one solution to the next than the solutions
    /// do, so the solutions moved extrapolate on the new grid to within its
    /// change over a few steps, where a history restarted there would take
    /// its first starts from a line, a parabola, and so on. A history that
    /// does not extrapolate to `entry` is cleared.
    pub fn carry_to(&mut self, sys: &System, entry: &Entry, steps: u32) {
        if steps == self.steps || self.ring.is_empty() {
            return;
        }
        match self.start(sys, &entry.target) {
            Some(old) => {
                let shift = sys.delta(&old, &entry.x);
                for e in &mut self.ring {
                    e.x = sys.apply(&e.x, &shift, 1.0);
                }
                self.steps = steps;
            }
            None => self.clear(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot, RobotParams, Wrench};
    use crate::rod::Rods;
    use crate::solver::system::Mode;
    use nalgebra::Vector3;

    fn pose(k: f64) -> Pose {
        Pose::from_rpy(
            Vector3::new(0.01 * k, 0.002 * k * k, 0.45),
            Vector3::zeros(),
        )
    }

    /// Unknowns whose every leg variable is the polynomial `poly` of the
    /// path parameter `k`.
    fn along(k: f64, poly: impl Fn(f64) -> f64) -> Unknowns {
        let mut x = Unknowns {
            legs: Default::default(),
            pose: pose(k),
        };
        for lv in &mut x.legs {
            lv.n0 = Vector3::new(poly(k), -poly(k), 0.5 * poly(k));
            lv.mz = poly(k);
            lv.q1 = poly(k);
            lv.q2 = 2.0 * poly(k);
            lv.q3 = -poly(k);
        }
        x
    }

    struct Setup {
        robot: Robot,
        rod: Rods,
    }

    impl Setup {
        fn new() -> Self {
            let robot = Robot::new(RobotParams::default()).expect("default robot");
            let rod = Rods::of_robot(&robot);
            Self { robot, rod }
        }
        fn system(&self) -> System<'_> {
            System {
                robot: &self.robot,
                rod: &self.rod,
                jacobian_rod: &self.rod,
                mode: Mode::Inverse,
                wrench: Wrench::default(),
            }
        }
    }

    fn history(ks: impl Iterator<Item = f64>, poly: &dyn Fn(f64) -> f64) -> History {
        let mut h = History::default();
        for k in ks {
            let target = Target::inverse(pose(k), Wrench::default());
            h.push(
                Entry {
                    target,
                    x: along(k, poly),
                },
                4,
            );
        }
        h
    }

    #[test]
    fn the_weights_reproduce_polynomials_up_to_the_order() {
        for degree in 1..=ORDER {
            let at_next = |power: usize| -> f64 {
                (0..=degree)
                    .map(|j| weight(j, degree) * (-(j as f64)).powi(power as i32))
                    .sum()
            };
            for power in 0..=degree {
                let next = at_next(power);
                assert!((next - 1.0).abs() < 1e-12, "x^{power} by {degree}: {next}");
            }
            let beyond = at_next(degree + 1);
            assert!((beyond - 1.0).abs() > 1.0, "x^{} by {degree}", degree + 1);
        }
    }

    #[test]
    fn an_equally_spaced_path_extrapolates_a_quartic_exactly() {
        let s = Setup::new();
        let sys = s.system();
        let quartic = |k: f64| 0.1 + 0.02 * k - 0.003 * k * k + 1e-4 * k.powi(4);
        let h = history((0..7).map(f64::from), &quartic);
        let target = Target::inverse(pose(7.0), Wrench::default());
        let x = h.start(&sys, &target).expect("a start");
        let want = along(7.0, quartic);
        let off = sys.delta(&want, &x).amax();
        assert!(off < 1e-12, "off by {off:e}");
        assert_eq!(x.pose, target.pose);
    }

    #[test]
    fn unequal_steps_or_too_few_points_give_no_start() {
        let s = Setup::new();
        let sys = s.system();
        let line = |k: f64| 0.1 * k;
        let h = history((0..POINTS).map(|k| k as f64), &line);
        let next = |k: f64| Target::inverse(pose(k), Wrench::default());
        let end = POINTS as f64;
        assert!(h.start(&sys, &next(end)).is_some());
        assert!(h.start(&sys, &next(end + 0.1)).is_none(), "a longer step");
        assert!(h.start(&sys, &next(end - 1.0)).is_none(), "no step");
        let short = history((0..LOWEST_ORDER).map(|k| k as f64), &line);
        let after = LOWEST_ORDER as f64;
        assert!(short.start(&sys, &next(after)).is_none(), "too few points");
        let loaded = Target::inverse(pose(5.0), Wrench::new(Vector3::x(), Vector3::zeros()));
        assert!(h.start(&sys, &loaded).is_none(), "a load step");
    }

    /// A history of one grid carried over to another by an entry of it:
    /// where the grids' solutions differ by a constant, the next start is
    /// that of the new grid's solutions; where the difference changes
    /// along the path, it is off by the difference's change over a step.
    #[test]
    fn a_history_carried_to_another_grid_is_off_by_the_change_of_the_grids_difference() {
        let s = Setup::new();
        let sys = s.system();
        let quartic = |k: f64| 0.1 + 0.02 * k - 0.003 * k * k + 1e-4 * k.powi(4);
        let target = |k: f64| Target::inverse(pose(k), Wrench::default());
        for slope in [0.0, 1e-6] {
            let fine = |k: f64| quartic(k) + 1e-4 + slope * k;
            let mut h = history((0..7).map(f64::from), &quartic);
            let entry = Entry {
                target: target(7.0),
                x: along(7.0, fine),
            };
            h.carry_to(&sys, &entry, 8);
            h.push(entry, 8);
            let x = h.start(&sys, &target(8.0)).expect("a start");
            let off = sys.delta(&along(8.0, fine), &x).amax();
            // The largest leg variable is 2 × the polynomial (`q2`).
            let change = 2.0 * slope;
            assert!(
                (off - change).abs() <= 1e-12 + 1e-3 * change,
                "slope {slope:e}: off by {off:e}, the change over a step {change:e}"
            );
        }
        let mut turned = history((0..7).map(f64::from), &quartic);
        let back = Entry {
            target: target(5.0),
            x: along(5.0, quartic),
        };
        turned.carry_to(&sys, &back, 8);
        assert!(
            turned.ring.is_empty(),
            "a history that does not extrapolate"
        );
    }

    #[test]
    fn the_ring_keeps_the_newest_points_and_round_trips() {
        let line = |k: f64| 0.1 * k;
        let h = history((0..9).map(f64::from), &line);
        assert_eq!(h.ring.len(), POINTS);
        for j in 0..POINTS {
            assert_eq!(h.get(j).x, along(8.0 - j as f64, line), "point {j}");
        }
        let saved = Saved::from(h.clone());
        assert_eq!(History::try_from(saved).expect("round trip"), h);
        let mut long = Saved::from(h);
        long.newest_first.push(long.newest_first[0]);
        assert!(History::try_from(long).is_err());
    }
}
