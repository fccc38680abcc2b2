//! The eNAC regression and step against the reference batches
//! (`data/golden/learners/enac_*.json`, `docs/algorithms.md` §12; the regression is that of §5.1
//! and §5.3).

mod common;

use common::{close, load, scaled_deviation};

use pamdp_linear::enac::{BaselineFeatures, EnacBatch, EnacParams, NUMPY_RCOND, apply_step};
use serde::Deserialize;

/// One recorded batch of N rollouts.
#[derive(Deserialize)]
struct Batch {
    label: String,
    #[serde(rename = "N")]
    n: usize,
    n_theta: usize,
    g: Vec<Vec<f64>>,
    phi0: Vec<Vec<f64>>,
    #[serde(rename = "R")]
    r: Vec<f64>,
    singular_values: Vec<f64>,
    w: Vec<f64>,
    w_normalised: Option<Vec<f64>>,
    beta: f64,
    theta_before: Vec<f64>,
    theta_after: Vec<f64>,
}

/// An `enac_*.json` file.
#[derive(Deserialize)]
struct File {
    normalise: bool,
    batches: Vec<Batch>,
}

/// The largest `|mine − ref| / max(1, |ref|)`.
fn max_scaled_deviation(mine: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(mine.len(), reference.len());
    mine.iter().zip(reference).map(|(m, r)| scaled_deviation(*m, *r)).fold(0.0, f64::max)
}

/// A start state whose baseline features are the recorded φ0: s0\[1\] = p_y for Goal (φ0 = (1,
/// p_y, p_y²)), nothing for Platform (φ0 = (1)).
fn start_state(baseline: BaselineFeatures, phi0: &[f64]) -> Vec<f64> {
    let s0 = match baseline {
        BaselineFeatures::Constant => vec![],
        BaselineFeatures::GoalPlayerY => vec![0.0, phi0[1]],
    };
    let mut features = vec![0.0; baseline.dim()];
    baseline.eval(&s0, &mut features);
    assert_eq!(features, phi0, "φ0 reconstructed from the start state");
    s0
}

/// Pushes the recorded rollouts, in reverse order when `reversed`.
fn fill(batch: &mut EnacBatch, recorded: &Batch, baseline: BaselineFeatures, reversed: bool) {
    batch.clear();
    assert_eq!((recorded.g.len(), recorded.r.len()), (recorded.n, recorded.n));
    let mut order: Vec<usize> = (0..recorded.n).collect();
    if reversed {
        order.reverse();
    }
    for i in order {
        batch.push(&recorded.g[i], &start_state(baseline, &recorded.phi0[i]), recorded.r[i]);
    }
}

/// Checks every batch of `name`; returns the largest scaled deviations (w, σ, θ_after).
fn check_file(name: &str, baseline: BaselineFeatures, normalise: bool) -> [f64; 3] {
    let file = load::<File>(name);
    assert_eq!(file.normalise, normalise, "{name}");
    let n_theta = file.batches[0].n_theta;
    let mut batch = EnacBatch::new(n_theta, baseline, 50);
    let mut worst = [0.0f64; 3];
    for recorded in &file.batches {
        let label = format!("{name} {}", recorded.label);
        fill(&mut batch, recorded, baseline, false);
        let solution = batch.solve(NUMPY_RCOND).unwrap();
        let mut w = vec![0.0; n_theta];
        batch.natural_gradient(NUMPY_RCOND, &mut w).unwrap();
        assert_eq!(w.as_slice(), &solution.x[..n_theta], "{label}");
        worst[0] = worst[0].max(check_close(&label, "w", &w, &recorded.w));
        worst[1] = worst[1].max(check_singular_values(&label, &solution.singular_values, &recorded.singular_values));
        assert_eq!(solution.rank, retained(&recorded.singular_values), "{label}: rank");
        if let Some(w_normalised) = &recorded.w_normalised {
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mine: Vec<f64> = w.iter().map(|x| x / norm).collect();
            check_close(&label, "w_normalised", &mine, w_normalised);
        }
        assert_eq!(recorded.w_normalised.is_some(), normalise, "{label}");
        // The rows' order is irrelevant to the regression; the solver must not care either.
        fill(&mut batch, recorded, baseline, true);
        let mut w_reversed = vec![0.0; n_theta];
        batch.natural_gradient(NUMPY_RCOND, &mut w_reversed).unwrap();
        worst[0] = worst[0].max(check_close(&label, "w (rows reversed)", &w_reversed, &recorded.w));
        let params = EnacParams { rollouts: recorded.n, step_size: recorded.beta, normalise, rcond: NUMPY_RCOND };
        params.validate().unwrap();
        let mut theta = recorded.theta_before.clone();
        apply_step(&mut theta, &w, &params);
        worst[2] = worst[2].max(check_close(&label, "theta_after", &theta, &recorded.theta_after));
    }
    eprintln!("{name}: max scaled deviation w {:.2e}, σ {:.2e}, θ_after {:.2e}", worst[0], worst[1], worst[2]);
    worst
}

fn check_close(label: &str, what: &str, mine: &[f64], reference: &[f64]) -> f64 {
    let deviation = max_scaled_deviation(mine, reference);
    let all_close = mine.iter().zip(reference).all(|(m, r)| close(*m, *r));
    assert!(all_close, "{label}: {what} off by {deviation:e}\nmine {mine:?}\nref  {reference:?}");
    deviation
}

/// The number of reference singular values above numpy's cut-off.
fn retained(reference: &[f64]) -> usize {
    let cutoff = NUMPY_RCOND * reference[0];
    reference.iter().filter(|&&s| s > cutoff).count()
}

/// Compares the singular values ≥ 10⁻¹⁰·σ_max relatively (1e-9); the others (round-off of exact
/// zeros) must stay below 10⁻¹⁰·σ_max too.
fn check_singular_values(label: &str, mine: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(mine.len(), reference.len(), "{label}");
    let floor = 1e-10 * reference[0];
    let mut worst = 0.0f64;
    for (m, r) in mine.iter().zip(reference) {
        if *r >= floor {
            let deviation = (m - r).abs() / r;
            assert!(deviation <= 1e-9, "{label}: σ {m} vs {r}");
            worst = worst.max(deviation);
        } else {
            assert!(*m < floor, "{label}: σ {m} should be numerically zero (ref {r})");
        }
    }
    worst
}

#[test]
fn orig_goal_batches() {
    check_file("enac_orig_goal.json", BaselineFeatures::GoalPlayerY, true);
}

#[test]
fn orig_platform_batches() {
    check_file("enac_orig_platform.json", BaselineFeatures::Constant, false);
}

#[test]
fn mpdqn_goal_batches() {
    check_file("enac_mpdqn_goal.json", BaselineFeatures::GoalPlayerY, true);
}

#[test]
fn mpdqn_platform_batches() {
    check_file("enac_mpdqn_platform.json", BaselineFeatures::Constant, false);
}

/// The ranks of Ψ that `docs/algorithms.md` §5.3 states.
#[test]
fn the_recorded_ranks_are_those_of_the_spec() {
    let ranks =
        |name: &str| load::<File>(name).batches.iter().map(|b| retained(&b.singular_values)).collect::<Vec<_>>();
    assert_eq!(ranks("enac_orig_goal.json"), [15, 15, 15]);
    assert_eq!(ranks("enac_orig_platform.json"), [6, 15, 15]);
    assert_eq!(ranks("enac_mpdqn_goal.json"), [13, 16, 16]);
    assert_eq!(ranks("enac_mpdqn_platform.json"), [6, 15, 15]);
}
