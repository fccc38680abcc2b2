//! The deep networks' backward passes against central finite differences of an independent
//! float64 forward pass: the three Q-networks (weights and ∂/∂x, what δ is made of), the
//! parameter network with its frozen passthrough, and PA-DDPG's critic (weights and ∂/∂[a; x]).

use pamdp_deep::nets::{Critic, PassthroughNet, QArch, QNet};
use pamdp_nn::{Activation, Init, Kernel, Linear, Mlp, MlpGrad};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus as Rng;
use rand_distr::{Distribution, Uniform};

const H: f64 = 1e-6;

/// A network's parameters in f64: per layer (W `[out, in]`, b).
type Params = Vec<(Vec<f64>, Vec<f64>)>;

fn params(mlp: &Mlp) -> Params {
    let f = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
    mlp.layers.iter().map(|l| (f(l.weight()), f(l.bias()))).collect()
}

fn forward(mlp: &Mlp, p: &Params, input: &[f64]) -> Vec<f64> {
    let mut h = input.to_vec();
    for (l, (layer, (w, b))) in mlp.layers.iter().zip(p).enumerate() {
        let (n_in, n_out) = (layer.inputs(), layer.outputs());
        let mut y: Vec<f64> =
            (0..n_out).map(|o| b[o] + (0..n_in).map(|i| w[o * n_in + i] * h[i]).sum::<f64>()).collect();
        if l + 1 < mlp.layers.len() {
            let slope = match mlp.activation {
                Activation::Relu => 0.0,
                Activation::LeakyRelu { slope } => f64::from(slope),
            };
            y.iter_mut().for_each(|v| *v = if *v > 0.0 { *v } else { *v * slope });
        }
        h = y;
    }
    h
}

fn random_mlp(widths: &[usize], activation: Activation, rng: &mut Rng) -> Mlp {
    let mut mlp = Mlp::zeros(widths, activation);
    let u = Uniform::new(-0.3f32, 0.3).unwrap();
    for layer in &mut mlp.layers {
        Init::KaimingNormal.apply(layer, rng);
        layer.modify(|_, b| b.iter_mut().for_each(|v| *v = u.sample(rng)));
    }
    mlp
}

fn uniform(n: usize, rng: &mut Rng) -> Vec<f32> {
    let u = Uniform::new(-1.0f32, 1.0).unwrap();
    (0..n).map(|_| u.sample(rng)).collect()
}

fn widen(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| f64::from(x)).collect()
}

fn assert_fd(what: &str, analytic: f32, numeric: f64) {
    assert!((f64::from(analytic) - numeric).abs() <= 1e-4 * numeric.abs().max(1e-2), "{what}: {analytic} vs {numeric}");
}

/// `J(x, θ) = Σ_b Σ_k c_bk·Q(s_b, x_b)_k` in f64, the Q-network evaluated per its architecture.
fn objective(q: &QNet, nets: &[Params], s: &[f64], x: &[f64], c: &[f64], rows: usize) -> f64 {
    let (ns, na, np) = (q.state_dim, q.num_actions(), q.param_dim());
    let mut total = 0.0;
    for b in 0..rows {
        let (sb, xb) = (&s[b * ns..(b + 1) * ns], &x[b * np..(b + 1) * np]);
        for k in 0..na {
            let (lo, hi) = (q.offsets[k], q.offsets[k + 1]);
            let value = match q.arch {
                QArch::Joint => forward(&q.nets[0], &nets[0], &[sb, xb].concat())[k],
                QArch::MultiPass => {
                    let mut masked = vec![0.0; np];
                    masked[lo..hi].copy_from_slice(&xb[lo..hi]);
                    forward(&q.nets[0], &nets[0], &[sb, &masked].concat())[k]
                }
                QArch::Split => forward(&q.nets[k], &nets[k], &[sb, &xb[lo..hi]].concat())[0],
            };
            total += c[b * na + k] * value;
        }
    }
    total
}

fn check_q(arch: QArch, seed: u64) {
    let mut rng = Rng::seed_from_u64(seed);
    let (ns, offsets, hidden, rows) = (5, vec![0, 2, 3, 4], 40, 3);
    let (na, np) = (3, 4);
    let nets = match arch {
        QArch::Joint | QArch::MultiPass => vec![random_mlp(&[ns + np, hidden, na], Activation::Relu, &mut rng)],
        QArch::Split => (0..na)
            .map(|k| random_mlp(&[ns + offsets[k + 1] - offsets[k], hidden, 1], Activation::Relu, &mut rng))
            .collect(),
    };
    let q = QNet { arch, state_dim: ns, offsets, nets };
    let (s, x, c) = (uniform(rows * ns, &mut rng), uniform(rows * np, &mut rng), uniform(rows * na, &mut rng));
    let kern = Kernel::best();
    let mut work = q.work(rows);
    let mut out = vec![0.0; rows * na];
    q.forward(&kern, &s, &x, rows, &mut work, &mut out);
    let mut grads = q.grads();
    let mut dx = vec![0.0; rows * np];
    q.backward(&kern, &mut work, &c, Some(&mut grads), Some(&mut dx));

    let (s64, x64, c64) = (widen(&s), widen(&x), widen(&c));
    let p64: Vec<Params> = q.nets.iter().map(params).collect();
    for j in 0..x64.len() {
        let (mut up, mut down) = (x64.clone(), x64.clone());
        up[j] += H;
        down[j] -= H;
        let numeric =
            (objective(&q, &p64, &s64, &up, &c64, rows) - objective(&q, &p64, &s64, &down, &c64, rows)) / (2.0 * H);
        assert_fd(&format!("{arch:?} dx[{j}]"), dx[j], numeric);
    }
    for (n, grad) in grads.iter().enumerate() {
        for (l, g) in grad.layers.iter().enumerate() {
            for (t, analytic) in [&g.w, &g.b].into_iter().enumerate() {
                for j in (0..analytic.len()).step_by(7) {
                    let perturbed = |delta: f64| {
                        let mut p = p64.clone();
                        let tensor = if t == 0 { &mut p[n][l].0 } else { &mut p[n][l].1 };
                        tensor[j] += delta;
                        objective(&q, &p, &s64, &x64, &c64, rows)
                    };
                    let numeric = (perturbed(H) - perturbed(-H)) / (2.0 * H);
                    assert_fd(&format!("{arch:?} net {n} layer {l} tensor {t} [{j}]"), analytic[j], numeric);
                }
            }
        }
    }
}

