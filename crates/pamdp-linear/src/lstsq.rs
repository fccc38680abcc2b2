//! Minimum-norm least squares by a singular value decomposition: `x = pinv(A)·b`, with numpy
//! `pinv`'s relative cut-off of small singular values — the regression inside every eNAC update
//! (`docs/algorithms.md` §5.3).
//!
//! eNAC's design matrix is structurally rank-deficient in both domains, so the cut-off matters:
//! singular values `σ ≤ rcond·σ_max` count as zero, numpy's rule with rcond = 10⁻¹⁵
//! ([`NUMPY_RCOND`]).

use nalgebra::{DMatrix, DVector, SVD};

use crate::householder::HouseholderQr;

/// numpy `pinv`'s default relative cut-off of the singular values.
pub const NUMPY_RCOND: f64 = 1e-15;

/// Why a minimum-norm least-squares solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LstsqError {
    /// An input has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Shape {
        /// Which input.
        what: &'static str,
        /// The length it should have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
    /// The matrix has no rows or no columns (e.g. an eNAC batch without rollouts).
    #[error("the least-squares matrix is empty ({rows} × {cols})")]
    Empty {
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// An input or the solution holds NaN or ±∞.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// `matrix`, `right-hand side` or `solution`.
        what: &'static str,
        /// The flat index of the first offending entry.
        index: usize,
    },
    /// The relative cut-off is not finite or not in [0, 1).
    #[error("rcond must be finite and in [0, 1), got {0}")]
    InvalidRcond(f64),
    /// The SVD iteration did not converge within its iteration bound.
    #[error("the SVD of the {rows} × {cols} matrix did not converge")]
    SvdFailed {
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
}

/// A minimum-norm least-squares solution together with the SVD facts behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct MinNormSolution {
    /// x = pinv(A)·b (length cols).
    pub x: Vec<f64>,
    /// The singular values of A, descending (length min(rows, cols)).
    pub singular_values: Vec<f64>,
    /// How many singular values lie above the cut-off `rcond·σ_max`.
    pub rank: usize,
}

/// Minimum-norm least squares by SVD with relative cut-off: x = pinv(A)·b, A row-major rows×cols.
///
/// Singular values `σ ≤ rcond·σ_max` are treated as zero (numpy `pinv`). The SVD is nalgebra's,
/// polished by one-sided Jacobi rotations until it is backward stable: nalgebra's alone misses
/// numpy's `w` by up to 2·10⁻⁷ on a recorded Platform batch, the polished one by ≤ 10⁻⁹. A wide A
/// is first reduced to a square triangular factor by a Householder QR of Aᵀ (as LAPACK's
/// `dgesdd` does for a long side well beyond the short one), so the SVD is of a rows × rows
/// matrix. Allocates (the SVD works on its own copies); it runs once per eNAC update, not per step.
pub fn min_norm_lstsq(a: &[f64], rows: usize, cols: usize, b: &[f64], rcond: f64) -> Result<Vec<f64>, LstsqError> {
    min_norm_lstsq_svd(a, rows, cols, b, rcond).map(|solution| solution.x)
}

/// [`min_norm_lstsq`], also returning the singular values and the numerical rank.
pub fn min_norm_lstsq_svd(
    a: &[f64],
    rows: usize,
    cols: usize,
    b: &[f64],
    rcond: f64,
) -> Result<MinNormSolution, LstsqError> {
    check_problem(a, rows, cols, b)?;
    check_rcond(rcond)?;
    let (x, singular_values) = if rows < cols {
        wide_pseudo_inverse_times(a, rows, cols, b, rcond)?
    } else {
        let svd = ThinSvd::new(a, rows, cols, true, rcond)?;
        let singular_values = svd.sorted_singular_values();
        (svd.pseudo_inverse_times(b, rcond * singular_values[0]), singular_values)
    };
    check_finite("solution", &x)?;
    let cutoff = rcond * singular_values[0];
    Ok(MinNormSolution { x, rank: singular_values.iter().filter(|&&s| s > cutoff).count(), singular_values })
}

