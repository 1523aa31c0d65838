//! Warm Newton solves on two grids (a defect correction): most residual
//! evaluations on half the rod grid, corrected by the grid defect of the
//! last solution, and only the last ones on the full grid.
//!
//! The residual `r_N` on the grid of `N` steps and `r_M` on `M = N/2`
//! steps differ by the grid defect `d(x) = r_N(x) − r_M(x)`, which changes
//! slowly with the configuration `x`. Along a path the defect at the next
//! solution is predicted from the last one and its change over the last
//! solve, in proportion to how far the first chord step moves the
//! unknowns along the last solve's move. With `r_M(x) + d` in place of
//! `r_N(x)`, a chord step integrates the rods on half the steps and
//! contracts as it would on the full grid, until the residual is as small
//! as the error of the predicted defect. The full grid then takes over,
//! and the answer meets the same tolerance on `r_N` as a solve on the full
//! grid alone ([`newton::solve`]).

use serde::{Deserialize, Serialize};

use super::accuracy;
use super::error::SolveError;
use super::newton::{self, Converged, Factored, Iterate};
use super::predictor::{Miss, Pattern, PERIOD};
use super::system::{System, Unknowns, Vec42};

/// The grid defect `r_N(x) − r_M(x)` at a converged configuration `x`
/// (residual units, see [`System`]), with its change over the last solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct GridDefect {
    /// Where it was taken.
    pub at: Unknowns,
    /// `r_N(at) − r_M(at)`.
    pub r: Vec42,
    /// `N`, the steps of the full grid.
    pub steps: u32,
    /// The change of the defect and of the unknowns over the last solve.
    pub slope: Option<Slope>,
}

/// Change of the defect `dd` over a change `dx` of the unknowns (in the
/// coordinates of a Newton step, [`System::delta`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Slope {
    pub dd: Vec42,
    pub dx: Vec42,
}

impl GridDefect {
    /// The defect at `x` from the residuals `fine` of the full grid and
    /// `coarse` of half of it.
    pub fn at_point(x: Unknowns, fine: &Vec42, coarse: &Vec42, steps: u32) -> Self {
        Self {
            at: x,
            r: fine - coarse,
            steps,
            slope: None,
        }
    }

    /// The defect predicted for a solve of `sys` from `start` whose first
    /// chord step is `step`: this one plus its slope times the projection
    /// of the move from [`GridDefect::at`] (to `start`, then the step) on
    /// the last solve's move.
    fn predicted(&self, sys: &System, start: &Unknowns, step: Option<Vec42>) -> Vec42 {
        let (Some(slope), Some(step)) = (self.slope, step) else {
            return self.r;
        };
        let moved = sys.delta(&self.at, start) + step;
        let along = moved.dot(&slope.dx) / slope.dx.norm_squared();
        match along.is_finite() {
            true => self.r + slope.dd * along.clamp(-2.0, 2.0),
            false => self.r,
        }
    }
}

/// What a warm solve learns along a path for the next one (kept in the
/// solver state as its two parts).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Track {
    /// The grid defect at the last answer.
    pub defect: Option<GridDefect>,
    /// The last solve's first chord step and its miss ([`super::predictor`]).
    pub miss: Option<Miss>,
}

