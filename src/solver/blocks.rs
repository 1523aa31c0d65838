//! The Newton matrix of either problem in blocks: per leg the inner block
//! `A_i`, the border block `B_i` and the balance block `C_i`, and the
//! balance-border block `D` (the structure `bordered.rs` factors), with
//! where those blocks sit in the 42×42 matrix.

use nalgebra::{Matrix6, SMatrix};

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

    /// The blocks extrapolated linearly one step past these, from the
    /// blocks `before` of the step before: `2 self − before`.
    pub fn extrapolated(&self, before: &Blocks) -> Self {
        let ext = |here: &Matrix6<f64>, prev: &Matrix6<f64>| here * 2.0 - prev;
        let mut m = Self::zeros();
        for i in 0..LEGS {
            m.a[i] = ext(&self.a[i], &before.a[i]);
            m.b[i] = ext(&self.b[i], &before.b[i]);
            m.c[i] = ext(&self.c[i], &before.c[i]);
        }
        m.d = ext(&self.d, &before.d);
        m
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
