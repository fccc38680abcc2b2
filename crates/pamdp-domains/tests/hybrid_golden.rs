//! Replays the recorded gym-hybrid and HyAR episodes (`data/golden/hybrid/*.jsonl.gz`, 60 per env,
//! recorded from the reference with every reset draw) and compares every step within the
//! reference checker's default tolerance, 1e-9 absolute or relative.

use std::io::{BufRead, BufReader};

use flate2::read::GzDecoder;
use pamdp_core::{Env, ParamAction, ReplayNoise};
use pamdp_domains::catch_point::CatchPoint;
use pamdp_domains::goal::GoalState;
use pamdp_domains::hard_goal::HardGoalEnv;
use pamdp_domains::hard_move::HardMove;
use pamdp_domains::moving::{BREAK, Kinematics, MovingEnv, MovingState};
use pamdp_domains::particle::{ParticleEnv, ParticleTask};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn episodes(file: &str) -> Vec<Value> {
    let path = format!("{}/../../data/golden/hybrid/{file}", env!("CARGO_MANIFEST_DIR"));
    let reader = BufReader::new(GzDecoder::new(std::fs::File::open(&path).expect("golden file")));
    reader.lines().map(|line| serde_json::from_str(&line.expect("a line")).expect("a JSON episode")).collect()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= TOL || (got - want).abs() <= TOL * want.abs()
}

fn assert_all_close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(close(*g, *w), "{what}[{i}]: {g} vs {w}");
    }
}

/// gym-hybrid's parameter choice: `params[k]` from a two-element list, else `params[0]`;
/// BREAK reads none.
fn action(step: &Value) -> ParamAction {
    let k = step["action"].as_u64().expect("an action") as usize;
    let params = numbers(&step["params"]);
    match (k, params.len()) {
        (BREAK, _) => ParamAction::new(k, vec![]),
        (_, 2) => ParamAction::new(k, vec![params[k]]),
        _ => ParamAction::new(k, vec![params[0]]),
    }
}

fn crafted_start(initial: &Value) -> MovingState {
    let (agent, target) = (&initial["agent"], &initial["target"]);
    let f = |v: &Value| v.as_f64().expect("a number");
    MovingState {
        x: f(&agent["x"]),
        y: f(&agent["y"]),
        speed: f(&agent["speed"]),
        theta: f(&agent["theta"]),
        phi: agent["phi"].as_f64().unwrap_or(0.0),
        target_x: f(&target["x"]),
        target_y: f(&target["y"]),
        step: initial["current_step"].as_u64().expect("a step") as u32,
    }
}

fn replay_all(file: &str, kinematics: Kinematics) -> usize {
    let mut matched = 0;
    for (e, episode) in episodes(file).iter().enumerate() {
        let label = format!("{file} episode {e} (seed {})", episode["seed"]);
        let draws = numbers(&episode["reset_draws"]);
        let mut env = MovingEnv::new(kinematics, ReplayNoise::new(vec![draws]));
        let obs0 = if episode.get("crafted").is_some() {
            env.reset(None);
            env.reset_to(crafted_start(&episode["initial_state"])).to_vec()
        } else {
            env.reset(None).to_vec()
        };
        assert_all_close(&obs0, &numbers(&episode["obs0"]), &format!("{label} obs0"));
        let steps = episode["steps"].as_array().expect("steps");
        for (t, step) in steps.iter().enumerate() {
            let what = format!("{label} step {t}");
            let result = env.step(&action(step)).unwrap_or_else(|err| panic!("{what}: {err}"));
            let (obs, reward, terminated, truncated) =
                (result.obs.to_vec(), result.reward, result.terminated, result.truncated);
            assert_all_close(&obs, &numbers(&step["obs"]), &format!("{what} obs"));
            let want_reward = step["reward"].as_f64().expect("a reward");
            assert!(close(reward, want_reward), "{what} reward: {reward} vs {want_reward}");
            assert_eq!(terminated, step["terminated"].as_bool().expect("a flag"), "{what} terminated");
            assert_eq!(truncated, step["truncated"].as_bool().expect("a flag"), "{what} truncated");
            let state = &step["state"];
            let raw = env.state();
            let mut want =
                vec![state["x"].as_f64(), state["y"].as_f64(), state["speed"].as_f64(), state["theta"].as_f64()];
            want.push(state["phi"].as_f64().or(Some(0.0)));
            let want: Vec<f64> = want.into_iter().map(|v| v.expect("a number")).collect();
            assert_all_close(&raw[..5], &want, &format!("{what} state"));
            assert_eq!(terminated || truncated, t + 1 == steps.len(), "{what}: the episode's length");
        }
        assert_eq!(env.outcome().map(|o| o.label), episode["outcome"].as_str(), "{label} outcome");
        matched += 1;
    }
    matched
}

