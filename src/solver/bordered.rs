//! The Newton matrix factored by its structure: bordered block-diagonal.
//!
//! Both problems have 42 unknowns: per leg six "inner" unknowns (`n0`,
//! `mz`, `q2`, `q3`) and six "border" unknowns shared by all rows (the
//! platform pose for the forward problem, the six motor angles for the
//! inverse one). The six tip rows of leg i depend only on leg i's inner
//! unknowns and on the border, the six platform-balance rows on everything:
//!
//! ```text
//! [ A_1           B_1 ]
//! [      ⋱         ⋮  ]     A_i, B_i, C_i, D: 6×6
//! [          A_6  B_6 ]
//! [ C_1  …   C_6   D  ]
//! ```
//!
//! Eliminating the inner unknowns leaves the Schur complement
//! `S = D − Σ C_i A_i⁻¹ B_i` (6×6; for the forward problem, the platform
//! stiffness). Seven 6×6 LU factorisations replace one of 42×42: about
//! fifty times fewer operations, and a third of the memory to carry.

use nalgebra::{Matrix6, Vector6, LU, U6};

use super::leg::{MZ, N0X, Q1, Q2, Q3};
use super::system::{Mat42, System, Vec42};
use crate::model::LEGS;

/// Leg variables that are inner unknowns, in block order.
const INNER: [usize; 6] = [N0X, N0X + 1, N0X + 2, MZ, Q2, Q3];

/// Where the blocks sit in the 42×42 matrix of one problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Layout {
    inner: [[usize; 6]; LEGS],
    border: [usize; 6],
}

impl Layout {
    fn of(sys: &System) -> Option<Self> {
        let mut inner = [[0; 6]; LEGS];
        for (i, cols) in inner.iter_mut().enumerate() {
            for (k, &var) in INNER.iter().enumerate() {
                cols[k] = sys.column(i, var)?;
            }
        }
        let border = match sys.column(0, Q1) {
            Some(_) => {
                let mut b = [0; 6];
                for (i, slot) in b.iter_mut().enumerate() {
                    *slot = sys.column(i, Q1)?;
                }
                b
            }
            None => std::array::from_fn(|k| 36 + k),
        };
        Some(Self { inner, border })
    }
}

/// The Schur complement `S = D − Σ C_i A_i⁻¹ B_i` of `jac` of `sys` (for
/// the forward problem: the platform balance's stiffness); None if a leg
/// block is singular.
pub(crate) fn schur_complement(sys: &System, jac: &Mat42) -> Option<Matrix6<f64>> {
    Elimination::of(sys, jac).map(|e| e.schur)
}

/// The leg blocks eliminated from a Newton matrix.
struct Elimination {
    layout: Layout,
    blocks: [LU<f64, U6, U6>; LEGS],
    aib: [Matrix6<f64>; LEGS],
    c: [Matrix6<f64>; LEGS],
    schur: Matrix6<f64>,
}

impl Elimination {
    fn of(sys: &System, jac: &Mat42) -> Option<Self> {
        let layout = Layout::of(sys)?;
        let mut d = Matrix6::from_fn(|r, k| jac[(36 + r, layout.border[k])]);
        let mut aib = [Matrix6::zeros(); LEGS];
        let mut c = [Matrix6::zeros(); LEGS];
        let mut blocks = Vec::with_capacity(LEGS);
        for i in 0..LEGS {
            let cols = &layout.inner[i];
            let a = Matrix6::from_fn(|r, k| jac[(6 * i + r, cols[k])]);
            let b = Matrix6::from_fn(|r, k| jac[(6 * i + r, layout.border[k])]);
            c[i] = Matrix6::from_fn(|r, k| jac[(36 + r, cols[k])]);
            let lu = a.lu();
            aib[i] = lu.solve(&b)?;
            if !aib[i].iter().all(|v| v.is_finite()) {
                return None;
            }
            d -= c[i] * aib[i];
            blocks.push(lu);
        }
        Some(Self {
            layout,
            blocks: blocks.try_into().ok()?,
            aib,
            c,
            schur: d,
        })
    }
}

/// The factored Newton matrix.
#[derive(Clone)]
pub(crate) struct Bordered {
    layout: Layout,
    blocks: [LU<f64, U6, U6>; LEGS],
    /// `A_i⁻¹ B_i`.
    aib: [Matrix6<f64>; LEGS],
    /// `C_i`.
    c: [Matrix6<f64>; LEGS],
    schur: LU<f64, U6, U6>,
}

impl Bordered {
    /// Factor `jac` of `sys`; None if a leg block or the Schur complement
    /// is singular (the caller then falls back to a dense factorisation).
    pub fn factor(sys: &System, jac: &Mat42) -> Option<Self> {
        let e = Elimination::of(sys, jac)?;
        let schur = e.schur.lu();
        if !schur.is_invertible() {
            return None;
        }
        Some(Self {
            layout: e.layout,
            blocks: e.blocks,
            aib: e.aib,
            c: e.c,
            schur,
        })
    }

    /// Solve `J dx = rhs`.
    pub fn solve(&self, rhs: &Vec42) -> Option<Vec42> {
        let mut w = [Vector6::zeros(); LEGS];
        let mut rp: Vector6<f64> = rhs.fixed_rows::<6>(36).into_owned();
        for (i, wi) in w.iter_mut().enumerate() {
            *wi = self.blocks[i].solve(&rhs.fixed_rows::<6>(6 * i).into_owned())?;
            rp -= self.c[i] * *wi;
        }
        let dz = self.schur.solve(&rp)?;
        let mut dx = Vec42::zeros();
        for (i, wi) in w.iter().enumerate() {
            let dy = wi - self.aib[i] * dz;
            for (k, &col) in self.layout.inner[i].iter().enumerate() {
                dx[col] = dy[k];
            }
        }
        for (k, &col) in self.layout.border.iter().enumerate() {
            dx[col] = dz[k];
        }
        Some(dx)
    }
}
