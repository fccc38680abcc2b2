//! Golden conformance of the four reference Fourier bases (`docs/algorithms.md` §3, §12): feature
//! count, the ordered coefficient vectors, ν, the normalisation bounds, the normalised states and
//! φ (fast and direct evaluation) for every recorded state.
//!
//! Run with `--nocapture` to see the largest deviations observed.

mod common;

use common::{close, floats, load};

use pamdp_linear::q_features::{goal_mpdqn, goal_orig, platform_mpdqn, platform_orig};
use pamdp_linear::{FourierBasis, FourierSpec};
use serde_json::Value;

fn integers(v: &Value) -> Vec<u32> {
    v.as_array().expect("array").iter().map(|x| u32::try_from(x.as_u64().expect("integer")).unwrap()).collect()
}

/// The golden tolerance `|mine − ref| ≤ 1e-9 · max(1, |ref|)`, returning the absolute deviation.
fn check_close(what: &str, mine: f64, reference: f64) -> f64 {
    let dev = (mine - reference).abs();
    assert!(close(mine, reference), "{what}: {mine} vs {reference}");

    dev
}

/// The input variables the file's bounds and `scaled` refer to: `observation_index` (MPDQN) or
/// all of them (ORIG).
fn observation_index(file: &Value, input_dim: usize) -> Vec<usize> {
    file.get("observation_index")
        .map_or_else(|| (0..input_dim).collect(), |idx| integers(idx).into_iter().map(|i| i as usize).collect())
}

fn check_coefficients(basis: &FourierBasis, file: &Value, index: &[usize]) {
    let reference = file["coefficients_j"].as_array().unwrap();
    assert_eq!(reference.len(), basis.len());
    for (i, want) in reference.iter().enumerate() {
        let mine = basis.coefficient(i);
        let picked: Vec<u32> = index.iter().map(|&v| mine[v]).collect();
        assert_eq!(picked, integers(want), "coefficient {i}");
        let outside = (0..mine.len()).filter(|v| !index.contains(v)).map(|v| mine[v]);
        assert!(outside.into_iter().all(|j| j == 0), "coefficient {i} has non-zeros outside the basis input");
    }
}

/// ν must be bit-identical to the reference (f64 ‖π j‖, or MPDQN Platform's float32 ‖j‖).
fn check_nu(basis: &FourierBasis, file: &Value) {
    let reference = floats(&file["nu"]);
    assert_eq!(reference.len(), basis.len());
    for (i, (mine, want)) in basis.nu().iter().zip(&reference).enumerate() {
        assert_eq!(mine.to_bits(), want.to_bits(), "nu {i}: {mine} vs {want}");
    }
}

fn check_bounds(spec: &FourierSpec, file: &Value, index: &[usize]) {
    let (low, range) = match file.get("shift") {
        Some(shift) => (floats(shift).iter().map(|s| -s).collect(), floats(&file["scale"])),
        None => (floats(&file["low"]), floats(&file["range"])),
    };
    for (k, &v) in index.iter().enumerate() {
        assert_eq!(spec.low[v], low[k], "low of variable {v}");
        assert_eq!(spec.range[v], range[k], "range of variable {v}");
    }
}

/// Largest deviations seen over a file's states.
#[derive(Debug, Default)]
struct Deviations {
    scaled: f64,
    eval: f64,
    direct: f64,
}

fn check_states(basis: &mut FourierBasis, file: &Value, index: &[usize]) -> Deviations {
    let mut dev = Deviations::default();
    let (mut phi, mut direct) = (vec![0.0; basis.len()], vec![0.0; basis.len()]);
    let mut scaled = vec![0.0; basis.input_dim()];
    for state in file["states"].as_array().unwrap() {
        let name = state["name"].as_str().unwrap();
        let s = floats(state.get("state").unwrap_or_else(|| &state["obs"]));
        basis.normalise(&s, &mut scaled);
        for (k, want) in floats(&state["scaled"]).iter().enumerate() {
            dev.scaled = dev.scaled.max(check_close(&format!("{name} scaled {k}"), scaled[index[k]], *want));
        }
        basis.eval(&s, &mut phi);
        basis.eval_direct(&s, &mut direct);
        let reference = floats(&state["phi"]);
        assert_eq!(reference.len(), basis.len(), "{name}: phi length");
        for (i, want) in reference.iter().enumerate() {
            dev.eval = dev.eval.max(check_close(&format!("{name} phi {i} (eval)"), phi[i], *want));
            dev.direct = dev.direct.max(check_close(&format!("{name} phi {i} (direct)"), direct[i], *want));
        }
    }
    dev
}

fn check_file(name: &str, spec: FourierSpec, n_states: usize) {
    let file = load::<Value>(name);
    let mut basis = FourierBasis::new(spec.clone()).unwrap();
    assert_eq!(file["n_features"].as_u64().unwrap() as usize, basis.len(), "{name}: n_features");
    assert_eq!(file["states"].as_array().unwrap().len(), n_states, "{name}: states");
    let index = observation_index(&file, basis.input_dim());
    check_coefficients(&basis, &file, &index);
    check_nu(&basis, &file);
    check_bounds(&spec, &file, &index);
    let dev = check_states(&mut basis, &file, &index);
    println!("{name}: {} features, ν bit-identical, max deviation {dev:?}", basis.len());
}

#[test]
fn orig_goal() {
    check_file("fourier_orig_goal.json", goal_orig(), 26);
}

#[test]
fn orig_platform() {
    check_file("fourier_orig_platform.json", platform_orig(), 23);
}

#[test]
fn mpdqn_goal() {
    check_file("fourier_mpdqn_goal.json", goal_mpdqn(), 34);
}

#[test]
fn mpdqn_platform() {
    check_file("fourier_mpdqn_platform.json", platform_mpdqn(), 26);
}

/// MPDQN Goal's float32 orientation bounds matter (`docs/algorithms.md` §3.1); ORIG's bounds miss
/// its φ by ~1e-7.
#[test]
fn mpdqn_goal_needs_float32_bounds() {
    let file = load::<Value>("fourier_mpdqn_goal.json");
    let mut basis = FourierBasis::new(goal_orig()).unwrap();
    let mut phi = vec![0.0; basis.len()];
    let mut worst: f64 = 0.0;
    for state in file["states"].as_array().unwrap() {
        basis.eval(&floats(&state["obs"]), &mut phi);
        let dev = phi.iter().zip(floats(&state["phi"])).map(|(m, w)| (m - w).abs()).fold(0.0, f64::max);
        worst = worst.max(dev);
    }
    println!("MPDQN Goal with ORIG bounds: max deviation {worst:e}");
    assert!(worst > 1e-8, "{worst}");
}