/// A warm Newton solve from `start` on the full grid of `sys` and on half
/// of it, with the grid defect of a nearby solution in `track`, and the
/// first step predicted from the last solve's miss ([`super::predictor`]).
/// Without a defect of this grid (of at least 2 steps), on the full grid
/// alone ([`newton::solve`]). Returns the answer; `track` then holds the
/// defect there, with its slope, and the first step's miss (the miss is
/// `None`, and the defect the old one, where the coarse phase did not take
/// a step).
///
/// First chord steps with the residual `r_M(x) + d`, `d` the predicted
/// defect, until the residual predicted after the next step (the last
/// step's contraction times the residual) is below a tenth of the
/// tolerance; that step is evaluated on the full grid, and the iteration
/// goes on there until `r_N` meets the tolerance. The defect at the answer
/// is `d + r_N` of the first full-grid point, exact to the chord step's
/// contraction times its residual: the point lies one chord step past the
/// last coarse one, where `r_M + d` was known. Where the coarse phase
/// fails, or its first full-grid point is no better than `start`, the full
/// grid starts again from `start`.
pub(crate) fn solve(
    sys: &System,
    track: &mut Track,
    start: Iterate,
    tol: f64,
    max_iter: u32,
    h: &mut Option<Factored>,
) -> Result<Converged, SolveError> {
    let last_miss = track.miss.take();
    let full = |h: &mut Option<Factored>| newton::solve(sys, start, tol, max_iter, h);
    let steps = sys.rod.steps();
    let Some(defect) = track.defect.filter(|d| d.steps == steps && steps >= 2) else {
        return full(h);
    };
    if start.r.amax() <= tol {
        return full(h);
    }
    let half = sys.rod.with_steps(defect.steps / 2);
    let coarse_sys = System { rod: &half, ..*sys };
    let step = h.as_ref().and_then(|hm| hm.solve(&(-start.r)));
    // Only an extrapolated matrix misses by what the path's curvature
    // sets: a kept one's miss changes with its age.
    let extrapolated = h.as_ref().is_some_and(|hm| hm.origin.path.is_some());
    let pattern = match h.as_ref().and_then(|hm| hm.origin.spacing()) {
        Some(PERIOD) => Pattern::Periodic,
        _ => Pattern::Smooth,
    };
    let predicted = step
        .filter(|_| extrapolated)
        .zip(last_miss.as_ref())
        .and_then(|(s, m)| m.predict(&s, pattern).map(|p| (s + p, m.contraction)));
    let d = defect.predicted(sys, &start.x, predicted.map(|(p, _)| p).or(step));
    let coarse = |x| {
        let mut it = Iterate::at(&coarse_sys, x);
        it.r += d;
        it
    };
    let pre = newton::iterate(
        sys,
        &coarse,
        start,
        COARSE_PHASE_END * tol,
        max_iter.saturating_sub(1),
        h,
        true,
        predicted,
    );
    let Ok(pre) = pre else {
        return full(h);
    };
    let Some(dx) = h.as_ref().and_then(|hm| hm.solve(&(-pre.point.r))) else {
        return full(h);
    };
    let first = Iterate::at(sys, sys.apply(&pre.point.x, &dx, 1.0));
    if !first.r.amax().is_finite() || first.r.norm() >= start.r.norm() {
        return full(h);
    }
    let used = pre.iterations + 1;
    let end = newton::solve(sys, first, tol, max_iter.saturating_sub(used), h)?;
    // Only a coarse step tells the defect: at `start`, `r_M + d` was not
    // evaluated.
    if pre.iterations > 0 {
        let r = d + first.r;
        track.defect = Some(GridDefect {
            at: end.point.x,
            r,
            steps: defect.steps,
            slope: Some(Slope {
                dd: r - defect.r,
                dx: sys.delta(&defect.at, &end.point.x),
            }),
        });
        // The full-grid step's contraction also holds the error of the
        // predicted defect: it bounds the chord contraction from above. A
        // coarse chord step measures it; without one, the last measure
        // stands while the full grid's first point meets the tolerance.
        let full_step = first.r.amax() / pre.point.r.amax();
        let kept = last_miss
            .as_ref()
            .filter(|_| end.iterations == 0)
            .map(|m| m.contraction);
        let contraction = pre
            .contraction
            .or(kept)
            .map_or(full_step, |c| c.min(full_step));
        track.miss = step.filter(|_| extrapolated).map(|s| {
            let reached = sys.apply(&start.x, &s, 1.0);
            let miss = sys.delta(&reached, &end.point.x);
            Miss::after(last_miss.as_ref(), s, miss, contraction)
        });
    }
    Ok(Converged {
        iterations: end.iterations + used,
        ..end
    })
}

/// Whether the warm solve after the answer `x` of `sys` is a two-grid one:
/// where no step of half the grid spans more than [`TWO_GRID_BENDING`] on
/// any rod ([`accuracy::bending_per_step`]).
pub(crate) fn serves(sys: &System, x: &Unknowns) -> bool {
    accuracy::half_grid_within(sys, x, TWO_GRID_BENDING)
}

/// Most bending (rad) a step of half the grid spans where a warm solve
/// takes its first steps there. The grid defect must be predicted to a
/// tenth of the tolerance, and its error grows fast with the bending a
/// step spans: along the paper's helix PACOMA's half grid spans about
/// 1.0 rad (1.4 rad under 5 N), and a two-grid solve takes 2.0 iterations,
/// one of them on half the grid; along Till's zigzag the continuum
/// Stewart–Gough's half grid of 4 steps spans 1.7 to 8.4 rad, and a
/// two-grid solve takes 3 to 7, two of them on the full grid.
const TWO_GRID_BENDING: f64 = 1.5;