#[test]
fn every_moving_episode_replays_within_the_checkers_tolerance() {
    assert_eq!(replay_all("Moving-v0.jsonl.gz", Kinematics::Moving), 60);
}

#[test]
fn every_sliding_episode_replays_within_the_checkers_tolerance() {
    assert_eq!(replay_all("Sliding-v0.jsonl.gz", Kinematics::Sliding), 60);
}

/// A particle episode's start, `[p, v, L, (valid_time)]`, from the golden `initial_state`.
fn particle_start(initial: &Value) -> Vec<f64> {
    let mut raw = numbers(&initial["agent_pos"]);
    raw.extend(numbers(&initial["agent_vel"]));
    raw.extend(numbers(&initial["landmark_pos"]));
    if let Some(v) = initial.get("valid_time") {
        raw.push(v.as_f64().expect("a number"));
    }
    raw
}

fn replay_particle<T: ParticleTask>(file: &str, task: impl Fn() -> T) -> usize {
    let mut matched = 0;
    for (e, episode) in episodes(file).iter().enumerate() {
        let label = format!("{file} episode {e} (seed {})", episode["seed"]);
        let mut env = ParticleEnv::new(task(), ReplayNoise::new(vec![numbers(&episode["reset_draws"])]));
        let obs0 = env.reset(None).to_vec();
        let obs0 = if episode.get("crafted").is_some() {
            env.reset_to(&particle_start(&episode["initial_state"])).expect("a valid start").to_vec()
        } else {
            obs0
        };
        assert_all_close(&obs0, &numbers(&episode["obs0"]), &format!("{label} obs0"));
        let steps = episode["steps"].as_array().expect("steps");
        for (t, step) in steps.iter().enumerate() {
            let what = format!("{label} step {t}");
            let k = step["action"].as_u64().expect("an action") as usize;
            let params = numbers(&step["params"]);
            let p = if params.len() == 1 { params[0] } else { params[k] };
            let result = env.step(&ParamAction::new(k, vec![p])).unwrap_or_else(|err| panic!("{what}: {err}"));
            let (obs, reward, terminated, truncated) =
                (result.obs.to_vec(), result.reward, result.terminated, result.truncated);
            assert_all_close(&obs, &numbers(&step["obs"]), &format!("{what} obs"));
            let want_reward = step["reward"].as_f64().expect("a reward");
            assert!(close(reward, want_reward), "{what} reward: {reward} vs {want_reward}");
            assert_eq!(terminated, step["terminated"].as_bool().expect("a flag"), "{what} terminated");
            assert_eq!(truncated, step["truncated"].as_bool().expect("a flag"), "{what} truncated");
            assert_all_close(env.state(), &numbers(&step["state"]), &format!("{what} state"));
            assert_eq!(terminated || truncated, t + 1 == steps.len(), "{what}: the episode's length");
        }
        assert_eq!(env.outcome().map(|o| o.label), episode["outcome"].as_str(), "{label} outcome");
        matched += 1;
    }
    matched
}

#[test]
fn every_catch_point_episode_replays_within_the_checkers_tolerance() {
    assert_eq!(replay_particle("CatchPoint.jsonl.gz", CatchPoint::new), 60);
}

#[test]
fn every_hard_move_episode_replays_within_the_checkers_tolerance() {
    for n in [4, 6, 8, 10] {
        let file = format!("HardMove-n{n}.jsonl.gz");
        assert_eq!(replay_particle(&file, || HardMove::new(n).expect("a valid n")), 60, "{file}");
    }
}

/// Hard Goal's action from HyAR's 12-vector: kick-to reads `p12[0..2]`, shot k reads `p12[k + 1]`.
fn hard_goal_action(step: &Value) -> ParamAction {
    let k = step["action"].as_u64().expect("an action") as usize;
    let p12 = numbers(&step["params"]);
    if k == 0 { ParamAction::new(0, p12[..2].to_vec()) } else { ParamAction::new(k, vec![p12[k + 1]]) }
}

