"""The vector environments: equal to N single environments, every action layout, bad input."""

import re

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import pamdp
from pamdp.envs import ACTION_FORMATS

STEPS = 400
"""Steps per comparison: several episodes per copy, so autoresets are covered (at least three
episode limits' worth, for Moving's and Sliding's long episodes)."""


def _single_envs(env_id, n, seed, **kwargs):
    envs = [gym.make(env_id, disable_env_checker=True, **kwargs) for _ in range(n)]
    first = [env.reset(seed=seed + i)[0] for i, env in enumerate(envs)]
    return envs, np.stack(first)


def _step_singles(envs, ended, actions_per_env):
    """One step of N single envs with next-step autoreset, as a vector env steps them."""
    obs, rewards, terminated, truncated, frames = [], [], [], [], []
    for i, env in enumerate(envs):
        if ended[i]:
            o, _ = env.reset()
            r, te, tr, f = 0.0, False, False, None
        else:
            o, r, te, tr, info = env.step(actions_per_env[i])
            f = info["frames"]
        ended[i] = te or tr
        obs.append(o)
        rewards.append(r)
        terminated.append(te)
        truncated.append(tr)
        frames.append(f)
    return np.stack(obs), np.array(rewards), np.array(terminated), np.array(truncated), frames


@pytest.mark.parametrize("action_format", ACTION_FORMATS)
def test_make_vec_equals_n_single_envs_with_the_same_seeds(env_id, action_format):
    n, seed = 5, 11
    vec = gym.make_vec(env_id, num_envs=n, action_format=action_format)
    assert isinstance(vec, pamdp.PamdpVectorEnv)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    singles, first = _single_envs(env_id, n, seed, action_format=action_format)
    obs, _ = vec.reset(seed=seed)
    np.testing.assert_array_equal(obs, first)
    vec.action_space.seed(3)
    ended = [False] * n
    episodes = 0
    for _ in range(max(STEPS, 3 * gym.spec(env_id).max_episode_steps)):
        actions = vec.action_space.sample()
        if action_format == "tuple":
            indices, params = actions
            per_env = [(int(indices[i]), tuple(p[i] for p in params)) for i in range(n)]
        else:
            per_env = list(actions)
        expected = _step_singles(singles, ended, per_env)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        np.testing.assert_array_equal(obs, expected[0])
        np.testing.assert_array_equal(rewards, expected[1])
        np.testing.assert_array_equal(terminated, expected[2])
        np.testing.assert_array_equal(truncated, expected[3])
        for i, frames in enumerate(expected[4]):
            assert infos["_frames"][i] == (frames is not None)
            if frames is not None:
                assert infos["frames"][i] == frames
        episodes += int(np.sum(terminated | truncated))
    assert episodes > 2 * n, "the comparison must span autoresets"


def test_make_vec_equals_gymnasiums_sync_vector_env():
    vec = gym.make_vec("pamdp/Goal-v0", num_envs=4)
    sync = gym.make_vec("pamdp/Goal-v0", num_envs=4, vectorization_mode="sync")
    np.testing.assert_array_equal(vec.reset(seed=5)[0], sync.reset(seed=5)[0])
    vec.action_space.seed(0)
    for _ in range(200):
        actions = vec.action_space.sample()
        ours, theirs = vec.step(actions), sync.step(actions)
        for a, b in zip(ours[:4], theirs[:4], strict=True):
            np.testing.assert_array_equal(a, b)
        for key in ("frames", "executed_params", "is_success", "outcome"):
            mask = f"_{key}"
            assert (mask in ours[4]) == (mask in theirs[4]), key
            if mask in ours[4]:
                assert ours[4][mask].tolist() == theirs[4][mask].tolist(), key
                np.testing.assert_array_equal(ours[4][key][ours[4][mask]], theirs[4][key][theirs[4][mask]])


def test_the_compact_layout_equals_the_per_action_layout():
    a = gym.make_vec("pamdp/Platform-v0", num_envs=6)
    b = gym.make_vec("pamdp/Platform-v0", num_envs=6)
    a.reset(seed=1)
    b.reset(seed=1)
    a.action_space.seed(2)
    for _ in range(100):
        indices, params = a.action_space.sample()
        compact = np.stack([params[k][i] for i, k in enumerate(indices)])
        for x, y in zip(a.step((indices, params))[:4], b.step((indices, compact))[:4], strict=True):
            np.testing.assert_array_equal(x, y)


def test_results_do_not_depend_on_the_number_of_threads():
    one = gym.make_vec("pamdp/Goal-v0", num_envs=50)
    three = gym.make_vec("pamdp/Goal-v0", num_envs=50, num_threads=3)
    np.testing.assert_array_equal(one.reset(seed=2)[0], three.reset(seed=2)[0])
    one.action_space.seed(4)
    for _ in range(100):
        actions = one.action_space.sample()
        for x, y in zip(one.step(actions)[:4], three.step(actions)[:4], strict=True):
            np.testing.assert_array_equal(x, y)
    with pytest.raises(ValueError, match="num_threads"):
        gym.make_vec("pamdp/Goal-v0", num_envs=2, num_threads=0)


