//! Adam, clipping and soft updates against hand-computed values.

use pamdp_nn::{Activation, Adam, AdamConfig, Kernel, Linear, Mlp, MlpGrad, clip_grad_norm, soft_update};

fn one_layer(w: Vec<f32>, b: Vec<f32>) -> Mlp {
    Mlp { layers: vec![Linear::from_parts(2, 1, w, b).unwrap()], activation: Activation::Relu }
}

fn grad_of(mlp: &Mlp, w: Vec<f32>, b: Vec<f32>) -> MlpGrad {
    let mut g = MlpGrad::for_mlp(mlp);
    g.layers[0].w = w;
    g.layers[0].b = b;
    g
}

#[test]
fn two_adam_steps_follow_the_pytorch_formula() {
    let mut mlp = one_layer(vec![0.5, -1.0], vec![0.25]);
    let config = AdamConfig::with_lr(1e-3);
    let mut adam = Adam::for_mlp(&mlp, config);
    let gs = [[0.1f64, -0.2, 0.3], [-0.05, 0.4, 0.0]];
    let (mut theta, mut m, mut v) = ([0.5f64, -1.0, 0.25], [0.0f64; 3], [0.0f64; 3]);
    for (t, g) in gs.iter().enumerate() {
        let grad = grad_of(&mlp, vec![g[0] as f32, g[1] as f32], vec![g[2] as f32]);
        adam.step(&Kernel::best(), &mut mlp, &grad);
        let t = t as i32 + 1;
        for j in 0..3 {
            m[j] = 0.9 * m[j] + 0.1 * g[j];
            v[j] = 0.999 * v[j] + 0.001 * g[j] * g[j];
            let mhat = m[j] / (1.0 - 0.9f64.powi(t));
            let denom = v[j].sqrt() / (1.0 - 0.999f64.powi(t)).sqrt() + 1e-8;
            theta[j] -= 1e-3 * mhat / denom;
        }
        let got = [mlp.layers[0].weight()[0], mlp.layers[0].weight()[1], mlp.layers[0].bias()[0]];
        for j in 0..3 {
            assert!((f64::from(got[j]) - theta[j]).abs() < 1e-7, "step {t} [{j}]: {} vs {}", got[j], theta[j]);
        }
    }
    assert_eq!(adam.step, 2);
}

#[test]
fn clipping_scales_only_norms_above_the_limit() {
    let mlp = one_layer(vec![0.0, 0.0], vec![0.0]);
    let mut small = grad_of(&mlp, vec![0.3, 0.4], vec![0.0]);
    let n = clip_grad_norm(std::slice::from_mut(&mut small), 10.0);
    assert!((n - 0.5).abs() < 1e-7);
    assert_eq!(small.layers[0].w, vec![0.3, 0.4], "a norm below the limit leaves the gradient as it is");

    let mut big = grad_of(&mlp, vec![3.0, 0.0], vec![4.0]);
    let n = clip_grad_norm(std::slice::from_mut(&mut big), 1.0);
    assert_eq!(n, 5.0);
    let coef = 1.0f32 / (5.0 + 1e-6);
    assert_eq!(big.layers[0].w, vec![3.0 * coef, 0.0]);
    assert_eq!(big.layers[0].b, vec![4.0 * coef]);

    let mut both = [grad_of(&mlp, vec![3.0, 0.0], vec![0.0]), grad_of(&mlp, vec![0.0, 4.0], vec![0.0])];
    assert_eq!(clip_grad_norm(&mut both, 100.0), 5.0, "the norm is global over networks");
}

#[test]
fn soft_update_mixes_in_float32_without_fusing() {
    let online = Linear::from_parts(1, 2, vec![1.0, 2.0], vec![3.0, -4.0]).unwrap();
    let mut target = Linear::from_parts(1, 2, vec![0.1, 0.2], vec![0.3, 0.4]).unwrap();
    soft_update(&mut target, &online, 0.1);
    let (t, keep) = (0.1f32, 0.9f32);
    assert_eq!(target.weight(), &[t * 1.0 + keep * 0.1, t * 2.0 + keep * 0.2]);
    assert_eq!(target.bias(), &[t * 3.0 + keep * 0.3, t * -4.0 + keep * 0.4]);
    assert_eq!(target.weight_column(0), target.weight(), "the transposed copy follows");

    let online = Linear::from_parts(3, 2, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0], vec![0.5, -0.5]).unwrap();
    let mut target = Linear::from_parts(3, 2, vec![0.7, -0.1, 0.3, 0.9, 0.2, -0.6], vec![0.3, 0.4]).unwrap();
    soft_update(&mut target, &online, 0.25);
    let resynced = Linear::from_parts(3, 2, target.weight().to_vec(), target.bias().to_vec()).unwrap();
    assert_eq!(target.weight_t(), resynced.weight_t(), "the transposed copy is the transpose of the new weights");
}
