//! Render smoke tests on every domain, from golden and recorded episodes and from episodes of a
//! policy: every file is written, the PNG decodes with the expected size and is not blank, the
//! GIF has one frame per trajectory frame, the SVG parses and the CSV names the state's fields
//! and has one row per frame. `from_hybrid` replays every recorded episode of the later domains
//! as the domains' own replay does. And the pixel tests: in hand-made states the entities are
//! drawn where the view puts them.

use std::collections::HashSet;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use flate2::read::GzDecoder;
use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;
use pamdp_core::{ActMode, ObservationError, ParamAction, Policy, UniformPolicy};
use pamdp_domains::replay::{HybridEpisode, parse_episode, replay_hybrid};
use pamdp_domains::{Domain, EnvSpec, Variant};
use pamdp_render::paint::{BALL_WHITE, OPPONENT_RED, PLAYER_BLUE, TARGET_TEAL};
use pamdp_render::trajectory::{state_dim, state_fields};
use pamdp_render::{
    FrameRenderer, RecordingEnv, RenderError, RenderOptions, Trajectory, from_golden, from_hybrid, record_episode,
    record_policy, render_episode,
};
use plotters::style::RGBColor;
use serde_json::Value;

fn golden(domain: Domain, k: usize) -> Trajectory {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../data/golden/{domain}.jsonl"));
    let text = std::fs::read_to_string(path).unwrap();
    let line = text.lines().nth(k).unwrap();
    from_golden(&parse_episode(line, k + 1).unwrap()).unwrap()
}

/// Goal: kicks the ball forward, then shoots at the far post; Platform (the other domain it is
/// used on): runs, then hops.
struct Scripted {
    domain: Domain,
    decisions: usize,
}

impl Policy for Scripted {
    fn observation_dim(&self) -> usize {
        0
    }

    fn num_actions(&self) -> usize {
        3
    }

    fn param_dim(&self, a: usize) -> usize {
        if self.domain == Domain::Goal && a == 0 { 2 } else { 1 }
    }

    fn act(&mut self, _: &[f64], _: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError> {
        let first = self.decisions == 0;
        self.decisions += 1;
        match (self.domain, first) {
            (Domain::Goal, true) => action.set(0, &[14.0, 0.0]),
            (Domain::Goal, false) => action.set(2, &[6.5]),
            (_, true) => action.set(0, &[25.0]),
            (_, false) => action.set(1, &[300.0]),
        }
        Ok(())
    }
}

fn policy_episode(spec: EnvSpec, seed: u64) -> Trajectory {
    record_policy(&mut Scripted { domain: spec.domain, decisions: 0 }, spec, seed, false).unwrap()
}

/// Renders `t` and checks every file.
fn check_render(t: &Trajectory, options: RenderOptions) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nested/out");
    let files = render_episode(t, &out, &options).unwrap();
    for file in files.all() {
        assert!(file.is_file(), "{} missing", file.display());
    }
    let (w, h) = options.frame_size(t.domain());
    let png = image::open(&files.png).unwrap().to_rgb8();
    assert_eq!((png.width(), png.height()), options.still_size(t.domain()));
    let colours: HashSet<[u8; 3]> = png.pixels().map(|p| p.0).collect();
    assert!(colours.len() >= 8, "{}: the still has only {} colours", t.title(), colours.len());

    let decoder = GifDecoder::new(BufReader::new(File::open(&files.gif).unwrap())).unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    let simulated: u32 = t.decisions.iter().map(|d| d.frames).sum();
    assert_eq!(frames.len(), 1 + simulated as usize, "GIF frames = initial state + every simulated frame");
    assert_eq!(frames.len(), t.frame_count());
    assert_eq!(frames[0].buffer().dimensions(), (w, h));

    let svg = std::fs::read_to_string(&files.svg).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert_eq!(doc.root_element().attribute("width"), Some(options.still_size(t.domain()).0.to_string().as_str()));
    assert!(doc.descendants().filter(|n| n.has_tag_name("circle") || n.has_tag_name("polyline")).count() > 10);

    let csv = std::fs::read_to_string(&files.csv).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    let fields: Vec<String> = state_fields(t.domain()).iter().map(|f| f.replace(' ', "_")).collect();
    assert_eq!(rows[0], format!("frame,step,action,reward,{}", fields.join(",")));
    assert_eq!(rows.len(), t.frame_count() + 1);
    let initial: Vec<f64> = rows[1].split(',').skip(4).map(|v| v.parse().unwrap()).collect();
    assert_eq!(initial, t.frame(0).unwrap());
}

