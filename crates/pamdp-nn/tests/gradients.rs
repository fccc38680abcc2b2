//! Backward passes against central finite differences of an independent float64 forward pass.

use pamdp_nn::{Activation, Init, Kernel, Mlp, MlpGrad};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus as Rng;
use rand_distr::{Distribution, Uniform};

/// The network's function in f64, written out independently of the crate.
fn forward64(mlp: &Mlp, x: &[f64], rows: usize, params: &[Vec<f64>]) -> Vec<f64> {
    let mut h = x.to_vec();
    let last = mlp.layers.len() - 1;
    for (l, layer) in mlp.layers.iter().enumerate() {
        let (n_in, n_out) = (layer.inputs(), layer.outputs());
        let (w, b) = (&params[2 * l], &params[2 * l + 1]);
        let mut y = vec![0.0; rows * n_out];
        for r in 0..rows {
            for o in 0..n_out {
                let mut s = b[o];
                for i in 0..n_in {
                    s += h[r * n_in + i] * w[o * n_in + i];
                }
                y[r * n_out + o] = if l < last {
                    match mlp.activation {
                        Activation::Relu => s.max(0.0),
                        Activation::LeakyRelu { slope } => {
                            if s > 0.0 {
                                s
                            } else {
                                s * f64::from(slope)
                            }
                        }
                    }
                } else {
                    s
                };
            }
        }
        h = y;
    }
    h
}

fn params64(mlp: &Mlp) -> Vec<Vec<f64>> {
    mlp.layers
        .iter()
        .flat_map(|l| {
            [l.weight().iter().map(|&v| f64::from(v)).collect(), l.bias().iter().map(|&v| f64::from(v)).collect()]
        })
        .collect()
}

fn loss64(mlp: &Mlp, x: &[f64], rows: usize, params: &[Vec<f64>], c: &[f64]) -> f64 {
    forward64(mlp, x, rows, params).iter().zip(c).map(|(y, c)| y * c).sum()
}

fn random_mlp(widths: &[usize], activation: Activation, rng: &mut Rng) -> Mlp {
    let mut mlp = Mlp::zeros(widths, activation);
    for layer in &mut mlp.layers {
        Init::KaimingNormal.apply(layer, rng);
        let u = Uniform::new(-0.3f32, 0.3).unwrap();
        layer.modify(|_, b| b.iter_mut().for_each(|v| *v = u.sample(rng)));
    }
    mlp
}

fn check(widths: &[usize], activation: Activation, rows: usize, seed: u64) {
    let mut rng = Rng::seed_from_u64(seed);
    let mlp = random_mlp(widths, activation, &mut rng);
    let u = Uniform::new(-1.0f32, 1.0).unwrap();
    let x: Vec<f32> = (0..rows * widths[0]).map(|_| u.sample(&mut rng)).collect();
    let c: Vec<f32> = (0..rows * mlp.outputs()).map(|_| u.sample(&mut rng)).collect();
    let k = Kernel::best();
    let mut cache = mlp.cache(rows);
    let y = mlp.forward(&k, &x, rows, &mut cache).to_vec();

    let x64: Vec<f64> = x.iter().map(|&v| f64::from(v)).collect();
    let c64: Vec<f64> = c.iter().map(|&v| f64::from(v)).collect();
    let p64 = params64(&mlp);
    let y64 = forward64(&mlp, &x64, rows, &p64);
    for (a, b) in y.iter().zip(&y64) {
        assert!((f64::from(*a) - b).abs() <= 1e-5 * b.abs().max(1.0), "forward {a} vs {b}");
    }

    let mut grad = MlpGrad::for_mlp(&mlp);
    let mut dx = vec![0.0f32; x.len()];
    mlp.backward(&k, &mut cache, &c, Some(&mut grad), Some(&mut dx));

    let h = 1e-6;
    let tol = |analytic: f32, numeric: f64| (f64::from(analytic) - numeric).abs() <= 1e-4 * numeric.abs().max(1e-2);
    for t in 0..p64.len() {
        let analytic = if t % 2 == 0 { &grad.layers[t / 2].w } else { &grad.layers[t / 2].b };
        for j in 0..p64[t].len() {
            let mut p = p64.clone();
            p[t][j] += h;
            let up = loss64(&mlp, &x64, rows, &p, &c64);
            p[t][j] -= 2.0 * h;
            let down = loss64(&mlp, &x64, rows, &p, &c64);
            let numeric = (up - down) / (2.0 * h);
            assert!(tol(analytic[j], numeric), "{widths:?} tensor {t} [{j}]: {} vs {numeric}", analytic[j]);
        }
    }
    for j in 0..x64.len() {
        let mut xp = x64.clone();
        xp[j] += h;
        let up = loss64(&mlp, &xp, rows, &p64, &c64);
        xp[j] -= 2.0 * h;
        let down = loss64(&mlp, &xp, rows, &p64, &c64);
        let numeric = (up - down) / (2.0 * h);
        assert!(tol(dx[j], numeric), "{widths:?} input [{j}]: {} vs {numeric}", dx[j]);
    }
}

#[test]
fn relu_networks_of_narrow_and_wide_layers() {
    check(&[12, 32, 3], Activation::Relu, 5, 1);
    check(&[3, 20, 9, 1], Activation::Relu, 4, 2);
    check(&[10, 6, 11], Activation::Relu, 3, 3);
}

#[test]
fn leaky_relu_networks() {
    check(&[9, 24, 16, 6], Activation::LEAKY_RELU, 4, 4);
    check(&[16, 7, 1], Activation::LEAKY_RELU, 6, 5);
}

#[test]
fn a_single_layer() {
    check(&[4, 9], Activation::Relu, 3, 6);
    check(&[9, 4], Activation::Relu, 3, 7);
}

#[test]
fn every_kernel_path_gives_the_same_bits() {
    let available: Vec<Kernel> = Kernel::available().collect();
    let mut rng = Rng::seed_from_u64(9);
    let mlp = random_mlp(&[21, 64, 3], Activation::Relu, &mut rng);
    let u = Uniform::new(-1.0f32, 1.0).unwrap();
    let rows = 17;
    let x: Vec<f32> = (0..rows * 21).map(|_| u.sample(&mut rng)).collect();
    let c: Vec<f32> = (0..rows * 3).map(|_| u.sample(&mut rng)).collect();
    let run = |k: &Kernel| {
        let mut cache = mlp.cache(rows);
        let y = mlp.forward(k, &x, rows, &mut cache).to_vec();
        let mut grad = MlpGrad::for_mlp(&mlp);
        let mut dx = vec![0.0f32; x.len()];
        mlp.backward(k, &mut cache, &c, Some(&mut grad), Some(&mut dx));
        let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        let mut all = bits(&y);
        all.extend(bits(&dx));
        grad.layers.iter().for_each(|g| {
            all.extend(bits(&g.w));
            all.extend(bits(&g.b));
        });
        all
    };
    let reference = run(&available[0]);
    for k in &available[1..] {
        assert_eq!(run(k), reference, "{} differs from {}", k.path(), available[0].path());
    }
}
