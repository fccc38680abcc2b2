"""The later literature's domains (``docs/hybrid-domains.md``) as Gymnasium environments: Moving,
Sliding, Hard Goal, Catch Point and Hard Move with its number of actuators — making, seeding,
stepping in both action formats, Gymnasium's checker, vector environments, frames, the deep
agents' presets, and the recorded reference episodes replayed through the public ``step``."""

import gzip
import json
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from conftest import make
from gymnasium.utils.env_checker import check_env

import pamdp
from pamdp.envs import ACTION_FORMATS

LATER = {
    "pamdp/Moving-v0": ("moving", 10, 3),
    "pamdp/Sliding-v0": ("sliding", 10, 3),
    "pamdp/HardGoal-v0": ("hard-goal", 17, 11),
    "pamdp/CatchPoint-v0": ("catch-point", 4, 2),
    "pamdp/HardMove-v0": ("hard-move", 4, 16),
}
"""Each later id: its domain, observation length and number of discrete actions (by default)."""

CASES = [(env_id, {}) for env_id in LATER] + [("pamdp/HardMove-v0", {"n_actuators": 6})]
"""Each later id with its default keywords, and Hard Move with 6 actuators."""

CASE_IDS = [f"{env_id.split('/')[1]}{''.join(f'-n{v}' for v in kwargs.values())}" for env_id, kwargs in CASES]

GOLDEN = Path(__file__).resolve().parents[3] / "data" / "golden" / "hybrid"
TOLERANCE = 1e-6
"""The replay's relative and absolute tolerance: the observations come back as float32."""


def num_actions(env_id, kwargs):
    return 2 ** kwargs["n_actuators"] if "n_actuators" in kwargs else LATER[env_id][2]


def test_the_later_ids_are_registered_with_their_domains():
    for env_id, (domain, _, _) in LATER.items():
        assert env_id in pamdp.ENV_IDS and pamdp.ENV_VARIANTS[env_id] == (domain, "gym-port")
        assert make(env_id).unwrapped.core.domain == domain


@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_spaces_and_names_come_from_the_core(env_id, kwargs):
    env = make(env_id, **kwargs)
    core = env.unwrapped.core
    _, dim, _ = LATER[env_id]
    k = num_actions(env_id, kwargs)
    assert env.observation_space.shape == (dim,) and env.observation_space.dtype == np.float32
    assert len(env.unwrapped.action_names) == k and env.action_space[0] == gym.spaces.Discrete(k)
    assert [(box.low.tolist(), box.high.tolist()) for box in env.action_space[1]] == [
        (np.float32(low).tolist(), np.float32(high).tolist()) for low, high in core.param_bounds
    ]
    low, high = core.observation_bounds
    np.testing.assert_array_equal(env.observation_space.low, np.asarray(low, np.float32))
    np.testing.assert_array_equal(env.observation_space.high, np.asarray(high, np.float32))
    assert core.n_actuators == (kwargs.get("n_actuators", pamdp.HARD_MOVE_ACTUATORS) if "HardMove" in env_id else None)
    assert core.variant == "gym-port"


def test_the_documented_action_names():
    assert make("pamdp/Moving-v0").unwrapped.action_names == ["accelerate", "turn", "break"]
    assert make("pamdp/CatchPoint-v0").unwrapped.action_names == ["move", "catch"]
    assert make("pamdp/HardMove-v0").unwrapped.action_names[:3] == ["move-0000", "move-0001", "move-0010"]
    assert make("pamdp/Sliding-v0").action_space[1][2].shape == (0,), "break has no parameter"


@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_a_seed_gives_the_same_start_and_the_same_episode(env_id, kwargs):
    env = make(env_id, **kwargs)
    first, _ = env.reset(seed=17)
    again, _ = env.reset(seed=17)
    other, _ = make(env_id, **kwargs).reset(seed=17)
    np.testing.assert_array_equal(first, again)
    np.testing.assert_array_equal(first, other)
    assert not np.array_equal(first, env.reset(seed=18)[0])
    env.action_space.seed(2)
    actions = [env.action_space.sample() for _ in range(40)]

    def episode():
        trace = [env.reset(seed=5)[0].tolist()]
        for action in actions:
            obs, reward, terminated, truncated, _ = env.step(action)
            trace.append((obs.tolist(), reward, terminated, truncated))
            if terminated or truncated:
                break
        return trace

    assert episode() == episode()