#[test]
fn goal_golden_episode_renders() {
    let t = golden(Domain::Goal, 0);
    assert!(t.decisions.len() > 1);
    check_render(&t, RenderOptions::default());
}

#[test]
fn platform_golden_episode_renders() {
    let t = golden(Domain::Platform, 0);
    assert_eq!(t.outcome.as_deref(), Some("goal"));
    check_render(&t, RenderOptions::default());
}

#[test]
fn goal_policy_episode_renders_at_a_chosen_size() {
    let t = policy_episode(EnvSpec::new(Domain::Goal, Variant::Original), 3);
    assert_eq!((t.domain(), t.spec.variant), (Domain::Goal, Variant::Original));
    check_render(&t, RenderOptions { frame_size: Some((240, 300)), still_scale: 1 });
}

#[test]
fn platform_policy_episode_renders_at_a_chosen_size() {
    let t = policy_episode(EnvSpec::new(Domain::Platform, Variant::GymPort), 5);
    assert_eq!(t.domain(), Domain::Platform);
    check_render(&t, RenderOptions { frame_size: Some((480, 160)), still_scale: 3 });
}

/// The later domains' environments: Hard Move with 4 and with 10 actuators.
fn later_specs() -> Vec<EnvSpec> {
    let mut specs: Vec<EnvSpec> = [Domain::Moving, Domain::Sliding, Domain::HardGoal, Domain::CatchPoint]
        .map(|d| EnvSpec::new(d, Variant::default()))
        .into();
    for n in [4, 10] {
        specs.push(EnvSpec { n_actuators: Some(n), ..EnvSpec::new(Domain::HardMove, Variant::default()) });
    }
    specs
}

/// An episode of uniform-random actions (seeded) on `spec` with live noise seeded by `seed`.
fn uniform_episode(spec: EnvSpec, seed: u64) -> Trajectory {
    let mut env = RecordingEnv::live(spec, seed);
    let mut policy = UniformPolicy::new(env.env_mut().action_space().clone(), seed);
    let mut action = ParamAction::default();
    record_episode(&mut env, Some(seed), |obs| {
        policy.act(obs, &mut action);
        Ok(action.clone())
    })
    .unwrap()
}

#[test]
fn later_domains_uniform_episodes_render() {
    for spec in later_specs() {
        let t = uniform_episode(spec, 11);
        assert!(!t.decisions.is_empty() && t.outcome.is_some(), "{}", t.title());
        assert_eq!(t.action_names.len(), spec.build(pamdp_domains::NoiseSource::Zero).action_space().num_actions());
        check_render(&t, RenderOptions { frame_size: None, still_scale: 1 });
    }
}

#[test]
fn hard_goal_decisions_keep_their_own_actions_and_goals_parameters() {
    let spec = EnvSpec::new(Domain::HardGoal, Variant::default());
    let mut env = RecordingEnv::live(spec, 2);
    let mut shots = [ParamAction::new(0, vec![-0.3, 0.0]), ParamAction::new(7, vec![0.5])].into_iter();
    let t = record_episode(&mut env, Some(2), |_| Ok(shots.next().unwrap_or(ParamAction::new(9, vec![0.0])))).unwrap();
    assert_eq!(t.decisions[0].action, 0);
    assert_eq!(t.action_name(0), "kick-to");
    // Kick-to's target is Goal's: x = 40·(p + 1)/2.
    assert!((t.decisions[0].params[0] - 14.0).abs() < 1e-9, "{:?}", t.decisions[0].params);
    if let Some(shot) = t.decisions.get(1) {
        assert_eq!((shot.action, t.action_name(shot.action)), (7, "shoot-right-1"));
        assert_eq!(shot.params.len(), 1);
    }
    check_render(&t, RenderOptions::default());
}

fn hybrid_episodes(file: &str) -> Vec<HybridEpisode> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/golden/hybrid").join(file);
    let reader = BufReader::new(GzDecoder::new(File::open(path).unwrap()));
    reader.lines().map(|line| serde_json::from_str(&line.unwrap()).unwrap()).collect()
}

