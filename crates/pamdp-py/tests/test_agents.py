"""The stable-baselines3-style agents: presets, training, prediction, files and errors."""

import json
import math
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from conftest import make

import pamdp
from pamdp import _core
from pamdp.envs import PAPER_DOMAINS

COLUMNS = {"episode", "phase", "return", "success", "decisions", "frames"}


@pytest.mark.parametrize(
    ("cls", "env", "kwargs", "preset"),
    [
        (pamdp.QPAMDP, "pamdp/Goal-orig-v0", {}, "goal-qpamdp1-orig"),
        (pamdp.QPAMDP, "pamdp/Goal-orig-v0", {"k": 1}, "goal-qpamdp1-orig"),
        (pamdp.QPAMDP, "pamdp/Goal-orig-v0", {"k": math.inf}, "goal-qpamdp-inf-orig"),
        (pamdp.QPAMDP, "pamdp/Platform-orig-v0", {}, "platform-qpamdp1-orig"),
        (pamdp.QPAMDP, "pamdp/Platform-orig-v0", {"k": "inf"}, "platform-qpamdp-inf-orig"),
        (pamdp.QPAMDP, "pamdp/Goal-v0", {}, "goal-qpamdp-mpdqn"),
        (pamdp.QPAMDP, "pamdp/Platform-v0", {"k": math.inf}, "platform-qpamdp-mpdqn"),
        (pamdp.QPAMDP, None, {}, "platform-qpamdp-mpdqn"),
        (pamdp.DirectEnac, "pamdp/Goal-orig-v0", {}, "goal-direct-enac-orig"),
        (pamdp.DirectEnac, "pamdp/Platform-orig-v0", {}, "platform-direct-enac-orig"),
        (pamdp.FixedSarsa, "pamdp/Goal-orig-v0", {}, "goal-fixed-sarsa-orig"),
        (pamdp.FixedSarsa, "pamdp/Platform-orig-v0", {}, "platform-fixed-sarsa-orig"),
        (pamdp.PDQN, "pamdp/Platform-v0", {}, "platform-pdqn"),
        (pamdp.PDQN, "pamdp/Goal-v0", {}, "goal-pdqn"),
        (pamdp.MPDQN, "pamdp/Platform-v0", {}, "platform-mpdqn"),
        (pamdp.MPDQN, "pamdp/Goal-v0", {}, "goal-mpdqn"),
        (pamdp.MPDQN, None, {}, "platform-mpdqn"),
        (pamdp.SPDQN, "pamdp/Platform-v0", {}, "platform-spdqn"),
        (pamdp.SPDQN, "pamdp/Goal-v0", {}, "goal-spdqn"),
        (pamdp.PADDPG, "pamdp/Platform-v0", {}, "platform-paddpg"),
        (pamdp.PADDPG, "pamdp/Goal-v0", {}, "goal-paddpg"),
        (pamdp.PADDPG, "pamdp/Platform-v0", {"fixed_terminals": True}, "platform-paddpg-fixed"),
        (pamdp.PADDPG, "pamdp/Goal-v0", {"fixed_terminals": True}, "goal-paddpg-fixed"),
        (pamdp.PADDPG, "pamdp/Goal-v0", {"fixed_terminals": False}, "goal-paddpg"),
    ],
)
def test_the_preset_follows_from_the_environment_and_the_class(cls, env, kwargs, preset):
    agent = cls(env, **kwargs)
    assert agent.preset_name == preset
    assert agent.env_id == (env or "pamdp/Platform-v0")
    assert agent.trained_episodes == 0 and agent.history is None
    assert agent.preset["algorithm"]["kind"] == cls.ALGORITHM


@pytest.mark.parametrize("env_id", ["pamdp/Goal-orig-v0", "pamdp/Platform-v0"])
def test_an_environment_made_from_an_id_selects_like_the_id(env_id):
    assert pamdp.QPAMDP(make(env_id)).preset_name == pamdp.QPAMDP(env_id).preset_name
    assert pamdp.QPAMDP(make(env_id).unwrapped).env_id == env_id


