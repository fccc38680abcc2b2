//! The wrapper chain against the reference's recordings (`wrappers_{platform,goal}`, and the
//! passthrough initialisation of every `nets_*` file), bit for bit: the reference's arithmetic
//! here is plain float64 (state scaling, Goal's features) or float32 (parameter scaling) with no
//! library reductions, so every value is reproducible exactly (`docs/deep.md` §1).

mod common;

use common::golden::{assert_bits_f32, assert_bits_f64};

use common::golden;
use pamdp_deep::wrappers::{DeepView, GOAL_STATE_DIM, ParamScaler, StateScaler, WrapperError, goal_features};
use serde_json::Value;

fn view(domain: &str) -> DeepView {
    match domain {
        "platform" => DeepView::platform(),
        "goal" => DeepView::goal(),
        other => panic!("unknown domain {other}"),
    }
}

/// The `values` of a `{"dtype", "values"}` record, checking its dtype.
fn values<'a>(record: &'a Value, dtype: &str, what: &str) -> &'a Value {
    assert_eq!(record["dtype"], dtype, "{what}: dtype");
    &record["values"]
}

/// A list of per-action arrays of different lengths, concatenated, as float32.
fn concat_f32s(v: &Value) -> Vec<f32> {
    v.as_array().expect("a list of arrays").iter().flat_map(golden::f32s).collect()
}

/// `(k, [params of each action])` of a recorded action, each parameter array as float32.
fn action(v: &Value) -> (usize, Vec<Vec<f32>>) {
    let k = v[0].as_u64().expect("action index") as usize;
    let params = v[1].as_array().expect("parameter arrays").iter().map(|p| golden::f32s(&p["values"])).collect();
    (k, params)
}

#[test]
fn the_views_have_the_reference_shapes() {
    let p = DeepView::platform();
    assert_eq!((p.state_dim(), p.env_obs_dim(), p.num_actions(), p.param_dim()), (9, 9, 3, 3));
    assert_eq!(p.param_offsets(), &[0, 1, 2, 3]);
    let g = DeepView::goal();
    assert_eq!((g.state_dim(), g.env_obs_dim(), g.num_actions(), g.param_dim()), (17, 14, 3, 4));
    assert_eq!(g.param_offsets(), &[0, 2, 3, 4]);
}

/// `scale_state_low_high` and `scaled_parameter_wrapper_bounds`: the float32 bounds.
#[test]
fn bounds_are_the_reference_float32_values() {
    for domain in ["platform", "goal"] {
        let file = golden::load(&format!("wrappers_{domain}"));
        let v = view(domain);
        let b = &file["scale_state_low_high"];
        assert_eq!(b["dtype"], "float32");
        assert_bits_f32(v.state_scaler().unwrap().low(), &golden::f32s(&b["low"]), &format!("{domain} state low"));
        assert_bits_f32(v.state_scaler().unwrap().high(), &golden::f32s(&b["high"]), &format!("{domain} state high"));
        let pb = &file["scaled_parameter_wrapper_bounds"];
        let ps = v.param_scaler();
        assert_bits_f32(ps.low(), &concat_f32s(&pb["low"]), &format!("{domain} parameter low"));
        assert_bits_f32(ps.high(), &concat_f32s(&pb["high"]), &format!("{domain} parameter high"));
        let range: Vec<f32> = ps.low().iter().zip(ps.high()).map(|(l, h)| h - l).collect();
        assert_bits_f32(&range, &concat_f32s(&pb["range"]), &format!("{domain} parameter range"));
    }
}

/// `scale_state_cases`: the ScaledStateWrapper and its inverse on bound and interior states.
#[test]
fn scale_state_cases_match_bit_for_bit() {
    let mut n = 0;
    for domain in ["platform", "goal"] {
        let file = golden::load(&format!("wrappers_{domain}"));
        let scaler = view(domain).state_scaler().unwrap().clone();
        for (i, case) in file["scale_state_cases"].as_array().unwrap().iter().enumerate() {
            let input = golden::f64s(&case["in"]);
            let mut out = vec![0.0; scaler.dim()];
            scaler.scale(&input, &mut out).unwrap();
            assert_bits_f64(&out, &golden::f64s(&case["out"]), &format!("{domain} case {i} out"));
            let mut back = vec![0.0; scaler.dim()];
            scaler.unscale(&out, &mut back).unwrap();
            assert_bits_f64(&back, &golden::f64s(&case["unscale_of_out"]), &format!("{domain} case {i} unscale"));
            n += 1;
        }
    }
    assert_eq!(n, 10);
}