const HYBRID_FILES: [&str; 8] = [
    "Moving-v0.jsonl.gz",
    "Sliding-v0.jsonl.gz",
    "HardGoal.jsonl.gz",
    "CatchPoint.jsonl.gz",
    "HardMove-n4.jsonl.gz",
    "HardMove-n6.jsonl.gz",
    "HardMove-n8.jsonl.gz",
    "HardMove-n10.jsonl.gz",
];

/// The raw state values a recorded state holds: gym-hybrid's object (`x, y, speed, theta`, and
/// Sliding's `phi`), the others' lists.
fn recorded_values(state: &Value) -> Vec<f64> {
    match state {
        Value::Object(agent) => ["x", "y", "speed", "theta"].iter().map(|k| agent[*k].as_f64().unwrap()).collect(),
        _ => state.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect(),
    }
}

#[test]
fn every_recorded_episode_of_the_later_domains_replays_as_the_domains_replay_does() {
    for file in HYBRID_FILES {
        for (e, episode) in hybrid_episodes(file).iter().enumerate() {
            let t = from_hybrid(episode).unwrap_or_else(|err| panic!("{file} episode {e}: {err}"));
            let (replay, error) = replay_hybrid(episode);
            assert!(error.is_none(), "{file} episode {e}: {error:?}");
            assert_eq!(t.decisions.len(), replay.steps.len(), "{file} episode {e}");
            assert_eq!(t.outcome.as_deref(), replay.outcome, "{file} episode {e}");
            let ends = t.decision_spans().map(|(_, span)| *span.end());
            for (k, (end, step)) in ends.zip(&replay.steps).enumerate() {
                let want = recorded_values(&step["state"]);
                let got = &t.frame(end).unwrap()[..want.len()];
                assert_eq!(got, want.as_slice(), "{file} episode {e} step {k}");
                assert_eq!(t.decisions[k].reward, step["reward"].as_f64().unwrap(), "{file} episode {e} step {k}");
            }
        }
    }
}

#[test]
fn one_recorded_episode_of_each_later_domain_renders_and_a_hand_made_start_too() {
    for file in HYBRID_FILES {
        let episodes = hybrid_episodes(file);
        check_render(&from_hybrid(&episodes[0]).unwrap(), RenderOptions { frame_size: None, still_scale: 1 });
        if file.starts_with("Sliding") {
            let crafted = episodes.iter().find(|e| e.crafted.is_some()).expect("a hand-made start");
            check_render(&from_hybrid(crafted).unwrap(), RenderOptions::default());
        }
    }
}

#[test]
fn rgb_array_draws_every_domains_state_and_refuses_other_lengths() {
    for domain in Domain::ALL {
        let mut env = EnvSpec::new(domain, Variant::default()).live(3);
        env.reset(Some(3));
        let mut renderer = FrameRenderer::for_domain(domain);
        let (w, h) = renderer.size();
        assert_eq!(renderer.rgb_array(domain, env.state()).unwrap().len(), 3 * w as usize * h as usize, "{domain}");
        let short = &env.state()[..env.state().len() - 1];
        let err = renderer.rgb_array(domain, short).unwrap_err();
        let expected = state_dim(domain);
        assert!(
            matches!(err, RenderError::StateLength { domain: d, expected: e, got } if d == domain && e == expected && got == expected - 1),
            "{domain}: {err}"
        );
    }
}

fn pixel(rgb: &[u8], width: u32, (x, y): (i32, i32)) -> RGBColor {
    let i = 3 * (usize::try_from(y).unwrap() * width as usize + usize::try_from(x).unwrap());
    RGBColor(rgb[i], rgb[i + 1], rgb[i + 2])
}

