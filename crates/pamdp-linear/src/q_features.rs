//! The Q-function feature bases φ of the two reference code bases, as data (`docs/algorithms.md`
//! §3.1–§3.3). Bare § in this file are sections of `docs/algorithms.md`.
//!
//! ORIG normalises with `(s + shift)/scale`; here that is `low = −shift`, `range = scale`, which
//! gives the same numbers exactly in IEEE arithmetic.

use std::f64::consts::PI;

use crate::fourier::{Enumeration, FourierSpec, NuForm};

/// Goal's state variables that get non-zero coefficients: px, py, pvx, kx, ky, kθ, bx, by
/// (ORIG skips 3 pvy, 4 pθ, 7 kvx, 8 kvy, 12 bvx, 13 bvy; §3.1).
const GOAL_USED: [usize; 8] = [0, 1, 2, 5, 6, 9, 10, 11];

/// Goal's `(s + shift)/scale` normalisation constants `(shift, scale)` for the 14 raw variables,
/// with `angle` standing for π (shift) and `full_turn` for 2π (scale) of the two orientations.
fn goal_bounds(angle: f64, full_turn: f64) -> (Vec<f64>, Vec<f64>) {
    let shift = vec![0.0, 15.0, 1.0, 1.0, angle, 0.0, 15.0, 1.0, 1.0, angle, 0.0, 15.0, 3.0, 3.0];
    let scale = vec![20.0, 30.0, 2.0, 2.0, full_turn, 20.0, 30.0, 2.0, 2.0, full_turn, 20.0, 30.0, 6.0, 6.0];
    (shift, scale)
}

/// A Goal basis with the given orientation bounds: order 6, at most 2 non-zeros, depth-first,
/// ν = π‖j‖.
fn goal_spec(angle: f64, full_turn: f64) -> FourierSpec {
    let (shift, scale) = goal_bounds(angle, full_turn);
    FourierSpec {
        low: shift.iter().map(|s| -s).collect(),
        range: scale,
        used: GOAL_USED.to_vec(),
        order: 6,
        max_nonzero: Some(2),
        enumeration: Enumeration::DepthFirst,
        nu: NuForm::PiNorm,
    }
}

/// ORIG Goal (§3.1): the 14 raw state variables, shift/scale as `low = −shift`,
/// `range = scale`; 1 + 8·6 + C(8,2)·6² = 1057 features.
pub fn goal_orig() -> FourierSpec {
    goal_spec(PI, 2.0 * PI)
}

/// MPDQN Goal (§3.1): as [`goal_orig`] but with the gym Box's float32 bounds, so the two
/// orientations have `low = −3.1415927410125732` and `range = 6.2831854820251465` (the float32
/// `high − low`).
pub fn goal_mpdqn() -> FourierSpec {
    let pi32 = std::f32::consts::PI;
    goal_spec(f64::from(pi32), f64::from(pi32 - (-pi32)))
}

/// ORIG Platform (§3.2): input the 4-d raw `(x, ẋ, ex, ėx)` with low (−20, 0, 0, −30) and range
/// (1055, 100, 1035, 60); order 5, at most 2 non-zeros, depth-first, ν = π‖j‖; 171 features.
pub fn platform_orig() -> FourierSpec {
    FourierSpec {
        low: vec![-20.0, 0.0, 0.0, -30.0],
        range: vec![1055.0, 100.0, 1035.0, 60.0],
        used: vec![0, 1, 2, 3],
        order: 5,
        max_nonzero: Some(2),
        enumeration: Enumeration::DepthFirst,
        nu: NuForm::PiNorm,
    }
}

/// MPDQN Platform (§3.2, §3.3): input the 9-d gym observation, whose first 4 entries are the
/// already scaled `(x, ẋ, ex, ėx)`; low 0 and range 1 (the identity); full tensor product of
/// order 6 over entries 0..4, lexicographic, ν = ‖j‖ in float32; 7⁴ = 2401 features.
pub fn platform_mpdqn() -> FourierSpec {
    FourierSpec {
        low: vec![0.0; 9],
        range: vec![1.0; 9],
        used: vec![0, 1, 2, 3],
        order: 6,
        max_nonzero: None,
        enumeration: Enumeration::Lexicographic,
        nu: NuForm::NormF32,
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::fourier::FourierBasis;

    #[test]
    fn reference_basis_sizes() {
        let sizes = [(goal_orig(), 1057), (goal_mpdqn(), 1057), (platform_orig(), 171), (platform_mpdqn(), 2401)];
        for (spec, n) in sizes {
            assert_eq!(FourierBasis::new(spec).unwrap().len(), n);
        }
    }

    #[test]
    fn goal_mpdqn_differs_from_orig_only_in_the_orientations() {
        let (orig, mpdqn) = (goal_orig(), goal_mpdqn());
        assert_eq!(mpdqn.low[4], -3.1415927410125732);
        assert_eq!(mpdqn.range[9], 6.2831854820251465);
        for i in (0..14).filter(|i| ![4, 9].contains(i)) {
            assert_eq!((orig.low[i], orig.range[i]), (mpdqn.low[i], mpdqn.range[i]));
        }
        assert_eq!(FourierSpec { low: orig.low.clone(), range: orig.range.clone(), ..mpdqn }, orig);
    }

    /// A state of `input_dim` values, each spanning one normalised range on either side of
    /// `[low, low + range]`, i.e. s̃ ∈ [−1, 2].
    fn states(spec: &FourierSpec) -> impl Strategy<Value = Vec<f64>> {
        let ranges: Vec<_> = spec.low.iter().zip(&spec.range).map(|(l, r)| (l - r)..(l + 2.0 * r)).collect();
        ranges
    }

    fn coupled3() -> FourierSpec {
        FourierSpec { max_nonzero: Some(3), order: 3, ..goal_orig() }
    }

    fn fast_matches_direct(spec: FourierSpec, s: &[f64]) -> Result<(), TestCaseError> {
        let mut basis = FourierBasis::new(spec).unwrap();
        let (mut fast, mut direct) = (vec![0.0; basis.len()], vec![0.0; basis.len()]);
        basis.eval(s, &mut fast);
        basis.eval_direct(s, &mut direct);
        for (i, (f, d)) in fast.iter().zip(&direct).enumerate() {
            prop_assert!((f - d).abs() <= 1e-12, "feature {i}: fast {f} vs direct {d}");
        }
        Ok(())
    }

    proptest! {
        #[test]
        fn fast_eval_equals_direct_goal_orig(s in states(&goal_orig())) {
            fast_matches_direct(goal_orig(), &s)?;
        }

        #[test]
        fn fast_eval_equals_direct_goal_mpdqn(s in states(&goal_mpdqn())) {
            fast_matches_direct(goal_mpdqn(), &s)?;
        }

        #[test]
        fn fast_eval_equals_direct_platform_orig(s in states(&platform_orig())) {
            fast_matches_direct(platform_orig(), &s)?;
        }

        #[test]
        fn fast_eval_equals_direct_platform_mpdqn(s in states(&platform_mpdqn())) {
            fast_matches_direct(platform_mpdqn(), &s)?;
        }

        #[test]
        fn fast_eval_equals_direct_three_nonzeros(s in states(&coupled3())) {
            fast_matches_direct(coupled3(), &s)?;
        }
    }
}
