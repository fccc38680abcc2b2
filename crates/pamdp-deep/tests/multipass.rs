//! MP-DQN's cheaper evaluation gives the values of the K-pass form, the first layer's weight
//! gradient within float32 rounding (`docs/deep.md` §4.3), and the Q-step's forward of the taken
//! passes alone the values and gradients of the full forward.

use pamdp_deep::nets::{QArch, QNet};
use pamdp_nn::{Activation, Init, Kernel, Mlp};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus as Rng;
use rand_distr::{Distribution, Uniform};

fn net(widths: &[usize], rng: &mut Rng) -> Mlp {
    let mut mlp = Mlp::zeros(widths, Activation::Relu);
    for layer in &mut mlp.layers {
        Init::KaimingNormal.apply(layer, rng);
        let u = Uniform::new(-0.2f32, 0.2).unwrap();
        layer.modify(|_, b| b.iter_mut().for_each(|v| *v = u.sample(rng)));
    }
    mlp
}

/// Equal values; an exact zero may have either sign.
fn same(what: &str, a: &[f32], b: &[f32]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(x.to_bits() == y.to_bits() || (*x == 0.0 && *y == 0.0), "{what}[{i}]: {x} vs {y}");
    }
}

/// Equal within float32 rounding of sums in another order: `|a − b| ≤ 1e-5·max|b|`.
fn close(what: &str, a: &[f32], b: &[f32]) {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= 1e-5 * scale, "{what}[{i}]: {x} vs {y}");
    }
}

fn check(ns: usize, offsets: &[usize], hidden: &[usize], rows: usize, seed: u64) {
    let mut rng = Rng::seed_from_u64(seed);
    let (na, np) = (offsets.len() - 1, offsets[offsets.len() - 1]);
    let mut widths = vec![ns + np];
    widths.extend_from_slice(hidden);
    widths.push(na);
    let q =
        QNet { arch: QArch::MultiPass, state_dim: ns, offsets: offsets.to_vec(), nets: vec![net(&widths, &mut rng)] };
    let u = Uniform::new(-1.0f32, 1.0).unwrap();
    let s: Vec<f32> = (0..rows * ns).map(|_| u.sample(&mut rng)).collect();
    let x: Vec<f32> = (0..rows * np).map(|_| u.sample(&mut rng)).collect();
    let dq: Vec<f32> = (0..rows * na).map(|_| u.sample(&mut rng)).collect();
    let kern = Kernel::best();
    let run = |mut work: pamdp_deep::nets::QWork| {
        let mut out = vec![0.0; rows * na];
        q.forward(&kern, &s, &x, rows, &mut work, &mut out);
        let mut grads = q.grads();
        let mut dx = vec![0.0; rows * np];
        q.backward(&kern, &mut work, &dq, Some(&mut grads), Some(&mut dx));
        (out, grads, dx)
    };
    let (q1, g1, dx1) = run(q.work(rows));
    let (q2, g2, dx2) = run(q.work_k_pass(rows));
    same("Q", &q1, &q2);
    same("dx", &dx1, &dx2);
    for (l, (a, b)) in g1[0].layers.iter().zip(&g2[0].layers).enumerate() {
        if l == 0 {
            close(&format!("layer {l} dW"), &a.w, &b.w);
            close(&format!("layer {l} db"), &a.b, &b.b);
        } else {
            same(&format!("layer {l} dW"), &a.w, &b.w);
            same(&format!("layer {l} db"), &a.b, &b.b);
        }
    }
}

#[test]
fn platform_and_goal_shapes() {
    check(9, &[0, 1, 2, 3], &[128], 128, 1);
    check(17, &[0, 2, 3, 4], &[256], 64, 2);
}

#[test]
fn deeper_networks_and_odd_widths() {
    check(9, &[0, 1, 2, 3], &[40, 33], 7, 3);
    check(5, &[0, 3, 4, 6, 7], &[70, 8, 32], 5, 4);
}

