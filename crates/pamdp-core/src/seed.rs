//! Seeds and the one random generator of the project.
//!
//! Every random draw comes from an [`Rng`] (xoshiro256++, a named, portable algorithm whose
//! output never changes between releases of `rand`) built from a `u64` seed. Seeds for the
//! independent streams of a run (environment noise, agent exploration, evaluation) are derived
//! from one master seed with [`derive_seed`], a fixed SplitMix64-based mixer, so a run is a pure
//! function of its seed whatever the thread count.

use rand::SeedableRng;

/// The generator used everywhere: xoshiro256++.
pub type Rng = rand::rngs::Xoshiro256PlusPlus;

/// A generator started from `seed` (xoshiro256++ seeded through SplitMix64).
pub fn rng_from_seed(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// The SplitMix64 output function: a bijective, well-mixing map of `u64`.
pub const fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of the child stream `label`/`index` of `parent`, e.g.
/// `derive_seed(run_seed, "env", 0)`. Fixed forever: changing it would change every result.
pub fn derive_seed(parent: u64, label: &str, index: u64) -> u64 {
    let mut h = splitmix64(parent);
    for byte in label.bytes() {
        h = splitmix64(h ^ u64::from(byte));
    }
    splitmix64(h ^ splitmix64(index))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // First outputs of Vigna's splitmix64.c started from state 0 (state += golden gamma,
        // then mix): the function above is the mix of the incremented state.
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn derived_seeds_are_stable_and_distinct() {
        let env = derive_seed(42, "env", 0);
        assert_eq!(env, derive_seed(42, "env", 0));
        assert_ne!(env, derive_seed(42, "agent", 0));
        assert_ne!(env, derive_seed(42, "env", 1));
        assert_ne!(env, derive_seed(43, "env", 0));
        assert_ne!(derive_seed(0, "ab", 0), derive_seed(0, "ba", 0));
    }

    #[test]
    fn generator_output_is_pinned() {
        // Guards against an accidental change of generator or seeding: results depend on it.
        let mut rng = rng_from_seed(0);
        let first: u64 = rng.random();
        assert_eq!(first, rng_from_seed(0).random::<u64>());
        assert_eq!(first, 0x53175d61490b23df);
    }
}