def test_every_registered_id_gets_an_agent_for_that_environment(env_id):
    env = make(env_id).unwrapped
    # The linear learners' presets are the paper's domains'; every domain has deep ones.
    agent = (pamdp.QPAMDP if env.core.domain in PAPER_DOMAINS else pamdp.PDQN)(env_id)
    assert agent.env_id == env_id
    assert (agent.core.domain, agent.core.variant) == (env.core.domain, env.core.variant)
    obs, _ = env.reset(seed=0)
    assert agent.core.observation_dim == obs.shape[0]
    assert agent.core.param_dims == [box.shape[0] for box in env.action_space[1]]


def test_the_earlier_names_keep_working():
    assert pamdp.EnacDirect is pamdp.DirectEnac
    for old, new in [("goal-enac-orig", "goal-direct-enac-orig"), ("platform-enac-orig", "platform-direct-enac-orig")]:
        agent = pamdp.EnacDirect(preset=old)
        assert isinstance(agent, pamdp.DirectEnac) and agent.preset_name == new


@pytest.mark.parametrize(
    ("make_agent", "error", "message"),
    [
        (lambda: pamdp.QPAMDP("pamdp/Goal-v0", k=1), ValueError, "no Q-PAMDP.1. preset for the gym port"),
        (lambda: pamdp.QPAMDP("pamdp/Goal-orig-v0", k=2), ValueError, "k must be 1 or math.inf"),
        (lambda: pamdp.QPAMDP(k=1, preset="goal-qpamdp1-orig"), ValueError, "k or preset"),
        (lambda: pamdp.DirectEnac("pamdp/Platform-v0"), ValueError, "original variants"),
        (lambda: pamdp.FixedSarsa("pamdp/Goal-v0"), ValueError, "original variants, not the gym port of goal"),
        (lambda: pamdp.FixedSarsa(), ValueError, "original variants"),
        (lambda: pamdp.QPAMDP("pamdp/Soccer-v0"), ValueError, "unknown environment"),
        (lambda: pamdp.QPAMDP(42), TypeError, "environment id"),
        (lambda: pamdp.QPAMDP(preset="goal-qpamdp-7"), ValueError, "unknown preset .* goal-qpamdp1-orig"),
        (lambda: pamdp.QPAMDP(preset="goal-direct-enac-orig"), ValueError, "direct-enac .* use DirectEnac"),
        (lambda: pamdp.FixedSarsa(preset="platform-qpamdp1-orig"), ValueError, "use QPAMDP"),
        (lambda: pamdp.QPAMDP("pamdp/Goal-orig-v0", preset="platform-qpamdp1-orig"), ValueError, "is for"),
        (lambda: pamdp.QPAMDP(seed=-1), ValueError, "seed"),
        (lambda: pamdp.QPAMDP(seed=2**64), ValueError, r"seed must lie in \[0, 2\*\*64\)"),
        (lambda: pamdp.QPAMDP(seed=1.5), TypeError, "seed"),
        (lambda: pamdp.MPDQN("pamdp/Platform-orig-v0"), ValueError, "gym ports only .variant gym-port., not original"),
        (lambda: pamdp.PDQN(preset="platform-qpamdp-mpdqn"), ValueError, "runs the qpamdp algorithm.*use QPAMDP"),
        (lambda: pamdp.QPAMDP(preset="goal-mpdqn"), ValueError, "runs the mpdqn algorithm.*use MPDQN"),
        (lambda: pamdp.SPDQN("pamdp/Goal-v0", preset="platform-spdqn"), ValueError, "is for pamdp/Platform-v0"),
        (lambda: pamdp.PADDPG(fixed_terminals=True, preset="goal-paddpg"), ValueError, "fixed_terminals or preset"),
        (lambda: pamdp.PADDPG(fixed_terminals=1), TypeError, "fixed_terminals must be True or False"),
    ],
)
def test_impossible_choices_are_explained(make_agent, error, message):
    with pytest.raises(error, match=message):
        make_agent()


