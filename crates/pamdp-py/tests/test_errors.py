"""Bad input raises a clear ValueError, TypeError or pamdp.Error, never a crash."""

import math

import numpy as np
import pytest
from conftest import make

import pamdp


@pytest.fixture
def env():
    env = make("pamdp/Goal-v0").unwrapped
    env.reset(seed=0)
    return env


@pytest.mark.parametrize(
    ("action", "error", "message"),
    [
        (3, TypeError, "pair"),
        ((0, [1.0, 2.0], 5), TypeError, "pair"),
        ("kick", TypeError, "pair"),
        ((1.0, [0.5]), TypeError, "index must be an integer"),
        ((True, [0.5]), TypeError, "index must be an integer"),
        ((3, [0.5]), ValueError, r"unknown action index 3: the action space has 3 actions \(indices 0 to 2\)"),
        ((-1, [0.5]), ValueError, "unknown action index -1"),
        ((0, [1.0]), ValueError, r"shape \(2,\)"),
        ((1, [[0.5]]), ValueError, r"shape \(1,\)"),
        ((1, 0.5), ValueError, r"shape \(1,\)"),
        ((1, ["a"]), TypeError, "must be numbers"),
        ((1, [math.nan]), ValueError, "finite"),
        ((0, [10.0, math.inf]), ValueError, "finite"),
        ((0, (np.array([np.nan, 0.0]), np.array([0.0]), np.array([0.0]))), ValueError, "finite"),
    ],
)
def test_bad_actions_raise_a_clear_error(env, action, error, message):
    with pytest.raises(error, match=message):
        env.step(action)


def test_a_failed_step_leaves_the_episode_untouched(env):
    state = env.state()
    with pytest.raises(ValueError):
        env.step((1, [math.nan]))
    assert np.array_equal(env.state(), state)


def test_stepping_a_finished_episode_raises_reset_needed():
    env = make("pamdp/Goal-v0").unwrapped
    with pytest.raises(pamdp.ResetNeeded, match="call reset"):
        env.step((1, [0.0]))
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step((2, [7.0]))
        done = terminated or truncated
    with pytest.raises(pamdp.Error):
        env.step((2, [7.0]))


def test_unknown_names_and_options_are_value_errors():
    with pytest.raises(ValueError, match="action_format"):
        make("pamdp/Goal-v0", action_format="dict")
    with pytest.raises(ValueError, match="render_mode"):
        pamdp.GoalEnv(render_mode="human")
    with pytest.raises(ValueError, match="unknown domain"):
        pamdp.PamdpEnv("soccer")
    with pytest.raises(ValueError, match="unknown variant"):
        pamdp.GoalEnv(variant="gym")
    with pytest.raises(ValueError, match="options"):
        make("pamdp/Goal-v0").reset(options={"start": 1})


def test_bad_replay_states_are_value_errors(env):
    with pytest.raises(ValueError, match="14 values"):
        env.reset_to_state([0.0] * 3)
    with pytest.raises(ValueError, match="invalid goal state"):
        env.reset_to_state([math.nan] * 14)