#[test]
fn every_hard_goal_episode_replays_within_the_checkers_tolerance() {
    let file = "HardGoal.jsonl.gz";
    let all = episodes(file);
    assert_eq!(all.len(), 60);
    for (e, episode) in all.iter().enumerate() {
        let label = format!("{file} episode {e} (seed {})", episode["seed"]);
        let steps = episode["steps"].as_array().expect("steps");
        let mut draws: Vec<Vec<f64>> = steps.iter().map(|s| numbers(&s["draws"])).collect();
        let mut first = numbers(&episode["reset_draws"]);
        first.extend(draws.first().cloned().unwrap_or_default());
        match draws.first_mut() {
            Some(d) => *d = first,
            None => draws.push(first),
        }
        let mut env = HardGoalEnv::new(ReplayNoise::new(draws));
        let obs0 = env.reset(None).to_vec();
        let obs0 = if episode.get("crafted").is_some() {
            let initial = &episode["initial_state"];
            let time = initial["time"].as_u64().expect("a time") as u32;
            let state = GoalState::from_raw(&numbers(&initial["state"]), time).expect("a valid state");
            env.reset_to(state).expect("a valid start").to_vec()
        } else {
            obs0
        };
        assert_all_close(&obs0, &numbers(&episode["obs0"]), &format!("{label} obs0"));
        for (t, step) in steps.iter().enumerate() {
            let what = format!("{label} step {t}");
            let result = env.step(&hard_goal_action(step)).unwrap_or_else(|err| panic!("{what}: {err}"));
            let (obs, reward, terminated, truncated) =
                (result.obs.to_vec(), result.reward, result.terminated, result.truncated);
            let (frames, executed) = (result.frames, result.executed.to_vec());
            assert_all_close(&obs, &numbers(&step["obs"]), &format!("{what} obs"));
            let want_reward = step["reward"].as_f64().expect("a reward");
            assert!(close(reward, want_reward), "{what} reward: {reward} vs {want_reward}");
            assert_eq!(terminated, step["terminated"].as_bool().expect("a flag"), "{what} terminated");
            assert_eq!(truncated, step["truncated"].as_bool().expect("a flag"), "{what} truncated");
            assert_eq!(u64::from(frames), step["frames"].as_u64().expect("frames"), "{what} frames");
            assert_all_close(&executed, &numbers(&step["goal_params"]), &format!("{what} goal_params"));
            assert_all_close(env.state(), &numbers(&step["state"]), &format!("{what} state"));
            assert_eq!(terminated || truncated, t + 1 == steps.len(), "{what}: the episode's length");
        }
        assert_eq!(env.outcome().map(|o| o.label), episode["outcome"].as_str(), "{label} outcome");
    }
}

/// Every recorded episode through the environment factory and `replay_hybrid`, compared with
/// the recording in the candidate layout (what `pamdp replay` writes); the candidates are left
/// in the test's scratch directory for the Python checker.
#[test]
fn every_recorded_episode_replays_through_the_factory() {
    let out_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("hybrid-candidates");
    std::fs::create_dir_all(&out_dir).unwrap();
    let files = ["Moving-v0", "Sliding-v0", "HardGoal", "CatchPoint", "HardMove-n4", "HardMove-n6", "HardMove-n8"];
    for name in files.into_iter().chain(["HardMove-n10"]) {
        let golden = episodes(&format!("{name}.jsonl.gz"));
        let mut lines = String::new();
        for (e, recorded) in golden.iter().enumerate() {
            let episode: pamdp_domains::replay::HybridEpisode = serde_json::from_value(recorded.clone()).unwrap();
            let (replayed, error) = pamdp_domains::replay::replay_hybrid(&episode);
            assert_eq!(error, None, "{name} episode {e}");
            assert_eq!(replayed.outcome, recorded["outcome"].as_str(), "{name} episode {e}");
            assert_all_close(&replayed.obs0, &numbers(&recorded["obs0"]), &format!("{name} episode {e} obs0"));
            let steps = recorded["steps"].as_array().unwrap();
            assert_eq!(replayed.steps.len(), steps.len(), "{name} episode {e}: steps");
            for (t, (got, want)) in replayed.steps.iter().zip(steps).enumerate() {
                let what = format!("{name} episode {e} step {t}");
                assert_all_close(&numbers(&got["obs"]), &numbers(&want["obs"]), &what);
                let (r, w) = (got["reward"].as_f64().unwrap(), want["reward"].as_f64().unwrap());
                assert!(close(r, w), "{what} reward: {r} vs {w}");
                assert_eq!(
                    (&got["terminated"], &got["truncated"]),
                    (&want["terminated"], &want["truncated"]),
                    "{what}"
                );
            }
            let candidate = serde_json::to_value(&replayed).unwrap();
            let checked = pamdp_domains::replay::compare_hybrid(&candidate, recorded, TOL);
            assert_eq!(checked, Ok(()), "{name} episode {e}: the checker's comparison");
            lines.push_str(&serde_json::to_string(&replayed).unwrap());
            lines.push('\n');
        }
        std::fs::write(out_dir.join(format!("{name}.jsonl")), lines).unwrap();
    }
}
