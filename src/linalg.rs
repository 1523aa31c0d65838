//! The 6×6 LU factorisation that the rod and solver layers share, and the
//! smallest eigenvalue of a symmetric 6×6 matrix that the stability test
//! reports ([`smallest_symmetric_eigenvalue`]).
//!
//! A checked warm solve factors 19 6×6 matrices and solves with them
//! about a hundred times (the Newton matrix's leg blocks and Schur
//! complement, the stability test's leg blocks, which are also the rods'
//! Jacobi matrices at their tips, and the Jacobi matrices at mid-rod of
//! the conjugate-point scan). [`Lu6`] factors with
//! nalgebra's algorithm, operation for operation (partial pivoting on the
//! first largest magnitude of each column, the column scaled by the
//! reciprocal of its pivot), so its factors and determinant are
//! nalgebra's bit for bit; the substitutions multiply by the pivots'
//! reciprocals, kept from the factorisation, where nalgebra divides, and
//! interleave the columns of a matrix right-hand side; independent
//! factorisations interleave their steps ([`Lu6::new_many`]). It works on
//! fixed-size arrays, without nalgebra's generic views, which cost more
//! than the arithmetic at this size.

// The loops index rows and columns as the algorithm's formulas do.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix6, Vector6};

const N: usize = 6;

/// `P A = L U` of a 6×6 matrix `A`, with row pivoting (`P`), unit lower
/// triangular `L` and upper triangular `U`. Unitless: it carries whatever
/// units the entries of `A` have.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lu6 {
    /// Row-major (`lu[row][column]`): `L` below the diagonal, `U` on and
    /// above it. Rows, as the pivoting swaps them and the elimination
    /// updates them.
    lu: [[f64; N]; N],
    /// Step `k` swapped rows `k` and `swap[k]` (`swap[k] == k`: no swap).
    swap: [usize; N],
    /// Whether an odd number of rows were swapped.
    odd: bool,
    /// `1 / U_kk` (infinite where a pivot is zero).
    inv_diag: [f64; N],
}

impl Lu6 {
    /// Factor `a`. A column with no nonzero entry left is skipped, leaving
    /// a zero pivot ([`Lu6::is_invertible`] is then false).
    #[inline]
    pub fn new(a: &Matrix6<f64>) -> Self {
        let [f] = Self::new_many([a]);
        f
    }

    /// Factor each of `a`, each as [`Lu6::new`] does, with the steps of
    /// the factorisations interleaved: each one is a chain of dependent
    /// operations, and the CPU overlaps independent chains.
    #[inline]
    pub fn new_many<const M: usize>(a: [&Matrix6<f64>; M]) -> [Self; M] {
        let mut fs = [Self::EMPTY; M];
        Self::factor_many(a, &mut fs);
        fs
    }

