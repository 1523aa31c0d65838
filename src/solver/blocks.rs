//! The Newton matrix of either problem in blocks: per leg the inner block
//! `A_i`, the border block `B_i` and the balance block `C_i`, and the
//! balance-border block `D` (the structure `bordered.rs` factors), with
//! where those blocks sit in the 42×42 matrix.

use arrayvec::ArrayVec;
use nalgebra::{Matrix6, SMatrix, SVector, Vector6};

use super::leg::{MZ, N0X, Q1, Q2, Q3};
use crate::model::LEGS;

/// Rows and columns of the full matrix.
const SIZE: usize = 6 * LEGS + 6;

/// Leg variables that are inner unknowns, in block order.
pub(crate) const INNER: [usize; 6] = [N0X, N0X + 1, N0X + 2, MZ, Q2, Q3];

/// The blocks of a Newton matrix (see the module docs): `a[i]`, `b[i]`,
/// `c[i]` of leg i and `d`, with the columns of the inner unknowns in
/// [`INNER`] order and the border columns in the order of the platform
/// pose `(p_e, θ_e)` (forward) or the motor angles `q1` of legs 1–6
/// (inverse).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Blocks {
    pub a: [Matrix6<f64>; LEGS],
    pub b: [Matrix6<f64>; LEGS],
    pub c: [Matrix6<f64>; LEGS],
    pub d: Matrix6<f64>,
}

impl Blocks {
    /// All blocks zero.
    pub fn zeros() -> Self {
        Self {
            a: [Matrix6::zeros(); LEGS],
            b: [Matrix6::zeros(); LEGS],
            c: [Matrix6::zeros(); LEGS],
            d: Matrix6::zeros(),
        }
    }

    /// Overwrite these blocks with the ones extrapolated along a path to a
    /// solve from `points` (one to three): the blocks of earlier solutions,
    /// newest first, each with the number of solves it lies before that one
    /// (distinct). Each block is the Lagrange polynomial in the solve count
    /// through the points, at the solve: linear through two, quadratic
    /// through three, and one point's own blocks. For the blocks one and
    /// two solves back that is `2 B₁ − B₂`. Written in place: a returned
    /// value of this size is moved through a copy.
    pub fn extrapolate(&mut self, points: &[(&Blocks, u32)]) {
        let w = lagrange_weights(points);
        for i in 0..LEGS {
            self.a[i] = combined(points, &w, |b| &b.a[i]);
            self.b[i] = combined(points, &w, |b| &b.b[i]);
            self.c[i] = combined(points, &w, |b| &b.c[i]);
        }
        self.d = combined(points, &w, |b| &b.d);
    }

    /// `H v` for the matrix `H` of the blocks [`Blocks::extrapolate`] makes
    /// from `points`, with the columns `layout`, without forming them:
    /// `Σ w_k (H_k v)`.
    pub fn extrapolated_product(
        points: &[(&Blocks, u32)],
        layout: &Layout,
        v: &SVector<f64, SIZE>,
    ) -> SVector<f64, SIZE> {
        let w = lagrange_weights(points);
        points
            .iter()
            .zip(&w)
            .fold(SVector::zeros(), |sum, (&(b, _), &wk)| {
                sum + b.product(layout, v) * wk
            })
    }

    /// `H v` for the matrix `H` of these blocks with the columns `layout`.
    fn product(&self, layout: &Layout, v: &SVector<f64, SIZE>) -> SVector<f64, SIZE> {
        let border = Vector6::from_fn(|k, _| v[layout.border[k]]);
        let mut out = SVector::<f64, SIZE>::zeros();
        let mut balance = self.d * border;
        for i in 0..LEGS {
            let inner = Vector6::from_fn(|k, _| v[layout.inner[i][k]]);
            let rows = self.a[i] * inner + self.b[i] * border;
            out.fixed_rows_mut::<6>(6 * i).copy_from(&rows);
            balance += self.c[i] * inner;
        }
        out.fixed_rows_mut::<6>(6 * LEGS).copy_from(&balance);
        out
    }

