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
#[inline(always)]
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
    sum_lanes(&lanes, tail)
}

/// The sixteen lanes of [`dot`] summed pairwise, then `tail`. Kept out of line: inlined, this
/// tree of pairs leads LLVM to vectorise the lanes' loop two at a time, whatever the vector width.
#[inline(never)]
fn sum_lanes(lanes: &[f64; 16], tail: f64) -> f64 {
    let halves: [f64; 8] = std::array::from_fn(|k| lanes[k] + lanes[k + 8]);
    let quarters: [f64; 4] = std::array::from_fn(|k| halves[k] + halves[k + 4]);
    (quarters[0] + quarters[2]) + (quarters[1] + quarters[3]) + tail
}

/// Reflectors formed together before they are applied to the later columns (see [`factor`]).
const PANEL: usize = 16;

/// Overwrites the column-major m × n `columns` with T and the reflectors' tails, and `tau`
/// with their factors (LAPACK `dgeqr2`'s reflectors).
///
/// Blocked for the cache: the reflectors are formed [`PANEL`] columns at a time, and each
/// later column then takes the whole panel's reflectors while it is in cache. Every column
/// still takes the reflectors one after another, in order, with the same operations, so the
/// result is bit for bit that of the unblocked algorithm. Compiled also for AVX2 and AVX-512,
/// chosen at run time: the same sums in the same order on wider vectors (Rust never fuses a
/// multiply and an add), so the bits do not depend on the CPU either.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn factor(columns: &mut [f64], m: usize, n: usize, tau: &mut [f64]) {
    for start in (0..n).step_by(PANEL) {
        let end = (start + PANEL).min(n);
        for k in start..end {
            let (head, tail) = columns.split_at_mut((k + 1) * m);
            tau[k] = form_reflector(&mut head[k * m + k..]);
            for later in tail[..(end - k - 1) * m].chunks_exact_mut(m) {
                reflect(&head[k * m + k + 1..], tau[k], &mut later[k..]);
            }
        }
        let (head, tail) = columns.split_at_mut(end * m);
        for later in tail.chunks_exact_mut(m) {
            for k in start..end {
                reflect(&head[k * m + k + 1..(k + 1) * m], tau[k], &mut later[k..]);
            }
        }
    }
}

/// Turns `column = (α, x)` into `(β, v)`, the reflector `H = I − τ (1, v)(1, v)ᵀ` that maps it
/// onto `β e_1`, and returns τ (0, and `column` unchanged, if x = 0: H = I).
#[inline(always)]
fn form_reflector(column: &mut [f64]) -> f64 {
    let alpha = column[0];
    let below = dot(&column[1..], &column[1..]);
    if below == 0.0 {
        return 0.0;
    }
    let norm = (alpha * alpha + below).sqrt();
    let beta = if alpha >= 0.0 { -norm } else { norm };
    let inverse = 1.0 / (alpha - beta);
    column[1..].iter_mut().for_each(|x| *x *= inverse);
    column[0] = beta;
    (beta - alpha) / beta
}

/// `target ← H target` for the reflector with tail `v` and factor τ (nothing when τ = 0).
#[inline(always)]
fn reflect(v: &[f64], tau: f64, target: &mut [f64]) {
    if tau == 0.0 {
        return;
    }
    let f = tau * (target[0] + dot(v, &target[1..]));
    target[0] -= f;
    target[1..].iter_mut().zip(v).for_each(|(x, &v_i)| *x -= f * v_i);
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
        factor(&mut columns, m, n, &mut tau);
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
            reflect(&self.factors[k * self.m + k + 1..(k + 1) * self.m], self.tau[k], &mut y[k..]);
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