@pytest.mark.parametrize("action_format", ACTION_FORMATS)
@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_random_actions_run_every_episode_to_its_end(env_id, kwargs, action_format):
    env = make(env_id, action_format=action_format, **kwargs)
    env.action_space.seed(1)
    limit = gym.spec(env_id).max_episode_steps
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        for _ in range(limit):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            assert obs.dtype == np.float32 and np.isfinite(reward)
            assert info["executed_params"].shape == (max(box.shape[0] for box in env.unwrapped._boxes),)
            if terminated or truncated:
                break
        assert terminated or truncated, f"an episode ends by the registered limit, {limit} steps"
        assert isinstance(info["outcome"], str) and isinstance(info["is_success"], bool)
    with pytest.raises(pamdp.ResetNeeded):
        env.unwrapped.step(env.action_space.sample())


def checker_warnings(env_id, action_format, **kwargs):
    """The messages of Gymnasium's checker on ``env_id``."""
    env = make(env_id, action_format=action_format, render_mode="rgb_array", **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    return {str(w.message) for w in caught}


PAPER_WARNINGS = {
    message
    for env_id in ("pamdp/Goal-v0", "pamdp/Platform-v0", "pamdp/Platform-orig-v0")
    for action_format in ACTION_FORMATS
    for message in checker_warnings(env_id, action_format)
}
"""The checker's advice on the paper's ids (unbounded observations, unnormalised boxes)."""


@pytest.mark.parametrize("action_format", ACTION_FORMATS)
@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_check_env_passes_with_no_warning_the_paper_ids_do_not_get(env_id, kwargs, action_format):
    assert checker_warnings(env_id, action_format, **kwargs) <= PAPER_WARNINGS


@pytest.mark.parametrize("action_format", ACTION_FORMATS)
@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_the_vector_env_equals_gymnasiums_sync_vector_env(env_id, kwargs, action_format):
    n = 3
    ours = gym.make_vec(env_id, num_envs=n, action_format=action_format, num_threads=2, **kwargs)
    sync = gym.make_vec(env_id, num_envs=n, action_format=action_format, vectorization_mode="sync", **kwargs)
    assert isinstance(ours, pamdp.PamdpVectorEnv) and isinstance(sync, gym.vector.SyncVectorEnv)
    assert ours.single_action_space == sync.single_action_space
    np.testing.assert_array_equal(ours.reset(seed=9)[0], sync.reset(seed=9)[0])
    ours.action_space.seed(4)
    ended = 0
    for _ in range(120):
        actions = ours.action_space.sample()
        got, expected = ours.step(actions), sync.step(actions)
        for a, b in zip(got[:4], expected[:4], strict=True):
            np.testing.assert_array_equal(a, b)
        ended += int(np.sum(got[2] | got[3]))
    assert ended > 0, "the comparison spans autoresets"


@pytest.mark.parametrize(("env_id", "kwargs"), CASES, ids=CASE_IDS)
def test_rgb_array_frames_show_the_state(env_id, kwargs):
    env = make(env_id, render_mode="rgb_array", **kwargs)
    env.reset(seed=3)
    width, height = env.unwrapped.core.frame_size
    before = env.render()
    assert before.dtype == np.uint8 and before.shape == (height, width, 3)
    assert len(np.unique(before.reshape(-1, 3), axis=0)) > 2
    env.action_space.seed(0)
    for _ in range(5):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            break
    assert not np.array_equal(before, env.render())
    vec = gym.make_vec(env_id, num_envs=2, render_mode="rgb_array", **kwargs)
    vec.reset(seed=3)
    images = vec.render()
    assert len(images) == 2 and all(image.shape == (height, width, 3) for image in images)
    np.testing.assert_array_equal(images[0], before)


@pytest.mark.parametrize("bad", [0, 13, -1])
def test_a_number_of_actuators_out_of_range_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match=rf"n_actuators`: must be from 1 to 12, not {bad}"):
        gym.make("pamdp/HardMove-v0", n_actuators=bad)
    with pytest.raises(ValueError, match="n_actuators"):
        gym.make_vec("pamdp/HardMove-v0", num_envs=2, n_actuators=bad)
    with pytest.raises(ValueError, match="n_actuators"):
        pamdp._core.CoreEnv("hard-move", n_actuators=bad)