#[test]
fn goal_entities_are_drawn_where_the_view_puts_them() {
    let mut renderer = FrameRenderer::for_domain(Domain::Goal);
    let (width, _) = renderer.size();
    let view = renderer.view(Domain::Goal);
    let mut state = [0.0; 14];
    let (player, keeper, ball) = ((4.0, -9.0), (16.0, 6.0), (9.0, 11.0));
    [state[0], state[1], state[5], state[6], state[10], state[11]] =
        [player.0, player.1, keeper.0, keeper.1, ball.0, ball.1];
    // The documented transform at 360×440: 13.0625 px per unit, the world's left edge
    // (x = -1) at column 20.375, its top (y = 16) at row 0.
    assert_eq!(view.to_pixel(player.0, player.1), (86, 327));
    let rgb = renderer.rgb_array(Domain::Goal, &state).unwrap().to_vec();
    for ((x, y), colour, name) in
        [(player, PLAYER_BLUE, "player"), (keeper, OPPONENT_RED, "keeper"), (ball, BALL_WHITE, "ball")]
    {
        let at = view.to_pixel(x, y);
        assert_eq!(pixel(&rgb, width, at), colour, "{name} at {at:?}");
    }
    // Moving the player moves its pixels: its old centre is grass now.
    state[1] = 9.0;
    let moved = renderer.rgb_array(Domain::Goal, &state).unwrap();
    assert_ne!(pixel(moved, width, view.to_pixel(player.0, player.1)), PLAYER_BLUE);
    assert_eq!(pixel(moved, width, view.to_pixel(player.0, 9.0)), PLAYER_BLUE);
}

#[test]
fn platform_entities_are_drawn_where_the_view_puts_them() {
    let mut renderer = FrameRenderer::new(720, 200).unwrap();
    let view = renderer.view(Domain::Platform);
    let state = [130.0, 90.0, 0.0, 0.0, 40.0, 30.0, 800.0, -30.0];
    let rgb = renderer.rgb_array(Domain::Platform, &state).unwrap();
    // Boxes are drawn from their lower-left corner; their centres are solid.
    assert_eq!(pixel(rgb, 720, view.to_pixel(140.0, 105.0)), PLAYER_BLUE);
    assert_eq!(pixel(rgb, 720, view.to_pixel(50.0, 50.0)), OPPONENT_RED);
    assert_eq!(pixel(rgb, 720, view.to_pixel(810.0, 50.0)), OPPONENT_RED);
    assert_ne!(pixel(rgb, 720, view.to_pixel(140.0, 60.0)), PLAYER_BLUE);
}

#[test]
fn field_entities_are_drawn_where_the_view_puts_them() {
    for domain in [Domain::Moving, Domain::Sliding] {
        let mut renderer = FrameRenderer::for_domain(domain);
        let (width, _) = renderer.size();
        let view = renderer.view(domain);
        let (agent, target) = ((-0.5, 0.25), (0.6, -0.4));
        let state = [agent.0, agent.1, 1.5, 0.3, 2.0, target.0, target.1, 12.0];
        let rgb = renderer.rgb_array(domain, &state).unwrap();
        assert_eq!(pixel(rgb, width, view.to_pixel(agent.0, agent.1)), PLAYER_BLUE, "{domain} agent");
        assert_eq!(pixel(rgb, width, view.to_pixel(target.0, target.1)), TARGET_TEAL, "{domain} target");
    }
}

#[test]
fn particle_entities_are_drawn_where_the_view_puts_them_and_a_far_agent_on_the_edge() {
    let mut renderer = FrameRenderer::for_domain(Domain::CatchPoint);
    let (width, _) = renderer.size();
    let view = renderer.view(Domain::CatchPoint);
    let (agent, target) = ((0.8, -0.7), (-0.3, 0.9));
    let state = [agent.0, agent.1, 0.4, -0.2, target.0, target.1, 3.0];
    let rgb = renderer.rgb_array(Domain::CatchPoint, &state).unwrap().to_vec();
    assert_eq!(pixel(&rgb, width, view.to_pixel(agent.0, agent.1)), PLAYER_BLUE);
    assert_eq!(pixel(&rgb, width, view.to_pixel(target.0, target.1)), TARGET_TEAL);
    // Three of the eleven failed-catch boxes in the top-left corner are filled.
    assert_eq!(pixel(&rgb, width, (10, 10)), OPPONENT_RED);
    assert_eq!(pixel(&rgb, width, (10 + 2 * 11, 10)), OPPONENT_RED);
    assert_ne!(pixel(&rgb, width, (10 + 3 * 11, 10)), OPPONENT_RED);
    let far = [9.0, 0.0, 0.0, 0.0, target.0, target.1];
    let rgb = renderer.rgb_array(Domain::HardMove, &far).unwrap();
    let (edge_x, edge_y) = view.to_pixel(1.5, 0.0);
    let ring = (edge_x - 6..=edge_x + 6).filter(|&x| pixel(rgb, width, (x, edge_y)) == PLAYER_BLUE).count();
    assert!(ring >= 2, "the far agent is marked on the edge");
}
