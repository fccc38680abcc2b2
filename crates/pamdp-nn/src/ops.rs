//! The loops every product is made of, each with a fixed accumulation order.
//!
//! Call them inside [`crate::Kernel::run`]; they are `#[inline(always)]` so that the kernel
//! path's instructions apply to them.

use crate::kernel::{Kernel, KernelPath};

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
    reduce(acc, tail)
}

/// [`dot`]'s pairwise sum of its lanes plus its tail: lane `l` plus lane `l + 16`, then `+ 8`,
/// `+ 4`, `+ 2`, `+ 1`, each level written out over fixed-size arrays so that the lanes stay in
/// registers (a loop over a varying width keeps them in memory, and the dot's main loop with them).
#[inline(always)]
fn reduce(acc: [f32; LANES], tail: f32) -> f32 {
    let h16 = halve::<32, 16>(&acc);
    let h8 = halve::<16, 8>(&h16);
    let h4 = halve::<8, 4>(&h8);
    let h2 = halve::<4, 2>(&h4);
    (h2[0] + h2[1]) + tail
}

/// `out_l = v_l + v_{l + H}` for `l < H` (`N = 2H`).
#[inline(always)]
fn halve<const N: usize, const H: usize>(v: &[f32; N]) -> [f32; H] {
    let mut out = [0.0f32; H];
    for l in 0..H {
        out[l] = v[l] + v[l + H];
    }
    out
}

/// `y_i ← α·x_i + y_i` with one fused multiply-add per element. Panics if the lengths differ.
#[inline(always)]
pub fn axpy(alpha: f32, x: &[f32], y: &mut [f32]) {
    assert_eq!(x.len(), y.len(), "axpy of slices of different lengths");
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi = alpha.mul_add(*xi, *yi);
    }
}

/// Chains of [`serial_dots`] interleaved: enough independent fused multiply-adds in flight to
/// hide their latency.
const SERIAL_GROUP: usize = 8;

/// `out[t·out_stride] = fma(a_{t,n−1}, c_{n−1}, … fma(a_{t,0}, c_0, 0))` for `t < count`, with
/// `a_{t,i} = a[t·a_step + i]`: single outputs of a wide product (the chain over `i` in order
/// that [`fma_chain`] makes for each output), eight chains at a time so that they overlap
/// instead of waiting on each other. Panics if a slice is too short.
#[inline(always)]
pub fn serial_dots(a: &[f32], a_step: usize, c: &[f32], n: usize, count: usize, out: &mut [f32], out_stride: usize) {
    let c = &c[..n];
    let row = |t: usize| &a[t * a_step..t * a_step + n];
    let mut t0 = 0;
    while t0 + SERIAL_GROUP <= count {
        let rows: [&[f32]; SERIAL_GROUP] = std::array::from_fn(|g| row(t0 + g));
        let mut acc = [0.0f32; SERIAL_GROUP];
        for (i, &ci) in c.iter().enumerate() {
            for g in 0..SERIAL_GROUP {
                acc[g] = rows[g][i].mul_add(ci, acc[g]);
            }
        }
        for (g, v) in acc.into_iter().enumerate() {
            out[(t0 + g) * out_stride] = v;
        }
        t0 += SERIAL_GROUP;
    }
    for t in t0..count {
        out[t * out_stride] = row(t).iter().zip(c).fold(0.0f32, |acc, (&x, &ci)| x.mul_add(ci, acc));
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
    Chain { a, a_stride, m, m_stride, n }.run(None, out, |_| {});
}

/// [`fma_chain`] with contiguous coefficients (`a_t = a[t]`) starting from `init` instead of
/// `out`'s values (`out_j ← chain from init_j`), each finished block of outputs passed through
/// `finish` (an element-wise map, e.g. an activation) before it is stored: one pass over `out`
/// instead of a copy, the chain and the map. Panics if a slice is too short.
#[inline(always)]
pub fn fma_chain_from(
    init: &[f32],
    a: &[f32],
    m: &[f32],
    m_stride: usize,
    n: usize,
    out: &mut [f32],
    finish: impl Fn(&mut [f32]),
) {
    Chain { a, a_stride: 1, m, m_stride, n }.run(Some(init), out, finish);
}

/// The terms of one [`fma_chain`]: `a_t = a[t·a_stride]`, `M_{t,j} = m[t·m_stride + j]`, `t < n`.
#[derive(Clone, Copy)]
struct Chain<'a> {
    a: &'a [f32],
    a_stride: usize,
    m: &'a [f32],
    m_stride: usize,
    n: usize,
}