    /// The 42×42 matrix of these blocks with the columns `layout` (zero
    /// outside the blocks).
    pub fn to_matrix(&self, layout: &Layout) -> SMatrix<f64, SIZE, SIZE> {
        let mut jac = SMatrix::zeros();
        for i in 0..LEGS {
            for r in 0..6 {
                for k in 0..6 {
                    jac[(6 * i + r, layout.inner[i][k])] = self.a[i][(r, k)];
                    jac[(6 * i + r, layout.border[k])] = self.b[i][(r, k)];
                    jac[(36 + r, layout.inner[i][k])] = self.c[i][(r, k)];
                }
            }
        }
        for r in 0..6 {
            for k in 0..6 {
                jac[(36 + r, layout.border[k])] = self.d[(r, k)];
            }
        }
        jac
    }
}

/// Where the blocks sit in the 42×42 matrix of one problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Columns of each leg's inner unknowns, in [`INNER`] order.
    pub inner: [[usize; 6]; LEGS],
    /// Columns of the border unknowns.
    pub border: [usize; 6],
}

impl Layout {
    /// The layout of a problem whose leg variable `var` of leg `leg` is
    /// in column `column(leg, var)` (None if it is not an unknown).
    pub fn of(column: impl Fn(usize, usize) -> Option<usize>) -> Option<Self> {
        let mut inner = [[0; 6]; LEGS];
        for (i, cols) in inner.iter_mut().enumerate() {
            for (k, &var) in INNER.iter().enumerate() {
                cols[k] = column(i, var)?;
            }
        }
        let border = match column(0, Q1) {
            Some(_) => {
                let mut b = [0; 6];
                for (i, slot) in b.iter_mut().enumerate() {
                    *slot = column(i, Q1)?;
                }
                b
            }
            None => std::array::from_fn(|k| 36 + k),
        };
        Some(Self { inner, border })
    }
}

/// The Lagrange weights of one to three `points` (distinct ages, in
/// solves before the one extrapolated to), at age 0.
fn lagrange_weights(points: &[(&Blocks, u32)]) -> ArrayVec<f64, 3> {
    assert!((1..=3).contains(&points.len()), "one to three points");
    let ages: ArrayVec<f64, 3> = points.iter().map(|&(_, a)| f64::from(a)).collect();
    let weight = |k: usize| {
        let others = ages.iter().enumerate().filter(|&(j, _)| j != k);
        others.map(|(_, aj)| aj / (aj - ages[k])).product::<f64>()
    };
    (0..points.len()).map(weight).collect()
}