/// The Q-step's forward of only the taken passes gives the taken outputs of the full forward and,
/// with a gradient on those outputs alone, the same gradients, on every architecture.
fn check_taken(arch: QArch, ns: usize, offsets: &[usize], hidden: &[usize], rows: usize, seed: u64) {
    let mut rng = Rng::seed_from_u64(seed);
    let (na, np) = (offsets.len() - 1, offsets[offsets.len() - 1]);
    let nets = match arch {
        QArch::Split => (0..na)
            .map(|k| {
                let mut widths = vec![ns + offsets[k + 1] - offsets[k]];
                widths.extend_from_slice(hidden);
                widths.push(1);
                net(&widths, &mut rng)
            })
            .collect(),
        QArch::Joint | QArch::MultiPass => {
            let mut widths = vec![ns + np];
            widths.extend_from_slice(hidden);
            widths.push(na);
            vec![net(&widths, &mut rng)]
        }
    };
    let q = QNet { arch, state_dim: ns, offsets: offsets.to_vec(), nets };
    let u = Uniform::new(-1.0f32, 1.0).unwrap();
    let s: Vec<f32> = (0..rows * ns).map(|_| u.sample(&mut rng)).collect();
    let x: Vec<f32> = (0..rows * np).map(|_| u.sample(&mut rng)).collect();
    let taken: Vec<usize> = (0..rows).map(|b| (b * 7 + 3) % na).collect();
    let mut dq = vec![0.0f32; rows * na];
    for (b, &k) in taken.iter().enumerate() {
        dq[b * na + k] = u.sample(&mut rng);
    }
    let kern = Kernel::best();
    let mut work = q.work(rows);
    let mut all = vec![0.0; rows * na];
    q.forward(&kern, &s, &x, rows, &mut work, &mut all);
    let mut g_all = q.grads();
    q.backward(&kern, &mut work, &dq, Some(&mut g_all), None);
    let mut some = vec![f32::NAN; rows];
    q.forward_taken(&kern, &s, &x, &taken, rows, &mut work, &mut some);
    let mut g_some = q.grads();
    q.backward(&kern, &mut work, &dq, Some(&mut g_some), None);
    let want: Vec<f32> = taken.iter().enumerate().map(|(b, &k)| all[b * na + k]).collect();
    same(&format!("{arch:?} Q taken"), &some, &want);
    for (n, (a, b)) in g_some.iter().zip(&g_all).enumerate() {
        for (l, (a, b)) in a.layers.iter().zip(&b.layers).enumerate() {
            same(&format!("{arch:?} net {n} layer {l} dW"), &a.w, &b.w);
            same(&format!("{arch:?} net {n} layer {l} db"), &a.b, &b.b);
        }
    }
}

#[test]
fn the_taken_passes_alone_give_the_q_steps_values_and_gradients() {
    for arch in [QArch::MultiPass, QArch::Joint, QArch::Split] {
        check_taken(arch, 9, &[0, 1, 2, 3], &[128], 128, 5);
        check_taken(arch, 17, &[0, 2, 3, 4], &[256], 37, 6);
        check_taken(arch, 5, &[0, 3, 4, 6, 7], &[70, 8, 32], 5, 7);
    }
}

#[test]
#[should_panic(expected = "a pass not made")]
fn a_gradient_on_a_pass_not_made_is_refused() {
    let mut rng = Rng::seed_from_u64(8);
    let q = QNet {
        arch: QArch::MultiPass,
        state_dim: 9,
        offsets: vec![0, 1, 2, 3],
        nets: vec![net(&[12, 128, 3], &mut rng)],
    };
    let (s, x) = (vec![0.5f32; 2 * 9], vec![0.1f32; 2 * 3]);
    let kern = Kernel::best();
    let mut work = q.work(2);
    let mut some = vec![0.0; 2];
    q.forward_taken(&kern, &s, &x, &[0, 1], 2, &mut work, &mut some);
    q.backward(&kern, &mut work, &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0], None, None);
}
