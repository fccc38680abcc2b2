//! A Householder QR of a tall matrix kept as its reflectors, `M = Q·T` with
//! `Q = H_0 H_1 ⋯ H_{n−1}` (m × n, orthonormal columns, never formed) and T upper triangular:
//! what the wide least-squares solve of [`crate::lstsq`] needs — T, and Q applied to one vector.
//!
//! nalgebra's `QR` offers T and an explicit Q, but no product Q·z without forming Q, which costs
//! as much again as the factorisation (`benches/enac.rs` times both on direct eNAC's shapes).
//! The reflectors are LAPACK `dgeqr2`'s: `H_k = I − τ_k v_k v_kᵀ` with `v_k = (0…0, 1, v_{k+1:m})`,
//! chosen so that H_k maps column k below the diagonal onto `β_k e_k`, `|β_k|` its norm.

/// `x · y` in sixteen interleaved lanes: enough independent sums to keep the adder busy on long
/// columns (four lanes leave a dot of 3188 waiting on one chain of additions).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    debug_assert_eq!(x.len(), y.len());
    let mut lanes = [0.0; 16];
    let (xc, xr) = x.as_chunks::<16>();
    let (yc, yr) = y.as_chunks::<16>();
    for (a, b) in xc.iter().zip(yc) {
        for k in 0..16 {
            lanes[k] += a[k] * b[k];
        }
    }
    let tail: f64 = xr.iter().zip(yr).map(|(a, b)| a * b).sum();
    let halves: [f64; 8] = std::array::from_fn(|k| lanes[k] + lanes[k + 8]);
    let quarters: [f64; 4] = std::array::from_fn(|k| halves[k] + halves[k + 4]);
    (quarters[0] + quarters[2]) + (quarters[1] + quarters[3]) + tail
}

/// The factorisation `M = Q·T` of a column-major m × n matrix (m ≥ n).
#[derive(Debug, Clone, PartialEq)]
pub struct HouseholderQr {
    /// m, the rows.
    m: usize,
    /// n, the columns.
    n: usize,
    /// Column-major m × n: T on and above the diagonal, the tails `v_{k+1:m}` of the reflectors
    /// below it.
    factors: Vec<f64>,
    /// τ_k of each reflector (0: H_k = I, column k was already zero below the diagonal).
    tau: Vec<f64>,
}

impl HouseholderQr {
    /// Factors the column-major m × n matrix `columns` (m ≥ n, `columns.len() == m·n`), whose
    /// entries should be of order one or less (no scaling is done against overflow).
    pub fn new(mut columns: Vec<f64>, m: usize, n: usize) -> Self {
        assert!(m >= n && columns.len() == m * n, "HouseholderQr takes a tall m × n matrix, got {m} × {n}");
        let mut tau = vec![0.0; n];
        for k in 0..n {
            let (head, tail) = columns.split_at_mut((k + 1) * m);
            let column = &mut head[k * m + k..];
            let alpha = column[0];
            let below = dot(&column[1..], &column[1..]);
            if below == 0.0 {
                continue;
            }
            let norm = (alpha * alpha + below).sqrt();
            let beta = if alpha >= 0.0 { -norm } else { norm };
            tau[k] = (beta - alpha) / beta;
            let inverse = 1.0 / (alpha - beta);
            column[1..].iter_mut().for_each(|x| *x *= inverse);
            column[0] = beta;
            let v = &column[1..];
            for later in tail.chunks_exact_mut(m) {
                let target = &mut later[k..];
                let f = tau[k] * (target[0] + dot(v, &target[1..]));
                target[0] -= f;
                target[1..].iter_mut().zip(v).for_each(|(x, &v_i)| *x -= f * v_i);
            }
        }
        Self { m, n, factors: columns, tau }
    }

    /// T, n × n upper triangular, column-major (equivalently Tᵀ row-major).
    pub fn triangular_factor(&self) -> Vec<f64> {
        let mut t = vec![0.0; self.n * self.n];
        for (k, column) in t.chunks_exact_mut(self.n).enumerate() {
            column[..=k].copy_from_slice(&self.factors[k * self.m..k * self.m + k + 1]);
        }
        t
    }

    /// Q·z (length m) for z of length n: `H_0 ⋯ H_{n−1} (z, 0…0)`.
    pub fn q_times(&self, z: &[f64]) -> Vec<f64> {
        assert_eq!(z.len(), self.n, "Q·z takes a vector of length n");
        let mut y = vec![0.0; self.m];
        y[..self.n].copy_from_slice(z);
        for k in (0..self.n).rev() {
            if self.tau[k] == 0.0 {
                continue;
            }
            let v = &self.factors[k * self.m + k + 1..(k + 1) * self.m];
            let target = &mut y[k..];
            let f = self.tau[k] * (target[0] + dot(v, &target[1..]));
            target[0] -= f;
            target[1..].iter_mut().zip(v).for_each(|(x, &v_i)| *x -= f * v_i);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Column-major 4 × 3 with a zero column.
    fn example() -> Vec<f64> {
        vec![3.0, 4.0, 0.0, 0.0, /* */ 0.0, 0.0, 0.0, 0.0, /* */ 1.0, -2.0, 5.0, 0.5]
    }

    fn product(m: usize, n: usize, left: &[f64], right: &[f64], inner: usize) -> Vec<f64> {
        // Column-major (m × inner)·(inner × n).
        let mut out = vec![0.0; m * n];
        for j in 0..n {
            for k in 0..inner {
                for i in 0..m {
                    out[j * m + i] += left[k * m + i] * right[j * inner + k];
                }
            }
        }
        out
    }

    #[test]
    fn first_column_by_hand() {
        // Column 0 = (3, 4, 0, 0): norm 5, α = 3 ≥ 0 so β = −5, τ = (−5 − 3)/(−5) = 1.6.
        let qr = HouseholderQr::new(example(), 4, 3);
        assert_eq!(qr.tau[0], 1.6);
        assert_eq!(qr.factors[0], -5.0);
        // The zero column needs no reflector.
        assert_eq!(qr.tau[1], 0.0);
    }

    #[test]
    fn q_times_t_rebuilds_the_matrix_and_q_is_orthonormal() {
        for (m, n, data) in [(4, 3, example()), (7, 4, (0..28).map(|i| ((i * 7 % 11) as f64 - 5.0) / 5.0).collect())] {
            let qr = HouseholderQr::new(data.clone(), m, n);
            let t = qr.triangular_factor();
            for j in 0..n {
                for i in j + 1..n {
                    assert_eq!(t[j * n + i], 0.0, "T is upper triangular");
                }
            }
            // Q column by column: Q·e_j.
            let q: Vec<f64> = (0..n)
                .flat_map(|j| qr.q_times(&(0..n).map(|k| f64::from(u8::from(k == j))).collect::<Vec<_>>()))
                .collect();
            assert_relative_eq!(product(m, n, &q, &t, n).as_slice(), data.as_slice(), epsilon = 1e-14);
            for a in 0..n {
                for b in 0..n {
                    let qa_qb = dot(&q[a * m..(a + 1) * m], &q[b * m..(b + 1) * m]);
                    assert_relative_eq!(qa_qb, f64::from(u8::from(a == b)), epsilon = 1e-14);
                }
            }
        }
    }
}
