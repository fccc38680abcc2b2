//! A deep agent's results do not depend on the kernel path: training with the portable path and
//! with the fastest this CPU runs gives the same state, bit for bit (`docs/deep.md` §7).

use std::ops::ControlFlow;

use pamdp_core::Learner;
use pamdp_deep::learner::DeepLearner;
use pamdp_deep::preset::{DeepAlgorithm, builtin};
use pamdp_nn::{Kernel, KernelPath};

/// A small version of `name` (narrow networks, a short warm-up) so that the portable path, one
/// library call per fused multiply-add on x86-64, stays quick.
fn small(name: &str) -> pamdp_deep::preset::DeepPreset {
    let mut preset = builtin(name).unwrap();
    let common = match &mut preset.algorithm {
        DeepAlgorithm::Pdqn(p) | DeepAlgorithm::Mpdqn(p) | DeepAlgorithm::Spdqn(p) => &mut p.common,
        DeepAlgorithm::Paddpg(p) => &mut p.common,
    };
    common.layers = vec![40; common.layers.len()];
    common.batch_size = 16;
    common.initial_memory_threshold = 16;
    preset
}

#[test]
fn every_path_trains_to_the_same_bits() {
    for name in ["platform-mpdqn", "goal-pdqn", "goal-spdqn", "platform-paddpg"] {
        let run = |path: KernelPath| {
            let preset = small(name);
            let mut env = preset.env.live(2);
            let mut learner = DeepLearner::new(preset, 3).unwrap();
            learner.set_kernel(Kernel::new(path).unwrap());
            learner.train(env.as_mut(), 40, &mut |_, _| ControlFlow::Continue(())).unwrap();
            let mut state = serde_json::to_value(learner.deep_state()).unwrap();
            state["kernel"] = serde_json::Value::Null;
            (state, learner.memory().len())
        };
        let portable = run(KernelPath::Portable);
        assert!(portable.1 > 16, "{name}: the run updated");
        for path in Kernel::available().map(|k| k.path()).filter(|&p| p != KernelPath::Portable) {
            assert!(run(path) == portable, "{name}: {path} differs from portable");
        }
    }
}
