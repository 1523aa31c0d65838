//! A predictor for the first step of a warm Newton solve along a path.
//!
//! A warm solve starts at the last answer with the new inputs. Its first
//! chord step `s = −H⁻¹ r` is the solution path's tangent over the input
//! step, and it misses the next answer by `m`, of second order in the step:
//! the path's curvature and the lag of `H`. Along a path whose steps change
//! slowly the miss changes slowly too, so the next one is predicted from
//! the last ones ([`Pattern`]), scaled with the square of the step. The
//! first step then takes `s` plus the predicted miss.
//!
//! - Where every solve's matrix is made the same way ([`Pattern::Smooth`]),
//!   the miss is extrapolated quadratically from the last three (linearly
//!   from two, or where the second difference of the misses exceeds their
//!   first, the path not being smooth on the scale of three steps).
//! - Where the matrix's sensitivities are taken at every [`PERIOD`]th
//!   solve ([`Pattern::Periodic`]), its lag, and with it the miss, repeats
//!   with that period: the miss is a smooth part plus one of period
//!   [`PERIOD`], each changing slowly. The last `2 PERIOD + 1` misses
//!   determine both, the smooth part to second order and the periodic one
//!   to first ([`PERIODIC_WEIGHTS`]); without them, the smooth
//!   extrapolation stands in.
//!
//! The step's size relative to the last one, `σ`, is the projection of
//! `s` on the last first step. Without a last step in nearly the same
//! direction (a turn, a jump, a reversal, a new start) there is no
//! prediction, and the first step is the chord step alone.

use serde::{Deserialize, Serialize};

use super::system::Vec42;

/// The period of the misses' periodic part in [`Pattern::Periodic`]: the
/// solves between two that take the Newton matrix's sensitivities without
/// the stability test.
pub(crate) const PERIOD: u32 = 3;

/// Misses of the solves before the last one that a record keeps: what the
/// periodic prediction needs besides the last.
const KEPT: usize = 2 * PERIOD as usize;

/// Most coefficients of an [`annihilator`].
const MAX_COEFFICIENTS: usize = 32;

/// The coefficients `c_0, c_1, …` (of `E⁰, E¹, …`) of the polynomial
/// `(E − 1)³ (1 + E + ⋯ + E^(period−1))²` in the shift `E` (`E m_k =
/// m_(k+1)`), of degree `2 period + 1`: it annihilates every sequence that is
/// a quadratic plus one of period `period` times a linear term (the first
/// factor the quadratic, the second squared the periodic part of a linearly
/// changing size).
pub(crate) const fn annihilator(period: usize) -> [i64; MAX_COEFFICIENTS] {
    let mut c = [0i64; MAX_COEFFICIENTS];
    c[0] = 1;
    let mut degree = 0;
    let mut f = 0;
    while f < 5 {
        // Three factors (E − 1), then two of the sum.
        let width = if f < 3 { 2 } else { period };
        let mut next = [0i64; MAX_COEFFICIENTS];
        let mut j = 0;
        while j < degree + width {
            let mut i = 0;
            while i < width && i <= j {
                let factor = if f < 3 && i == 0 { -1 } else { 1 };
                next[j] += factor * c[j - i];
                i += 1;
            }
            j += 1;
        }
        c = next;
        degree += width - 1;
        f += 1;
    }
    c
}

/// The weights `w_k` of the periodic prediction `m_(n+1) = Σ w_k m_(n−k)`,
/// `k = 0 … 2 PERIOD`, from the last `2 PERIOD + 1` misses: the zero of the
/// [`annihilator`] of [`PERIOD`] (`w_k = −c_(2 PERIOD − k)`, its leading
/// coefficient being 1).
pub(crate) const PERIODIC_WEIGHTS: [f64; KEPT + 1] = {
    let c = annihilator(PERIOD as usize);
    let mut w = [0.0; KEPT + 1];
    let mut k = 0;
    while k <= KEPT {
        w[k] = -(c[KEPT - k] as f64);
        k += 1;
    }
    w
};