/// `goal_observation_wrapper_cases`: random, degenerate (gx == bx) and clipped cases.
#[test]
fn goal_observation_wrapper_cases_match_bit_for_bit() {
    let file = golden::load("wrappers_goal");
    let cases = file["goal_observation_wrapper_cases"].as_array().unwrap();
    assert_eq!(cases.len(), 10);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let raw = golden::f64s(&case["raw14"]);
        let f = goal_features(&raw);
        assert_bits_f64(&f[..2], &golden::f64s(&case["ball_features"]), &format!("{name} ball features"));
        assert_bits_f64(&f[2..], &golden::f64s(&case["keeper_features"]), &format!("{name} keeper feature"));
        let out17: Vec<f64> = raw.iter().copied().chain(f).collect();
        assert_bits_f64(&out17, &golden::f64s(&case["out17"]), &format!("{name} out17"));
    }
}

/// `scaled_parameter_action_cases`: scaled → raw for the chosen action only, out-of-range
/// inputs included; the other actions' parameters pass unchanged.
#[test]
fn scaled_parameter_action_cases_match_bit_for_bit() {
    let mut n = 0;
    for domain in ["platform", "goal"] {
        let file = golden::load(&format!("wrappers_{domain}"));
        let v = view(domain);
        for (i, case) in file["scaled_parameter_action_cases"].as_array().unwrap().iter().enumerate() {
            let ((k, input), (k_out, output)) = (action(&case["in"]), action(&case["out"]));
            assert_eq!(k, k_out);
            for (j, (a, b)) in input.iter().zip(&output).enumerate() {
                if j != k {
                    assert_bits_f32(a, b, &format!("{domain} case {i}: untouched action {j}"));
                }
            }
            let mut raw32 = vec![0.0f32; input[k].len()];
            v.param_scaler().unscale(k, &input[k], &mut raw32).unwrap();
            assert_bits_f32(&raw32, &output[k], &format!("{domain} case {i}: action {k}"));
            let mut raw = vec![0.0f64; input[k].len()];
            v.unscale(k, &input[k], &mut raw).unwrap();
            let widened: Vec<f64> = output[k].iter().map(|&x| f64::from(x)).collect();
            assert_bits_f64(&raw, &widened, &format!("{domain} case {i}: action {k} (view)"));
            n += 1;
        }
    }
    assert_eq!(n, 36);
}

/// `raw_to_scaled_parameter_cases`: raw → scaled, in float32.
#[test]
fn raw_to_scaled_parameter_cases_match_bit_for_bit() {
    let mut n = 0;
    for domain in ["platform", "goal"] {
        let file = golden::load(&format!("wrappers_{domain}"));
        let v = view(domain);
        for (i, case) in file["raw_to_scaled_parameter_cases"].as_array().unwrap().iter().enumerate() {
            let k = case["action"].as_u64().unwrap() as usize;
            let raw = golden::f64s(&case["raw"]);
            let mut scaled = vec![0.0f32; raw.len()];
            v.scale(k, &raw, &mut scaled).unwrap();
            assert_bits_f32(&scaled, &golden::f32s(&case["scaled"]), &format!("{domain} case {i}: action {k}"));
            n += 1;
        }
    }
    assert_eq!(n, 18);
}