impl Chain<'_> {
    /// Every output of `out` in blocks of [`BLOCK`], then 32, then one by one, each started from
    /// `init` (or `out` itself) and passed through `finish` before it is stored.
    #[inline(always)]
    fn run(&self, init: Option<&[f32]>, out: &mut [f32], finish: impl Fn(&mut [f32])) {
        let width = out.len();
        let mut j0 = 0;
        while j0 + BLOCK <= width {
            self.block::<BLOCK>(init, j0, out, &finish);
            j0 += BLOCK;
        }
        if j0 + BLOCK / 2 <= width {
            self.block::<{ BLOCK / 2 }>(init, j0, out, &finish);
            j0 += BLOCK / 2;
        }
        if j0 < width {
            let tail = &mut out[j0..];
            if let Some(init) = init {
                tail.copy_from_slice(&init[j0..width]);
            }
            for t in 0..self.n {
                axpy(self.a[t * self.a_stride], &self.m[t * self.m_stride + j0..t * self.m_stride + width], tail);
            }
            finish(tail);
        }
    }

    /// Outputs `j0 … j0 + W`, kept in registers over the whole chain.
    #[inline(always)]
    fn block<const W: usize>(&self, init: Option<&[f32]>, j0: usize, out: &mut [f32], finish: &impl Fn(&mut [f32])) {
        let start = init.unwrap_or(out);
        let mut acc: [f32; W] = start[j0..j0 + W].try_into().expect("a block");
        for t in 0..self.n {
            let c = self.a[t * self.a_stride];
            let row: &[f32; W] =
                self.m[t * self.m_stride + j0..t * self.m_stride + j0 + W].try_into().expect("a block");
            fma_row(c, row, &mut acc);
        }
        finish(&mut acc);
        out[j0..j0 + W].copy_from_slice(&acc);
    }
}

/// Where the chains of [`fma_chains`] read and write: chain `c` (of `count`) computes
/// `out[c·out_step + j] ← fma(a_{c,n−1}, M_{n−1,j}, … fma(a_{c,0}, M_{0,j}, out[c·out_step + j]))`
/// for `j < width`, with `a_{c,t} = a[c·a_step + t·a_stride]` and `M_{t,j} = m[t·m_stride + j]`.
#[derive(Debug, Clone, Copy)]
pub struct Chains {
    /// Number of chains.
    pub count: usize,
    /// Terms per chain (`t = 0 … n−1`).
    pub n: usize,
    /// Outputs per chain.
    pub width: usize,
    /// Distance in `a` between consecutive chains' first coefficients.
    pub a_step: usize,
    /// Distance in `a` between consecutive terms of one chain.
    pub a_stride: usize,
    /// Distance in `m` between consecutive terms' rows.
    pub m_stride: usize,
    /// Distance in `out` between consecutive chains' outputs.
    pub out_step: usize,
}

impl Chains {
    /// Row times matrix, `count` times: chain `c` takes row `c` of `a` (`[count, n]`) times
    /// `M` (`[n, width]`) into row `c` of `out` (`[count, width]`) — a forward pass or an input
    /// gradient over a batch of rows.
    pub fn rows(count: usize, n: usize, width: usize) -> Chains {
        Chains { count, n, width, a_step: n, a_stride: 1, m_stride: width, out_step: width }
    }

    /// Column times matrix, `count` times: chain `c` takes column `c` of `a` (`[n, a_width]`,
    /// summed over its `n` rows) times `M` (`[n, width]`) into row `c` of `out`
    /// (`[count, width]`) — a weight gradient summed over a batch.
    pub fn columns(count: usize, n: usize, a_width: usize, width: usize) -> Chains {
        Chains { count, n, width, a_step: 1, a_stride: a_width, m_stride: width, out_step: width }
    }
}

/// Where every chain of [`fma_chains`] starts.
#[derive(Debug, Clone, Copy)]
pub enum Start<'a> {
    /// From `out`'s current values (accumulate into them).
    Out,
    /// From zero.
    Zero,
    /// From `row[j]` for output `j`, the same row for every chain (a bias): no copy of it into
    /// `out` beforehand.
    Row(&'a [f32]),
}