def test_an_explicit_preset_picks_any_built_in_preset_of_the_class():
    agent = pamdp.QPAMDP("pamdp/Platform-orig-v0", preset="platform-qpamdp1-orig-2015")
    assert agent.preset_name == "platform-qpamdp1-orig-2015"
    assert agent.preset["algorithm"]["schedule"]["relearn_episodes"] == 25
    assert pamdp.QPAMDP(preset="goal-qpamdp-mpdqn").env_id == "pamdp/Goal-v0"


def test_keyword_overrides_change_the_preset():
    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0", algorithm={"sarsa": {"lambda": 0.5}}, episodes=np.int64(5000))
    preset = agent.preset
    assert preset["algorithm"]["sarsa"]["lambda"] == 0.5 and preset["episodes"] == 5000
    default = pamdp.QPAMDP("pamdp/Goal-orig-v0").preset
    assert preset["algorithm"]["sarsa"]["gamma"] == default["algorithm"]["sarsa"]["gamma"]


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"algorithm": {"sarsa": {"lamda": 0.5}}}, "`algorithm.sarsa.lamda`: the preset has no such field"),
        ({"episodes": "many"}, "`episodes`"),
        ({"algorithm": {"sarsa": {"lambda": 1.5}}}, "algorithm.sarsa.lambda"),
        ({"algorithm": {"kind": "fixed-sarsa"}}, "algorithm"),
    ],
)
def test_bad_overrides_name_their_key(overrides, message):
    with pytest.raises(ValueError, match=message):
        pamdp.QPAMDP("pamdp/Goal-orig-v0", **overrides)


def greedy_actions(agent, observations):
    return [(index, params.tolist()) for index, params in (agent.predict(obs)[0] for obs in observations)]


def observations(env_id, count, seed=3):
    """`count` observations from random play in a real environment."""
    env = make(env_id)
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    seen = []
    while len(seen) < count:
        seen.append(obs)
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, _ = env.reset()
    return seen


def test_learn_save_load_predict_round_trip(tmp_path):
    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0", seed=2, algorithm={"schedule": {"init_episodes": 200}})
    agent.learn(400)
    path = tmp_path / "agent.json"
    agent.save(path)
    loaded = pamdp.QPAMDP.load(path)
    assert json.loads(path.read_text())["trained_episodes"] == 400 == loaded.trained_episodes
    assert loaded.preset == agent.preset and repr(loaded) == repr(agent)
    np.testing.assert_array_equal(loaded.omega, agent.omega)
    assert all(np.array_equal(a, b) for a, b in zip(loaded.theta, agent.theta, strict=True))
    seen = observations("pamdp/Goal-orig-v0", 50)
    actions = greedy_actions(agent, seen)
    assert greedy_actions(loaded, seen) == actions
    assert len({index for index, _ in actions}) > 1, "the trained agent uses more than one action"
    record = loaded.learn(300, reset_num_timesteps=False).history
    assert record["episode"][0] == 400 and loaded.trained_episodes == 700 and loaded.num_timesteps == 700
    assert isinstance(pamdp.load_agent(str(path)), pamdp.QPAMDP)


def test_predict_gives_actions_the_environment_steps_in_both_formats():
    agent = pamdp.FixedSarsa("pamdp/Platform-orig-v0")
    agent.learn(200)
    for action_format in ("tuple", "oneof"):
        env = make("pamdp/Platform-orig-v0", action_format=action_format)
        obs, _ = env.reset(seed=0)
        action, state = agent.predict(obs)
        assert state is None and isinstance(action[0], int) and action[1].dtype == np.float64
        env.step(action)


def test_a_batch_of_observations_gives_zero_padded_rows():
    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0", algorithm={"schedule": {"init_episodes": 200}})
    assert agent.learn(300) is agent
    seen = observations("pamdp/Goal-orig-v0", 20)
    (indices, params), _ = agent.predict(np.stack(seen))
    assert indices.dtype == np.int64 and indices.shape == (20,) and params.shape == (20, 2)
    for obs, index, row in zip(seen, indices, params, strict=True):
        one_index, one_params = agent.predict(obs)[0]
        assert one_index == index and row.tolist() == one_params.tolist() + [0.0] * (2 - len(one_params))
    assert agent.predict(seen[0].tolist())[0][0] == indices[0], "a list is an observation too"