/// pinv(A)·b and the singular values of a wide A (rows < cols), through a Householder QR of Aᵀ
/// first ([`HouseholderQr`]: Q is applied, never formed): `Aᵀ/s = Q·T` with Q (cols × rows)
/// orthonormal columns and T (rows × rows) upper triangular, so `A/s = Tᵀ·Qᵀ`, the singular
/// values of A/s are those of Tᵀ, and `pinv(A)·b = Q·pinv(Tᵀ)·b / s` (Qᵀ has orthonormal rows).
/// The SVD ([`ThinSvd`], polished) is then that of the small square Tᵀ: its Jacobi sweeps cost
/// rows³ instead of rows²·cols (direct eNAC: 50 × 544 on Platform, 50 × 3188 on Goal).
/// s = max|a_ij| (1 for A = 0) keeps the reflectors' norms clear of overflow; both steps are
/// backward stable, so the result is that of the SVD of A itself to working precision.
fn wide_pseudo_inverse_times(
    a: &[f64],
    rows: usize,
    cols: usize,
    b: &[f64],
    rcond: f64,
) -> Result<(Vec<f64>, Vec<f64>), LstsqError> {
    let max = a.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let scale = if max > 0.0 { max } else { 1.0 };
    // A row-major slice is Aᵀ column-major.
    let qr = HouseholderQr::new(a.iter().map(|x| x / scale).collect(), cols, rows);
    // T column-major is Tᵀ row-major.
    let svd = ThinSvd::new(&qr.triangular_factor(), rows, rows, true, rcond)
        .map_err(|_| LstsqError::SvdFailed { rows, cols })?;
    let scaled_sigma = svd.sorted_singular_values();
    let z = svd.pseudo_inverse_times(b, rcond * scaled_sigma[0]);
    let x = qr.q_times(&z).into_iter().map(|x| x / scale).collect();
    Ok((x, scaled_sigma.iter().map(|sigma| scale * sigma).collect()))
}

/// A thin SVD of a tall or square A (m × n, m ≥ n), through M = A/s: `M·V = B` with V
/// orthogonal (n × n) and the columns of B orthogonal, so that `M = U Σ Vᵀ` with `σ_j = ‖b_j‖`
/// and `u_j = b_j/σ_j`.
///
/// V starts from nalgebra's SVD and is then polished by one-sided (Hestenes) Jacobi rotations
/// until every pair of columns of B is orthogonal to working precision. The polish is needed:
/// nalgebra's bidiagonal QR can leave a backward error far above machine precision (5·10⁻¹³·σ_max
/// on the `enac_orig_platform` batch b, where `w` then differs from numpy's by 2·10⁻⁷), while the
/// Jacobi rotations make the decomposition backward stable. If nalgebra's SVD does not converge,
/// the rotations start from V = I.
///
/// s = max|a_ij| (no overflow or underflow in the squared norms). Columns of B with norm
/// ≤ ε²·‖M‖_F are pure round-off: they are not rotated and count as σ = 0. Columns at or below
/// the pseudo-inverse's cut-off (rcond times the largest column norm after the warm start) are
/// not rotated either, and the pseudo-inverse leaves them out: they would be cut off anyway, and
/// the rotations among such columns — most of a rank-deficient eNAC matrix's, sweep after sweep —
/// change nothing above it. Leaving them unrotated perturbs M by no more than they weigh, below
/// the cut-off, so the decomposition stays backward stable at that level.
struct ThinSvd {
    /// m, the rows of M.
    m: usize,
    /// n, the columns of M (n ≤ m).
    n: usize,
    /// B = M·V, column-major m × n.
    b: DMatrix<f64>,
    /// V, column-major n × n.
    v: DMatrix<f64>,
    /// The scale s of M = A/s: max |a_ij|, or 1 for A = 0.
    scale: f64,
    /// Column norms up to this are treated as 0 (ε²·‖M‖_F).
    negligible: f64,
    /// Columns with norms up to this are neither rotated nor used by the pseudo-inverse: the
    /// larger of `negligible` and rcond times the largest column norm of the starting B.
    frozen: f64,
    /// ‖b_j‖², recomputed whenever column j rotates (the same values as computing them afresh
    /// for every pair).
    norms: Vec<f64>,
}

/// The most Jacobi sweeps before the polish is declared failed (it converges in a few).
const MAX_JACOBI_SWEEPS: usize = 60;

