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

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector6};

use super::blocks::{Blocks, Layout};
use super::system::{System, Vec42};
use crate::linalg::Lu6;
use crate::model::LEGS;

/// The Schur complement `S = D − Σ C_i A_i⁻¹ B_i` of the Newton matrix
/// `blocks` of `sys` (for the forward problem: the platform balance's
/// stiffness), with the factorisations `leg_blocks` of its `A_i`; None if
/// a leg block is singular.
pub(crate) fn schur_complement(
    sys: &System,
    blocks: &Blocks,
    leg_blocks: &[Lu6; LEGS],
) -> Option<Matrix6<f64>> {
    sys.layout()?;
    let mut d = blocks.d;
    for (i, lu) in leg_blocks.iter().enumerate() {
        let mut aib = blocks.b[i];
        if !eliminate_leg(lu, &mut aib, &blocks.c[i], &mut d) {
            return None;
        }
    }
    Some(d)
}

/// The factorisations of the leg blocks `A_i`, interleaved.
#[cfg(test)]
pub(crate) fn leg_factors(blocks: &Blocks) -> [Lu6; LEGS] {
    let mut fs = [Lu6::EMPTY; LEGS];
    leg_factors_into(blocks, &mut fs);
    fs
}

/// The factorisations of the leg blocks `A_i` into `fs`, interleaved.
fn leg_factors_into(blocks: &Blocks, fs: &mut [Lu6; LEGS]) {
    let [a0, a1, a2, a3, a4, a5] = &blocks.a;
    Lu6::factor_many([a0, a1, a2, a3, a4, a5], fs);
}

/// One leg's step of the elimination: `aib` (`B_i` on entry) becomes
/// `A_i⁻¹ B_i` with the factorisation `lu` of `A_i`, and `d` loses
/// `C_i A_i⁻¹ B_i`; false if the solve fails or is not finite. A zero
/// column of `B_i` stays zero and leaves its column of `d` as it is: the
/// inverse problem's `B_i` has one nonzero column (the leg's motor angle),
/// which is all that is solved for. The forward problem's `B_i` is
/// `[−I, S; 0, 0]` (the tip position's change with the platform pose,
/// `S` the skew matrix of the joint's arm, and nothing in the tip moment
/// rows): with `Y = A_i⁻¹ [I; 0]` (three columns) and `G = C_i Y`,
/// `A_i⁻¹ B_i = [−Y, Y S]` and `C_i A_i⁻¹ B_i = [−G, G S]`.
fn eliminate_leg(lu: &Lu6, aib: &mut Matrix6<f64>, c: &Matrix6<f64>, d: &mut Matrix6<f64>) -> bool {
    if !lu.is_invertible() {
        return false;
    }
    if let Some(s) = pose_border(aib) {
        let mut y = [[0.0; 6]; 3];
        for (k, col) in y.iter_mut().enumerate() {
            col[k] = 1.0;
        }
        if !lu.solve_many(&mut y) {
            return false;
        }
        let y = SMatrix::<f64, 6, 3>::from_fn(|r, k| y[k][r]);
        if !y.iter().all(|v| v.is_finite()) {
            return false;
        }
        let g = c * y;
        let (gs, ys) = (g * s, y * s);
        for k in 0..3 {
            d.set_column(k, &(d.column(k) + g.column(k)));
            d.set_column(k + 3, &(d.column(k + 3) - gs.column(k)));
            aib.set_column(k, &(-y.column(k)));
            aib.set_column(k + 3, &ys.column(k));
        }
        return true;
    }
    let nonzero: [bool; 6] = std::array::from_fn(|k| aib.column(k).iter().any(|&v| v != 0.0));
    if nonzero.iter().all(|&n| n) {
        if !lu.solve_mut(aib) || !aib.iter().all(|v| v.is_finite()) {
            return false;
        }
        *d -= c * *aib;
        return true;
    }
    for k in (0..6).filter(|&k| nonzero[k]) {
        let Some(x) = lu.solve(&aib.column(k).into_owned()) else {
            return false;
        };
        if !x.iter().all(|v| v.is_finite()) {
            return false;
        }
        aib.set_column(k, &x);
        let dk = d.column(k) - c * x;
        d.set_column(k, &dk);
    }
    true
}

