//! A predictor for the first step of a warm Newton solve along a path.
//!
//! A warm solve starts at the last answer with the new inputs. Its first
//! chord step `s = −H⁻¹ r` is the solution path's tangent over the input
//! step, and it misses the next answer by `m`, of second order in the step:
//! the path's curvature and the lag of `H`. Along a path whose steps change
//! slowly the miss changes slowly too, so the next one is predicted from
//! the last three: extrapolated quadratically along the path (linearly
//! from two, or where the second difference of the misses exceeds their
//! first, the path not being smooth on the scale of three steps), and
//! scaled with the square of the step. The first step then takes `s` plus
//! the predicted miss.
//!
//! The step's size relative to the last one, `σ`, is the projection of
//! `s` on the last first step. Without a last step in nearly the same
//! direction (a turn, a jump, a reversal, a new start) there is no
//! prediction, and the first step is the chord step alone.

use serde::{Deserialize, Serialize};

use super::system::Vec42;

/// The first chord step of a warm solve and what it missed (both in the
/// coordinates of a Newton step, [`super::system::System::delta`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Miss {
    /// The first chord step `s`.
    pub step: Vec42,
    /// The answer less the point that `s` reached.
    pub miss: Vec42,
    /// The miss of the solve before, scaled to this one's step (`σ²` times
    /// it), where that solve stepped in nearly the same direction.
    pub before: Option<Vec42>,
    /// The miss of the solve before that, scaled to this one's step in
    /// the same way, where the three solves stepped in nearly the same
    /// direction.
    #[serde(default)]
    pub earlier: Option<Vec42>,
    /// The contraction of the residual (max-norm) across a chord step after
    /// the first one, at most 1: what the next solve expects after its
    /// predicted step.
    pub contraction: f64,
}

/// A step this much shorter or longer than the last one (`σ` out of
/// `[1/SCALE_LIMIT, SCALE_LIMIT]`) gets no prediction.
const SCALE_LIMIT: f64 = 2.0;
/// The part of a step off the line of the last step (2-norm, relative)
/// beyond which it gets no prediction.
const OFF_LINE_LIMIT: f64 = 0.1;
/// A predicted miss larger than this fraction of the step (max-norm) is
/// not taken: the path is not smooth on the scale of the step.
const MISS_LIMIT: f64 = 0.25;

impl Miss {
    /// `σ`, the length of `step` along this one's step, where `step` lies
    /// on its line and is of a comparable length.
    fn scale(&self, step: &Vec42) -> Option<f64> {
        let (mut dot, mut last, mut this) = (0.0, 0.0, 0.0);
        for (a, b) in step.iter().zip(self.step.iter()) {
            dot += a * b;
            last += b * b;
            this += a * a;
        }
        let sigma = dot / last;
        // `|step − σ self.step|²`, from the three products in one pass.
        let off = this - sigma * dot;
        let along = sigma.is_finite()
            && (1.0 / SCALE_LIMIT..=SCALE_LIMIT).contains(&sigma)
            && off <= OFF_LINE_LIMIT * OFF_LINE_LIMIT * this;
        along.then_some(sigma)
    }

    /// The miss predicted for the first chord step `step` of the next
    /// solve, if it continues this one's direction.
    pub fn predict(&self, step: &Vec42) -> Option<Vec42> {
        let sigma = self.scale(step)?;
        // Newton's backward differences at the last three misses, one
        // step apart, evaluated `σ` steps on.
        let slope = self.before.map_or(Vec42::zeros(), |b| self.miss - b);
        let bend = self
            .before
            .zip(self.earlier)
            .map(|(b, e)| self.miss - b * 2.0 + e)
            .filter(|bend| bend.amax() <= slope.amax())
            .unwrap_or_else(Vec42::zeros);
        let along = slope * sigma + bend * (0.5 * sigma * (sigma + 1.0));
        let predicted = (self.miss + along) * (sigma * sigma);
        let small = predicted.amax() <= MISS_LIMIT * step.amax();
        (small && predicted.iter().all(|v| v.is_finite())).then_some(predicted)
    }