def test_rows_as_nested_lists_are_the_compact_layout_even_when_n_equals_the_action_count():
    a = gym.make_vec("pamdp/Platform-v0", num_envs=3)
    b = gym.make_vec("pamdp/Platform-v0", num_envs=3)
    a.reset(seed=8)
    b.reset(seed=8)
    rows = a.step(([0, 1, 2], [[10.0], [200.0], [300.0]]))
    arrays = b.step((np.array([0, 1, 2]), np.array([[10.0], [200.0], [300.0]])))
    for x, y in zip(rows[:4], arrays[:4], strict=True):
        np.testing.assert_array_equal(x, y)


def test_seeding_repeats_and_an_unseeded_reset_continues():
    vec = gym.make_vec("pamdp/Goal-v0", num_envs=3)
    first = vec.reset(seed=9)[0]
    second = vec.reset()[0]
    assert not np.array_equal(first, second)
    np.testing.assert_array_equal(vec.reset(seed=9)[0], first)
    per_copy = vec.reset(seed=[9, None, 11])[0]
    np.testing.assert_array_equal(per_copy[0], first[0])
    np.testing.assert_array_equal(per_copy[2], first[2])


def test_spaces_outcomes_and_rendering():
    vec = gym.make_vec("pamdp/Platform-orig-v0", num_envs=2, render_mode="rgb_array")
    assert vec.observation_space.shape == (2, 4)
    assert vec.single_action_space == gym.make("pamdp/Platform-orig-v0").action_space
    vec.reset(seed=0)
    frames = vec.render()
    assert len(frames) == 2 and frames[0].shape == (200, 720, 3) and frames[0].dtype == np.uint8
    # Run forward until both episodes have ended once: outcomes are reported with masks.
    seen = set()
    for _ in range(500):
        _, _, terminated, truncated, infos = vec.step((np.array([0, 0]), np.array([[20.0], [20.0]])))
        if "outcome" in infos:
            ended = terminated | truncated
            assert infos["_outcome"].tolist() == ended.tolist()
            seen.update(infos["outcome"][ended].tolist())
            assert infos["is_success"][~ended].tolist() == [False] * int(np.sum(~ended))
    assert seen, "no episode ended"


@pytest.mark.parametrize(
    ("actions", "error", "message"),
    [
        (
            (np.array([0, 3]), np.zeros((2, 1))),
            ValueError,
            "environment 1: unknown action index 3: the action space has 3 actions (indices 0 to 2)",
        ),
        ((np.array([0, -1]), np.zeros((2, 1))), ValueError, "environment 1: unknown action index -1"),
        ((np.array([0, 0]), np.array([[1.0], [np.nan]])), ValueError, "environment 1: parameter 0 of action 0"),
        ((np.array([0, 0]), np.zeros((3, 1))), ValueError, "shape (2, 1)"),
        ((np.array([0]), np.zeros((2, 1))), ValueError, "1 action indices for 2 environments"),
        ((np.array([0.5, 1.0]), np.zeros((2, 1))), TypeError, "must be integers"),
        (([0, True], np.zeros((2, 1))), TypeError, "environment 1: the action index must be an integer, got bool"),
        (([0.0, 1.0], np.zeros((2, 1))), TypeError, "environment 0: the action index must be an integer, got float"),
        ((np.array([True, False]), np.zeros((2, 1))), TypeError, "must be integers, got an array of dtype bool"),
        ((np.array([0, 0]), "fast"), ValueError, "could not convert"),
        ("run", TypeError, "actions must be"),
        ((np.array([0, 0]), [1.0, 2.0]), ValueError, "one (2, d_a) array per action or one (2, 1) array"),
        (((0, [1.0]), (1, [1.0, 2.0])), ValueError, "environment 1: action 1 takes a parameter vector of shape (1,)"),
    ],
)
def test_bad_actions_raise_clear_errors_and_move_nothing(actions, error, message):
    vec = gym.make_vec("pamdp/Platform-v0", num_envs=2)
    vec.reset(seed=4)
    with pytest.raises(error, match=re.escape(message)):
        vec.step(actions)
    again, *_ = vec.step((np.array([0, 0]), np.array([[5.0], [5.0]])))
    fresh = gym.make_vec("pamdp/Platform-v0", num_envs=2)
    fresh.reset(seed=4)
    np.testing.assert_array_equal(again, fresh.step((np.array([0, 0]), np.array([[5.0], [5.0]])))[0])


def test_bad_construction_and_order_of_calls():
    with pytest.raises(ValueError, match="num_envs"):
        pamdp.PlatformVectorEnv(num_envs=0)
    with pytest.raises(ValueError, match="action_format"):
        pamdp.GoalVectorEnv(num_envs=2, action_format="dict")
    with pytest.raises(ValueError, match="seed"):
        pamdp.GoalVectorEnv(num_envs=2).reset(seed=[1, 2, 3])
    with pytest.raises(pamdp.ResetNeeded, match="reset"):
        pamdp.GoalVectorEnv(num_envs=1).step((np.array([1]), np.zeros((1, 2))))


def test_copy_seeds_stay_in_the_cores_u64_range():
    vec = gym.make_vec("pamdp/Goal-v0", num_envs=2)
    obs, _ = vec.reset(seed=2**64 - 2)
    single = pamdp._core.CoreEnv("goal", "gym-port")
    np.testing.assert_array_equal(obs[1], single.reset(2**64 - 1))
    with pytest.raises(ValueError, match=r"seed \+ 1 must lie in \[0, 2\*\*64\)"):
        vec.reset(seed=2**64 - 1)
    with pytest.raises(ValueError, match=r"seed\[0\] must lie in \[0, 2\*\*64\)"):
        vec.reset(seed=[2**64, 0])