/// The coarse phase ends where the residual predicted after its next step
/// is below this fraction of the tolerance: that step's full-grid residual
/// is then the error of the predicted defect plus about this much.
const COARSE_PHASE_END: f64 = 0.1;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Pose, Robot, RobotParams, Wrench};
    use crate::rod::Rods;
    use crate::solver::guess;
    use crate::solver::system::Mode;
    use crate::solver::target::Target;
    use nalgebra::Vector3;

    struct Setup {
        robot: Robot,
        rod: Rods,
        jacobian_rod: Rods,
    }

    impl Setup {
        fn new() -> Self {
            let robot = Robot::new(RobotParams::default()).expect("default robot");
            let rod = Rods::of_robot(&robot);
            Self {
                jacobian_rod: rod.with_steps(1),
                rod,
                robot,
            }
        }

        fn system(&self, mode: Mode) -> System<'_> {
            System {
                robot: &self.robot,
                rod: &self.rod,
                jacobian_rod: &self.jacobian_rod,
                mode,
                wrench: Wrench::new(Vector3::new(0.5, -0.3, -2.0), Vector3::zeros()),
            }
        }

        /// A cold solve of `sys` at `pose(0)`, and its Newton matrix.
        fn cold(&self, sys: &System) -> (Converged, Option<Factored>) {
            let tol = self.robot.settings().tolerance;
            let x0 = guess::at_pose(&self.robot, &pose(0), &sys.wrench).expect("rigid guess");
            let mut h = None;
            let c = newton::solve(sys, Iterate::at(sys, x0), tol, 50, &mut h).expect("cold");
            (c, h)
        }

        /// The true defect at `x`.
        fn defect(&self, sys: &System, x: &Unknowns) -> Vec42 {
            let half = self.rod.with_steps(self.rod.steps() / 2);
            sys.residual(x) - System { rod: &half, ..*sys }.residual(x)
        }
    }

    fn pose(k: u32) -> Pose {
        let s = f64::from(k) * 0.003;
        Pose::from_rpy(
            Vector3::new(0.1 + s, 0.05 - 0.5 * s, 0.45),
            Vector3::zeros(),
        )
    }

    /// The start of a warm solve from `from` towards the pose `p`.
    fn start(sys: &System, from: &Iterate, p: Pose) -> Iterate {
        let x = Target::inverse(p, sys.wrench).apply_to(&from.x);
        Iterate {
            r: sys.residual_from_tips(&x, &from.tips),
            x,
            tips: from.tips,
        }
    }

    #[test]
    fn delta_inverts_apply() {
        let s = Setup::new();
        for mode in [Mode::Inverse, Mode::Forward] {
            let sys = s.system(mode);
            let x = guess::at_pose(&s.robot, &pose(0), &sys.wrench).expect("rigid guess");
            let dx = Vec42::from_fn(|i, _| 1e-3 * (i as f64 - 20.0));
            let y = sys.apply(&x, &dx, 1.0);
            let back = sys.delta(&x, &y);
            assert!(
                (back - dx).amax() < 1e-12,
                "{mode:?}: {:e}",
                (back - dx).amax()
            );
        }
    }

    #[test]
    fn a_two_grid_walk_meets_the_full_grid_tolerance_and_tracks_the_defect() {
        let s = Setup::new();
        let sys = s.system(Mode::Inverse);
        let tol = s.robot.settings().tolerance;
        let (first, h) = s.cold(&sys);
        let mut point = first.point;
        let mut track = Track {
            defect: Some(GridDefect::at_point(
                point.x,
                &s.defect(&sys, &point.x),
                &Vec42::zeros(),
                4,
            )),
            miss: None,
        };
        for k in 1..=4 {
            let from = start(&sys, &point, pose(k));
            let defect = track.defect.expect("a defect");
            let two =
                solve(&sys, &mut track, from, tol, 8, &mut h.clone()).expect("two-grid solve");
            let plain = newton::solve(&sys, from, tol, 8, &mut h.clone()).expect("plain solve");
            let full = sys.residual(&two.point.x).amax();
            assert!(full <= tol, "step {k}: full-grid residual {full:e}");
            let dq = common_q_diff(&two.point.x, &plain.point.x);
            assert!(
                dq <= 1e-9,
                "step {k}: motor angles {dq:e} from the plain solve"
            );
            let updated = track.defect.expect("a defect");
            assert_ne!(updated, defect, "step {k}: the coarse phase took a step");
            // The defect moves by more than 1e-10 a step; the update
            // follows it to the chord step's error.
            let truth = s.defect(&sys, &two.point.x);
            let stale = (defect.r - truth).amax();
            let off = (updated.r - truth).amax();
            assert!(
                off <= 2e-11 && stale >= 1e-10,
                "step {k}: defect off by {off:e}, the last one by {stale:e}"
            );
            assert!(updated.slope.is_some());
            point = two.point;
        }
    }

    #[test]
    fn a_wrong_defect_still_gives_a_full_grid_answer() {
        let s = Setup::new();
        let sys = s.system(Mode::Inverse);
        let tol = s.robot.settings().tolerance;
        let (first, mut h) = s.cold(&sys);
        let wrong = Vec42::from_element(1e-4);
        let mut track = Track {
            defect: Some(GridDefect::at_point(
                first.point.x,
                &wrong,
                &Vec42::zeros(),
                4,
            )),
            miss: None,
        };
        let two = solve(
            &sys,
            &mut track,
            start(&sys, &first.point, pose(1)),
            tol,
            50,
            &mut h,
        )
        .expect("two-grid solve");
        assert!(sys.residual(&two.point.x).amax() <= tol);
    }

    /// Largest difference of the motor angles of `a` and `b` (rad).
    fn common_q_diff(a: &Unknowns, b: &Unknowns) -> f64 {
        a.motor_angles()
            .iter()
            .zip(b.motor_angles())
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, |m, d| if d.is_nan() || d > m { d } else { m })
    }
}