/// The passthrough layer against the wrapper files' and every `nets_*` file's
/// `config.passthrough_initial_*` (float64 in the scripts, rounded to float32) and the network
/// tensors themselves (`action_parameters_passthrough_layer`, float32).
#[test]
fn initial_passthrough_matches_every_recording() {
    for domain in ["platform", "goal"] {
        let v = view(domain);
        let (w, b) = v.initial_passthrough();
        let (p, s) = (v.param_dim(), v.state_dim());
        assert_eq!((w.len(), b.len()), (p * s, p));
        let file = golden::load(&format!("wrappers_{domain}"));
        assert_eq!(golden::shape(&file["passthrough_initial_weights"]), [p, s]);
        assert_bits_f32(&w, &golden::f32s(&file["passthrough_initial_weights"]), &format!("{domain} wrappers W"));
        assert_bits_f32(&b, &golden::f32s(&file["passthrough_initial_bias"]), &format!("{domain} wrappers b"));
        for agent in ["pdqn", "mpdqn", "spdqn", "paddpg"] {
            let nets = golden::load(&format!("nets_{agent}_{domain}"));
            let what = format!("nets_{agent}_{domain}");
            let config = &nets["config"];
            assert_bits_f32(&w, &golden::f32s(&config["passthrough_initial_weights"]), &format!("{what} config W"));
            assert_bits_f32(&b, &golden::f32s(&config["passthrough_initial_bias"]), &format!("{what} config b"));
            let net = if agent == "paddpg" { "actor" } else { "actor_param" };
            for target in [net.to_owned(), format!("{net}_target")] {
                let tensors = nets["networks"][&target].as_array().unwrap();
                let find = |name: &str| {
                    tensors.iter().find(|t| t["name"] == name).unwrap_or_else(|| panic!("{what} {target}: no {name}"))
                };
                let tw = find("action_parameters_passthrough_layer.weight");
                let tb = find("action_parameters_passthrough_layer.bias");
                assert_eq!(golden::shape(&tw["values"]), [p, s]);
                assert_bits_f32(&w, &golden::f32s(&tw["values"]), &format!("{what} {target} weight"));
                assert_bits_f32(&b, &golden::f32s(&tb["values"]), &format!("{what} {target} bias"));
            }
        }
    }
    // Goal's float64 script values, before torch's float32 storage, also agree exactly.
    let goal = golden::load("wrappers_goal");
    let b64 = golden::f64s(&goal["passthrough_initial_bias"]);
    assert_eq!(b64, [-0.375, 0.0, 6.01 / 7.01, -6.01 / 7.01]);
    let w64 = golden::f64s(&goal["passthrough_initial_weights"]);
    let nonzero: Vec<(usize, f64)> = w64.iter().copied().enumerate().filter(|&(_, x)| x != 0.0).collect();
    let s = GOAL_STATE_DIM;
    assert_eq!(nonzero, [(10, 0.5), (14, 0.0625), (s + 11, 5.0 / 6.0), (s + 15, 1.0 / 9.0)]);
}

/// A user's view starts from a zero passthrough.
#[test]
fn a_view_from_bounds_scales_and_starts_at_zero() {
    let v = DeepView::from_bounds(
        vec![-2.0, 0.0],
        vec![2.0, 10.0],
        vec![vec![0.0], vec![], vec![-1.0, 5.0]],
        vec![vec![4.0], vec![], vec![1.0, 6.0]],
    )
    .unwrap();
    assert_eq!((v.state_dim(), v.env_obs_dim(), v.num_actions(), v.param_dim()), (2, 2, 3, 3));
    assert_eq!(v.param_offsets(), &[0, 1, 1, 3]);
    let (w, b) = v.initial_passthrough();
    assert_eq!((w, b), (vec![0.0; 6], vec![0.0; 3]));
    let mut s = [0.0f32; 2];
    v.observe(&[1.0, 2.5], &mut s).unwrap();
    assert_eq!(s, [0.5, -0.5]);
    let mut raw = [0.0; 2];
    v.unscale(2, &[0.0, 1.0], &mut raw).unwrap();
    assert_eq!(raw, [0.0, 6.0]);
    v.unscale(1, &[], &mut []).unwrap();
    let mut back = [0.0f32; 2];
    v.scale(2, &raw, &mut back).unwrap();
    assert_eq!(back, [0.0, 1.0]);
}