#[test]
fn the_three_q_networks() {
    check_q(QArch::Joint, 1);
    check_q(QArch::MultiPass, 2);
    check_q(QArch::Split, 3);
}

#[test]
fn the_parameter_network_trains_only_its_own_layers() {
    let mut rng = Rng::seed_from_u64(4);
    let (ns, np, rows) = (6, 3, 4);
    let mlp = random_mlp(&[ns, 36, np], Activation::Relu, &mut rng);
    let passthrough = Linear::from_parts(ns, np, uniform(ns * np, &mut rng), uniform(np, &mut rng)).unwrap();
    let net = PassthroughNet { mlp, passthrough };
    let (s, c) = (uniform(rows * ns, &mut rng), uniform(rows * np, &mut rng));
    let kern = Kernel::best();
    let mut work = net.work(rows);
    let out = net.forward(&kern, &s, rows, &mut work).to_vec();
    let mut grad = MlpGrad::for_mlp(&net.mlp);
    net.backward(&kern, &mut work, &c, &mut grad);
    let (s64, c64) = (widen(&s), widen(&c));
    let pt = params(&Mlp { layers: vec![net.passthrough.clone()], activation: Activation::Relu });
    let p64 = params(&net.mlp);
    let value = |p: &Params| -> f64 {
        (0..rows)
            .map(|b| {
                let row = &s64[b * ns..(b + 1) * ns];
                let f = forward(&net.mlp, p, row);
                let t = forward(&Mlp { layers: vec![net.passthrough.clone()], activation: Activation::Relu }, &pt, row);
                (0..np).map(|o| c64[b * np + o] * (f[o] + t[o])).sum::<f64>()
            })
            .sum()
    };
    for b in 0..rows {
        let row = &s64[b * ns..(b + 1) * ns];
        let f = forward(&net.mlp, &p64, row);
        for o in 0..np {
            let through: f64 = (0..ns).map(|i| pt[0].0[o * ns + i] * row[i]).sum::<f64>() + pt[0].1[o];
            assert!((f64::from(out[b * np + o]) - (f[o] + through)).abs() < 1e-5, "the passthrough is added");
        }
    }
    for (l, g) in grad.layers.iter().enumerate() {
        for (t, analytic) in [&g.w, &g.b].into_iter().enumerate() {
            for j in (0..analytic.len()).step_by(5) {
                let perturbed = |delta: f64| {
                    let mut p = p64.clone();
                    if t == 0 {
                        p[l].0[j] += delta
                    } else {
                        p[l].1[j] += delta
                    }
                    value(&p)
                };
                assert_fd(
                    &format!("param net layer {l} tensor {t} [{j}]"),
                    analytic[j],
                    (perturbed(H) - perturbed(-H)) / (2.0 * H),
                );
            }
        }
    }
}

#[test]
fn the_critic_gives_weight_and_action_gradients() {
    let mut rng = Rng::seed_from_u64(5);
    let (ns, nu, rows) = (5, 7, 3);
    let critic = Critic { mlp: random_mlp(&[ns + nu, 34, 33, 1], Activation::LEAKY_RELU, &mut rng), state_dim: ns };
    let (s, u, c) = (uniform(rows * ns, &mut rng), uniform(rows * nu, &mut rng), uniform(rows, &mut rng));
    let kern = Kernel::best();
    let mut work = critic.work(rows);
    critic.forward(&kern, &s, &u, rows, &mut work);
    let mut grad = MlpGrad::for_mlp(&critic.mlp);
    let mut du = vec![0.0; rows * nu];
    critic.backward(&kern, &mut work, &c, Some(&mut grad), Some(&mut du));
    let (s64, u64_, c64) = (widen(&s), widen(&u), widen(&c));
    let p64 = params(&critic.mlp);
    let value = |p: &Params, u: &[f64]| -> f64 {
        (0..rows)
            .map(|b| {
                c64[b] * forward(&critic.mlp, p, &[&s64[b * ns..(b + 1) * ns], &u[b * nu..(b + 1) * nu]].concat())[0]
            })
            .sum()
    };
    for j in 0..u64_.len() {
        let (mut up, mut down) = (u64_.clone(), u64_.clone());
        up[j] += H;
        down[j] -= H;
        assert_fd(&format!("critic du[{j}]"), du[j], (value(&p64, &up) - value(&p64, &down)) / (2.0 * H));
    }
    for (l, g) in grad.layers.iter().enumerate() {
        for (t, analytic) in [&g.w, &g.b].into_iter().enumerate() {
            for j in (0..analytic.len()).step_by(11) {
                let perturbed = |delta: f64| {
                    let mut p = p64.clone();
                    if t == 0 {
                        p[l].0[j] += delta
                    } else {
                        p[l].1[j] += delta
                    }
                    value(&p, &u64_)
                };
                assert_fd(
                    &format!("critic layer {l} tensor {t} [{j}]"),
                    analytic[j],
                    (perturbed(H) - perturbed(-H)) / (2.0 * H),
                );
            }
        }
    }
}
