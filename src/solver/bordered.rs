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

use nalgebra::{Matrix6, Vector6};

use super::blocks::{Blocks, Layout};
use super::system::{System, Vec42};
use crate::linalg::Lu6;
use crate::model::LEGS;

/// The Schur complement `S = D − Σ C_i A_i⁻¹ B_i` of the Newton matrix
/// `blocks` of `sys` (for the forward problem: the platform balance's
/// stiffness); None if a leg block is singular.
pub(crate) fn schur_complement(sys: &System, blocks: &Blocks) -> Option<Matrix6<f64>> {
    sys.layout()?;
    let mut d = blocks.d;
    for i in 0..LEGS {
        // Only the complement is wanted: the leg factorisations are
        // dropped, not moved into an array.
        let mut aib = blocks.b[i];
        if !eliminate_leg(&Lu6::new(&blocks.a[i]), &mut aib, &blocks.c[i], &mut d) {
            return None;
        }
    }
    Some(d)
}

/// One leg's step of the elimination: `aib` (`B_i` on entry) becomes
/// `A_i⁻¹ B_i` with the factorisation `lu` of `A_i`, and `d` loses
/// `C_i A_i⁻¹ B_i`; false if the solve fails or is not finite.
fn eliminate_leg(lu: &Lu6, aib: &mut Matrix6<f64>, c: &Matrix6<f64>, d: &mut Matrix6<f64>) -> bool {
    if !lu.solve_mut(aib) || !aib.iter().all(|v| v.is_finite()) {
        return false;
    }
    *d -= c * *aib;
    true
}

/// The leg blocks eliminated from a Newton matrix.
struct Elimination {
    layout: Layout,
    blocks: [Lu6; LEGS],
    aib: [Matrix6<f64>; LEGS],
    c: [Matrix6<f64>; LEGS],
    schur: Matrix6<f64>,
}

impl Elimination {
    fn of(sys: &System, m: &Blocks) -> Option<Self> {
        let layout = sys.layout()?;
        let mut d = m.d;
        let mut aib = m.b;
        let blocks = m.a.each_ref().map(Lu6::new);
        for (i, lu) in blocks.iter().enumerate() {
            if !eliminate_leg(lu, &mut aib[i], &m.c[i], &mut d) {
                return None;
            }
        }
        Some(Self {
            layout,
            blocks,
            aib,
            c: m.c,
            schur: d,
        })
    }
}

/// The factored Newton matrix.
#[derive(Clone)]
pub(crate) struct Bordered {
    layout: Layout,
    blocks: [Lu6; LEGS],
    /// `A_i⁻¹ B_i`.
    aib: [Matrix6<f64>; LEGS],
    /// `C_i`.
    c: [Matrix6<f64>; LEGS],
    schur: Lu6,
}

impl Bordered {
    /// Factor the Newton matrix `blocks` of `sys`; None if a leg block or
    /// the Schur complement is singular (the caller then falls back to a
    /// dense factorisation).
    pub fn factor(sys: &System, blocks: &Blocks) -> Option<Self> {
        let e = Elimination::of(sys, blocks)?;
        let schur = Lu6::new(&e.schur);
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