impl ThinSvd {
    /// The decomposition of the row-major `rows × cols` matrix `a` (rows ≥ cols), the Jacobi
    /// rotations starting from nalgebra's V when `warm_start`, else from V = I, for a
    /// pseudo-inverse with relative cut-off `rcond`.
    fn new(a: &[f64], rows: usize, cols: usize, warm_start: bool, rcond: f64) -> Result<Self, LstsqError> {
        debug_assert!(rows >= cols, "ThinSvd takes a tall or square matrix, got {rows} × {cols}");
        let mut m = DMatrix::from_row_slice(rows, cols, a);
        let max = m.amax();
        let scale = if max > 0.0 { max } else { 1.0 };
        m.unscale_mut(scale);
        let (m_rows, n) = m.shape();
        let v = warm_start.then(|| nalgebra_v(&m)).flatten().unwrap_or_else(|| DMatrix::identity(n, n));
        let negligible = f64::EPSILON * f64::EPSILON * m.norm();
        let b = &m * &v;
        let norms: Vec<f64> = b.column_iter().map(|column| column.norm_squared()).collect();
        let frozen = negligible.max(rcond * norms.iter().fold(0.0, |a: f64, &b| a.max(b)).sqrt());
        let mut svd = Self { m: m_rows, n, b, v, scale, negligible, frozen, norms };
        if svd.polish() { Ok(svd) } else { Err(LstsqError::SvdFailed { rows, cols }) }
    }

    /// Jacobi sweeps until a sweep rotates nothing; false if that takes too long.
    fn polish(&mut self) -> bool {
        let tolerance = self.m as f64 * f64::EPSILON;
        for _ in 0..MAX_JACOBI_SWEEPS {
            let mut rotated = false;
            for p in 0..self.n {
                for q in p + 1..self.n {
                    rotated |= self.orthogonalise(p, q, tolerance);
                }
            }
            if !rotated {
                return true;
            }
        }
        false
    }

    /// Rotates columns p < q of B (and of V) to make b_p ⟂ b_q, unless either is frozen or
    /// they already are within `tolerance` (relative to ‖b_p‖‖b_q‖), and then updates their
    /// squared norms. Returns whether it rotated.
    fn orthogonalise(&mut self, p: usize, q: usize, tolerance: f64) -> bool {
        let (alpha, beta) = (self.norms[p], self.norms[q]);
        if alpha.min(beta) <= self.frozen * self.frozen {
            return false;
        }
        let gamma = self.b.column(p).dot(&self.b.column(q));
        if gamma.abs() <= tolerance * (alpha.sqrt() * beta.sqrt()) {
            return false;
        }
        let zeta = (beta - alpha) / (2.0 * gamma);
        let t = zeta.signum() / (zeta.abs() + 1f64.hypot(zeta));
        let c = 1.0 / 1f64.hypot(t);
        let s = c * t;
        rotate_columns(&mut self.b, p, q, c, s);
        rotate_columns(&mut self.v, p, q, c, s);
        self.norms[p] = self.b.column(p).norm_squared();
        self.norms[q] = self.b.column(q).norm_squared();
        true
    }

    /// σ_j = ‖b_j‖ of M (0 if negligible), in column order.
    fn scaled_singular_value(&self, j: usize) -> f64 {
        let sigma = self.b.column(j).norm();
        if sigma > self.negligible { sigma } else { 0.0 }
    }

    /// All singular values, descending.
    fn sorted_singular_values(&self) -> Vec<f64> {
        let mut sigma: Vec<f64> = (0..self.n).map(|j| self.scale * self.scaled_singular_value(j)).collect();
        sigma.sort_by(|x, y| y.total_cmp(x));
        sigma
    }

    /// pinv(A)·rhs keeping the singular values `σ > cutoff` of the columns that are not
    /// frozen: with M = A/s, `Σ_j v_j (b_j·rhs)/σ_j²/s`, σ_j those of M.
    fn pseudo_inverse_times(&self, rhs: &[f64], cutoff: f64) -> Vec<f64> {
        let rhs = DVector::from_column_slice(rhs);
        let mut x = DVector::zeros(self.n);
        for j in 0..self.n {
            let sigma = self.scaled_singular_value(j);
            if self.scale * sigma > cutoff && sigma > self.frozen {
                x.axpy(self.b.column(j).dot(&rhs) / sigma / sigma, &self.v.column(j), 1.0);
            }
        }
        x.unscale_mut(self.scale);
        x.as_slice().to_vec()
    }
}

/// V of nalgebra's SVD of M (n × n), if it converges within LAPACK `dbdsqr`'s 6·n² iterations
/// and is finite.
fn nalgebra_v(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.ncols();
    let svd = SVD::try_new(m.clone(), false, true, 5.0 * f64::EPSILON, 6 * n * n + 100)?;
    let v = svd.v_t?.transpose();
    v.iter().all(|x| x.is_finite()).then_some(v)
}

