"""The Python environments replay the bundled golden episodes (``docs/domains.md`` §4) to the
comparison rule of the Rust checker, ``|got − expected| ≤ 1e-6 + 1e-6·|expected|`` (§4.8).

Each episode starts from its recorded ``initial_state`` through ``reset_to_state`` with its
recorded noise draws (or the noise-free dynamics), and is stepped with ``params_in`` through
the public ``step``: every recorded state, observation, reward, frame count, executed
parameter vector and end flag must match.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import make

import pamdp

GOLDEN = Path(__file__).resolve().parents[3] / "data" / "golden"
TOLERANCE = 1e-6
"""Both the relative and the absolute tolerance (numpy's ``isclose`` rule is the checker's)."""


def episodes(domain):
    with open(GOLDEN / f"{domain}.jsonl", encoding="utf-8") as lines:
        return [json.loads(line) for line in lines if line.strip()]


def assert_close(got, expected, what):
    np.testing.assert_allclose(
        np.asarray(got, dtype=np.float64),
        np.asarray(expected, dtype=np.float64),
        rtol=TOLERANCE,
        atol=TOLERANCE,
        err_msg=what,
    )


def replay(env, episode):
    noise = [step["noise"] for step in episode["steps"]] if episode["noise_mode"] == "recorded" else None
    env.reset_to_state(episode["initial_state"]["state"], noise)
    for n, step in enumerate(episode["steps"]):
        obs, reward, terminated, truncated, info = env.step((step["action"], step["params_in"]))
        where = f"seed {episode['seed']} step {n}"
        assert_close(env.state(), step["state"], f"{where} state")
        assert_close(obs, step["obs"], f"{where} obs")
        assert_close([reward], [step["reward"]], f"{where} reward")
        executed = info["executed_params"]
        assert_close(executed[: len(step["params"])], step["params"], f"{where} params")
        assert not executed[len(step["params"]) :].any(), f"{where} padding"
        assert info["frames"] == step["frames"], where
        assert (terminated or truncated) == step["terminal"], where
        assert truncated == step.get("truncated", False), where
    assert info["outcome"] == episode["outcome"]


@pytest.mark.parametrize("domain", ["goal", "platform"])
def test_every_golden_episode_replays(domain):
    all_episodes = episodes(domain)
    assert len(all_episodes) == 120
    envs = {key: make(env_id).unwrapped for env_id, key in pamdp.ENV_VARIANTS.items()}
    for episode in all_episodes:
        replay(envs[(episode["domain"], episode["variant"])], episode)
    assert {e["noise_mode"] for e in all_episodes} == {"recorded", "zero"}


def test_the_rule_is_absolute_plus_relative():
    assert_close([1.0 + 1.9e-6, 1e-7], [1.0, 0.0], "inside")
    for got, expected in [(1.0 + 2.1e-6, 1.0), (2e-6, 0.0)]:
        with pytest.raises(AssertionError):
            assert_close([got], [expected], "outside")


def test_a_replay_with_missing_noise_raises_replay_mismatch():
    episode = next(e for e in episodes("platform") if e["noise_mode"] == "recorded")
    env = make("pamdp/Platform-v0").unwrapped
    env.reset_to_state(episode["initial_state"]["state"], [step["noise"][:-1] for step in episode["steps"]])
    with pytest.raises(pamdp.ReplayMismatch, match="ran dry"):
        env.step((episode["steps"][0]["action"], episode["steps"][0]["params_in"]))