impl Start<'_> {
    /// The starting values of outputs `j0 … j0 + W` of the chain writing `out[o …]`.
    #[inline(always)]
    fn block<const W: usize>(self, out: &[f32], o: usize, j0: usize) -> [f32; W] {
        match self {
            Start::Out => out[o..o + W].try_into().expect("a block"),
            Start::Zero => [0.0; W],
            Start::Row(row) => row[j0..j0 + W].try_into().expect("a block"),
        }
    }
}

/// Several [`fma_chain`]s over the same matrix `M` at once (layout in [`Chains`]), each started
/// as `start` says and with the bits of its own [`fma_chain`] from those values: a tile of
/// chains × outputs is kept in registers over the whole chain, so that every load of `M` serves
/// several chains. The tile suits the path: 4 chains × 64 outputs on
/// [`crate::KernelPath::Avx512`] (sixteen 16-lane registers), 3 × 32 elsewhere (twelve 8-lane
/// registers); leftover chains and outputs go through [`fma_chain`]. Panics if a slice is too
/// short.
#[inline(always)]
pub fn fma_chains(kern: &Kernel, l: &Chains, start: Start, a: &[f32], m: &[f32], out: &mut [f32]) {
    if kern.path() == KernelPath::Avx512 {
        tiled::<4, 64>(l, start, a, m, out);
    } else {
        tiled::<3, 32>(l, start, a, m, out);
    }
}

/// The tiles of [`fma_chains`]: `R` chains × `W` outputs at a time, `R` being 3 or 4.
#[inline(always)]
fn tiled<const R: usize, const W: usize>(l: &Chains, start: Start, a: &[f32], m: &[f32], out: &mut [f32]) {
    const { assert!(R == 3 || R == 4, "a tile is 3 or 4 chains high") };
    let mut c0 = 0;
    while c0 + R <= l.count {
        let mut j0 = 0;
        while j0 + W <= l.width {
            if R == 4 {
                tile4::<W>(l, start, c0, j0, a, m, out);
            } else {
                tile3::<W>(l, start, c0, j0, a, m, out);
            }
            j0 += W;
        }
        if j0 < l.width {
            for c in c0..c0 + R {
                chain_at(l, start, c, j0, a, m, out);
            }
        }
        c0 += R;
    }
    for c in c0..l.count {
        chain_at(l, start, c, 0, a, m, out);
    }
}

/// Chain `c`'s outputs from `j0` on, by [`fma_chain`].
#[inline(always)]
fn chain_at(l: &Chains, start: Start, c: usize, j0: usize, a: &[f32], m: &[f32], out: &mut [f32]) {
    let o = c * l.out_step;
    let chain = Chain { a: &a[c * l.a_step..], a_stride: l.a_stride, m: &m[j0..], m_stride: l.m_stride, n: l.n };
    let out = &mut out[o + j0..o + l.width];
    match start {
        Start::Out => chain.run(None, out, |_| {}),
        Start::Zero => {
            out.fill(0.0);
            chain.run(None, out, |_| {});
        }
        Start::Row(row) => chain.run(Some(&row[j0..l.width]), out, |_| {}),
    }
}

/// `acc_j ← fma(c, row_j, acc_j)` for every `j`.
#[inline(always)]
fn fma_row<const W: usize>(c: f32, row: &[f32; W], acc: &mut [f32; W]) {
    for j in 0..W {
        acc[j] = c.mul_add(row[j], acc[j]);
    }
}

/// A tile function of [`tiled`]: chains `c0 …` (one accumulator each, named) × outputs
/// `j0 … j0 + W`, kept in registers over the whole chain. Written out per tile height so that
/// every accumulator is a separate array the compiler keeps in registers.
macro_rules! tile {
    ($name:ident, $($acc:ident = $r:literal),+) => {
        #[inline(always)]
        fn $name<const W: usize>(
            l: &Chains,
            start: Start,
            c0: usize,
            j0: usize,
            a: &[f32],
            m: &[f32],
            out: &mut [f32],
        ) {
            $( let mut $acc: [f32; W] = start.block(out, (c0 + $r) * l.out_step + j0, j0); )+
            for t in 0..l.n {
                let at = c0 * l.a_step + t * l.a_stride;
                let row: &[f32; W] = m[t * l.m_stride + j0..t * l.m_stride + j0 + W].try_into().expect("a block");
                $( fma_row(a[at + $r * l.a_step], row, &mut $acc); )+
            }
            $(
                let o = (c0 + $r) * l.out_step + j0;
                out[o..o + W].copy_from_slice(&$acc);
            )+
        }
    };
}

