"""The deep agents (P-DQN, MP-DQN, SP-DQN, PA-DDPG): on the gym ports, with their replay memory
beside the agent file, and on a Gymnasium environment of the user's own, stepped through Python."""

import json

import gymnasium as gym
import numpy as np
import pytest
from conftest import make
from gymnasium import spaces

import pamdp

DEEP = (pamdp.PDQN, pamdp.MPDQN, pamdp.SPDQN, pamdp.PADDPG)
GYM_PORTS = ("pamdp/Platform-v0", "pamdp/Goal-v0")
COLUMNS = {"episode", "phase", "return", "success", "decisions", "frames"}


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


def greedy(agent, observations):
    return [(index, params.tolist()) for index, params in (agent.predict(obs)[0] for obs in observations)]


@pytest.mark.parametrize("env_id", GYM_PORTS)
@pytest.mark.parametrize("cls", DEEP)
def test_every_deep_class_learns_and_acts_on_both_gym_ports(cls, env_id):
    agent = cls(env_id, seed=1)
    assert agent.preset_name == f"{env_id.split('/')[1].split('-')[0].lower()}-{cls.ALGORITHM}"
    assert agent.core.family == "deep" and agent.env is None and agent.env_id == env_id
    record = agent.learn(20).history
    assert set(record) == COLUMNS and len(record["episode"]) == 20 and (record["phase"] == "train").all()
    assert agent.trained_episodes == 20 and (record["decisions"] >= 1).all()
    assert agent.evaluate(3)["episodes"] == 3
    for action_format in ("tuple", "oneof"):  # the scaling is the agent's: a plain env takes its actions
        env = make(env_id, action_format=action_format)
        obs, _ = env.reset(seed=0)
        action, state = agent.predict(obs)
        assert state is None and isinstance(action[0], int) and action[1].dtype == np.float64
        env.step(action)
    (indices, params), _ = agent.predict(np.stack(observations(env_id, 5)))
    assert indices.shape == (5,) and params.shape == (5, max(agent.core.param_dims))
    weights = agent.weights
    assert all(np.isfinite(w).all() for w in weights.values())
    assert any(name.startswith(("param.", "actor.")) for name in weights)
    with pytest.raises(AttributeError, match="weights"):
        _ = agent.omega


def test_paddpg_picks_the_corrected_preset_and_differs_only_in_terminals():
    reference, fixed = pamdp.PADDPG("pamdp/Platform-v0"), pamdp.PADDPG("pamdp/Platform-v0", fixed_terminals=True)
    assert (reference.preset_name, fixed.preset_name) == ("platform-paddpg", "platform-paddpg-fixed")
    assert (reference.preset["algorithm"]["store_terminals"], fixed.preset["algorithm"]["store_terminals"]) == (
        False,
        True,
    )
    assert pamdp.PADDPG(preset="goal-paddpg-fixed").env_id == "pamdp/Goal-v0"


def test_a_deep_agent_saves_its_replay_memory_beside_its_file(tmp_path):
    agent = pamdp.MPDQN("pamdp/Goal-v0", seed=3).learn(150)
    path = tmp_path / "goal.json"
    agent.save(path)
    replay = tmp_path / "goal.replay"
    assert replay.is_file() and replay.stat().st_size > 0
    saved = json.loads(path.read_text())
    assert saved["family"] == "deep" and set(saved["sidecar"]) == {"bytes", "fnv1a64"}
    assert saved["sidecar"]["bytes"] == replay.stat().st_size
    loaded = pamdp.MPDQN.load(path)
    assert isinstance(pamdp.load_agent(path), pamdp.MPDQN) and repr(loaded) == repr(agent)
    for name, values in agent.weights.items():
        np.testing.assert_array_equal(loaded.weights[name], values, err_msg=name)
    seen = observations("pamdp/Goal-v0", 40)
    assert greedy(loaded, seen) == greedy(agent, seen)
    assert loaded.evaluate(20) == agent.evaluate(20), "the evaluation stream was saved too"
    more = agent.learn(30, reset_num_timesteps=False).history
    np.testing.assert_array_equal(loaded.learn(30, reset_num_timesteps=False).history["return"], more["return"])

    replay.write_bytes(replay.read_bytes()[:-1] + b"\x00")
    with pytest.raises(pamdp.AgentFileError, match=r"goal\.replay is not the file saved with this agent"):
        pamdp.MPDQN.load(path)
    replay.unlink()
    with pytest.raises(FileNotFoundError, match=r"goal\.replay"):
        pamdp.MPDQN.load(path)


