//! A plain single-precision matrix product, the reference for the GFLOP/s a tuned kernel reaches
//! on this machine at the shapes of the deep agents' updates (`docs/deep-performance.md`).
//!
//! `C = A·B` (`A` `[M, K]`, `B` `[K, N]`, all row-major f32) through ndarray's `general_mat_mul`,
//! which hands f32 products to `matrixmultiply::sgemm` (single-threaded, AVX/FMA kernels chosen
//! at run time); ndarray is the safe way in, `sgemm` itself being an `unsafe fn` that this
//! workspace's `unsafe_code = "forbid"` rules out. Each benchmark's throughput is `2·M·K·N`
//! FLOPs, so criterion's `elem/s` is FLOP/s.
//!
//! ```text
//! cargo bench -p pamdp-deep --bench sgemm -- --warm-up-time 1 --measurement-time 3
//! ```

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ndarray::Array2;
use ndarray::linalg::general_mat_mul;

/// `(M, K, N)` and where the shape occurs (Platform MP-DQN: S = 9, P = 3, K = 3, hidden 128,
/// B = 128, so the multi-pass Q-network sees 384 rows of 12 inputs).
const SHAPES: [(usize, usize, usize, &str); 10] = [
    (128, 12, 128, "P-DQN Q layer 1 forward (128 rows, 12 → 128)"),
    (384, 12, 128, "MP-DQN Q layer 1 forward (3·128 rows)"),
    (128, 128, 3, "Q output layer forward (128 → 3)"),
    (384, 128, 3, "MP-DQN Q output layer forward"),
    (128, 384, 12, "MP-DQN Q layer 1 weight gradient (dWᵀ = xᵀ·dy, summed over 384 rows)"),
    (384, 3, 128, "MP-DQN Q output layer input gradient (dx = dy·W)"),
    (128, 9, 128, "parameter network layer 1 forward (9 → 128)"),
    (128, 256, 128, "Goal hidden-size product (256 inner)"),
    (128, 128, 128, "square 128"),
    (256, 256, 256, "square 256 (peak reference)"),
];

fn sgemm(c: &mut Criterion) {
    let mut group = c.benchmark_group("sgemm");
    for &(m, k, n, _) in &SHAPES {
        let a = Array2::from_shape_fn((m, k), |(i, j)| ((i * 7 + j * 3) % 17) as f32 / 17.0 - 0.5);
        let b = Array2::from_shape_fn((k, n), |(i, j)| ((i * 5 + j * 11) % 13) as f32 / 13.0 - 0.5);
        let mut out = Array2::<f32>::zeros((m, n));
        group.throughput(Throughput::Elements(2 * (m * k * n) as u64));
        group.bench_function(format!("{m}x{k}x{n}"), |bench| {
            bench.iter(|| {
                general_mat_mul(1.0, black_box(&a), black_box(&b), 0.0, &mut out);
                black_box(out[[0, 0]])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sgemm);
criterion_main!(benches);