/// `Σ w_k block(B_k)` over one to three `points`, summed newest first:
/// `2 B₁ − B₂` comes out bit for bit.
#[inline(always)]
fn combined(
    points: &[(&Blocks, u32)],
    w: &[f64],
    block: impl Fn(&Blocks) -> &Matrix6<f64>,
) -> Matrix6<f64> {
    let term = |k: usize| block(points[k].0) * w[k];
    match points.len() {
        1 => term(0),
        2 => term(0) + term(1),
        _ => term(0) + term(1) + term(2),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks whose entries are `f(t)` at solve count `t`, entry by entry
    /// shifted.
    fn at(t: f64, f: impl Fn(f64) -> f64) -> Blocks {
        let mut b = Blocks::zeros();
        let entry = |k: usize, r: usize, c: usize| f(t + 0.1 * (k * 36 + r * 6 + c) as f64);
        for i in 0..LEGS {
            b.a[i] = Matrix6::from_fn(|r, c| entry(3 * i, r, c));
            b.b[i] = Matrix6::from_fn(|r, c| entry(3 * i + 1, r, c));
            b.c[i] = Matrix6::from_fn(|r, c| entry(3 * i + 2, r, c));
        }
        b.d = Matrix6::from_fn(|r, c| entry(3 * LEGS, r, c));
        b
    }

    fn max_diff(x: &Blocks, y: &Blocks) -> f64 {
        let d = |p: &Matrix6<f64>, q: &Matrix6<f64>| (p - q).amax();
        (0..LEGS)
            .map(|i| {
                d(&x.a[i], &y.a[i])
                    .max(d(&x.b[i], &y.b[i]))
                    .max(d(&x.c[i], &y.c[i]))
            })
            .fold(d(&x.d, &y.d), f64::max)
    }

    #[test]
    fn extrapolation_is_exact_for_polynomials_of_its_order() {
        let line = |t: f64| 0.5 + 2.0 * t;
        let parabola = |t: f64| 1.0 - 0.3 * t + 0.7 * t * t;
        // Linear through the last two solves: `2 B₁ − B₂`, bit for bit.
        let (b1, b2) = (at(-1.0, line), at(-2.0, line));
        let mut two = Blocks::zeros();
        two.extrapolate(&[(&b1, 1), (&b2, 2)]);
        let mut by_hand = Blocks::zeros();
        for i in 0..LEGS {
            by_hand.a[i] = b1.a[i] * 2.0 - b2.a[i];
            by_hand.b[i] = b1.b[i] * 2.0 - b2.b[i];
            by_hand.c[i] = b1.c[i] * 2.0 - b2.c[i];
        }
        by_hand.d = b1.d * 2.0 - b2.d;
        assert_eq!(two, by_hand);
        assert!(max_diff(&two, &at(0.0, line)) < 1e-12);
        // Quadratic through points three solves apart, from one to three
        // solves on, and through the uneven points after a cold start.
        for ages in [[1, 4, 7], [2, 5, 8], [3, 6, 9], [1, 4, 5]] {
            let b: Vec<Blocks> = ages.iter().map(|&a| at(-f64::from(a), parabola)).collect();
            let mut three = Blocks::zeros();
            three.extrapolate(&[(&b[0], ages[0]), (&b[1], ages[1]), (&b[2], ages[2])]);
            assert!(max_diff(&three, &at(0.0, parabola)) < 1e-10, "{ages:?}");
            // A line through two of them misses the curvature.
            let mut two = Blocks::zeros();
            two.extrapolate(&[(&b[0], ages[0]), (&b[1], ages[1])]);
            assert!(max_diff(&two, &at(0.0, parabola)) > 1.0, "{ages:?}");
        }
    }

    #[test]
    fn the_extrapolated_product_is_that_of_the_extrapolated_matrix() {
        let wave = |t: f64| (0.3 * t).sin() + 0.1 * t;
        let ages = [2, 5, 8];
        let b: Vec<Blocks> = ages.iter().map(|&a| at(-f64::from(a), wave)).collect();
        let points = [(&b[0], ages[0]), (&b[1], ages[1]), (&b[2], ages[2])];
        let mut h = Blocks::zeros();
        h.extrapolate(&points);
        // The inverse problem's layout: the motor angles after each leg's
        // inner unknowns.
        let layout = Layout {
            inner: std::array::from_fn(|i| std::array::from_fn(|k| 7 * i + k)),
            border: std::array::from_fn(|i| 7 * i + 6),
        };
        let v = SVector::<f64, SIZE>::from_fn(|k, _| (k as f64 * 0.37).cos());
        let want = h.to_matrix(&layout) * v;
        let got = Blocks::extrapolated_product(&points, &layout, &v);
        assert!(
            (got - want).amax() < 1e-12 * want.amax(),
            "{}",
            (got - want).amax()
        );
        // Each block row and column counts: a product of one point is that
        // point's matrix.
        let one = Blocks::extrapolated_product(&points[..1], &layout, &v);
        assert!((one - b[0].to_matrix(&layout) * v).amax() < 1e-12 * want.amax());
    }
}