@pytest.mark.parametrize("bad", [4.0, True, "4"])
def test_a_number_of_actuators_that_is_no_integer_is_a_type_error(bad):
    with pytest.raises(TypeError, match="n_actuators must be an integer"):
        pamdp.HardMoveEnv(n_actuators=bad)


@pytest.mark.parametrize("env_id", [env_id for env_id in pamdp.ENV_IDS if env_id != "pamdp/HardMove-v0"])
def test_actuators_for_another_domain_are_a_value_error(env_id):
    with pytest.raises(ValueError, match="n_actuators`: only Hard Move has actuators"):
        gym.make(env_id, n_actuators=4)
    with pytest.raises(ValueError, match="only Hard Move has actuators"):
        gym.make_vec(env_id, num_envs=2, n_actuators=4)


def test_the_later_domains_have_no_variants():
    with pytest.raises(ValueError, match="only goal and platform have variants, not moving"):
        pamdp.PamdpEnv("moving", "original")


@pytest.mark.parametrize("n", [4, 6, 8, 10])
def test_every_paper_number_of_actuators_makes(n):
    env = make("pamdp/HardMove-v0", n_actuators=n)
    assert env.action_space[0].n == 2**n and env.unwrapped.core.n_actuators == n
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step((2**n - 1, [np.ones(1, np.float32)] * 2**n))
    assert obs.shape == (4,)


DEEP = (pamdp.PDQN, pamdp.MPDQN, pamdp.SPDQN, pamdp.PADDPG)
STEMS = {
    "pamdp/Moving-v0": "moving",
    "pamdp/Sliding-v0": "sliding",
    "pamdp/HardGoal-v0": "hard-goal",
    "pamdp/CatchPoint-v0": "catch-point",
    "pamdp/HardMove-v0": "hard-move4",
}


@pytest.mark.parametrize("cls", DEEP)
@pytest.mark.parametrize("env_id", list(LATER))
def test_the_deep_classes_pick_their_preset_on_every_later_id(cls, env_id):
    expected = f"{STEMS[env_id]}-{cls.ALGORITHM}"
    assert cls(env_id).preset_name == expected
    assert cls(make(env_id)).preset_name == expected
    assert cls(env_id).env_id == env_id


@pytest.mark.parametrize("n", [6, 8, 10])
def test_hard_move_beyond_four_actuators_gets_its_own_presets(n):
    env = make("pamdp/HardMove-v0", n_actuators=n)
    for cls in (pamdp.PDQN, pamdp.PADDPG):
        agent = cls(env)
        assert agent.preset_name == f"hard-move{n}-{cls.ALGORITHM}" and agent.core.n_actuators == n
        assert agent.core.num_actions == 2**n
    for cls in (pamdp.MPDQN, pamdp.SPDQN):
        with pytest.raises(ValueError, match=rf"no deep preset `hard-move{n}-{cls.ALGORITHM}`"):
            cls(env)
    with pytest.raises(ValueError, match=f"is for pamdp/HardMove-v0 with n_actuators={n}, not pamdp/HardMove-v0"):
        pamdp.PDQN("pamdp/HardMove-v0", preset=f"hard-move{n}-pdqn")
    listed = {p["name"]: p for p in pamdp.presets()}[f"hard-move{n}-pdqn"]
    assert (listed["env_id"], listed["n_actuators"]) == ("pamdp/HardMove-v0", n)


def test_the_linear_learners_have_no_preset_on_the_later_domains():
    with pytest.raises(ValueError, match="goal and platform"):
        pamdp.QPAMDP("pamdp/CatchPoint-v0")


def test_a_deep_agent_learns_and_acts_on_a_later_domain(tmp_path):
    agent = pamdp.PDQN("pamdp/CatchPoint-v0", seed=2).learn(4)
    assert len(agent.history["episode"]) == 4 and agent.trained_episodes == 4
    assert agent.evaluate(2)["episodes"] == 2
    for action_format in ACTION_FORMATS:
        env = make("pamdp/CatchPoint-v0", action_format=action_format)
        obs, _ = env.reset(seed=0)
        action, _ = agent.predict(obs)
        env.step(action)
    hard_move = pamdp.PADDPG(make("pamdp/HardMove-v0", n_actuators=6), seed=1).learn(2)
    hard_move.save(tmp_path / "agent.json")
    loaded = pamdp.load_agent(tmp_path / "agent.json")
    assert (loaded.preset_name, loaded.core.n_actuators) == ("hard-move6-paddpg", 6)
    env = make("pamdp/HardMove-v0", n_actuators=6)
    obs, _ = env.reset(seed=0)
    (index, params), _ = loaded.predict(obs)
    assert 0 <= index < 64
    env.step((index, params))