/// The later domains' views pass the observation on bit for bit and scale each action's
/// parameters from the environment's own box.
#[test]
fn the_later_domains_are_seen_unscaled_with_their_own_parameter_boxes() {
    use pamdp_domains::{Domain, EnvSpec, Variant};
    for domain in [Domain::Moving, Domain::Sliding, Domain::HardGoal, Domain::CatchPoint, Domain::HardMove] {
        let spec = EnvSpec::new(domain, Variant::GymPort);
        let v = pamdp_deep::learner::view_of(&spec);
        assert!(v.state_scaler().is_none(), "{domain}");
        let mut env = spec.live(3);
        let obs = env.reset(Some(3)).to_vec();
        assert_eq!((v.env_obs_dim(), v.state_dim()), (obs.len(), obs.len()), "{domain}");
        assert_eq!(v.num_actions(), env.action_space().num_actions(), "{domain}");
        let mut seen = vec![0.0; obs.len()];
        v.observe_f64(&obs, &mut seen).unwrap();
        assert_eq!(seen, obs, "{domain}: passed on as it is");
        let (w, b) = v.initial_passthrough();
        assert!(w.iter().chain(&b).all(|&x| x == 0.0), "{domain}");
        for (k, action) in env.action_space().actions().iter().enumerate() {
            let n = action.params.dim();
            let mut raw = vec![0.0; n];
            v.unscale(k, &vec![-1.0; n], &mut raw).unwrap();
            assert_eq!(raw, action.params.low(), "{domain} action {k}: -1 is the box's low end");
            v.unscale(k, &vec![1.0; n], &mut raw).unwrap();
            assert_eq!(raw, action.params.high(), "{domain} action {k}: +1 is its high end");
        }
    }
}

#[test]
fn bad_bounds_and_inputs_are_typed_errors() {
    assert!(matches!(
        StateScaler::new(vec![0.0, 1.0], vec![1.0, 1.0]),
        Err(WrapperError::InvalidBound { what: "state", index: 1, .. })
    ));
    assert!(matches!(StateScaler::new(vec![0.0], vec![f32::INFINITY]), Err(WrapperError::InvalidBound { .. })));
    assert!(matches!(StateScaler::new(vec![0.0], vec![1.0, 2.0]), Err(WrapperError::LengthMismatch { .. })));
    assert_eq!(ParamScaler::new(vec![], vec![]), Err(WrapperError::NoActions));
    assert!(matches!(
        ParamScaler::new(vec![vec![0.0]], vec![vec![0.0, 1.0]]),
        Err(WrapperError::LengthMismatch { .. })
    ));
    assert!(matches!(
        ParamScaler::new(vec![vec![0.0], vec![2.0]], vec![vec![1.0], vec![f32::NAN]]),
        Err(WrapperError::InvalidBound { what: "parameter", index: 1, .. })
    ));
    let g = DeepView::goal();
    let mut out = [0.0f32; 17];
    assert_eq!(
        g.observe(&[0.0; 17], &mut out),
        Err(WrapperError::LengthMismatch { what: "environment observation", expected: 14, got: 17 })
    );
    assert!(matches!(g.observe(&[0.0; 14], &mut out[..9]), Err(WrapperError::LengthMismatch { .. })));
    let mut raw = [0.0; 2];
    assert_eq!(g.unscale(3, &[0.0], &mut raw[..1]), Err(WrapperError::UnknownAction { index: 3, actions: 3 }));
    assert!(matches!(g.unscale(0, &[0.0], &mut raw[..1]), Err(WrapperError::LengthMismatch { .. })));
    assert!(matches!(g.scale(1, &[0.0, 0.0], &mut [0.0; 2]), Err(WrapperError::LengthMismatch { .. })));
}

/// Counts of what [`check_traced_episodes`] checked.
#[derive(Debug, Default, PartialEq, Eq)]
struct TraceCounts {
    observations: usize,
    observation_wrappers: usize,
    action_wrappers: usize,
}

