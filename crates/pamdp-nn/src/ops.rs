//! The two loops every product is made of, each with a fixed accumulation order.
//!
//! Call them inside [`crate::Kernel::run`]; they are `#[inline(always)]` so that the kernel
//! path's instructions apply to them.

/// The lanes of [`dot`]: 32 partial sums, four AVX2 registers, so that four independent chains
/// of fused multiply-adds hide their latency.
pub const LANES: usize = 32;

/// `Σ_i a_i·b_i` over [`LANES`] lanes: lane `l` accumulates the elements `i ≡ l (mod 32)` of the
/// leading multiple of 32 with fused multiply-adds, the tail accumulates the rest in order, and
/// the lanes are summed pairwise (`l` with `l + 16`, then `l + 8`, `l + 4`, `l + 2`, `l + 1`), then
/// the tail is added. Panics if the lengths differ.
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "dot of slices of different lengths");
    let mut acc = [0.0f32; LANES];
    let (a32, a_tail) = a.as_chunks::<LANES>();
    let (b32, b_tail) = b.as_chunks::<LANES>();
    for (x, y) in a32.iter().zip(b32) {
        for l in 0..LANES {
            acc[l] = x[l].mul_add(y[l], acc[l]);
        }
    }
    let mut tail = 0.0f32;
    for (x, y) in a_tail.iter().zip(b_tail) {
        tail = x.mul_add(*y, tail);
    }
    let mut width = LANES / 2;
    while width > 0 {
        for l in 0..width {
            acc[l] += acc[l + width];
        }
        width /= 2;
    }
    acc[0] + tail
}

/// `y_i ← α·x_i + y_i` with one fused multiply-add per element. Panics if the lengths differ.
#[inline(always)]
pub fn axpy(alpha: f32, x: &[f32], y: &mut [f32]) {
    assert_eq!(x.len(), y.len(), "axpy of slices of different lengths");
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi = alpha.mul_add(*xi, *yi);
    }
}

/// Outputs accumulated at once by [`fma_chain`]: eight AVX2 registers, enough independent
/// chains to keep both fused multiply-add units busy.
pub const BLOCK: usize = 64;

/// `out_j ← fma(a_{n−1}, M_{n−1,j}, … fma(a_0, M_{0,j}, out_j))` for every `j`: each output a
/// fused multiply-add chain over `t = 0 … n−1` in order, starting from its current value, with
/// `a_t = a[t·a_stride]` and `M_{t,j} = m[t·m_stride + j]`. The outputs are worked on in blocks
/// of [`BLOCK`], then 32, then one by one, each block kept in registers over the whole chain;
/// the result is that of `n` [`axpy`]s whatever the blocking. Panics if a slice is too short.
#[inline(always)]
pub fn fma_chain(a: &[f32], a_stride: usize, m: &[f32], m_stride: usize, n: usize, out: &mut [f32]) {
    let width = out.len();
    let mut j0 = 0;
    while j0 + BLOCK <= width {
        chain_block::<BLOCK>(a, a_stride, m, m_stride, n, j0, out);
        j0 += BLOCK;
    }
    if j0 + BLOCK / 2 <= width {
        chain_block::<{ BLOCK / 2 }>(a, a_stride, m, m_stride, n, j0, out);
        j0 += BLOCK / 2;
    }
    if j0 < width {
        let tail = &mut out[j0..];
        for t in 0..n {
            axpy(a[t * a_stride], &m[t * m_stride + j0..t * m_stride + width], tail);
        }
    }
}

#[inline(always)]
fn chain_block<const W: usize>(
    a: &[f32],
    a_stride: usize,
    m: &[f32],
    m_stride: usize,
    n: usize,
    j0: usize,
    out: &mut [f32],
) {
    let mut acc: [f32; W] = out[j0..j0 + W].try_into().expect("a block");
    for t in 0..n {
        let c = a[t * a_stride];
        let row: &[f32; W] = m[t * m_stride + j0..t * m_stride + j0 + W].try_into().expect("a block");
        for j in 0..W {
            acc[j] = c.mul_add(row[j], acc[j]);
        }
    }
    out[j0..j0 + W].copy_from_slice(&acc);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_sums_in_its_documented_order() {
        let n = 75;
        let a: Vec<f32> = (0..n).map(|i| 1.0 + i as f32 * 0.37).collect();
        let b: Vec<f32> = (0..n).map(|i| 0.5 - i as f32 * 0.11).collect();
        let mut lanes = [0.0f32; 32];
        for i in 0..64 {
            lanes[i % 32] = a[i].mul_add(b[i], lanes[i % 32]);
        }
        let mut tail = 0.0f32;
        for i in 64..n {
            tail = a[i].mul_add(b[i], tail);
        }
        for width in [16, 8, 4, 2, 1] {
            for l in 0..width {
                lanes[l] += lanes[l + width];
            }
        }
        assert_eq!(dot(&a, &b).to_bits(), (lanes[0] + tail).to_bits());
        let exact: f64 = a.iter().zip(&b).map(|(x, y)| f64::from(*x) * f64::from(*y)).sum();
        assert!((f64::from(dot(&a, &b)) - exact).abs() < 1e-5 * exact.abs());
    }

    #[test]
    fn fma_chain_equals_its_axpys() {
        for width in [3, 32, 45, 70, 64, 100, 130] {
            let n = 5;
            let a: Vec<f32> = (0..n * 2).map(|i| 0.3 - i as f32 * 0.17).collect();
            let m: Vec<f32> = (0..n * (width + 1)).map(|i| ((i * 37) % 23) as f32 * 0.01 - 0.1).collect();
            let init: Vec<f32> = (0..width).map(|j| j as f32 * 0.5).collect();
            let mut want = init.clone();
            for t in 0..n {
                axpy(a[t * 2], &m[t * (width + 1)..t * (width + 1) + width], &mut want);
            }
            let mut got = init.clone();
            fma_chain(&a, 2, &m, width + 1, n, &mut got);
            assert_eq!(got, want, "width {width}");
        }
    }

    #[test]
    fn axpy_is_one_rounding_per_element() {
        let mut y = vec![1.0f32, -2.0, 3.0];
        axpy(0.1, &[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![0.1f32.mul_add(1.0, 1.0), 0.1f32.mul_add(2.0, -2.0), 0.1f32.mul_add(3.0, 3.0)]);
    }
}