    /// The record of a solve whose first chord step `step` missed its
    /// answer by `miss`, and whose later chord steps contracted the
    /// residual by `contraction`, after the solve recorded in `last` (if
    /// any).
    pub fn after(last: Option<&Miss>, step: Vec42, miss: Vec42, contraction: f64) -> Self {
        let scaled = last.and_then(|l| {
            let sigma = l.scale(&step)?;
            let square = sigma * sigma;
            Some((l.miss * square, l.before.map(|b| b * square)))
        });
        Self {
            step,
            miss,
            before: scaled.map(|(b, _)| b),
            earlier: scaled.and_then(|(_, e)| e),
            contraction: if contraction.is_nan() {
                1.0
            } else {
                contraction.min(1.0)
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path `x(t)` of unknowns with curvature and a third derivative;
    /// a chord step from `x(t)` over `h` reaches `x(t) + h x'(t)`.
    fn path(t: f64) -> Vec42 {
        Vec42::from_fn(|i, _| {
            let a = 1.0 + i as f64 * 0.02;
            (a * t).sin() + 0.3 * (2.0 * a * t).cos()
        })
    }

    fn tangent(t: f64) -> Vec42 {
        let e = 1e-6;
        (path(t + e) - path(t - e)) / (2.0 * e)
    }

    /// The chord step over `[t, t + h]` and its miss.
    fn chord(t: f64, h: f64) -> (Vec42, Vec42) {
        let s = tangent(t) * h;
        (s, path(t + h) - path(t) - s)
    }

    /// The record after `n` solves along the path, of steps `h` from 0.
    fn records(n: usize, h: f64) -> Miss {
        let mut last = None;
        for k in 0..n {
            let (s, m) = chord(k as f64 * h, h);
            last = Some(Miss::after(last.as_ref(), s, m, 1e-4));
        }
        last.expect("n > 0")
    }

    #[test]
    fn the_prediction_removes_the_second_and_third_order_of_the_miss() {
        let h = 0.01;
        let (s1, m1) = chord(h, h);
        let (s2, m2) = chord(2.0 * h, h);
        let second = records(2, h);
        assert!(second.before.is_some());
        let predicted = second.predict(&s2).expect("a prediction");
        let left = (m2 - predicted).amax();
        // The miss is O(h²); what the prediction leaves is O(h⁴).
        assert!(m2.amax() > 1e-5, "miss {:e}", m2.amax());
        assert!(left < 1e-2 * m2.amax(), "left {left:e} of {:e}", m2.amax());
        // One record alone predicts to first order: O(h³).
        let alone = Miss::after(None, s1, m1, 1e-4)
            .predict(&s2)
            .expect("a prediction");
        let left1 = (m2 - alone).amax();
        assert!(left1 < 0.1 * m2.amax() && left1 > 10.0 * left, "{left1:e}");
    }

    #[test]
    fn three_records_predict_to_one_order_more() {
        let h = 0.01;
        let (s3, m3) = chord(3.0 * h, h);
        let three = records(3, h);
        assert!(three.earlier.is_some());
        let left = (m3 - three.predict(&s3).expect("a prediction")).amax();
        // Two records leave the miss's second difference, O(h⁴); three
        // leave its third, O(h⁵), and the O(h⁴) by which `σ`, a projection,
        // falls short of the ratio of the steps' lengths on a curved path.
        let two = Miss {
            earlier: None,
            ..three
        };
        let left2 = (m3 - two.predict(&s3).expect("a prediction")).amax();
        assert!(left < 0.5 * left2, "three {left:e}, two {left2:e}");
        assert_eq!(records(2, h).earlier, None);
    }

    #[test]
    fn a_bend_larger_than_the_slope_is_not_extrapolated() {
        let h = 0.01;
        let (s2, m2) = chord(2.0 * h, h);
        let two = records(2, h);
        let linear = two.predict(&s2).expect("a prediction");
        // A miss record that zigzags: its second difference exceeds its
        // first, and the prediction stays linear.
        let zigzag = Miss {
            earlier: Some(two.miss),
            ..two
        };
        assert_eq!(zigzag.predict(&s2), Some(linear));
        assert!((m2 - linear).amax() < 1e-2 * m2.amax());
    }

    #[test]
    fn a_step_at_another_scale_is_predicted_with_the_square_of_its_length() {
        let h = 0.01;
        let (s0, m0) = chord(0.0, h);
        let (s1, m1) = chord(h, 0.6 * h);
        let last = Miss::after(None, s0, m0, 1e-4);
        let predicted = last.predict(&s1).expect("a shorter step");
        assert!((m1 - predicted).amax() < 0.1 * m1.amax());
        // `after` scales the older miss to the newer step.
        let rec = Miss::after(Some(&last), s1, m1, 1e-4);
        let before = rec.before.expect("on the same line");
        assert!((before - m0 * 0.36).amax() < 5e-2 * m0.amax());
    }

    #[test]
    fn turns_reversals_and_jumps_get_no_prediction() {
        let h = 0.01;
        let (s0, m0) = chord(0.0, h);
        let last = Miss::after(None, s0, m0, 1e-4);
        assert!(last.predict(&(-s0)).is_none(), "reversal");
        assert!(last.predict(&(s0 * 3.0)).is_none(), "jump");
        assert!(last.predict(&(s0 * 0.3)).is_none(), "stop");
        let mut turned = s0;
        turned[0] += s0.norm();
        assert!(last.predict(&turned).is_none(), "turn");
        assert!(last.predict(&Vec42::zeros()).is_none(), "no step");
        let stale = Miss::after(None, s0, s0 * 0.5, 1e-4);
        assert!(stale.predict(&s0).is_none(), "a miss as large as the step");
        assert!(Miss::after(Some(&last), -s0, m0, 1e-4).before.is_none());
    }
}