/// Every observation and action through every wrapper of the traced episodes.
fn check_traced_episodes(domain: &str) -> TraceCounts {
    let file = golden::load(&format!("wrappers_{domain}"));
    let v = view(domain);
    let mut counts = TraceCounts::default();
    for (e, episode) in file["episodes"].as_array().unwrap().iter().enumerate() {
        let records = std::iter::once(&episode["reset"]).chain(episode["steps"].as_array().unwrap());
        for (t, record) in records.enumerate() {
            let at = format!("{domain} episode {e} record {t}");
            let agent_action = record.get("agent_action").map(action);
            let mut env_obs: Option<Vec<f64>> = None;
            for entry in record["trace"].as_array().unwrap() {
                let layer = entry["layer"].as_str().unwrap();
                match entry["kind"].as_str().unwrap() {
                    "env.reset" | "env.step" => {
                        env_obs = Some(golden::f64s(values(&entry["out_obs"][0], "float64", &at)));
                        if entry["kind"] == "env.step" {
                            // The environment receives the agent's action with only the chosen
                            // action's parameters unscaled.
                            let (k, env_params) = action(&entry["in"]);
                            let (k_agent, agent_params) = agent_action.as_ref().expect("a step's agent action");
                            assert_eq!(k, *k_agent, "{at}");
                            let mut raw = vec![0.0; agent_params[k].len()];
                            v.unscale(k, &agent_params[k], &mut raw).unwrap();
                            let env_k: Vec<f64> = env_params[k].iter().map(|&x| f64::from(x)).collect();
                            assert_bits_f64(&raw, &env_k, &format!("{at}: env parameters"));
                        }
                    }
                    "action" => {
                        let ((k, input), (k_out, output)) = (action(&entry["in"]), action(&entry["out"]));
                        assert_eq!(k, k_out, "{at}");
                        if layer == "ScaledParameterisedActionWrapper" {
                            let mut raw = vec![0.0f32; input[k].len()];
                            v.param_scaler().unscale(k, &input[k], &mut raw).unwrap();
                            assert_bits_f32(&raw, &output[k], &format!("{at}: {layer}"));
                            for j in (0..input.len()).filter(|&j| j != k) {
                                assert_bits_f32(&input[j], &output[j], &format!("{at}: {layer} action {j}"));
                            }
                        } else {
                            assert!(layer.ends_with("FlattenedActionWrapper"), "{at}: unknown action wrapper {layer}");
                            assert_eq!(input, output, "{at}: {layer} is the identity");
                        }
                        counts.action_wrappers += 1;
                    }
                    "observation" => {
                        let input = golden::f64s(values(&entry["in"][0], "float64", &at));
                        let output = golden::f64s(values(&entry["out"][0], "float64", &at));
                        assert_eq!(entry["in"][1], entry["out"][1], "{at}: steps pass through");
                        let mine: Vec<f64> = match layer {
                            "GoalObservationWrapper" => input.iter().copied().chain(goal_features(&input)).collect(),
                            "ScaledStateWrapper" => {
                                let mut out = vec![0.0; input.len()];
                                v.state_scaler().unwrap().scale(&input, &mut out).unwrap();
                                out
                            }
                            other => panic!("{at}: unknown observation wrapper {other}"),
                        };
                        assert_bits_f64(&mine, &output, &format!("{at}: {layer}"));
                        counts.observation_wrappers += 1;
                    }
                    other => panic!("{at}: unknown trace kind {other}"),
                }
            }
            // The whole chain at once: the outermost output and the scripts' float32 cast.
            let env_obs = env_obs.expect("the environment's observation");
            let mut final64 = vec![0.0; v.state_dim()];
            v.observe_f64(&env_obs, &mut final64).unwrap();
            assert_bits_f64(&final64, &golden::f64s(values(&record["final_obs"][0], "float64", &at)), &at);
            let mut agent = vec![0.0f32; v.state_dim()];
            v.observe(&env_obs, &mut agent).unwrap();
            assert_bits_f32(&agent, &golden::f32s(&record["agent_obs_float32"]), &format!("{at}: agent obs"));
            counts.observations += 1;
        }
    }
    counts
}

#[test]
fn platform_traced_episodes_match_through_every_wrapper() {
    let counts = check_traced_episodes("platform");
    assert_eq!(counts, TraceCounts { observations: 27, observation_wrappers: 27, action_wrappers: 38 });
}

#[test]
fn goal_traced_episodes_match_through_every_wrapper() {
    let counts = check_traced_episodes("goal");
    assert_eq!(counts, TraceCounts { observations: 19, observation_wrappers: 38, action_wrappers: 22 });
}
