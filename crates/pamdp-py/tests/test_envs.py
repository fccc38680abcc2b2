"""The registered environments against the Gymnasium API."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from conftest import make
from gymnasium.utils.env_checker import check_env

import pamdp
from pamdp.envs import ACTION_FORMATS


@pytest.mark.parametrize("action_format", ACTION_FORMATS)
def test_check_env_passes(env_id, action_format):
    env = make(env_id, action_format=action_format, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the advice on unbounded and unnormalised boxes
        check_env(env.unwrapped)


def test_the_nine_ids_are_registered_with_their_time_limits():
    limits = {env_id: gym.spec(env_id).max_episode_steps for env_id in pamdp.ENV_IDS}
    assert limits == {
        "pamdp/Goal-v0": 100,
        "pamdp/Platform-v0": 200,
        "pamdp/Goal-orig-v0": 100,
        "pamdp/Platform-orig-v0": 200,
        "pamdp/Moving-v0": 201,
        "pamdp/Sliding-v0": 201,
        "pamdp/HardGoal-v0": 100,
        "pamdp/CatchPoint-v0": 25,
        "pamdp/HardMove-v0": 30,
    }


@pytest.mark.parametrize(
    ("env_id", "dim"),
    [("pamdp/Goal-v0", 14), ("pamdp/Goal-orig-v0", 14), ("pamdp/Platform-v0", 9), ("pamdp/Platform-orig-v0", 4)],
)
def test_observations_are_float32_boxes_of_the_documented_size(env_id, dim):
    env = make(env_id)
    obs, info = env.reset(seed=0)
    assert env.observation_space.shape == (dim,) and env.observation_space.dtype == np.float32
    assert obs.dtype == np.float32 and obs.shape == (dim,) and obs in env.observation_space
    assert info == {}


def test_unbounded_goal_positions_are_infinite_bounds():
    space = make("pamdp/Goal-v0").observation_space
    assert np.isinf(space.low[0]) and np.isinf(space.high[0]) and space.high[2] == 1.0


def test_tuple_action_space_is_one_box_per_discrete_action():
    space = make("pamdp/Goal-v0").action_space
    assert isinstance(space, gym.spaces.Tuple) and space[0] == gym.spaces.Discrete(3)
    assert [box.shape for box in space[1]] == [(2,), (1,), (1,)]
    assert space[1][0].high.tolist() == [40.0, 15.0]


def test_oneof_action_space_holds_the_same_boxes():
    env = make("pamdp/Platform-v0", action_format="oneof")
    assert isinstance(env.action_space, gym.spaces.OneOf)
    assert [box.high.tolist() for box in env.action_space.spaces] == [[30.0], [720.0], [430.0]]


def run_episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    trace = [obs.tolist()]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        trace.append((obs.tolist(), reward, terminated, truncated, info["frames"]))
        if terminated or truncated:
            break
    return trace


def test_equal_seeds_give_identical_episodes_for_identical_actions(env_id):
    env = make(env_id)
    env.action_space.seed(4)
    actions = [env.action_space.sample() for _ in range(30)]
    assert run_episode(env, 11, actions) == run_episode(env, 11, actions)
    assert run_episode(make(env_id), 11, actions) == run_episode(env, 11, actions)


def test_an_unseeded_reset_continues_the_stream():
    env = make("pamdp/Goal-v0")
    first, _ = env.reset(seed=5)
    second, _ = env.reset()
    again, _ = env.reset(seed=5)
    assert np.array_equal(first, again) and not np.array_equal(first, second)
    assert np.array_equal(env.reset()[0], second)


def test_unseeded_first_resets_differ_between_envs():
    starts = {tuple(make("pamdp/Goal-v0").reset()[0].tolist()) for _ in range(4)}
    assert len(starts) > 1


def test_both_action_forms_are_accepted_whatever_the_space():
    tuple_env, oneof_env = make("pamdp/Platform-v0"), make("pamdp/Platform-v0", action_format="oneof")
    per_action = (np.array([3.0]), np.array([300.0]), np.array([100.0]))
    results = []
    for env, action in [
        (tuple_env, (1, per_action)),
        (oneof_env, (1, np.array([300.0]))),
        (oneof_env, (1, per_action)),
    ]:
        env.reset(seed=2)
        obs, reward, terminated, truncated, _ = env.step(action)
        results.append((obs.tolist(), reward, terminated, truncated))
    assert results[0] == results[1] == results[2]


def test_the_time_limit_truncates_without_terminating():
    env = make("pamdp/Platform-v0", max_episode_steps=2)
    env.reset(seed=0)
    flags = [env.step((0, [5.0]))[2:4] for _ in range(2)]
    assert flags == [(False, False), (False, True)]


def test_golden_files_cover_both_ends_of_time():
    import json

    from test_golden import GOLDEN

    goal = [json.loads(line) for line in (GOLDEN / "goal.jsonl").read_text(encoding="utf-8").splitlines()]
    platform = [json.loads(line) for line in (GOLDEN / "platform.jsonl").read_text(encoding="utf-8").splitlines()]
    # Replayed in test_golden: Goal's 100th decision ends the episode as terminated, Platform's
    # 200-step limit as truncated.
    assert any(e["outcome"] == "timeout" and e["n_steps"] == 100 for e in goal)
    assert any(e["n_steps"] == 200 and e["steps"][-1].get("truncated") for e in platform)


def test_info_reports_frames_executed_parameters_and_outcome():
    env = make("pamdp/Platform-v0")
    env.reset(seed=0)
    _, _, _, _, info = env.step((0, [99.0]))
    assert info["frames"] > 0 and info["executed_params"].tolist() == [30.0]  # the gym port clips
    original = make("pamdp/Platform-orig-v0")
    original.reset(seed=0)
    assert original.step((0, [-5.0]))[4]["executed_params"].tolist() == [5.0]  # the original runs |p|


@pytest.mark.parametrize(("env_id", "shape"), [("pamdp/Goal-v0", (440, 360, 3)), ("pamdp/Platform-v0", (200, 720, 3))])
def test_rgb_array_frames_are_uint8_images_that_change_with_the_state(env_id, shape):
    env = make(env_id, render_mode="rgb_array")
    env.reset(seed=1)
    before = env.render()
    env.step(env.action_space.sample())
    after = env.render()
    assert before.dtype == np.uint8 and before.shape == shape
    assert len(np.unique(before.reshape(-1, 3), axis=0)) > 2
    assert not np.array_equal(before, after)
    env.close()


def test_render_without_a_render_mode_returns_none():
    env = make("pamdp/Goal-v0")
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.unwrapped.render() is None


def test_seeds_are_the_cores_u64_range(env_id):
    env = make(env_id)
    top, _ = env.reset(seed=2**64 - 1)
    core = pamdp._core.CoreEnv(*pamdp.ENV_VARIANTS[env_id])
    np.testing.assert_array_equal(top, core.reset(2**64 - 1))
    for bad in (2**64, -1):
        with pytest.raises(ValueError, match=r"seed must lie in \[0, 2\*\*64\)"):
            env.reset(seed=bad)
    with pytest.raises(TypeError, match="seed must be an integer"):
        env.reset(seed=1.0)


def test_unseeded_first_resets_draw_from_the_whole_range():
    rng = np.random.default_rng(0)
    draws = [pamdp.seeds.draw_seed(rng) for _ in range(200)]
    assert all(0 <= d < pamdp.SEED_LIMIT for d in draws) and max(draws) >= 2**63
