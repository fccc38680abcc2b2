//! One eNAC regression (`EnacBatch::natural_gradient`, N = 50 rollouts) at the three sizes of the
//! experiments; the QR of a wide regression's Ψᵀ with Q applied to one vector, by
//! [`HouseholderQr`] and by nalgebra's `QR` (which must form Q first); and one softmax decision
//! (`softmax::select`) of each rule.
//!
//! Run with `cargo bench -p pamdp-linear --bench enac`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use pamdp_core::seed::rng_from_seed;
use pamdp_linear::enac::{BaselineFeatures, EnacBatch, NUMPY_RCOND};
use pamdp_linear::householder::HouseholderQr;
use pamdp_linear::softmax::{SoftmaxRule, select};
use rand::RngExt;

/// A full batch of 50 random rollouts for |θ| = `n_theta`; every tenth log-gradient column is
/// zero, as for never-used features, so Ψ is rank-deficient like the real batches.
fn random_batch(n_theta: usize, baseline: BaselineFeatures, seed: u64) -> EnacBatch {
    let mut rng = rng_from_seed(seed);
    let mut batch = EnacBatch::new(n_theta, baseline, 50);
    let mut g = vec![0.0; n_theta];
    while !batch.is_full() {
        for (j, x) in g.iter_mut().enumerate() {
            *x = if j % 10 == 9 { 0.0 } else { 20.0 * rng.random::<f64>() - 10.0 };
        }
        let s0 = [0.0, 30.0 * rng.random::<f64>() - 15.0];
        batch.push(&g, &s0, rng.random::<f64>());
    }
    batch
}

fn natural_gradient(c: &mut Criterion) {
    let mut group = c.benchmark_group("enac/natural_gradient-50-rollouts");
    let sizes = [
        ("goal-qpamdp-17-columns", 14, BaselineFeatures::GoalPlayerY),
        ("platform-qpamdp-31-columns", 30, BaselineFeatures::Constant),
        ("goal-direct-enac-3188-columns", 3 * 1057 + 14, BaselineFeatures::GoalPlayerY),
    ];
    for (name, n_theta, baseline) in sizes {
        let batch = random_batch(n_theta, baseline, 3);
        let mut w = vec![0.0; n_theta];
        group.bench_function(name, |b| b.iter(|| batch.natural_gradient(NUMPY_RCOND, black_box(&mut w)).unwrap()));
    }
    group.finish();
}

/// Factor Ψᵀ (columns × 50, entries in [−1, 1]) and apply Q to a 50-vector, as the wide solve
/// does: our reflectors against nalgebra's `qr()` then `q() · z`.
fn wide_qr(c: &mut Criterion) {
    let mut group = c.benchmark_group("lstsq/wide-qr-50-rows");
    for (name, cols) in [("platform-544-columns", 544), ("goal-3188-columns", 3188)] {
        let mut rng = rng_from_seed(5);
        let data: Vec<f64> = (0..cols * 50).map(|_| 2.0 * rng.random::<f64>() - 1.0).collect();
        let z: Vec<f64> = (0..50).map(|i| f64::from(i) - 25.0).collect();
        group.bench_function(format!("householder/{name}"), |b| {
            b.iter(|| HouseholderQr::new(black_box(data.clone()), cols, 50).q_times(&z))
        });
        group.bench_function(format!("nalgebra/{name}"), |b| {
            b.iter(|| {
                let qr = DMatrix::from_column_slice(cols, 50, black_box(&data)).qr();
                qr.q() * DVector::from_column_slice(&z)
            })
        });
    }
    group.finish();
}

fn softmax_select(c: &mut Criterion) {
    let mut group = c.benchmark_group("softmax/select-3-actions");
    let q = [0.4, 1.3, -0.2];
    let mut probs = [0.0; 3];
    for (name, rule, tau) in [
        ("orig-tau-1", SoftmaxRule::Orig, 1.0),
        ("mpdqn-tau-1", SoftmaxRule::Mpdqn, 1.0),
        ("mpdqn-greedy", SoftmaxRule::Mpdqn, 0.0),
    ] {
        let mut rng = rng_from_seed(9);
        group.bench_function(name, |b| b.iter(|| select(rule, black_box(&q), tau, &mut probs, &mut rng)));
    }
    group.finish();
}

criterion_group!(benches, natural_gradient, wide_qr, softmax_select);
criterion_main!(benches);
