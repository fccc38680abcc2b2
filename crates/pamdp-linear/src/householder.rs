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
/// Blocked for the cache: the reflectors are formed [`PANEL`] columns at a time, and the later
/// columns then take the whole panel's reflectors four at a time ([`reflect4`]: one pass over
/// each reflector for four columns) while they are in cache. Every column still takes the
/// reflectors one after another, in order, with the same operations, so the result is bit for
/// bit that of the unblocked algorithm. Compiled also for AVX2 and AVX-512,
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
        let mut groups = tail.chunks_exact_mut(4 * m);
        for group in &mut groups {
            let (a, rest) = group.split_at_mut(m);
            let (b, rest) = rest.split_at_mut(m);
            let (c, d) = rest.split_at_mut(m);
            for k in start..end {
                reflect4(
                    &head[k * m + k + 1..(k + 1) * m],
                    tau[k],
                    [&mut a[k..], &mut b[k..], &mut c[k..], &mut d[k..]],
                );
            }
        }
        for later in groups.into_remainder().chunks_exact_mut(m) {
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

/// [`reflect`] on four targets at once: one pass over `v` for the four dot products and one for
/// the four updates, each target taking exactly [`reflect`]'s operations in its order (the same
/// sixteen lanes, the same tail and sums), so the bits are [`reflect`]'s.
#[inline(always)]
fn reflect4(v: &[f64], tau: f64, targets: [&mut [f64]; 4]) {
    if tau == 0.0 {
        return;
    }
    let [a, b, c, d] = targets;
    let (ta, tb, tc, td) = (&a[1..], &b[1..], &c[1..], &d[1..]);
    let mut lanes = [[0.0; 16]; 4];
    let (vc, vr) = v.as_chunks::<16>();
    let ((ac, ar), (bc, br), (cc, cr), (dc, dr)) =
        (ta.as_chunks::<16>(), tb.as_chunks::<16>(), tc.as_chunks::<16>(), td.as_chunks::<16>());
    for ((((x, ya), yb), yc), yd) in vc.iter().zip(ac).zip(bc).zip(cc).zip(dc) {
        for k in 0..16 {
            lanes[0][k] += x[k] * ya[k];
            lanes[1][k] += x[k] * yb[k];
            lanes[2][k] += x[k] * yc[k];
            lanes[3][k] += x[k] * yd[k];
        }
    }
    let tail = |y: &[f64]| -> f64 { vr.iter().zip(y).map(|(x, y)| x * y).sum() };
    let dots = [
        sum_lanes(&lanes[0], tail(ar)),
        sum_lanes(&lanes[1], tail(br)),
        sum_lanes(&lanes[2], tail(cr)),
        sum_lanes(&lanes[3], tail(dr)),
    ];
    let f = [tau * (a[0] + dots[0]), tau * (b[0] + dots[1]), tau * (c[0] + dots[2]), tau * (d[0] + dots[3])];
    a[0] -= f[0];
    b[0] -= f[1];
    c[0] -= f[2];
    d[0] -= f[3];
    let (ta, tb, tc, td) = (&mut a[1..], &mut b[1..], &mut c[1..], &mut d[1..]);
    for ((((&x, ya), yb), yc), yd) in
        v.iter().zip(ta.iter_mut()).zip(tb.iter_mut()).zip(tc.iter_mut()).zip(td.iter_mut())
    {
        *ya -= f[0] * x;
        *yb -= f[1] * x;
        *yc -= f[2] * x;
        *yd -= f[3] * x;
    }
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

    /// The textbook order: reflector k formed, then applied to every later column, one by one.
    fn factor_unblocked(columns: &mut [f64], m: usize, n: usize, tau: &mut [f64]) {
        for k in 0..n {
            let (head, tail) = columns.split_at_mut((k + 1) * m);
            tau[k] = form_reflector(&mut head[k * m + k..]);
            for later in tail.chunks_exact_mut(m) {
                reflect(&head[k * m + k + 1..], tau[k], &mut later[k..]);
            }
        }
    }

    /// Panels, groups of four later columns and their remainders change the order in which the
    /// columns are visited, never a column's own operations: the bits are the unblocked ones.
    #[test]
    fn blocking_keeps_the_bits_of_the_unblocked_factorisation() {
        for (m, n) in [(1, 1), (5, 3), (37, 21), (100, 50), (544, 50), (300, 64)] {
            let mut data: Vec<f64> = (0..m * n).map(|i| ((i * 7919 % 1009) as f64 - 504.0) / 97.0).collect();
            // A zero column and one already triangular (τ = 0 for both).
            data[2.min(n - 1) * m..(2.min(n - 1) + 1) * m].fill(0.0);
            if n > 5 {
                data[5 * m + 6..6 * m].fill(0.0);
            }
            let (mut blocked, mut tau_blocked) = (data.clone(), vec![0.0; n]);
            factor(&mut blocked, m, n, &mut tau_blocked);
            let (mut plain, mut tau_plain) = (data, vec![0.0; n]);
            factor_unblocked(&mut plain, m, n, &mut tau_plain);
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&tau_blocked), bits(&tau_plain), "τ of {m} × {n}");
            assert_eq!(bits(&blocked), bits(&plain), "factors of {m} × {n}");
        }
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
