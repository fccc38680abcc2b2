//! `Env::step`, `reset` and `reset_to` (an environment built at a raw state) on every domain and
//! variant, with arbitrary actions: any index, any arity, NaN, ±inf, subnormals, ±1e308.
//!
//! Properties: nothing panics; an accepted step gives a finite reward, finite executed
//! parameters and a finite observation, inside the observation space while the episode began
//! with `reset`; a refused step or state changes nothing (a twin that never saw it stays equal,
//! bit for bit, noise stream included).
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use pamdp_core::ParamAction;
use pamdp_domains::{BoxedEnv, Domain, EnvSpec, NoiseSource, Variant};

/// A number, biased towards the values that break arithmetic.
#[derive(Arbitrary, Debug)]
enum Number {
    Bits(u64),
    Small(i8),
    Zero,
    NegZero,
    Nan,
    Inf,
    NegInf,
    Subnormal,
    Huge,
    NegHuge,
}

impl Number {
    fn value(&self) -> f64 {
        match *self {
            Number::Bits(bits) => f64::from_bits(bits),
            Number::Small(v) => f64::from(v) / 8.0,
            Number::Zero => 0.0,
            Number::NegZero => -0.0,
            Number::Nan => f64::NAN,
            Number::Inf => f64::INFINITY,
            Number::NegInf => f64::NEG_INFINITY,
            Number::Subnormal => f64::from_bits(1),
            Number::Huge => 1e308,
            Number::NegHuge => -1e308,
        }
    }
}

#[derive(Arbitrary, Debug)]
enum Op {
    Reset(Option<u64>),
    /// A fresh environment started at a raw state (`EnvSpec::build_at`).
    ResetTo {
        state: Vec<Number>,
        time: u32,
        seed: u64,
    },
    Step {
        index: u8,
        params: Vec<Number>,
    },
    /// A step with well-formed parameters of the chosen action, to get deep into episodes.
    Valid {
        index: u8,
        params: [Number; 2],
    },
}

#[derive(Arbitrary, Debug)]
struct Input {
    domain: u8,
    original: bool,
    actuators: u8,
    seed: u64,
    ops: Vec<Op>,
}

fn spec_of(input: &Input) -> EnvSpec {
    let domain = Domain::ALL[usize::from(input.domain) % Domain::ALL.len()];
    let variant = if domain.has_variants() && input.original { Variant::Original } else { Variant::default() };
    let mut spec = EnvSpec::new(domain, variant);
    if domain == Domain::HardMove {
        spec.n_actuators = Some(1 + u32::from(input.actuators) % pamdp_domains::hard_move::MAX_ACTUATORS);
    }
    spec
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn assert_twins(env: &BoxedEnv, twin: &BoxedEnv, input: &Op) {
    assert!(same(env.state(), twin.state()), "{input:?} changed the state");
    assert!(same(env.observation(), twin.observation()), "{input:?} changed the observation");
}

fn check_observation(env: &BoxedEnv, from_reset: bool, op: &Op) {
    let obs = env.observation();
    assert!(obs.iter().all(|v| v.is_finite()), "{op:?}: observation {obs:?} is not finite");
    let state = env.state();
    assert!(state.iter().all(|v| v.is_finite()), "{op:?}: state {state:?} is not finite");
    if from_reset {
        assert!(env.observation_space().contains(obs), "{op:?}: observation {obs:?} is outside the space");
    }
}

fuzz_target!(|input: Input| {
    let spec = spec_of(&input);
    let mut env = spec.live(input.seed);
    let mut twin = spec.live(input.seed);
    let mut from_reset = true;
    for op in input.ops.iter().take(256) {
        match op {
            Op::Reset(seed) => {
                env.reset(*seed);
                twin.reset(*seed);
                from_reset = true;
                check_observation(&env, from_reset, op);
            }
            Op::ResetTo { state, time, seed } => {
                let raw: Vec<f64> = state.iter().map(Number::value).collect();
                match spec.build_at(NoiseSource::Live(*seed), &raw, *time) {
                    Ok(built) => {
                        env = built;
                        twin = spec.build_at(NoiseSource::Live(*seed), &raw, *time).expect("the same state again");
                        from_reset = false;
                        check_observation(&env, from_reset, op);
                    }
                    Err(err) => assert!(!err.to_string().is_empty()),
                }
            }
            Op::Step { index, params } => {
                let action =
                    ParamAction::new(usize::from(*index), params.iter().map(Number::value).collect::<Vec<_>>());
                step(&mut env, &mut twin, &action, from_reset, op);
            }
            Op::Valid { index, params } => {
                let index = usize::from(*index) % env.action_space().num_actions();
                let dim = env.action_space().params(index).expect("an index in range").dim();
                let values: Vec<f64> = params.iter().map(Number::value).cycle().take(dim).collect();
                step(&mut env, &mut twin, &ParamAction::new(index, values), from_reset, op);
            }
        }
    }
});

fn step(env: &mut BoxedEnv, twin: &mut BoxedEnv, action: &ParamAction, from_reset: bool, op: &Op) {
    match env.step(action) {
        Ok(step) => {
            assert!(step.reward.is_finite(), "{op:?}: reward {} is not finite", step.reward);
            assert!(step.executed.iter().all(|v| v.is_finite()), "{op:?}: executed {:?}", step.executed);
            let reward = step.reward;
            let twin_step = twin.step(action).expect("the twin accepts what the environment accepted");
            assert_eq!(reward.to_bits(), twin_step.reward.to_bits(), "{op:?}: the twins' streams differ");
            check_observation(env, from_reset, op);
        }
        Err(err) => {
            assert!(!err.to_string().is_empty());
            assert_twins(env, twin, op);
        }
    }
}