    /// [`Lu6::new_many`] into `fs`, where they live (not moved).
    #[inline]
    pub fn factor_many<const M: usize>(a: [&Matrix6<f64>; M], fs: &mut [Self; M]) {
        for (f, a) in fs.iter_mut().zip(a) {
            for (r, row) in f.lu.iter_mut().enumerate() {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = a[(r, c)];
                }
            }
            f.swap = [0, 1, 2, 3, 4, 5];
            f.odd = false;
            f.inv_diag = [f64::INFINITY; N];
        }
        for k in 0..N {
            for f in fs.iter_mut() {
                f.eliminate(k);
            }
        }
    }

    /// A placeholder to factor into ([`Lu6::factor_many`]): all zero, not
    /// invertible.
    pub const EMPTY: Self = Self {
        lu: [[0.0; N]; N],
        swap: [0, 1, 2, 3, 4, 5],
        odd: false,
        inv_diag: [f64::INFINITY; N],
    };

    /// Step `k` of the factorisation: pivot on column `k` and eliminate it
    /// below the diagonal.
    #[inline(always)]
    fn eliminate(&mut self, k: usize) {
        let lu = &mut self.lu;
        let mut piv = k;
        let mut largest = lu[k][k].abs();
        for r in k + 1..N {
            if lu[r][k].abs() > largest {
                largest = lu[r][k].abs();
                piv = r;
            }
        }
        let diag = lu[piv][k];
        if diag == 0.0 {
            return;
        }
        if piv != k {
            lu.swap(k, piv);
            self.swap[k] = piv;
            self.odd = !self.odd;
        }
        let inv = 1.0 / diag;
        self.inv_diag[k] = inv;
        let (upper, lower) = lu.split_at_mut(k + 1);
        let pivot_row = &upper[k];
        for row in lower.iter_mut() {
            let l = row[k] * inv;
            row[k] = l;
            for c in k + 1..N {
                row[c] -= l * pivot_row[c];
            }
        }
    }

    /// Whether no pivot is zero.
    #[inline]
    pub fn is_invertible(&self) -> bool {
        (0..N).all(|k| self.lu[k][k] != 0.0)
    }

    /// `det A`.
    #[inline]
    pub fn determinant(&self) -> f64 {
        let det = (0..N).fold(1.0, |d, k| d * self.lu[k][k]);
        if self.odd {
            -det
        } else {
            det
        }
    }

    /// Overwrite the columns `b` with `A⁻¹ b`; false (with `b` unchanged)
    /// if a pivot is zero. The columns are independent chains of
    /// operations, interleaved step by step.
    #[inline]
    fn solve_columns<const M: usize>(&self, b: &mut [[f64; N]; M]) -> bool {
        if !self.is_invertible() {
            return false;
        }
        for col in b.iter_mut() {
            for (k, &s) in self.swap.iter().enumerate() {
                col.swap(k, s);
            }
        }
        for k in 0..N - 1 {
            for col in b.iter_mut() {
                let coeff = col[k];
                for r in k + 1..N {
                    col[r] -= coeff * self.lu[r][k];
                }
            }
        }
        for k in (0..N).rev() {
            let inv = self.inv_diag[k];
            for col in b.iter_mut() {
                let coeff = col[k] * inv;
                col[k] = coeff;
                for r in 0..k {
                    col[r] -= coeff * self.lu[r][k];
                }
            }
        }
        true
    }

    /// `A⁻¹ b`; None if a pivot is zero.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Option<Vector6<f64>> {
        let mut x = b.data.0;
        self.solve_columns(&mut x).then(|| Vector6::from(x[0]))
    }

    /// Overwrite `b` with `A⁻¹ b`; false (with `b` unchanged) if a pivot
    /// is zero.
    #[inline]
    pub fn solve_mut(&self, b: &mut Matrix6<f64>) -> bool {
        self.solve_columns(&mut b.data.0)
    }

    /// Overwrite the `M` columns `b` with `A⁻¹ b`; false (with `b`
    /// unchanged) if a pivot is zero.
    #[inline]
    pub fn solve_many<const M: usize>(&self, b: &mut [[f64; N]; M]) -> bool {
        self.solve_columns(b)
    }
}

/// The smallest eigenvalue of the symmetric 6×6 matrix `a` (its lower
/// triangle and diagonal are read, as by nalgebra's symmetric
/// decompositions; units those of `a`), NaN if an entry is not finite.
///
/// `a` is reduced to tridiagonal form `T` (nalgebra's Householder
/// reduction), whose characteristic polynomial `p(λ) = det(T − λI)` and
/// its derivative follow from the three-term recurrence of its leading
/// minors. Newton's method on `p` from Gershgorin's lower bound (less a few
/// units of rounding, so that it lies below every root) climbs
/// monotonically to the smallest root, as every root of `p` is real, and
/// stops where rounding ends the climb: the eigenvalue to within a few
/// units of `‖a‖ ε`, as a symmetric QR iteration gives it, at a third of
/// its cost. A climb that has not ended after [`MAX_CLIMB`] steps (a
/// cluster of eigenvalues slows it) falls back to nalgebra's
/// `symmetric_eigenvalues`.
pub(crate) fn smallest_symmetric_eigenvalue(a: &Matrix6<f64>) -> f64 {
    if !a.iter().all(|v| v.is_finite()) {
        return f64::NAN;
    }
    let t = nalgebra::linalg::SymmetricTridiagonal::new(*a);
    let (d, e) = (t.diagonal(), t.off_diagonal());
    // The off-diagonal entries beside row `i` of `T`.
    let left = |i: usize| if i > 0 { e[i - 1].abs() } else { 0.0 };
    let right = |i: usize| if i < N - 1 { e[i].abs() } else { 0.0 };
    let norm = (0..N)
        .map(|i| d[i].abs() + left(i) + right(i))
        .fold(0.0, f64::max);
    if norm == 0.0 {
        return 0.0;
    }
    // A power of two scales `p` away from overflow without rounding.
    let scale = 2f64.powi(-(norm.log2().ceil() as i32));
    let gershgorin = (0..N)
        .map(|i| d[i] - left(i) - right(i))
        .fold(f64::INFINITY, f64::min);
    let d: [f64; N] = std::array::from_fn(|i| d[i] * scale);
    let e2: [f64; N - 1] = std::array::from_fn(|i| (e[i] * scale).powi(2));
    // The scaled matrix has a norm of at most 1.
    let mut x = gershgorin * scale - 8.0 * f64::EPSILON;
    for _ in 0..MAX_CLIMB {
        // `p_k(x)` of the leading k×k block and its derivative.
        let (mut p0, mut p1) = (1.0, d[0] - x);
        let (mut q0, mut q1) = (0.0, -1.0);
        for k in 1..N {
            let p2 = (d[k] - x) * p1 - e2[k - 1] * p0;
            let q2 = (d[k] - x) * q1 - p1 - e2[k - 1] * q0;
            (p0, p1, q0, q1) = (p1, p2, q1, q2);
        }
        let next = x - p1 / q1;
        // Not higher (or NaN): rounding has ended the climb.
        if next.partial_cmp(&x) != Some(std::cmp::Ordering::Greater) {
            return x / scale;
        }
        x = next;
    }
    a.symmetric_eigenvalues().min()
}

