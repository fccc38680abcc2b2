//! MP-DQN learns Platform: with a fixed seed and 1500 training episodes (about 7000 steps and as
//! many updates; a second or two in a release build) its greedy policy covers well over the
//! uniform-random policy's fraction of the level, and far more than its initial policy.
//!
//! The budget was chosen from measurements (`pamdp train --preset platform-mpdqn --episodes N
//! --seed S --eval-episodes 200`, seeds 0–5): after 1000 episodes the greedy return ranged over
//! 0.33–0.89, after 1500 over 0.38–0.76, after 2000 over 0.38–0.98; the initial greedy policy
//! scores 0.0004–0.25 and the random policy 0.155. The threshold, 0.3, holds for every measured
//! seed at 1500 episodes.

use std::ops::ControlFlow;

use pamdp_core::{Env, Learner, ParamAction, UniformPolicy, evaluate_greedy};
use pamdp_deep::learner::DeepLearner;
use pamdp_deep::preset::builtin;

const EVAL_EPISODES: u64 = 200;

fn random_return(env: &mut dyn Env, episodes: u64) -> f64 {
    let mut policy = UniformPolicy::new(env.action_space().clone(), 9);
    let mut action = ParamAction::default();
    let mut total = 0.0;
    for _ in 0..episodes {
        let mut obs = env.reset(None).to_vec();
        loop {
            policy.act(&obs, &mut action);
            let step = env.step(&action).unwrap();
            total += step.reward;
            if step.done() {
                break;
            }
            obs = step.obs.to_vec();
        }
    }
    total / episodes as f64
}

#[test]
fn mpdqn_beats_the_random_and_the_initial_policy_on_platform() {
    let preset = builtin("platform-mpdqn").unwrap();
    let spec = preset.env;
    let mut learner = DeepLearner::new(preset, 1).unwrap();
    let greedy = |learner: &mut DeepLearner| {
        let mut eval_env = spec.live(1000);
        evaluate_greedy(learner.policy(), eval_env.as_mut(), EVAL_EPISODES).unwrap().mean_return
    };
    let initial = greedy(&mut learner);
    let random = random_return(spec.live(1000).as_mut(), EVAL_EPISODES);
    let mut env = spec.live(1);
    learner.train(env.as_mut(), 1500, &mut |_, _| ControlFlow::Continue(())).unwrap();
    let trained = greedy(&mut learner);
    eprintln!("platform-mpdqn: initial {initial:.3}, random {random:.3}, after 1500 episodes {trained:.3}");
    assert!(trained >= 0.3, "the greedy return {trained:.3} is not well above random's {random:.3}");
    assert!(trained >= 2.0 * random, "{trained:.3} vs random {random:.3}");
    assert!(trained >= initial + 0.2, "{trained:.3} vs initial {initial:.3}");
}
