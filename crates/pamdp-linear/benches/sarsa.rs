//! One Sarsa(λ) update (`docs/algorithms.md` §4) at the sizes of the reference bases: Goal (1057
//! features), Platform ORIG (171) and Platform MPDQN (2401), three actions each, with and
//! without the adaptive-α bound.

use criterion::{Criterion, criterion_group, criterion_main};
use pamdp_core::seed::rng_from_seed;
use pamdp_linear::{AlphaBound, LinearQ, SarsaLambda, SarsaParams, StepSize, Transition, TruncationRule};
use rand::RngExt;
use std::hint::black_box;

fn bench_update(c: &mut Criterion, name: &str, n: usize, alpha: StepSize) {
    let mut rng = rng_from_seed(1);
    let phi: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
    let phi_next: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
    let nu: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
    let params = SarsaParams {
        alpha,
        lambda: 0.5,
        gamma: 0.999,
        smdp_discount: true,
        bootstrap_terminal: false,
        truncation: TruncationRule::AsTerminal,
    };
    let mut sarsa = SarsaLambda::new(params, 3, &nu);
    let mut q = LinearQ::zeros(3, n);
    let mut step = 0usize;
    c.bench_function(&format!("sarsa_update/{name}"), |b| {
        b.iter(|| {
            step += 1;
            let t = Transition {
                phi: &phi,
                action: step % 3,
                reward: 0.01,
                phi_next: &phi_next,
                action_next: (step + 1) % 3,
                terminated: false,
                truncated: false,
                frames: 20,
            };
            black_box(sarsa.update(&mut q, black_box(&t)).unwrap())
        })
    });
}

fn sarsa(c: &mut Criterion) {
    bench_update(c, "goal-1057-fixed", 1057, StepSize::Fixed { alpha: 0.01 });
    bench_update(c, "platform-orig-171-adaptive", 171, StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Orig });
    bench_update(c, "platform-mpdqn-2401-adaptive", 2401, StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Mpdqn });
}

criterion_group!(benches, sarsa);
criterion_main!(benches);