/// Newton steps of [`smallest_symmetric_eigenvalue`] before it falls back
/// to a QR iteration: an isolated eigenvalue takes 6 to 20 (the tests' 2,400
/// random matrices), a double one about 50 (its convergence is linear,
/// halving the distance).
const MAX_CLIMB: usize = 200;

/// A 6×6 matrix of deterministic pseudo-random entries in [-1, 1), for
/// the tests of the 6×6 algebra here and in the solver.
#[cfg(test)]
pub(crate) fn test_matrix(seed: u64) -> Matrix6<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    Matrix6::from_fn(|_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `‖A x − b‖∞ ≤ 1e-14 (‖A‖∞ ‖x‖∞ + ‖b‖∞)`: backward stable.
    fn assert_solves(a: &Matrix6<f64>, x: &Vector6<f64>, b: &Vector6<f64>) {
        let norm_a = a.row_iter().map(|r| r.abs().sum()).fold(0.0, f64::max);
        let bound = 1e-14 * (norm_a * x.amax() + b.amax());
        assert!(
            (a * x - b).amax() <= bound,
            "residual {} > {bound}",
            (a * x - b).amax()
        );
    }

    fn assert_same_as_nalgebra(a: &Matrix6<f64>) {
        let ours = Lu6::new(a);
        let theirs = a.lu();
        assert_eq!(ours.is_invertible(), theirs.is_invertible());
        assert_eq!(ours.determinant().to_bits(), theirs.determinant().to_bits());
        let (l, u) = (theirs.l(), theirs.u());
        for (r, row) in ours.lu.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                let theirs = if r <= c { u[(r, c)] } else { l[(r, c)] };
                assert_eq!(v.to_bits(), theirs.to_bits(), "factor entry ({r}, {c})");
            }
        }
        let b = Vector6::from_fn(|i, _| i as f64 - 2.5);
        match (ours.solve(&b), theirs.solve(&b)) {
            (Some(x), Some(_)) => assert_solves(a, &x, &b),
            (None, None) => {}
            (x, y) => panic!("solve: {x:?} against nalgebra's {y:?}"),
        }
        let mut x = a.transpose();
        assert_eq!(ours.solve_mut(&mut x), theirs.is_invertible());
        if ours.is_invertible() {
            for c in 0..6 {
                assert_solves(
                    a,
                    &x.column(c).into_owned(),
                    &a.transpose().column(c).into_owned(),
                );
            }
        }
    }

    #[test]
    fn nalgebras_factors_on_random_matrices() {
        for seed in 0..500 {
            assert_same_as_nalgebra(&test_matrix(seed));
        }
    }

    #[test]
    fn nalgebras_factors_on_singular_and_permuted_matrices() {
        let mut a = test_matrix(7);
        a.set_column(3, &Vector6::zeros());
        assert_same_as_nalgebra(&a);
        assert!(!Lu6::new(&a).is_invertible());
        let mut b = test_matrix(8);
        let row = b.row(1).into_owned();
        b.set_row(4, &(row * 2.0));
        assert_same_as_nalgebra(&b);
        let p = Matrix6::from_fn(|r, c| f64::from(u8::from(c == (r + 2) % 6)));
        assert_same_as_nalgebra(&p);
        assert_same_as_nalgebra(&Matrix6::zeros());
    }

    #[test]
    fn interleaved_factorisations_equal_single_ones_bit_for_bit() {
        let mut singular = test_matrix(11);
        singular.set_column(2, &Vector6::zeros());
        let a = [test_matrix(9), singular, test_matrix(10), Matrix6::zeros()];
        let many = Lu6::new_many([&a[0], &a[1], &a[2], &a[3]]);
        for (m, f) in a.iter().zip(&many) {
            let one = Lu6::new(m);
            assert_eq!(f.swap, one.swap);
            assert_eq!(f.odd, one.odd);
            let bits = |g: &Lu6| g.lu.map(|row| row.map(f64::to_bits));
            assert_eq!(bits(f), bits(&one));
            assert_eq!(f.inv_diag.map(f64::to_bits), one.inv_diag.map(f64::to_bits));
            assert_same_as_nalgebra(m);
        }
        assert!(!many[1].is_invertible() && !many[3].is_invertible());
    }

    #[test]
    fn solves_a_known_system() {
        let a = Matrix6::from_fn(|r, c| {
            if r == c {
                4.0
            } else {
                1.0 / (1.0 + (r + c) as f64)
            }
        });
        let x = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.5, 0.25);
        let lu = Lu6::new(&a);
        let solved = lu.solve(&(a * x)).expect("invertible");
        assert!((solved - x).amax() < 1e-14);
        let mut m = a * Matrix6::identity();
        assert!(lu.solve_mut(&mut m));
        assert!((m - Matrix6::identity()).amax() < 1e-14);
        // det of a permutation matrix of a 6-cycle: (-1)^5.
        let cycle = Matrix6::from_fn(|r, c| f64::from(u8::from(c == (r + 1) % 6)));
        assert_eq!(Lu6::new(&cycle).determinant(), -1.0);
        assert_eq!(Lu6::new(&(Matrix6::identity() * 2.0)).determinant(), 64.0);
    }

    /// The smallest eigenvalue agrees with nalgebra's symmetric QR
    /// iteration to a few units of `‖a‖ ε`, across scales, definiteness,
    /// a diagonal (already tridiagonal, decoupled) matrix and a double
    /// eigenvalue.
    #[test]
    fn the_smallest_eigenvalue_is_that_of_a_qr_iteration() {
        let check = |a: &Matrix6<f64>| {
            let ours = smallest_symmetric_eigenvalue(a);
            let qr = a.symmetric_eigenvalues().min();
            let norm = a.amax();
            assert!(
                (ours - qr).abs() <= 64.0 * f64::EPSILON * norm,
                "{ours} against {qr}, norm {norm}"
            );
        };
        for seed in 0..200 {
            let m = test_matrix(seed);
            let sym = (m + m.transpose()) * 0.5;
            for scale in [1e-8, 1.0, 3e4, 1e12] {
                check(&(sym * scale));
                check(&(m * m.transpose() * scale));
                check(&(-(m * m.transpose()) * scale));
            }
        }
        let diagonal = Matrix6::from_diagonal(&Vector6::new(5.0, -2.0, 7.0, 1.0, -2.5, 3.0));
        assert!((smallest_symmetric_eigenvalue(&diagonal) + 2.5).abs() <= 4.0 * f64::EPSILON);
        // Eigenvalues 1, 1, 2, 3, 4, 5 in a rotated basis.
        let q = test_matrix(7).qr().q();
        let double =
            q * Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 2.0, 3.0, 4.0, 5.0)) * q.transpose();
        check(&((double + double.transpose()) * 0.5));
        assert!(smallest_symmetric_eigenvalue(&Matrix6::from_element(f64::NAN)).is_nan());
        assert_eq!(smallest_symmetric_eigenvalue(&Matrix6::zeros()), 0.0);
    }
}