tile!(tile3, acc0 = 0, acc1 = 1, acc2 = 2);
tile!(tile4, acc0 = 0, acc1 = 1, acc2 = 2, acc3 = 3);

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
    fn fma_chain_from_starts_from_its_init_and_maps_each_block() {
        for width in [3, 32, 45, 70, 130] {
            let n = 4;
            let a: Vec<f32> = (0..n).map(|i| 0.7 - i as f32 * 0.31).collect();
            let m: Vec<f32> = (0..n * width).map(|i| ((i * 29) % 17) as f32 * 0.02 - 0.15).collect();
            let init: Vec<f32> = (0..width).map(|j| j as f32 * 0.01 - 0.2).collect();
            let mut want = init.clone();
            fma_chain(&a, 1, &m, width, n, &mut want);
            want.iter_mut().for_each(|v| *v = v.max(0.0));
            let mut got = vec![f32::NAN; width];
            fma_chain_from(&init, &a, &m, width, n, &mut got, |v| v.iter_mut().for_each(|x| *x = x.max(0.0)));
            assert_eq!(got, want, "width {width}");
        }
    }

    #[test]
    fn fma_chains_equal_their_single_chains_from_every_start_on_every_path() {
        let kernels: Vec<Kernel> = Kernel::available().collect();
        for (count, width) in [(1, 3), (3, 32), (4, 64), (5, 70), (9, 130), (13, 256), (7, 17)] {
            let n = 6;
            let l = Chains { count, n, width, a_step: n + 1, a_stride: 1, m_stride: width + 3, out_step: width + 2 };
            let a: Vec<f32> = (0..count * (n + 1)).map(|i| 0.4 - i as f32 * 0.013).collect();
            let m: Vec<f32> = (0..n * (width + 3)).map(|i| ((i * 37) % 23) as f32 * 0.01 - 0.1).collect();
            let init: Vec<f32> = (0..count * (width + 2)).map(|j| (j % 11) as f32 * 0.25).collect();
            let mut want = init.clone();
            for c in 0..count {
                let o = c * l.out_step;
                fma_chain(&a[c * l.a_step..], 1, &m, l.m_stride, n, &mut want[o..o + width]);
            }
            let bias: Vec<f32> = (0..width).map(|j| 0.5 - j as f32 * 0.03).collect();
            let mut from_bias = init.clone();
            let mut from_zero = init.clone();
            for c in 0..count {
                let o = c * l.out_step;
                from_bias[o..o + width].copy_from_slice(&bias);
                fma_chain(&a[c * l.a_step..], 1, &m, l.m_stride, n, &mut from_bias[o..o + width]);
                from_zero[o..o + width].fill(0.0);
                fma_chain(&a[c * l.a_step..], 1, &m, l.m_stride, n, &mut from_zero[o..o + width]);
            }
            for kern in &kernels {
                for (start, want) in [(Start::Out, &want), (Start::Row(&bias), &from_bias), (Start::Zero, &from_zero)] {
                    let mut got = init.clone();
                    kern.run(|| fma_chains(kern, &l, start, &a, &m, &mut got));
                    assert_eq!(&got, want, "{count} chains × {width} from {start:?} on {}", kern.path());
                }
            }
        }
    }

    #[test]
    fn serial_dots_are_the_chains_in_order() {
        for count in [1, 7, 8, 9, 19] {
            let (n, a_step, out_stride) = (13, 15, 3);
            let a: Vec<f32> = (0..count * a_step).map(|i| ((i * 31) % 19) as f32 * 0.07 - 0.6).collect();
            let c: Vec<f32> = (0..n).map(|i| 0.9 - i as f32 * 0.11).collect();
            let mut got = vec![f32::NAN; count * out_stride];
            serial_dots(&a, a_step, &c, n, count, &mut got, out_stride);
            for t in 0..count {
                let mut want = [0.0f32];
                for i in 0..n {
                    axpy(a[t * a_step + i], &c[i..i + 1], &mut want);
                }
                assert_eq!(got[t * out_stride].to_bits(), want[0].to_bits(), "chain {t} of {count}");
            }
        }
    }

    #[test]
    fn axpy_is_one_rounding_per_element() {
        let mut y = vec![1.0f32, -2.0, 3.0];
        axpy(0.1, &[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![0.1f32.mul_add(1.0, 1.0), 0.1f32.mul_add(2.0, -2.0), 0.1f32.mul_add(3.0, 3.0)]);
    }
}