def test_sampled_predictions_repeat_for_a_seed():
    obs = observations("pamdp/Goal-v0", 1)[0]

    def draws(seed):
        agent = pamdp.QPAMDP("pamdp/Goal-v0", seed=seed)
        return [(i, p.tolist()) for i, p in (agent.predict(obs, deterministic=False)[0] for _ in range(30))]

    assert draws(1) == draws(1) != draws(2)
    assert len({index for index, _ in draws(1)}) == 3, "τ = 1 with ω = 0 tries every action"


def mean_greedy_return(agent, env_id, episodes=200):
    """The greedy policy's mean return on a separate Gymnasium env, seeds 1000, 1001, …"""
    env = gym.make(env_id)
    total = 0.0
    for i in range(episodes):
        obs, _ = env.reset(seed=1000 + i)
        done = False
        while not done:
            action, _ = agent.predict(obs)
            obs, reward, terminated, truncated, _ = env.step(action)
            total += reward
            done = terminated or truncated
    return total / episodes


@pytest.mark.parametrize(
    ("cls", "env_id", "episodes", "margin"),
    # Measured over seeds 0-19: Goal -12.36 untrained, 5.6 to 11.3 trained; Platform 0.131
    # untrained, 0.398 to 0.420 trained.
    [(pamdp.QPAMDP, "pamdp/Goal-orig-v0", 3000, 10.0), (pamdp.FixedSarsa, "pamdp/Platform-orig-v0", 2000, 0.15)],
)
def test_a_short_training_beats_the_untrained_greedy_policy(cls, env_id, episodes, margin):
    agent = cls(env_id, seed=5)
    untrained = mean_greedy_return(agent, env_id)
    agent.learn(episodes)
    assert mean_greedy_return(agent, env_id) > untrained + margin


def test_the_record_has_the_documented_columns():
    agent = pamdp.QPAMDP("pamdp/Platform-orig-v0", algorithm={"schedule": {"init_episodes": 100}})
    record = agent.learn(200).history  # 100 init, 50 eNAC rollouts, 10 relearn, 40 of the next batch
    assert set(record) == COLUMNS
    dtypes = {name: column.dtype.kind for name, column in record.items()}
    assert dtypes == {"episode": "i", "phase": "U", "return": "f", "success": "b", "decisions": "i", "frames": "i"}
    assert all(len(column) == 200 for column in record.values())
    assert record["episode"].tolist() == list(range(200))
    assert (record["phase"][:100] == "init").all() and (record["phase"][100:150] == "enac").all()
    assert (record["phase"][150:160] == "relearn").all() and (record["phase"][160:] == "enac").all()
    assert (record["decisions"] >= 1).all() and (record["frames"] >= record["decisions"]).all()


def test_same_seed_same_records_and_another_seed_others():
    def record(seed):
        return pamdp.FixedSarsa("pamdp/Goal-orig-v0", seed=seed).learn(300).history

    first, again, other = record(4), record(4), record(5)
    assert all(np.array_equal(first[c], again[c]) for c in COLUMNS)
    assert not np.array_equal(first["return"], other["return"])


def test_the_callback_sees_every_episode_and_false_stops():
    rows = []

    def callback(row):
        rows.append(row)
        return row["episode"] < 9

    agent = pamdp.FixedSarsa("pamdp/Platform-orig-v0")
    record = agent.learn(100, callback=callback).history
    assert len(record["episode"]) == len(rows) == 10 == agent.trained_episodes
    assert set(rows[0]) == COLUMNS and rows[0]["phase"] == "fixed-sarsa"
    assert [row["return"] for row in rows] == record["return"].tolist()
    assert rows[-1]["episode"] == 9 and isinstance(rows[-1]["success"], bool)
    assert len(agent.learn(20, callback=lambda row: None).history["episode"]) == 20, "None goes on"
    assert agent.learn(5, callback=rows.append, reset_num_timesteps=False).history["episode"][0] == 20
    assert rows[-1]["episode"] == 24, "rows count on within a run"
    assert agent.learn(5, callback=rows.append).history["episode"][0] == 0 and rows[-1]["episode"] == 4
    assert agent.trained_episodes == 40, "the trained episodes count over runs"