/// The first chord step of a warm solve and what it missed (both in the
/// coordinates of a Newton step, [`super::system::System::delta`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Miss {
    /// The first chord step `s`.
    pub step: Vec42,
    /// The answer less the point that `s` reached.
    pub miss: Vec42,
    /// The misses of the solves before, newest first, each scaled to this
    /// one's step (`σ²` times it), back to the first solve that did not
    /// step in nearly the same direction as the one after it (none from
    /// there on).
    pub before: [Option<Vec42>; KEPT],
    /// The contraction of the residual (max-norm) across a chord step after
    /// the first one, at most 1: what the next solve expects after its
    /// predicted step.
    pub contraction: f64,
}

/// How the misses of successive solves change, by how their Newton
/// matrices are made (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pattern {
    /// Every solve's matrix is made the same way: the misses change
    /// smoothly.
    Smooth,
    /// The matrices' sensitivities are taken at every [`PERIOD`]th solve:
    /// the misses repeat with that period about a smooth part.
    Periodic,
}

/// A step this much shorter or longer than the last one (`σ` out of
/// `[1/SCALE_LIMIT, SCALE_LIMIT]`) gets no prediction.
const SCALE_LIMIT: f64 = 2.0;
/// The periodic part is extrapolated solve by solve, which holds for steps
/// of about the same length: a step this much shorter or longer than the
/// last one gets the smooth extrapolation.
const EQUAL_STEPS: f64 = 1.25;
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
    /// solve, if it continues this one's direction, for misses that change
    /// as `pattern` says.
    pub fn predict(&self, step: &Vec42, pattern: Pattern) -> Option<Vec42> {
        let sigma = self.scale(step)?;
        let equal = (1.0 / EQUAL_STEPS..=EQUAL_STEPS).contains(&sigma);
        let at_unit_steps = match pattern {
            Pattern::Periodic if equal => self.periodic(),
            _ => None,
        };
        let predicted = at_unit_steps.unwrap_or_else(|| self.smooth(sigma)) * (sigma * sigma);
        let small = predicted.amax() <= MISS_LIMIT * step.amax();
        (small && predicted.iter().all(|v| v.is_finite())).then_some(predicted)
    }

    /// The next miss at this one's scale, one step on, from this one and
    /// the [`KEPT`] before it by the [`PERIODIC_WEIGHTS`] (zero weights
    /// skipped); None without all of them.
    fn periodic(&self) -> Option<Vec42> {
        let mut next = self.miss * PERIODIC_WEIGHTS[0];
        for (b, &w) in self.before.iter().zip(&PERIODIC_WEIGHTS[1..]) {
            let b = (*b)?;
            if w != 0.0 {
                next += b * w;
            }
        }
        Some(next)
    }

    /// The next miss at this one's scale, `σ` steps on: Newton's backward
    /// differences at the last three misses, one step apart.
    fn smooth(&self, sigma: f64) -> Vec42 {
        let [before, earlier, ..] = self.before;
        let slope = before.map_or(Vec42::zeros(), |b| self.miss - b);
        let bend = before
            .zip(earlier)
            .map(|(b, e)| self.miss - b * 2.0 + e)
            .filter(|bend| bend.amax() <= slope.amax())
            .unwrap_or_else(Vec42::zeros);
        let along = slope * sigma + bend * (0.5 * sigma * (sigma + 1.0));
        self.miss + along
    }

    /// The record of a solve whose first chord step `step` missed its
    /// answer by `miss`, and whose later chord steps contracted the
    /// residual by `contraction`, after the solve recorded in `last` (if
    /// any).
    pub fn after(last: Option<&Miss>, step: Vec42, miss: Vec42, contraction: f64) -> Self {
        let mut before = [None; KEPT];
        if let Some((l, sigma)) = last.and_then(|l| Some((l, l.scale(&step)?))) {
            let square = sigma * sigma;
            before[0] = Some(l.miss * square);
            for (b, older) in before[1..].iter_mut().zip(&l.before) {
                *b = older.map(|m| m * square);
            }
        }
        Self {
            step,
            miss,
            before,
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
        assert!(second.before[0].is_some());
        let predicted = second.predict(&s2, Pattern::Smooth).expect("a prediction");
        let left = (m2 - predicted).amax();
        // The miss is O(h²); what the prediction leaves is O(h⁴).
        assert!(m2.amax() > 1e-5, "miss {:e}", m2.amax());
        assert!(left < 1e-2 * m2.amax(), "left {left:e} of {:e}", m2.amax());
        // One record alone predicts to first order: O(h³).
        let alone = Miss::after(None, s1, m1, 1e-4)
            .predict(&s2, Pattern::Smooth)
            .expect("a prediction");
        let left1 = (m2 - alone).amax();
        assert!(left1 < 0.1 * m2.amax() && left1 > 10.0 * left, "{left1:e}");
    }

    #[test]
    fn three_records_predict_to_one_order_more() {
        let h = 0.01;
        let (s3, m3) = chord(3.0 * h, h);
        let three = records(3, h);
        assert!(three.before[1].is_some());
        let left = (m3 - three.predict(&s3, Pattern::Smooth).expect("a prediction")).amax();
        // Two records leave the miss's second difference, O(h⁴); three
        // leave its third, O(h⁵), and the O(h⁴) by which `σ`, a projection,
        // falls short of the ratio of the steps' lengths on a curved path.
        let two = Miss {
            before: [three.before[0], None, None, None, None, None],
            ..three
        };
        let left2 = (m3 - two.predict(&s3, Pattern::Smooth).expect("a prediction")).amax();
        assert!(left < 0.5 * left2, "three {left:e}, two {left2:e}");
        assert_eq!(records(2, h).before[1], None);
    }

    /// The records after `n` solves along the path whose misses also carry
    /// a part of period three (of a slowly changing size), and the next
    /// solve's step and miss.
    fn periodic(n: usize, h: f64) -> (Miss, Vec42, Vec42) {
        let part = |k: usize| {
            let t = k as f64 * h;
            let phase = [1.0, -0.3, 0.6][k % 3];
            Vec42::from_fn(|i, _| phase * h * h * (0.5 + 0.2 * (t + 0.1 * i as f64).cos()))
        };
        let mut last = None;
        for k in 0..n {
            let (s, m) = chord(k as f64 * h, h);
            last = Some(Miss::after(last.as_ref(), s, m + part(k), 1e-4));
        }
        let (s, m) = chord(n as f64 * h, h);
        (last.expect("n > 0"), s, m + part(n))
    }

    #[test]
    fn a_part_of_period_three_is_predicted_from_seven_misses() {
        let h = 0.01;
        let (seven, s, m) = periodic(7, h);
        assert!(seven.before.iter().all(Option::is_some));
        let left = (m - seven.predict(&s, Pattern::Periodic).expect("a prediction")).amax();
        let smooth = (m - seven.predict(&s, Pattern::Smooth).expect("a prediction")).amax();
        // The periodic part is O(h²) as the miss; seven records leave the
        // third difference of the smooth part and the second of the
        // periodic one's size, O(h⁴).
        assert!(m.amax() > 1e-5, "miss {:e}", m.amax());
        assert!(left < 1e-2 * m.amax(), "left {left:e} of {:e}", m.amax());
        assert!(smooth > 30.0 * left, "smooth {smooth:e}, periodic {left:e}");
        // Misses without a periodic part are predicted as well.
        let (s7, m7) = chord(7.0 * h, h);
        let plain = records(7, h).predict(&s7, Pattern::Periodic);
        assert!((m7 - plain.expect("a prediction")).amax() < 1e-2 * m7.amax());
        // With fewer than seven records, or steps of unequal length, the
        // smooth extrapolation stands in.
        let (six, s6, _) = periodic(6, h);
        assert!(six.before[5].is_none());
        assert_eq!(
            six.predict(&s6, Pattern::Periodic),
            six.predict(&s6, Pattern::Smooth)
        );
        let longer = s * 1.4;
        assert_eq!(
            seven.predict(&longer, Pattern::Periodic),
            seven.predict(&longer, Pattern::Smooth)
        );
    }

    /// `Σ c_j x_j` over the window `x` of a sequence.
    fn apply(c: &[i64], x: &[f64]) -> f64 {
        c.iter().zip(x).map(|(&c, x)| c as f64 * x).sum()
    }

    #[test]
    fn the_annihilator_of_each_period_zeroes_its_sequences_and_no_other() {
        for period in 1..=5 {
            let c = annihilator(period);
            let n = 2 * period + 2;
            assert_eq!(c[n - 1], 1, "period {period}: monic of degree 2p + 1");
            assert!(c[n..].iter().all(|&x| x == 0));
            let phase = |k: usize| [0.7, -1.3, 0.4, 2.0, -0.6][k % period];
            let seq = |k: usize| {
                let t = k as f64;
                1.5 - 0.4 * t + 0.03 * t * t + phase(k) * (2.0 + 0.5 * t)
            };
            for start in 0..4 {
                let x: Vec<f64> = (start..start + n).map(seq).collect();
                let r = apply(&c[..n], &x);
                assert!(r.abs() < 1e-9, "period {period}: {r:e}");
            }
            // A cubic is not annihilated, nor a period-p part of quadratic
            // size: the prediction is exact for what it claims, no more.
            let cubic: Vec<f64> = (0..n).map(|k| (k as f64).powi(3)).collect();
            assert!(apply(&c[..n], &cubic).abs() > 1.0);
            if period > 1 {
                let growing: Vec<f64> = (0..n).map(|k| phase(k) * (k as f64).powi(2)).collect();
                assert!(apply(&c[..n], &growing).abs() > 1e-3, "period {period}");
            }
        }
    }

    #[test]
    fn the_periodic_weights_are_those_of_the_period() {
        let c = annihilator(PERIOD as usize);
        for (k, w) in PERIODIC_WEIGHTS.iter().enumerate() {
            assert_eq!(*w, -(c[KEPT - k] as f64));
        }
        assert_eq!(PERIODIC_WEIGHTS.len(), 2 * PERIOD as usize + 1);
    }

    #[test]
    fn a_bend_larger_than_the_slope_is_not_extrapolated() {
        let h = 0.01;
        let (s2, m2) = chord(2.0 * h, h);
        let two = records(2, h);
        let linear = two.predict(&s2, Pattern::Smooth).expect("a prediction");
        // A miss record that zigzags: its second difference exceeds its
        // first, and the prediction stays linear.
        let zigzag = Miss {
            before: [two.before[0], Some(two.miss), None, None, None, None],
            ..two
        };
        assert_eq!(zigzag.predict(&s2, Pattern::Smooth), Some(linear));
        assert!((m2 - linear).amax() < 1e-2 * m2.amax());
    }

    #[test]
    fn a_step_at_another_scale_is_predicted_with_the_square_of_its_length() {
        let h = 0.01;
        let (s0, m0) = chord(0.0, h);
        let (s1, m1) = chord(h, 0.6 * h);
        let last = Miss::after(None, s0, m0, 1e-4);
        let predicted = last.predict(&s1, Pattern::Smooth).expect("a shorter step");
        assert!((m1 - predicted).amax() < 0.1 * m1.amax());
        // `after` scales the older miss to the newer step.
        let rec = Miss::after(Some(&last), s1, m1, 1e-4);
        let before = rec.before[0].expect("on the same line");
        assert!((before - m0 * 0.36).amax() < 5e-2 * m0.amax());
    }

    #[test]
    fn turns_reversals_and_jumps_get_no_prediction() {
        let h = 0.01;
        let (s0, m0) = chord(0.0, h);
        let last = Miss::after(None, s0, m0, 1e-4);
        assert!(last.predict(&(-s0), Pattern::Smooth).is_none(), "reversal");
        assert!(last.predict(&(s0 * 3.0), Pattern::Smooth).is_none(), "jump");
        assert!(last.predict(&(s0 * 0.3), Pattern::Smooth).is_none(), "stop");
        let mut turned = s0;
        turned[0] += s0.norm();
        assert!(last.predict(&turned, Pattern::Smooth).is_none(), "turn");
        assert!(
            last.predict(&Vec42::zeros(), Pattern::Smooth).is_none(),
            "no step"
        );
        let stale = Miss::after(None, s0, s0 * 0.5, 1e-4);
        assert!(
            stale.predict(&s0, Pattern::Smooth).is_none(),
            "a miss as large as the step"
        );
        assert!(Miss::after(Some(&last), -s0, m0, 1e-4).before[0].is_none());
    }
}