def recorded(name):
    with gzip.open(GOLDEN / f"{name}.jsonl.gz", "rt", encoding="utf-8") as lines:
        return [json.loads(line) for line in lines if line.strip()]


def raw_start(domain, initial):
    """The raw start of a recorded ``initial_state`` (``pamdp_domains::replay::hybrid::recorded_start``)."""
    if domain in ("moving", "sliding"):
        agent, target = initial["agent"], initial["target"]
        phi = 0.0 if agent["phi"] is None else agent["phi"]
        return [
            agent["x"],
            agent["y"],
            agent["speed"],
            agent["theta"],
            phi,
            target["x"],
            target["y"],
            initial["current_step"],
        ]
    if domain == "hard-goal":
        assert initial["time"] == 0, "reset_to_state starts at decision 0"
        return initial["state"]
    extra = [initial["valid_time"]] if domain == "catch-point" else []
    return initial["agent_pos"] + initial["agent_vel"] + initial["landmark_pos"] + extra


def action_of(domain, k, params):
    """The ``(index, params)`` the reference read from the recorded list
    (``pamdp_domains::replay::hybrid::recorded_action``)."""
    if domain in ("moving", "sliding"):
        if k == 2:
            return k, []
        return k, [params[k] if len(params) == 2 else params[0]]
    if domain == "hard-goal":
        return k, params[0:2] if k == 0 else [params[k + 1]]
    if domain == "hard-move" and len(params) != 1:
        return k, [params[k]]
    return k, [params[0]]


def state_values(domain, recorded_state, raw):
    """The recorded step state and the matching raw values."""
    if domain in ("moving", "sliding"):
        keys = ["x", "y", "speed", "theta"] + (["phi"] if recorded_state["phi"] is not None else [])
        return [recorded_state[key] for key in keys], raw[: len(keys)]
    return recorded_state, raw


RECORDINGS = {
    "Moving-v0": ("pamdp/Moving-v0", {}),
    "Sliding-v0": ("pamdp/Sliding-v0", {}),
    "HardGoal": ("pamdp/HardGoal-v0", {}),
    "CatchPoint": ("pamdp/CatchPoint-v0", {}),
    **{f"HardMove-n{n}": ("pamdp/HardMove-v0", {"n_actuators": n}) for n in (4, 6, 8, 10)},
}


@pytest.mark.parametrize("name", list(RECORDINGS))
def test_the_recorded_reference_episodes_replay(name):
    env_id, kwargs = RECORDINGS[name]
    env = make(env_id, **kwargs).unwrapped
    domain = env.core.domain
    episodes = recorded(name)
    assert len(episodes) == 60
    replayed = 0
    for episode in episodes:
        if domain == "hard-goal" and episode["initial_state"]["time"] != 0:
            continue  # a hand-made start later in the episode: the Rust replay covers it
        noise = [step["draws"] for step in episode["steps"]] if domain == "hard-goal" else None
        obs, _ = env.reset_to_state(raw_start(domain, episode["initial_state"]), noise)
        np.testing.assert_allclose(obs, episode["obs0"], rtol=TOLERANCE, atol=TOLERANCE)
        for n, step in enumerate(episode["steps"]):
            where = f"{name} seed {episode['seed']} step {n}"
            obs, reward, terminated, truncated, info = env.step(action_of(domain, step["action"], step["params"]))
            expected, got = state_values(domain, step["state"], env.state())
            np.testing.assert_allclose(got, expected, rtol=TOLERANCE, atol=TOLERANCE, err_msg=f"{where} state")
            np.testing.assert_allclose(obs, step["obs"], rtol=TOLERANCE, atol=TOLERANCE, err_msg=f"{where} obs")
            np.testing.assert_allclose(reward, step["reward"], rtol=TOLERANCE, atol=TOLERANCE, err_msg=where)
            assert (terminated, truncated) == (step["terminated"], step["truncated"]), where
        assert info["outcome"] == episode["outcome"], name
        replayed += 1
    assert replayed >= 50