/// Columns (p, q) ← (c·p − s·q, s·p + c·q), for p < q.
fn rotate_columns(matrix: &mut DMatrix<f64>, p: usize, q: usize, c: f64, s: f64) {
    let rows = matrix.nrows();
    let (before_q, from_q) = matrix.as_mut_slice().split_at_mut(q * rows);
    for (xp, xq) in before_q[p * rows..(p + 1) * rows].iter_mut().zip(&mut from_q[..rows]) {
        (*xp, *xq) = (c * *xp - s * *xq, s * *xp + c * *xq);
    }
}

/// Shape and finiteness of A (row-major rows × cols) and b (rows).
fn check_problem(a: &[f64], rows: usize, cols: usize, b: &[f64]) -> Result<(), LstsqError> {
    if rows == 0 || cols == 0 {
        return Err(LstsqError::Empty { rows, cols });
    }
    check_len("matrix", rows * cols, a.len())?;
    check_len("right-hand side", rows, b.len())?;
    check_finite("matrix", a)?;
    check_finite("right-hand side", b)
}

/// A [`LstsqError::Shape`] unless `got == expected`.
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), LstsqError> {
    if got == expected { Ok(()) } else { Err(LstsqError::Shape { what, expected, got }) }
}

/// A [`LstsqError::NonFinite`] at the first NaN or ±∞ of `values`.
fn check_finite(what: &'static str, values: &[f64]) -> Result<(), LstsqError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(LstsqError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// A [`LstsqError::InvalidRcond`] unless rcond is finite and in [0, 1).
pub(crate) fn check_rcond(rcond: f64) -> Result<(), LstsqError> {
    if (0.0..1.0).contains(&rcond) { Ok(()) } else { Err(LstsqError::InvalidRcond(rcond)) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A = [[1, 1, 0, 2], [2, 2, 0, 1]]: columns 0 and 1 duplicate, column 2 zero, 2 rows < 4
    /// columns. Row space = span{(1, 1, 0, 0), (0, 0, 0, 1)}.
    const A: [f64; 8] = [1.0, 1.0, 0.0, 2.0, 2.0, 2.0, 0.0, 1.0];

    #[test]
    fn rank_deficient_system_gets_the_minimum_norm_solution() {
        // x = (t, t, 0, u): t + t + 2u = 3, 2t + 2t + u = 3 → 2t + 2u = 3, 4t + u = 3
        // → u = 1, t = 0.5, so x = (0.5, 0.5, 0, 1).
        let solution = min_norm_lstsq_svd(&A, 2, 4, &[3.0, 3.0], NUMPY_RCOND).unwrap();
        assert_relative_eq!(solution.x.as_slice(), [0.5, 0.5, 0.0, 1.0].as_slice(), epsilon = 1e-14);
        assert_eq!(solution.rank, 2);
        // No component in the null space, spanned by (1, −1, 0, 0) and (0, 0, 1, 0).
        assert!((solution.x[0] - solution.x[1]).abs() < 1e-14);
        assert!(solution.x[2].abs() < 1e-14);
    }

    #[test]
    fn inconsistent_rank_deficient_system_gets_the_minimum_norm_least_squares_solution() {
        // Three rows, one repeated with a different right-hand side: rows (1,1,0,2), (2,2,0,1),
        // (1,1,0,2) with b = (1, 3, 5). Least squares on the row space x = (t, t, 0, u):
        // residuals 2t + 2u − 1, 4t + u − 3, 2t + 2u − 5 → the repeated rows average to 3:
        // 2t + 2u = 3 and 4t + u = 3 → t = 0.5, u = 1 again.
        let a: Vec<f64> = A.iter().chain(&A[..4]).copied().collect();
        let x = min_norm_lstsq(&a, 3, 4, &[1.0, 3.0, 5.0], NUMPY_RCOND).unwrap();
        assert_relative_eq!(x.as_slice(), [0.5, 0.5, 0.0, 1.0].as_slice(), epsilon = 1e-14);
    }

    #[test]
    fn minimum_norm_solution_matches_the_row_space_normal_equations() {
        // Tall, rank 2 of 3 columns (column 2 = column 0 + column 1). The minimum-norm solution
        // lies in the row space, spanned by r1 = (1, 0, 1) and r2 = (0, 1, 1): x = α r1 + β r2
        // with A r1 = (2, 1, 3, 3), A r2 = (1, 2, 3, 0), so (α, β) solve the normal equations
        // [[23, 13], [13, 14]] (α, β) = (10, 11).
        let a = [1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, -1.0, 1.0];
        let b = [1.0, 2.0, 2.0, 0.0];
        let x = min_norm_lstsq(&a, 4, 3, &b, NUMPY_RCOND).unwrap();
        let (g11, g12, g22, h1, h2) = (23.0, 13.0, 14.0, 10.0, 11.0);
        let det = g11 * g22 - g12 * g12;
        let alpha = (h1 * g22 - g12 * h2) / det;
        let beta = (g11 * h2 - g12 * h1) / det;
        assert_relative_eq!(x.as_slice(), [alpha, beta, alpha + beta].as_slice(), epsilon = 1e-13);
    }

    #[test]
    fn jacobi_from_the_identity_agrees_with_the_warm_start() {
        // The transpose of a wide, rank-deficient matrix (column 3 = column 0, row 2 = row 0 +
        // row 1), and its square upper-left block: the cold start (pure one-sided Jacobi) gives
        // the same σ and pinv·b.
        let a = [1.0, 2.0, -1.0, 1.0, 0.5, 3.0, 0.0, 2.0, 3.0, 1.5, 4.0, 2.0, 1.0, 4.0, 2.0];
        let square = [a[0], a[1], a[2], a[5], a[6], a[7], a[10], a[11], a[12]];
        for (rows, cols, data) in [(5, 3, transpose(&a, 3, 5)), (3, 3, square.to_vec())] {
            let b: Vec<f64> = (0..rows).map(|i| i as f64 - 0.7).collect();
            let warm = ThinSvd::new(&data, rows, cols, true, NUMPY_RCOND).unwrap();
            let cold = ThinSvd::new(&data, rows, cols, false, NUMPY_RCOND).unwrap();
            let (sw, sc) = (warm.sorted_singular_values(), cold.sorted_singular_values());
            assert_relative_eq!(sw.as_slice(), sc.as_slice(), epsilon = 1e-14);
            assert!(sw[1] > 1.0 && sw[2] < 1e-15, "rank 2: {sw:?}");
            let cutoff = NUMPY_RCOND * sw[0];
            let (xw, xc) = (warm.pseudo_inverse_times(&b, cutoff), cold.pseudo_inverse_times(&b, cutoff));
            assert_relative_eq!(xw.as_slice(), xc.as_slice(), epsilon = 1e-13);
        }
    }

    /// A random `rows × cols` matrix of rank `rank` (a product of random rows × rank and
    /// rank × cols factors), entries of either sign, with one column exactly zero.
    fn random_low_rank(rows: usize, cols: usize, rank: usize, seed: u64) -> Vec<f64> {
        use rand::RngExt;
        let mut rng = pamdp_core::seed::rng_from_seed(seed);
        let mut draw = |n: usize| (0..n).map(|_| 2.0 * rng.random::<f64>() - 1.0).collect::<Vec<f64>>();
        let (left, right) = (draw(rows * rank), draw(rank * cols));
        let mut a = vec![0.0; rows * cols];
        for i in 0..rows {
            for j in 0..cols - 1 {
                a[i * cols + j] = (0..rank).map(|k| left[i * rank + k] * right[k * cols + j]).sum();
            }
        }
        a
    }

    #[test]
    fn wide_solve_matches_the_normal_equations_of_the_rows() {
        // pinv(A) = Aᵀ·pinv(A·Aᵀ), and the squared singular values of A are those of the square,
        // symmetric A·Aᵀ (solved on the tall path): an independent route to what the QR-first
        // route gives, on wide matrices of full row rank and of lower rank, at eNAC's shape too.
        for (rows, cols, rank, seed) in [(6, 40, 6, 1), (6, 40, 4, 2), (50, 544, 30, 3), (12, 13, 12, 4)] {
            let a = random_low_rank(rows, cols, rank, seed);
            let b: Vec<f64> = (0..rows).map(|i| (i as f64 * 0.37).sin()).collect();
            let wide = min_norm_lstsq_svd(&a, rows, cols, &b, NUMPY_RCOND).unwrap();
            assert_eq!(wide.rank, rank);
            let am = DMatrix::from_row_slice(rows, cols, &a);
            let gram = &am * am.transpose();
            let gram_rows: Vec<f64> = gram.transpose().as_slice().to_vec();
            // The Gram matrix squares the condition number: its cut-off must be wider.
            let square = min_norm_lstsq_svd(&gram_rows, rows, rows, &b, 1e-12).unwrap();
            assert_eq!(square.rank, rank);
            // The Gram route loses κ(A·Aᵀ)·ε ≈ 10⁻⁹ relative here; a wrong route would be far off.
            let lambda_max = square.singular_values[0];
            for (sigma, lambda) in wide.singular_values.iter().zip(&square.singular_values).take(rank) {
                assert_relative_eq!(sigma * sigma, *lambda, epsilon = 1e-13 * lambda_max);
            }
            let reference = am.transpose() * DVector::from_vec(square.x);
            let x = DVector::from_column_slice(&wide.x);
            assert!((&x - &reference).amax() <= 1e-7 * reference.amax(), "{}", (&x - &reference).amax());
            // Least-squares optimality, Aᵀ(A·x − b) = 0, to the working precision of A itself.
            let normal = am.transpose() * (&am * &x - DVector::from_column_slice(&b));
            assert!(normal.amax() <= 1e-12 * lambda_max * x.amax().max(1.0), "{}", normal.amax());
            // The zero column gets no weight, and A·x reproduces b where b is reachable.
            assert!(wide.x[cols - 1].abs() <= 1e-15, "{}", wide.x[cols - 1]);
            if rank == rows {
                assert_relative_eq!((&am * &x).as_slice(), b.as_slice(), epsilon = 1e-11);
            }
        }
    }

    fn transpose(a: &[f64], rows: usize, cols: usize) -> Vec<f64> {
        (0..cols).flat_map(|j| (0..rows).map(move |i| a[i * cols + j])).collect()
    }

    #[test]
    fn zero_matrix_gives_zero() {
        let x = min_norm_lstsq(&[0.0; 6], 2, 3, &[1.0, -1.0], NUMPY_RCOND).unwrap();
        assert_eq!(x, vec![0.0; 3]);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert_eq!(min_norm_lstsq(&[], 0, 3, &[], 0.0), Err(LstsqError::Empty { rows: 0, cols: 3 }));
        assert_eq!(
            min_norm_lstsq(&A, 2, 3, &[1.0, 2.0], 0.0),
            Err(LstsqError::Shape { what: "matrix", expected: 6, got: 8 })
        );
        assert_eq!(
            min_norm_lstsq(&A, 2, 4, &[1.0], 0.0),
            Err(LstsqError::Shape { what: "right-hand side", expected: 2, got: 1 })
        );
        let mut nan = A;
        nan[5] = f64::NAN;
        assert_eq!(
            min_norm_lstsq(&nan, 2, 4, &[1.0, 2.0], 0.0),
            Err(LstsqError::NonFinite { what: "matrix", index: 5 })
        );
        assert_eq!(
            min_norm_lstsq(&A, 2, 4, &[1.0, f64::INFINITY], 0.0),
            Err(LstsqError::NonFinite { what: "right-hand side", index: 1 })
        );
        assert_eq!(min_norm_lstsq(&A, 2, 4, &[1.0, 2.0], -1e-15), Err(LstsqError::InvalidRcond(-1e-15)));
        assert_eq!(
            min_norm_lstsq(&A, 2, 4, &[1.0, 2.0], f64::NAN).unwrap_err().to_string(),
            "rcond must be finite and in [0, 1), got NaN"
        );
    }

    #[test]
    fn relative_cut_off_drops_tiny_singular_values() {
        // diag(1, 1e-16): with rcond 1e-15 the second direction is dropped, with 0 it is kept.
        let a = [1.0, 0.0, 0.0, 1e-16];
        let kept = min_norm_lstsq_svd(&a, 2, 2, &[1.0, 1e-16], 0.0).unwrap();
        assert_eq!((kept.rank, kept.x.clone()), (2, vec![1.0, 1.0]));
        let dropped = min_norm_lstsq_svd(&a, 2, 2, &[1.0, 1e-16], NUMPY_RCOND).unwrap();
        assert_eq!((dropped.rank, dropped.x), (1, vec![1.0, 0.0]));
        // The cut-off is relative: scaling A by 1e-20 changes nothing but the scale of x.
        let tiny = a.map(|v| v * 1e-20);
        let scaled = min_norm_lstsq_svd(&tiny, 2, 2, &[1e-20, 1e-36], NUMPY_RCOND).unwrap();
        assert_eq!(scaled.rank, 1);
        assert_relative_eq!(scaled.x.as_slice(), [1.0, 0.0].as_slice(), max_relative = 1e-14);
    }
}
