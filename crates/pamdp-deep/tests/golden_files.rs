//! Checks the loader of the packed deep-agent recordings (`tests/common/golden.rs`): every file
//! loads, and spot values read from the original JSON recordings come back exactly.

mod common;

use std::time::Instant;

use common::golden::{f32s, f64s, load, shape};
use serde_json::Value;

/// Every recording that `data/golden/deep/` must hold.
const NAMES: [&str; 20] = [
    "epsilon_noise",
    "f64_crosscheck",
    "nets_mpdqn_goal",
    "nets_mpdqn_platform",
    "nets_paddpg_goal",
    "nets_paddpg_platform",
    "nets_pdqn_goal",
    "nets_pdqn_platform",
    "nets_spdqn_goal",
    "nets_spdqn_platform",
    "update_mpdqn_goal",
    "update_mpdqn_platform",
    "update_paddpg_goal",
    "update_paddpg_platform",
    "update_pdqn_goal",
    "update_pdqn_platform",
    "update_spdqn_goal",
    "update_spdqn_platform",
    "wrappers_goal",
    "wrappers_platform",
];

/// Fails if a packed-array reference survived the expansion.
fn assert_fully_expanded(v: &Value, at: &str) {
    match v {
        Value::Object(map) => {
            assert!(!map.contains_key("__packed__"), "{at}: unexpanded packed array");
            map.iter().for_each(|(k, x)| assert_fully_expanded(x, &format!("{at}.{k}")));
        }
        Value::Array(items) => {
            items.iter().enumerate().for_each(|(i, x)| assert_fully_expanded(x, &format!("{at}[{i}]")))
        }
        _ => {}
    }
}

/// `x` as an f32 if it holds exactly a float32 value.
fn exact_f32(x: f64) -> Option<f32> {
    let y = x as f32;
    (f64::from(y) == x).then_some(y)
}

#[test]
fn every_recording_is_present_and_loads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/golden/deep/");
    let mut on_disk: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {dir}: {e}"))
        .filter_map(|entry| entry.unwrap().file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".pgz").map(str::to_owned))
        .collect();
    on_disk.sort();
    assert_eq!(on_disk, NAMES, "the .pgz files in {dir}");

    for name in NAMES {
        let start = Instant::now();
        let v = load(name);
        let took = start.elapsed();
        eprintln!("{name}: loaded in {took:.2?}");
        let map = v.as_object().unwrap_or_else(|| panic!("{name}: not a JSON object"));
        assert!(!map.is_empty(), "{name}: empty object");
        assert_fully_expanded(&v, name);
    }
}

/// Every tensor record of the network files: `values` has the recorded `shape`, holds exactly
/// float32 values, and `f32s` returns them bit for bit.
#[test]
fn network_tensors_have_their_shapes_and_are_exact_f32() {
    for name in NAMES.iter().filter(|n| n.starts_with("nets_")) {
        let v = load(name);
        let networks = v["networks"].as_object().unwrap();
        assert_eq!(networks.len(), 4, "{name}");
        for (net, tensors) in networks {
            for t in tensors.as_array().unwrap() {
                let what = format!("{name}: {net}.{}", t["name"]);
                let recorded: Vec<usize> =
                    t["shape"].as_array().unwrap().iter().map(|d| d.as_u64().unwrap() as usize).collect();
                assert_eq!(shape(&t["values"]), recorded, "{what}");
                assert_eq!(t["dtype"], "float32", "{what}");
                let wide = f64s(&t["values"]);
                let narrow = f32s(&t["values"]);
                assert_eq!(wide.len(), recorded.iter().product::<usize>(), "{what}");
                for (x, y) in wide.iter().zip(&narrow) {
                    assert_eq!(exact_f32(*x).map(f32::to_bits), Some(y.to_bits()), "{what}: {x} is not an f32");
                }
            }
        }
    }
}

#[test]
fn spot_values_of_a_network_file() {
    let v = load("nets_mpdqn_platform");
    let actor_param = &v["networks"]["actor_param"];
    assert_eq!(actor_param[0]["name"], "layers.0.weight");
    assert_eq!(shape(&actor_param[0]["values"]), [128, 9]);
    // Row 0 of layers.0.weight: -0.551652729511261, -0.28339195251464844, 0.03899897634983063,
    // 0.3264758884906769 in the original JSON.
    let first: Vec<u32> = f32s(&actor_param[0]["values"]).iter().take(4).map(|x| x.to_bits()).collect();
    assert_eq!(first, [0xbf0d_391d, 0xbe91_18c0, 0x3d1f_bd64, 0x3ea7_27d9]);
    assert_eq!(actor_param[0]["values"][0][0].as_f64(), Some(-0.551652729511261));
    // The passthrough bias: three elements, left inline.
    assert_eq!(actor_param[5]["name"], "action_parameters_passthrough_layer.bias");
    assert_eq!(f64s(&actor_param[5]["values"]), [-0.800000011920929, -0.9722222089767456, 0.8604651689529419]);
    assert_eq!(f32s(&actor_param[5]["values"])[0], -0.8f32);
    assert_eq!(actor_param[5]["requires_grad"], false);
}

#[test]
fn spot_values_of_update_files() {
    let v = load("update_paddpg_platform");
    let memory = &v["replay_memory"];
    assert_eq!(shape(&memory["states"]), [256, 9]);
    assert_eq!(memory["states"][17][2].as_f64(), Some(-0.5555555820465088));
    assert_eq!(memory["actions"][255][3].as_f64(), Some(-0.8009725213050842));
    let update = &v["updates"][2];
    assert_eq!(update["update"], 3);
    // Indices are integers again, not floats.
    let indices: Vec<u64> =
        update["sampled_indices"].as_array().unwrap()[..5].iter().map(|i| i.as_u64().unwrap()).collect();
    assert_eq!(indices, [237, 131, 73, 247, 94]);
    assert_eq!(update["loss_critic"].as_f64(), Some(0.0021558008156716824));
    assert_eq!(update["params_after"]["critic_target"][5]["values"][0].as_f64(), Some(3.2131309126270935e-05));

    let v = load("update_mpdqn_goal");
    let memory = &v["replay_memory"];
    // Packed as f64: Goal's raw rewards are float64 in the reference.
    assert_eq!(memory["raw_rewards_before_scaling"][2].as_f64(), Some(-15.419819128599038));
    assert_eq!(memory["next_states"][100][16].as_f64(), Some(-0.43584832549095154));
    let adam = &v["updates"][0]["adam_after"]["actor_param_optimiser"]["state"][0];
    assert_eq!(adam["exp_avg_sq"][3][5].as_f64(), Some(2.1225610018372327e-21));
}

#[test]
fn spot_values_of_epsilon_noise_and_wrappers() {
    let v = load("epsilon_noise");
    let eps = &v["epsilon"]["run_platform_pdqn.py"]["after_k_end_episode_calls"]["998"];
    assert_eq!(eps.as_f64(), Some(0.01197999999999999));
    // 20 OU samples of 3: packed as f64.
    let samples = &v["ou"]["run_platform_pdqn.py"]["samples"];
    assert_eq!(shape(samples), [20, 3]);
    assert_eq!(f64s(samples)[5], -0.000275048468630422);

    let v = load("wrappers_goal");
    let low = &v["scale_state_low_high"]["low"];
    assert_eq!(shape(low), [17]);
    let low = f64s(low);
    assert_eq!(low[16], -7.010000228881836);
    assert!(low[0] == 0.0 && low[0].is_sign_negative(), "low[0] is -0.0 in the original");
    assert_eq!(shape(&Value::from(1.5)), Vec::<usize>::new());
}
