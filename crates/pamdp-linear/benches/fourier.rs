//! One evaluation of φ(s) for each of the four reference Fourier bases, fast (tabulated
//! trigonometry and angle addition) against direct (one cosine per feature).
//!
//! Run with `cargo bench -p pamdp-linear --bench fourier`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use pamdp_linear::q_features::{goal_mpdqn, goal_orig, platform_mpdqn, platform_orig};
use pamdp_linear::{FourierBasis, FourierSpec};

/// A state in the middle of the basis' normalised box, nudged so no feature is trivial.
fn mid_state(spec: &FourierSpec) -> Vec<f64> {
    spec.low.iter().zip(&spec.range).enumerate().map(|(i, (l, r))| l + r * (0.3 + 0.05 * i as f64)).collect()
}

fn fourier_eval(c: &mut Criterion) {
    let bases = [
        ("goal-orig", goal_orig()),
        ("goal-mpdqn", goal_mpdqn()),
        ("platform-orig", platform_orig()),
        ("platform-mpdqn", platform_mpdqn()),
    ];
    let mut group = c.benchmark_group("fourier/eval");
    for (name, spec) in bases {
        let s = mid_state(&spec);
        let mut basis = FourierBasis::new(spec).unwrap();
        let mut phi = vec![0.0; basis.len()];
        let n = basis.len();
        group.bench_function(format!("{name} ({n}) fast"), |b| b.iter(|| basis.eval(black_box(&s), &mut phi)));
        group.bench_function(format!("{name} ({n}) direct"), |b| b.iter(|| basis.eval_direct(black_box(&s), &mut phi)));
    }
    group.finish();
}

criterion_group!(benches, fourier_eval);
criterion_main!(benches);