def test_a_deep_agent_of_another_algorithm_is_refused(tmp_path):
    path = tmp_path / "pdqn.json"
    pamdp.PDQN("pamdp/Platform-v0").save(path)
    with pytest.raises(ValueError, match="pdqn agent, but MPDQN loads mpdqn"):
        pamdp.MPDQN.load(path)


# A Gymnasium environment of the user's own.


class Reach(gym.Env):
    """A 1-D task with two parameterized actions: the position x and the target g lie in
    [-1, 1]; action 0 moves right by its parameter d ∈ [0, 1], action 1 left. Every step costs
    the distance left, reaching the target (within 0.1) pays 1 and ends the episode; it is
    truncated after 10 steps. ``layout`` picks the action space's form."""

    def __init__(self, layout="nested"):
        self.observation_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        boxes = (spaces.Box(0.0, 1.0, (1,), np.float32), spaces.Box(0.0, 1.0, (1,), np.float32))
        self.action_space = {
            "nested": lambda: spaces.Tuple((spaces.Discrete(2), spaces.Tuple(boxes))),
            "flat": lambda: spaces.Tuple((spaces.Discrete(2), *boxes)),
            "oneof": lambda: spaces.OneOf(boxes),
        }[layout]()
        self.layout = layout
        self.x = self.g = 0.0
        self.t = 0

    def _obs(self):
        return np.array([self.x, self.g], np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.g = (float(v) for v in self.np_random.uniform(-1, 1, 2))
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        assert self.action_space.contains(action), action
        k = int(action[0])
        param = {"nested": lambda: action[1][k], "flat": lambda: action[1 + k], "oneof": lambda: action[1]}
        d = float(param[self.layout]()[0])
        self.x = float(np.clip(self.x + (d if k == 0 else -d), -1.0, 1.0))
        self.t += 1
        distance = abs(self.x - self.g)
        if distance < 0.1:
            return self._obs(), 1.0, True, False, {"is_success": True}
        truncated = self.t >= 10
        return self._obs(), -distance, False, truncated, {"is_success": False} if truncated else {}


def mean_return(env, act, episodes=200):
    """The mean return of ``act(obs)`` over episodes seeded 1000, 1001, …"""
    total = 0.0
    for i in range(episodes):
        obs, _ = env.reset(seed=1000 + i)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(act(obs))
            total += reward
            done = terminated or truncated
    return total / episodes


def test_mpdqn_learns_an_environment_of_your_own():
    env = Reach()
    env.action_space.seed(0)
    random = mean_return(Reach(), lambda obs: env.action_space.sample())
    agent = pamdp.MPDQN(env, seed=0)
    untrained = mean_return(Reach(), lambda obs: agent.predict(obs)[0])
    agent.learn(300)  # ~2000 decisions, 0.3 s
    trained = mean_return(Reach(), lambda obs: agent.predict(obs)[0])
    # Measured over seeds 0-19: random play -5.76; the untrained greedy policy -2.0 to -12.9 (seed
    # 0: -6.50); after 300 episodes -1.33 to +0.11 (seed 0: -1.03), success rates 0.36 to 0.94.
    assert trained > random + 3.0 and trained > untrained + 1.0, (random, untrained, trained)
    assert agent.evaluate(50)["success_rate"] > 0.2


@pytest.mark.parametrize("cls", DEEP)
def test_every_deep_class_trains_on_every_action_layout_alike(cls):
    """The layout changes only how actions are written: the same seed gives the same run."""
    runs = {}
    for layout in ("nested", "flat", "oneof"):
        env = Reach(layout)
        agent = cls(env, seed=2)
        assert agent.env is env and agent.preset_name == f"platform-{cls.ALGORITHM}"
        record = agent.learn(40).history
        assert len(record["episode"]) == 40 and (record["phase"] == "train").all()
        obs, _ = env.reset(seed=5)
        action, _ = agent.predict(obs)
        assert env.action_space.contains(action), "predict gives the environment's own action format"
        env.step(action)
        runs[layout] = record
    for column in COLUMNS:
        np.testing.assert_array_equal(runs["nested"][column], runs["flat"][column])
        np.testing.assert_array_equal(runs["nested"][column], runs["oneof"][column])


def test_an_environment_of_your_own_trains_repeatably_and_resumes_exactly(tmp_path):
    def agent(seed=4):
        return pamdp.MPDQN(Reach(), seed=seed)

    whole = agent().learn(160)
    assert np.array_equal(agent().learn(160).history["return"], whole.history["return"]), "same seed, same run"
    assert not np.array_equal(agent(5).learn(160).history["return"], whole.history["return"])
    assert whole.history["decisions"].sum() > 600, "past the warm-up (500 decisions): the networks learned"

    split = agent().learn(100)
    split.learn(60, reset_num_timesteps=False)
    np.testing.assert_array_equal(split.history["return"], whole.history["return"][100:])

    half = agent().learn(100)
    half.save(tmp_path / "half" / "agent.json")
    assert (tmp_path / "half" / "agent.replay").is_file()
    saved = json.loads((tmp_path / "half" / "agent.json").read_text())
    assert saved["format"] == "pamdp-env-agent" and saved["spaces"]["observation"] == [[-1.0, -1.0], [1.0, 1.0]]
    resumed = pamdp.MPDQN.load(tmp_path / "half" / "agent.json", env=half.env)  # the same env goes on
    assert isinstance(resumed, pamdp.MPDQN) and resumed.trained_episodes == 100 and resumed.env is half.env
    seen = [np.array([x, g], np.float32) for x in (-0.9, 0.0, 0.7) for g in (-0.5, 0.4)]
    assert [a[0] for a in (resumed.predict(o)[0] for o in seen)] == [a[0] for a in (half.predict(o)[0] for o in seen)]
    resumed.learn(60, reset_num_timesteps=False)
    np.testing.assert_array_equal(resumed.history["return"], whole.history["return"][100:])
    for name, values in whole.weights.items():
        np.testing.assert_array_equal(resumed.weights[name], values, err_msg=name)
    resumed.save(tmp_path / "resumed" / "agent.json")
    whole.save(tmp_path / "whole" / "agent.json")
    for name in ("agent.json", "agent.replay"):
        assert (tmp_path / "resumed" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    assert isinstance(pamdp.load_agent(tmp_path / "whole" / "agent.json", env=Reach("oneof")), pamdp.MPDQN)


def test_a_registered_environment_of_your_own_keeps_its_id_and_limit():
    if "pamdp-test/Reach-v0" not in gym.registry:
        gym.register("pamdp-test/Reach-v0", entry_point=Reach, max_episode_steps=5)
    env = gym.make("pamdp-test/Reach-v0")
    agent = pamdp.SPDQN(env, seed=1, preset="goal-spdqn")  # Goal's hyper-parameters
    assert agent.env_id == "pamdp-test/Reach-v0" and agent.preset_name == "goal-spdqn"
    assert (agent.learn(30).history["decisions"] <= 5).all()
    assert pamdp.MPDQN(Reach()).env_id == "test_deep.Reach"


def test_predictions_on_an_environment_of_your_own():
    env = Reach("flat")
    agent = pamdp.PDQN(env, seed=3).learn(50)
    obs, _ = env.reset(seed=0)
    action, _ = agent.predict(obs)
    assert len(action) == 3 and env.action_space.contains(action)
    assert all(slot.dtype == np.float32 for slot in action[1:])
    sampled = {agent.predict(obs, deterministic=False)[0][0] for _ in range(40)}
    assert sampled == {0, 1}, "sampling is ε-greedy with the run's ε"
    (indices, params), _ = agent.predict(np.stack([obs, obs]))
    assert indices.shape == (2,) and params.shape == (2, 1)
    with pytest.raises(ValueError, match="3 values, but the policy reads 2"):
        agent.predict(np.zeros(3))
    with pytest.raises(NotImplementedError, match="pamdp's own domains"):
        agent.render_episode("unused")


def test_callbacks_and_keyword_overrides_apply_to_an_environment_of_your_own():
    rows = []
    agent = pamdp.MPDQN(Reach(), algorithm={"exploration": {"epsilon_episodes": 10}})
    assert agent.preset["algorithm"]["exploration"]["epsilon_episodes"] == 10
    agent.learn(100, callback=lambda row: rows.append(row) or row["episode"] < 6)
    assert len(rows) == 7 == agent.trained_episodes == agent.num_timesteps
    assert agent.learn(5, reset_num_timesteps=False).history["episode"][0] == 7


class Broken(Reach):
    """`Reach` that fails in a chosen way after a few steps."""

    def __init__(self, fail, after=3):
        super().__init__()
        self.fail, self.after, self.steps = fail, after, 0

    def step(self, action):
        self.steps += 1
        obs, reward, terminated, truncated, info = super().step(action)
        if self.steps > self.after:
            if self.fail == "raise":
                raise RuntimeError("the simulator broke")
            if self.fail == "nan":
                obs = np.array([np.nan, 0.0], np.float32)
            if self.fail == "shape":
                obs = np.zeros(3, np.float32)
            if self.fail == "reward":
                reward = float("inf")
        return obs, reward, terminated, truncated, info


@pytest.mark.parametrize(
    ("fail", "error", "message"),
    [
        ("raise", RuntimeError, "the simulator broke"),
        ("nan", ValueError, "observation is not finite"),
        ("shape", ValueError, r"observation has shape \(3,\), but its observation space has shape \(2,\)"),
        ("reward", ValueError, "reward is not finite"),
    ],
)
def test_an_environment_that_fails_stops_training_with_its_error(fail, error, message):
    agent = pamdp.MPDQN(Broken(fail), seed=0)
    with pytest.raises(error, match=message):
        agent.learn(50)
    assert agent.history is None and agent.trained_episodes < 50
    with pytest.raises(error, match=message):
        agent.evaluate(10)


def box(low=0.0, high=1.0, shape=(1,), dtype=np.float32):
    return spaces.Box(low, high, shape, dtype)


class Spaces(gym.Env):
    """An environment with the given spaces (never stepped)."""

    def __init__(self, action_space, observation_space=None):
        self.action_space = action_space
        self.observation_space = observation_space if observation_space is not None else box(shape=(2,))


@pytest.mark.parametrize(
    ("action_space", "observation_space", "error", "message"),
    [
        (spaces.Discrete(3), None, TypeError, "parameterized action space, Tuple.Discrete.K., Tuple.Box_0"),
        (box(), None, TypeError, "must be a parameterized action space"),
        (spaces.Tuple((box(), box())), None, TypeError, "first element must be a Discrete space, got Box"),
        (spaces.Tuple((spaces.Discrete(3), spaces.Tuple((box(), box())))), None, ValueError, "Discrete.3. must .*2"),
        (spaces.Tuple((spaces.Discrete(2, start=1), box(), box())), None, ValueError, "start at 0"),
        (spaces.Tuple((spaces.Discrete(1), spaces.Discrete(2))), None, TypeError, "action 0 must be a .*Box"),
        (spaces.Tuple((spaces.Discrete(1), box(shape=(2, 2)))), None, ValueError, "action 0 must be a 1-D Box"),
        (spaces.Tuple((spaces.Discrete(1), box(0, 5, dtype=np.int64))), None, ValueError, "floating dtype"),
        (spaces.OneOf((box(), box(-np.inf, 0.0))), None, ValueError, "action 1 must have finite bounds"),
        (spaces.OneOf((box(shape=(0,)), box(shape=(0,)))), None, ValueError, "no action has parameters"),
        (spaces.OneOf((box(), box(1.0, 1.0))), None, ValueError, "action 1 needs low < high"),
        (spaces.OneOf((box(),)), box(-np.inf, np.inf, (3,)), ValueError, "observation space must have finite bounds"),
        (spaces.OneOf((box(),)), box(shape=(2, 3)), ValueError, "observation space must be a 1-D Box"),
        (spaces.OneOf((box(),)), spaces.Dict({"x": box()}), TypeError, "observation space must be a .*Box, got Dict"),
        (spaces.OneOf((box(),)), box(-3e38, 3e38, (2,)), ValueError, "cannot be scaled.*state bound 0 is invalid"),
    ],
)
def test_environments_the_deep_agents_cannot_train_on_are_explained(action_space, observation_space, error, message):
    env = Spaces(action_space, observation_space)
    with pytest.raises(error, match=message):
        pamdp.MPDQN(env)


def test_the_other_choices_an_environment_of_your_own_refuses(tmp_path):
    with pytest.raises(TypeError, match="the deep agents PDQN, MPDQN, SPDQN and PADDPG also train on one"):
        pamdp.QPAMDP(Reach())
    with pytest.raises(ValueError, match="is a linear preset; only the deep agents"):
        pamdp.MPDQN(Reach(), preset="platform-qpamdp-mpdqn")
    own, port = tmp_path / "own.json", tmp_path / "port.json"
    pamdp.PDQN(Reach()).save(own)
    pamdp.PDQN("pamdp/Platform-v0").save(port)
    with pytest.raises(ValueError, match="an environment of your own: load it with the environment"):
        pamdp.load_agent(own)
    with pytest.raises(ValueError, match=r"one of pamdp's own environments.*load it without env"):
        pamdp.PDQN.load(port, env=Reach())
    with pytest.raises(TypeError, match="load agents of pamdp's environments without env"):
        pamdp.PDQN.load(port, env=make("pamdp/Platform-v0"))
    wider = Spaces(Reach().action_space, box(-2.0, 2.0, (2,)))
    with pytest.raises(ValueError, match="an environment with other spaces"):
        pamdp.PDQN.load(own, env=wider)
    with pytest.raises(ValueError, match="pdqn agent, but SPDQN loads spdqn"):
        pamdp.SPDQN.load(own, env=Reach())
    assert pamdp.PDQN.load(own, env=Reach(), seed=9).seed == 9


class Jump(Reach):
    """`Reach` whose action 1 has no parameter: it moves left by 0.3."""

    def __init__(self):
        super().__init__("oneof")
        self.action_space = spaces.OneOf((box(), box(shape=(0,))))

    def step(self, action):
        assert self.action_space.contains(action), action
        k, params = int(action[0]), action[1]
        self.x = float(np.clip(self.x + (float(params[0]) if k == 0 else -0.3), -1.0, 1.0))
        self.t += 1
        distance = abs(self.x - self.g)
        return self._obs(), 1.0 if distance < 0.1 else -distance, distance < 0.1, self.t >= 10, {}


@pytest.mark.parametrize("cls", DEEP)
def test_an_action_without_parameters_is_an_action_too(cls):
    env = Jump()
    agent = cls(env, seed=1).learn(60 if cls is pamdp.PADDPG else 150)  # warm-ups of 128 and 500 decisions
    algorithm = agent.preset["algorithm"]
    warm_up = max(algorithm["batch_size"], algorithm["initial_memory_threshold"])
    assert agent.core.param_dims == [1, 0] and agent.history["decisions"].sum() > warm_up, "the networks learned"
    obs, _ = env.reset(seed=2)
    for _ in range(10):
        action, _ = agent.predict(obs)
        obs, _, terminated, truncated, _ = env.step(action)  # Jump checks that its space contains the action
        if terminated or truncated:
            obs, _ = env.reset()
    (_, params), _ = agent.predict(np.stack([obs, obs]))
    assert params.shape == (2, 1)


def test_ctrl_c_interrupts_training_on_an_environment_of_your_own(sigint_after):
    agent = pamdp.MPDQN(Reach())
    sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        agent.learn(1_000_000)  # ~20 min uninterrupted
    assert 0 < agent.trained_episodes < 1_000_000
    assert agent.learn(3).trained_episodes > 3, "the agent goes on after the interruption"