def test_an_exception_in_the_callback_propagates_and_keeps_the_episodes():
    class Stop(Exception):
        pass

    def callback(row):
        if row["episode"] == 4:
            raise Stop("from the callback")

    agent = pamdp.FixedSarsa("pamdp/Goal-orig-v0")
    with pytest.raises(Stop, match="from the callback"):
        agent.learn(100, callback=callback)
    assert agent.trained_episodes == 5 and agent.history is None, "no record of a call that raised"
    with pytest.raises(TypeError, match="callable"):
        agent.learn(10, callback=3)


def test_a_callback_cannot_use_the_agent_while_it_trains():
    agent = pamdp.FixedSarsa("pamdp/Platform-orig-v0")
    with pytest.raises(RuntimeError, match="borrowed"):
        agent.learn(10, callback=lambda row: agent.trained_episodes)
    assert agent.trained_episodes == 1


def test_ctrl_c_interrupts_training_without_a_callback(sigint_after):
    budget = 2_000_000  # ~25 s uninterrupted: stopping short of it shows the signal was seen in training
    agent = pamdp.FixedSarsa("pamdp/Platform-orig-v0")
    sigint_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        agent.learn(budget)
    assert 0 < agent.trained_episodes < budget


def test_missing_and_corrupt_files(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(FileNotFoundError, match=r"missing\.json") as err:
        pamdp.QPAMDP.load(missing)
    assert err.value.filename == str(missing)
    corrupt = tmp_path / "corrupt.json"
    corrupt.write_text('{"format": "pamdp-agent", "format_version": 1, "omega": [')
    with pytest.raises(pamdp.AgentFileError, match="not a valid pamdp agent file"):
        pamdp.load_agent(corrupt)
    assert issubclass(pamdp.AgentFileError, pamdp.Error)
    agent = pamdp.FixedSarsa("pamdp/Goal-orig-v0")
    agent.save(tmp_path / "new-dir" / "agent.json")  # the directory is created, as stable-baselines3 does
    assert pamdp.load_agent(tmp_path / "new-dir" / "agent.json").preset == agent.preset
    (tmp_path / "a-file").write_text("")
    with pytest.raises(OSError, match="a-file"):
        agent.save(tmp_path / "a-file" / "agent.json")


def test_a_file_from_a_newer_pamdp_is_an_agent_file_error(tmp_path):
    path = tmp_path / "agent.json"
    pamdp.FixedSarsa("pamdp/Goal-orig-v0").save(path)
    saved = json.loads(path.read_text())
    path.write_text(json.dumps({**saved, "format_version": 99}))
    with pytest.raises(pamdp.AgentFileError, match="version 99 is newer"):
        pamdp.FixedSarsa.load(path)


def test_an_agent_of_another_algorithm_is_refused(tmp_path):
    path = tmp_path / "sarsa.json"
    pamdp.FixedSarsa("pamdp/Goal-orig-v0").save(path)
    with pytest.raises(ValueError, match="fixed-sarsa agent, but QPAMDP loads qpamdp"):
        pamdp.QPAMDP.load(path)
    assert isinstance(pamdp.load_agent(path), pamdp.FixedSarsa)


@pytest.mark.parametrize(
    ("observation", "error", "message"),
    [
        (np.zeros(3), ValueError, "3 values, but the policy reads 14"),
        (np.zeros((2, 5)), ValueError, "5 columns.*14"),
        (np.zeros((2, 2, 14)), ValueError, "3 dimensions"),
        (np.full(14, np.nan), ValueError, "finite"),
        ([0.0] * 13 + [math.inf], ValueError, "finite"),
        (np.vstack([np.zeros(14), np.full(14, np.nan)]), ValueError, "row 1"),
        ("kick", ValueError, "could not convert"),
    ],
)
def test_bad_observations_raise(observation, error, message):
    agent = pamdp.QPAMDP("pamdp/Goal-v0")
    with pytest.raises(error, match=message):
        agent.predict(observation)


@pytest.mark.parametrize(
    ("episodes", "error", "message"),
    [(-1, ValueError, "negative"), (10.0, TypeError, "integer"), (True, TypeError, "integer")],
)
def test_impossible_budgets_raise(episodes, error, message):
    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0")
    with pytest.raises(error, match=message):
        agent.learn(episodes)
    assert agent.trained_episodes == 0


def test_a_run_too_short_for_an_update_warns_and_trains():
    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0")
    with pytest.warns(UserWarning, match="fewer than the 2050.*reset_num_timesteps=False"):
        agent.learn(30)
    assert agent.trained_episodes == 30 and (agent.history["phase"] == "init").all()
    with pytest.warns(UserWarning, match="fewer than the 2050"):
        agent.learn(30, reset_num_timesteps=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        agent.learn(2000, reset_num_timesteps=False)  # 2060 episodes: the run reaches its first update


def test_a_non_finite_td_error_is_a_training_error():
    agent = pamdp.FixedSarsa("pamdp/Goal-orig-v0", algorithm={"sarsa": {"alpha": {"alpha0": 1e308}}})
    with pytest.raises(pamdp.TrainingError, match=r"Sarsa.*update failed: the TD error δ = NaN is not finite"):
        agent.learn(1000)
    assert issubclass(pamdp.TrainingError, pamdp.Error)


def test_the_core_agent_matches_the_stubbed_names():
    core = _core.CoreAgent("platform-qpamdp-mpdqn", seed=3)
    assert (core.algorithm, core.domain, core.variant, core.seed) == ("qpamdp", "platform", "gym-port", 3)
    assert (core.observation_dim, core.num_actions, core.param_dims) == (9, 3, [1, 1, 1])
    weights = core.weights
    assert set(weights) == {"omega", "theta[0]", "theta[1]", "theta[2]"} and core.family == "linear"
    assert weights["omega"].shape == (3, 2401) and [weights[f"theta[{a}]"].shape for a in range(3)] == [(10,)] * 3
    assert _core.CoreAgent.preset_for("fixed-sarsa", "goal", "original") == "goal-fixed-sarsa-orig"


def test_render_episode_writes_the_pictures_of_a_trained_agents_episode(tmp_path):
    agent = pamdp.FixedSarsa("pamdp/Platform-orig-v0", seed=0)
    agent.learn(300)
    result = agent.render_episode(tmp_path / "ep", seed=4)
    for key in ("png", "svg", "gif", "csv"):
        assert Path(result[key]).is_file() and Path(result[key]).stat().st_size > 0, key
    assert Path(result["gif"]).read_bytes()[:6] == b"GIF89a"
    assert result["decisions"] >= 1 and result["frames"] >= result["decisions"]
    assert result["outcome"] is not None
    assert agent.render_episode(tmp_path / "again", seed=4)["return"] == result["return"]
    rows = Path(result["csv"]).read_text().strip().splitlines()
    assert len(rows) == result["frames"] + 1, "a header and one row per frame, the initial state included"
    with pytest.raises(ValueError, match="too small"):
        agent.render_episode(tmp_path / "tiny", size=(4, 4))


PRESETS = pamdp.presets()
PAPER_ENV_IDS = [env_id for env_id, (domain, _) in pamdp.ENV_VARIANTS.items() if domain in PAPER_DOMAINS]


def agent_of(preset, seed=7):
    cls = next(cls for cls in pamdp.agents.AGENT_CLASSES if cls.ALGORITHM == preset["algorithm"])
    return cls(preset=preset["name"], seed=seed)


def assert_same_training(one, other):
    """Two agents trained alike: the same weights, counters and greedy actions."""
    assert (one.trained_episodes, one.num_timesteps) == (other.trained_episodes, other.num_timesteps)
    for name, values in one.weights.items():
        np.testing.assert_array_equal(values, other.weights[name], err_msg=name)
    seen = observations(one.env_id, 20)
    assert greedy_actions(one, seen) == greedy_actions(other, seen)


DEEP_FIRST_CALL = {"pdqn": 400, "mpdqn": 400, "spdqn": 400, "paddpg": 160}
"""Episodes of a deep agent's first call, past its first update: the warm-up of 500 (Platform
P-DQN family) or 128 (Goal, PA-DDPG) decisions takes up to about 280 and 100 episodes of random
play (checked below). Deep agents cost ~0.5-2 ms per decision, so their second call is short."""


LATER_TWO_CALLS = (
    "catch-point-pdqn",
    "catch-point-mpdqn",
    "catch-point-spdqn",
    "catch-point-paddpg",
    "hard-move6-pdqn",
)
"""The later domains' presets :func:`test_learning_in_two_calls_equals_learning_in_one` covers: the
four algorithms on the domain with the shortest episodes, and Hard Move beyond its default
actuators. The others differ from them only in the environment, and train at ~5-10 ms a decision
(HyAR's 256 × 256 networks), too slowly to run here several hundred episodes each."""

TWO_CALL_PRESETS = [p for p in PRESETS if p["env_id"] in PAPER_ENV_IDS or p["name"] in LATER_TWO_CALLS]


def budgets(preset):
    """The first and second call's budgets of :func:`test_learning_in_two_calls_equals_learning_in_one`."""
    if preset["name"] in LATER_TWO_CALLS:
        return 10, 5  # 10 episodes of at most 25 or 30 steps pass HyAR's warm-up of 128 decisions
    if preset["family"] == "deep":
        return DEEP_FIRST_CALL[preset["algorithm"]], 20
    # past the first update, in the middle of a phase (the gym-port presets finish an eNAC batch
    # past a budget, as MP-DQN does: the first call may run more)
    return preset["min_episodes"] + 37, 2000


def assert_past_the_first_update(agent):
    """A deep agent's first call made updates: it stored more transitions than its warm-up."""
    algorithm = agent.preset["algorithm"]
    warm_up = max(algorithm["batch_size"], algorithm["initial_memory_threshold"])
    assert agent.history["decisions"].sum() > warm_up + 50, "the first call reaches the first update"


@pytest.mark.parametrize("preset", TWO_CALL_PRESETS, ids=[p["name"] for p in TWO_CALL_PRESETS])
def test_learning_in_two_calls_equals_learning_in_one(preset, tmp_path):
    first, more = budgets(preset)
    whole = agent_of(preset).learn(first + more)
    split = agent_of(preset).learn(first)
    before = split.history
    if preset["family"] == "deep":
        assert_past_the_first_update(split)
    split.learn(more, reset_num_timesteps=False)
    for column in COLUMNS:
        np.testing.assert_array_equal(np.concatenate([before[column], split.history[column]]), whole.history[column])
    assert_same_training(split, whole)

    resumed = agent_of(preset).learn(first)
    resumed.save(tmp_path / "half.json")
    resumed = pamdp.load_agent(tmp_path / "half.json").learn(more, reset_num_timesteps=False)
    np.testing.assert_array_equal(resumed.history["return"], whole.history["return"][len(before["return"]) :])
    assert_same_training(resumed, whole)
    resumed.save(tmp_path / "resumed" / "agent.json")  # one name: a deep agent's file names its replay file
    whole.save(tmp_path / "whole" / "agent.json")
    assert (tmp_path / "resumed" / "agent.json").read_bytes() == (tmp_path / "whole" / "agent.json").read_bytes()
    replay = [tmp_path / run / "agent.replay" for run in ("resumed", "whole")]  # a deep agent's replay memory
    if preset["family"] == "deep":
        assert replay[0].read_bytes() == replay[1].read_bytes()
    else:
        assert not replay[1].exists()


def test_the_preset_list_matches_the_classes_and_the_environments():
    names = [p["name"] for p in PRESETS]
    assert len(names) == len(set(names)) and "goal-qpamdp1-orig" in names
    for preset in PRESETS:
        agent = agent_of(preset)
        assert (agent.preset_name, agent.env_id) == (preset["name"], preset["env_id"])
        assert agent.preset["episodes"] == preset["episodes"] and preset["family"] == agent.core.family
        assert 1 <= preset["min_episodes"] <= preset["episodes"]