/// `S` where `b` is `[−I, S; 0, 0]` (3×3 blocks), the forward problem's
/// border block of a leg.
fn pose_border(b: &Matrix6<f64>) -> Option<Matrix3<f64>> {
    let top_left = b.fixed_view::<3, 3>(0, 0) == -Matrix3::identity();
    let bottom = b.fixed_rows::<3>(3).iter().all(|&v| v == 0.0);
    (top_left && bottom).then(|| b.fixed_view::<3, 3>(0, 3).into_owned())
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
    /// Factor the Newton matrix `m` of `sys`; None if a leg block or the
    /// Schur complement is singular (the caller then falls back to a dense
    /// factorisation). Built in its box: the factorisation (14 kB) is not
    /// moved.
    pub fn factor(sys: &System, m: &Blocks) -> Option<Box<Self>> {
        let layout = sys.layout()?;
        let mut f = Box::new(Self {
            layout,
            blocks: [Lu6::EMPTY; LEGS],
            aib: m.b,
            c: m.c,
            schur: Lu6::EMPTY,
        });
        leg_factors_into(m, &mut f.blocks);
        let mut d = m.d;
        let Self { blocks, aib, c, .. } = &mut *f;
        for (i, lu) in blocks.iter().enumerate() {
            if !eliminate_leg(lu, &mut aib[i], &c[i], &mut d) {
                return None;
            }
        }
        f.schur = Lu6::new(&d);
        f.schur.is_invertible().then_some(f)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// [`crate::linalg::test_matrix`] plus `diag` on the diagonal.
    fn matrix(seed: u64, diag: f64) -> Matrix6<f64> {
        crate::linalg::test_matrix(seed) + Matrix6::identity() * diag
    }

    /// `eliminate_leg` against `D − C A⁻¹ B` by nalgebra's LU.
    fn check_elimination(a: &Matrix6<f64>, b: &Matrix6<f64>) {
        let (c, d) = (matrix(5, 0.0), matrix(6, 0.0));
        let mut aib = *b;
        let mut ours = d;
        assert!(eliminate_leg(&Lu6::new(a), &mut aib, &c, &mut ours));
        let x = a.lu().solve(b).expect("invertible");
        assert!((aib - x).amax() <= 1e-13 * x.amax().max(1.0));
        let theirs = d - c * x;
        assert!((ours - theirs).amax() <= 1e-13 * theirs.amax());
        for k in (0..6).filter(|&k| b.column(k).iter().all(|&v| v == 0.0)) {
            assert_eq!(aib.column(k), Matrix6::zeros().column(k), "column {k}");
            assert_eq!(ours.column(k), d.column(k), "column {k}");
        }
    }

    #[test]
    fn eliminating_a_leg_solves_only_the_nonzero_columns_of_b() {
        let a = matrix(1, 3.0);
        check_elimination(&a, &matrix(2, 0.0));
        let mut one = Matrix6::zeros();
        one.set_column(4, &matrix(3, 0.0).column(0));
        check_elimination(&a, &one);
        let mut two = one;
        two.set_column(0, &matrix(4, 0.0).column(1));
        check_elimination(&a, &two);
        // The forward problem's border `[−I, S; 0, 0]`.
        let s = matrix(7, 0.0).fixed_view::<3, 3>(0, 0).into_owned();
        let mut pose = Matrix6::zeros();
        pose.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-Matrix3::identity()));
        pose.fixed_view_mut::<3, 3>(0, 3).copy_from(&s);
        assert_eq!(pose_border(&pose), Some(s));
        check_elimination(&a, &pose);
        pose[(4, 1)] = 1e-3;
        assert_eq!(pose_border(&pose), None);
        check_elimination(&a, &pose);
    }

    #[test]
    fn a_singular_leg_block_fails_even_where_b_is_zero() {
        let mut a = matrix(1, 3.0);
        a.set_row(2, &Matrix6::<f64>::zeros().row(0));
        let (c, mut d) = (matrix(5, 0.0), matrix(6, 0.0));
        for b in [Matrix6::zeros(), matrix(2, 0.0)] {
            let mut aib = b;
            assert!(!eliminate_leg(&Lu6::new(&a), &mut aib, &c, &mut d));
        }
    }
}
