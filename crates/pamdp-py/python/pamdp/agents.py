"""The paper's learners with a stable-baselines3-style interface, trained by the Rust core.

::

    import gymnasium as gym
    import pamdp

    agent = pamdp.QPAMDP("pamdp/Goal-orig-v0", seed=1)
    agent.learn(20_000)                     # returns the agent; agent.history: one row per episode
    env = gym.make("pamdp/Goal-orig-v0")
    obs, _ = env.reset(seed=0)
    action, _ = agent.predict(obs)          # the greedy (index, params)
    obs, reward, terminated, truncated, info = env.step(action)
    agent.save("goal-agent.json")
    agent = pamdp.load_agent("goal-agent.json")

Every agent is a built-in preset of ``pamdp presets`` (the environment, features, policies
and hyper-parameters of one algorithm), chosen from the environment and the class or named
with ``preset=``, adjusted by keyword arguments: nested dicts of preset fields, e.g.
``QPAMDP("pamdp/Goal-orig-v0", algorithm={"sarsa": {"lambda": 0.5}})``.

An agent trains on its own environment inside the core, seeded as ``pamdp train --seed``
seeds a run: ``QPAMDP(preset=p, seed=s).learn(n)`` runs the episodes of
``pamdp train --preset p --seed s --episodes n``, and ``learn(a)`` then
``learn(b, reset_num_timesteps=False)`` runs those of ``learn(a + b)``. One of pamdp's
environments passed to the constructor only selects the preset; it is not stepped. Which preset
serves a class on an environment is the Rust core's to say (``pamdp._core.CoreAgent.preset_for``).
The deep agents (:class:`DeepAgent`: :class:`PDQN`, :class:`MPDQN`, :class:`SPDQN`,
:class:`PADDPG`) also train on a Gymnasium environment of your own, which they step
(:mod:`pamdp.custom`).

Differences from stable-baselines3: ``learn`` counts episodes, not time steps (and its
``reset_num_timesteps`` restarts the algorithm's schedule and episode count on the current
weights); a callback is a plain callable ``callback(record) -> bool | None``; the training record
of the last call is kept as :attr:`BaseAgent.history`; ``load`` continues the saved streams
unless given a seed.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np

from pamdp import _core
from pamdp.custom import EnvBridge, is_own_env, param_spaces
from pamdp.envs import ENV_VARIANTS, DomainName, VariantName
from pamdp.seeds import as_integer, check_seed

DEFAULT_ENV = "pamdp/Platform-v0"
"""The environment an agent is for when neither ``env`` nor ``preset`` is given."""

Record = dict[str, np.ndarray]
"""A training record: the columns ``episode``, ``phase``, ``return``, ``success``,
``decisions``, ``frames``, one row per training episode."""

Callback = Callable[[dict[str, Any]], "bool | None"]
"""Called after every training episode with that episode's row of the record (Python
scalars); returning ``False`` stops training."""

AgentT = TypeVar("AgentT", bound="BaseAgent")

EnvKey = tuple[DomainName, VariantName, int | None]
"""An environment as the presets tell them apart: its domain, variant and number of actuators
(Hard Move's, ``None`` for the other domains)."""

AnyCore = _core.CoreAgent | _core.CoreEnvAgent
"""The Rust agent: a session on one of pamdp's domains, or a deep agent on an environment of
the user's own."""


class BaseAgent:
    """An agent of one of the paper's algorithms over a :class:`pamdp._core.CoreAgent`.

    Use the subclasses :class:`QPAMDP`, :class:`DirectEnac` and :class:`FixedSarsa` (the
    linear learners) and :class:`PDQN`, :class:`MPDQN`, :class:`SPDQN` and :class:`PADDPG` (the
    deep ones, :class:`DeepAgent`).
    """

    ALGORITHM: ClassVar[str]
    """The serde tag of the presets this class runs (``pamdp presets``' ``algorithm.kind``)."""

    history: Record | None
    """The record of the last :meth:`learn` call (``None`` before the first)."""

    _bridge: EnvBridge | None = None
    """How a deep agent steps the environment of the user's own it trains on (``None`` on
    pamdp's domains)."""

    def __init__(
        self,
        env: Any = None,
        *,
        preset: str | None = None,
        seed: int = 0,
        **overrides: Any,
    ) -> None:
        """An untrained agent for ``env`` (a registered id or an environment made from one; Hard
        Move's preset follows the number of actuators of an environment made with ``n_actuators``).

        ``env=None`` means the preset's environment if ``preset`` is given, else
        :data:`DEFAULT_ENV`. ``preset`` names any built-in preset of this class's algorithm;
        without it the preset follows from the environment. ``overrides`` are preset fields
        (nested dicts) merged into the preset. ``seed`` seeds training and sampled predictions.
        """
        wanted = None if env is None else env_key(env)
        name = preset if preset is not None else self._default_preset(wanted or env_key(DEFAULT_ENV))
        self._init_core(_core.CoreAgent(name, check_seed(seed), _overrides_json(overrides)), wanted)

    def _default_preset(self, env: EnvKey, schedule: str | None = None) -> str:
        """The built-in preset of this class for ``env`` (Hard Move's: for its number of actuators)."""
        domain, variant, n_actuators = env
        return _core.CoreAgent.preset_for(self.ALGORITHM, domain, variant, schedule, n_actuators)

    def _init_core(self, core: AnyCore, wanted: EnvKey | None) -> None:
        if core.algorithm != self.ALGORITHM:
            raise ValueError(
                f"preset {core.preset_name!r} runs the {core.algorithm} algorithm, but {type(self).__name__} runs "
                f"{self.ALGORITHM}; use {_class_for(core.algorithm).__name__} or another preset"
            )
        if wanted is not None and isinstance(core, _core.CoreAgent) and wanted != _core_key(core):
            raise ValueError(
                f"preset {core.preset_name!r} is for {_describe(_core_key(core))}, not {_describe(wanted)}"
            )
        self._core = core
        self.history = None

    def learn(
        self: AgentT,
        total_episodes: int,
        callback: Callback | None = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> AgentT:
        """Trains ``total_episodes`` training episodes and returns the agent.

        With ``reset_num_timesteps`` (the default, as in stable-baselines3) a new run starts on the
        current weights: the algorithm's schedule (Q-PAMDP: the initial Sarsa episodes, then the
        cycles), its temperatures and decaying step sizes, and the episode count start again.
        With ``reset_num_timesteps=False`` the current run goes on: ``learn(a)`` then
        ``learn(b, reset_num_timesteps=False)`` trains exactly as ``learn(a + b)``. Either way the
        environment and random streams continue. The gym-port presets may run a few episodes past
        the budget to finish an eNAC batch, as MP-DQN does.

        :attr:`history` holds the episodes' record afterwards (columns ``episode`` — counted
        within the run —, ``phase`` — a numpy array of str: ``init``, ``enac``, ``relearn`` or
        ``fixed-sarsa`` —, ``return``, ``success``, ``decisions``, ``frames``). ``callback(row)``
        runs after every episode; returning ``False`` stops training there, and an exception it
        raises stops training and propagates from here (the episodes already run stay learned).
        The agent is busy while it trains: a callback that uses it (``predict``, ``save``, a
        property) gets ``RuntimeError``, so monitor training through the rows. ``progress_bar``
        shows a progress line on standard error. Ctrl-C interrupts training with
        ``KeyboardInterrupt``.
        """
        episodes = _check_count("total_episodes", total_episodes)
        self.history = self._core.learn(episodes, callback, bool(reset_num_timesteps), bool(progress_bar))
        return self

    def evaluate(self, episodes: int = 100) -> dict[str, Any]:
        """``episodes`` episodes of the greedy policy on the agent's own evaluation environment
        (seeded apart from training; its stream goes on): ``episodes``, ``mean_return``,
        ``success_rate`` and ``mean_decisions``."""
        return self._core.evaluate(_check_count("episodes", episodes))

    def predict(self, observation: Any, deterministic: bool = True) -> tuple[tuple[Any, np.ndarray], None]:
        """The action for ``observation`` and, as stable-baselines3's second value, ``None``.

        For one observation ``(obs_dim,)`` the action is ``(index, params)`` with ``params`` a
        float64 array of that action's parameters, which every pamdp environment's ``step``
        accepts in both action formats; for a batch ``(n, obs_dim)`` it is
        ``(indices (n,), params (n, max_param_dim))`` with each row's parameters zero-padded.
        ``deterministic`` gives the paper's greedy action (τ = 0, mean parameters), otherwise
        it is sampled from the policy (τ = 1) with the agent's own sampling stream.
        Observations of the wrong length or with NaN or infinite values raise ``ValueError``.
        """
        return self._core.predict(observation, bool(deterministic)), None

    def render_episode(
        self,
        out_dir: str | os.PathLike[str],
        *,
        seed: int = 0,
        deterministic: bool = True,
        size: tuple[int, int] | None = None,
    ) -> dict[str, Any]:
        """Draws one episode of the agent into ``out_dir``, as ``pamdp render --agent`` does.

        The episode runs on the agent's own environment (its preset's domain and variant) with
        live noise seeded by ``seed``, greedy if ``deterministic`` else sampled at τ = 1. Writes
        ``episode.png`` and ``episode.svg`` (the whole episode's paths, decisions marked),
        ``episode.gif`` (every simulator frame, captioned) and ``trajectory.csv`` (the state of
        every frame); ``size`` is the GIF's ``(width, height)`` (the stills are twice as large).
        Returns the four paths (keys ``png``, ``svg``, ``gif``, ``csv``) and the episode's
        ``decisions``, ``frames``, ``outcome`` and ``return``. Only pamdp's own domains are drawn:
        an agent of an environment of your own raises ``NotImplementedError``.
        """
        if not isinstance(self._core, _core.CoreAgent):
            raise NotImplementedError("render_episode draws pamdp's own domains only, not an environment of your own")
        return self._core.render_episode(os.fspath(out_dir), check_seed(seed), bool(deterministic), _check_size(size))

    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the agent file (JSON: the preset, the learner's complete state — weights, step
        sizes, the position in its schedule, its generator — and the streams), from which
        :meth:`load` goes on exactly; its directory is created if need be, as stable-baselines3
        does. The file is written whole or not at all (a temporary file renamed over it)."""
        self._core.save(os.fspath(path))

    @classmethod
    def load(cls: type[AgentT], path: str | os.PathLike[str], seed: int | None = None) -> AgentT:
        """The agent saved in ``path``, exactly as it was saved (``learn(…,
        reset_num_timesteps=False)`` then goes on as if it had never stopped), or, with ``seed``,
        with every stream started again from ``seed``.

        A missing file raises ``FileNotFoundError``, a file that is no usable agent file
        :class:`pamdp.AgentFileError`, an agent of another algorithm ``ValueError``.
        """
        return cls._load(path, seed, None)

    @classmethod
    def _load(cls: type[AgentT], path: str | os.PathLike[str], seed: int | None, env: Any) -> AgentT:
        core, bridge = _load_core(path, seed, env)
        if core.algorithm != getattr(cls, "ALGORITHM", core.algorithm):
            raise ValueError(
                f"{os.fspath(path)} holds a {core.algorithm} agent, but {cls.__name__} loads {cls.ALGORITHM} "
                f"agents; use {_class_for(core.algorithm).__name__}.load or pamdp.load_agent"
            )
        return cls._load_into(core, bridge)

    @classmethod
    def _from_core(cls: type[AgentT], core: AnyCore) -> AgentT:
        agent = cls.__new__(cls)
        agent._init_core(core, None)
        return agent

    @classmethod
    def _load_into(cls: type[AgentT], core: AnyCore, bridge: EnvBridge | None) -> AgentT:
        agent = cls._from_core(core)
        agent._bridge = bridge
        return agent

    @property
    def core(self) -> AnyCore:
        """The Rust agent (:class:`pamdp._core.CoreEnvAgent` for an environment of your own)."""
        return self._core

    @property
    def preset(self) -> dict[str, Any]:
        """The complete preset, overrides included (a fresh dict on every access)."""
        preset: dict[str, Any] = json.loads(self._core.preset_json)
        return preset

    @property
    def preset_name(self) -> str:
        """The built-in preset's name."""
        return self._core.preset_name

    @property
    def env_id(self) -> str:
        """The registered environment id of the preset's domain and variant (Hard Move's number of
        actuators is ``core.n_actuators``; for an agent of an environment of your own: the
        environment's ``spec.id``, or its class's qualified name if it has no spec)."""
        if isinstance(self._core, _core.CoreAgent):
            return _env_id(self._core.domain, self._core.variant)
        return _own_env_id(None if self._bridge is None else self._bridge.env)

    @property
    def seed(self) -> int:
        """The seed of the agent's streams."""
        return self._core.seed

    @property
    def trained_episodes(self) -> int:
        """The training episodes that produced the weights, over every :meth:`learn` call."""
        return self._core.trained_episodes

    @property
    def num_timesteps(self) -> int:
        """The training episodes of the current run (stable-baselines3's counter, in episodes)."""
        return self._core.episodes

    @property
    def weights(self) -> dict[str, np.ndarray]:
        """Copies of the learned weights by name."""
        return self._core.weights

    @property
    def omega(self) -> np.ndarray:
        """A copy of ω, shape ``(num_actions, num_features)``."""
        return self._core.weights["omega"]

    @property
    def theta(self) -> list[np.ndarray]:
        """A copy of θ: one 1-D array per discrete action (the agent file's layout)."""
        weights = self._core.weights
        return [weights[f"theta[{a}]"] for a in range(self._core.num_actions)]

    def __repr__(self) -> str:
        """Class, preset and trained episodes."""
        return f"{type(self).__name__}(preset={self.preset_name!r}, trained_episodes={self.trained_episodes})"


class QPAMDP(BaseAgent):
    """Q-PAMDP(k): Sarsa(λ) on the discrete actions and eNAC on their parameters, alternating.

    ``k`` picks the schedule on the original variants: ``1`` (the default: one eNAC update,
    then a few Sarsa episodes, per cycle) or ``math.inf`` / ``"inf"`` (eNAC updates until
    convergence, as the paper's code approximates it). On the gym ports the only preset is
    MP-DQN's (``{domain}-qpamdp-mpdqn``), a Q-PAMDP(∞) schedule.
    """

    ALGORITHM = "qpamdp"

    def __init__(
        self,
        env: Any = None,
        *,
        k: int | float | str | None = None,
        preset: str | None = None,
        seed: int = 0,
        **overrides: Any,
    ) -> None:
        """See :class:`BaseAgent`; ``k`` (``1`` or ``math.inf``) cannot be given with ``preset``."""
        if k is not None and preset is not None:
            raise ValueError("give k or preset, not both: a preset fixes its schedule")
        self._k = _qpamdp_k(k)
        super().__init__(env, preset=preset, seed=seed, **overrides)

    def _default_preset(self, env: EnvKey, schedule: str | None = None) -> str:
        return super()._default_preset(env, self._k)


class DirectEnac(BaseAgent):
    """Direct eNAC policy search over the discrete and the parameter weights together.

    Its presets are for the original variants only (``pamdp/Goal-orig-v0``,
    ``pamdp/Platform-orig-v0``).
    """

    ALGORITHM = "direct-enac"


EnacDirect = DirectEnac
"""The earlier name of :class:`DirectEnac`; it keeps working."""


class FixedSarsa(BaseAgent):
    """Sarsa(λ) over the discrete actions with the parameter policy fixed at its start θ0.

    Its presets are for the original variants only (``pamdp/Goal-orig-v0``,
    ``pamdp/Platform-orig-v0``).
    """

    ALGORITHM = "fixed-sarsa"


OWN_ENV_PRESET_DOMAIN: DomainName = "platform"
"""Whose hyper-parameters a deep agent of an environment of your own uses by default: the
algorithm's Platform preset (``platform-mpdqn`` etc.)."""


class DeepAgent(BaseAgent):
    """A deep agent as cycraig/MP-DQN runs it (``docs/deep.md``): the base of :class:`PDQN`,
    :class:`MPDQN`, :class:`SPDQN` and :class:`PADDPG`.

    On pamdp's gym ports (``pamdp/Platform-v0``, ``pamdp/Goal-v0``) and on the later domains
    (``pamdp/Moving-v0``, ``pamdp/Sliding-v0``, ``pamdp/HardGoal-v0``, ``pamdp/CatchPoint-v0``,
    ``pamdp/HardMove-v0``) the agent is the built-in ``{domain}-{algorithm}`` preset
    (``hard-move{n}-{algorithm}`` for Hard Move with ``n`` actuators, from an environment made with
    ``n_actuators=n``; only P-DQN and PA-DDPG have presets beyond 4 actuators) and trains on its
    own environment inside the core, as the other agents do; on the gym ports it sees the
    reference's scaled observations and acts with scaled parameters, the scaling being part of the
    agent (a plain ``gym.make`` environment steps with its actions). The original variants have no
    deep presets.

    ``env`` may also be any Gymnasium environment of your own with a parameterized action
    space (:mod:`pamdp.custom`: ``Tuple(Discrete(K), Tuple(Box_0, …, Box_{K-1}))``,
    ``Tuple(Discrete(K), Box_0, …)`` or ``OneOf((Box_0, …))``) and a 1-D ``Box`` observation
    space, all bounds finite. The agent then trains on that very environment, stepped through
    Python: observations are scaled onto ``[-1, 1]`` by the declared bounds and parameters mapped
    from ``[-1, 1]`` onto each action's box (clipped into it before ``step``), as the reference's
    wrappers do for Platform and Goal. Its hyper-parameters are the algorithm's Platform preset's
    (``platform-mpdqn`` etc.; ``preset=`` names another, e.g. ``"goal-mpdqn"``, and keyword
    overrides apply as usual); its ``env`` field is not used. The first reset is seeded from
    ``seed``; later resets continue the environment's stream. :meth:`evaluate` runs greedy
    episodes on the same environment (``success_rate`` counts episodes whose last ``info`` has
    a true ``is_success``). The environment must end its episodes (``terminated`` or
    ``truncated``; ``gym.make`` adds the registered time limit). An exception the environment
    raises stops :meth:`learn` or :meth:`evaluate` and propagates (the episodes already run
    stay learned). :meth:`save` works as for any agent; :meth:`load` then needs the environment,
    ``load(path, env=env)``. :meth:`render_episode` draws pamdp's own domains only.
    """

    def __init__(
        self,
        env: Any = None,
        *,
        preset: str | None = None,
        seed: int = 0,
        **overrides: Any,
    ) -> None:
        """See :class:`BaseAgent` and the class's description (``env`` may be an environment of
        your own)."""
        if not is_own_env(env):
            super().__init__(env, preset=preset, seed=seed, **overrides)
            return
        spaces = param_spaces(env)
        name = preset if preset is not None else self._default_preset((OWN_ENV_PRESET_DOMAIN, "gym-port", None))
        bridge = EnvBridge(env, spaces)
        core = _core.CoreEnvAgent(
            bridge,
            name,
            spaces.observation_bounds,
            spaces.param_bounds,
            bridge.max_episode_steps,
            check_seed(seed),
            _overrides_json(overrides),
        )
        self._init_core(core, None)
        self._bridge = bridge

    @property
    def env(self) -> Any:
        """The environment of your own the agent trains on (``None`` on pamdp's domains, whose
        environments live inside the core)."""
        return None if self._bridge is None else self._bridge.env

    def predict(self, observation: Any, deterministic: bool = True) -> tuple[Any, None]:
        """As :meth:`BaseAgent.predict`; on an environment of your own, the action for one
        observation is in that environment's format (``(index, (x_0, …, x_{K-1}))``, ``(index,
        x_0, …, x_{K-1})`` or ``(index, x_index)``, the other actions' slots zeros clipped into
        their boxes, the parameters clipped into the box and of its dtype), so that
        ``env.step(action)`` takes it; a batch gives ``(indices, params)`` as on pamdp's
        environments (unclipped)."""
        action, state = super().predict(observation, deterministic)
        if self._bridge is None or np.ndim(observation) != 1:
            return action, state
        index, params = action
        return self._bridge.env_action(int(index), params), state

    @classmethod
    def load(cls: type[AgentT], path: str | os.PathLike[str], seed: int | None = None, env: Any = None) -> AgentT:
        """As :meth:`BaseAgent.load`; an agent of an environment of your own needs ``env``, an
        environment with the spaces it was saved with. The file holds no environment stream: the
        agent goes on with ``env`` wherever that environment stands (the same environment object
        continues exactly), or, with ``seed``, reseeds it at its next reset."""
        return cls._load(path, seed, env)

    @property
    def omega(self) -> np.ndarray:
        """Linear agents only: a deep agent's weights are :attr:`weights`."""
        raise AttributeError(f"{type(self).__name__} has no omega: its networks' weights are in .weights")

    @property
    def theta(self) -> list[np.ndarray]:
        """Linear agents only: a deep agent's weights are :attr:`weights`."""
        raise AttributeError(f"{type(self).__name__} has no theta: its networks' weights are in .weights")


class PDQN(DeepAgent):
    """P-DQN (Xiong et al. 2018): a Q-network over the state and all actions' parameters, and a
    parameter network proposing them (``docs/deep.md`` §4.2)."""

    ALGORITHM = "pdqn"


class MPDQN(DeepAgent):
    """MP-DQN (Bester, James & Konidaris 2019): P-DQN whose Q-network runs one pass per action,
    each seeing only that action's parameters (``docs/deep.md`` §4.3)."""

    ALGORITHM = "mpdqn"


class SPDQN(DeepAgent):
    """SP-DQN (Bester, James & Konidaris 2019): P-DQN with one Q-network per action
    (``docs/deep.md`` §4.4)."""

    ALGORITHM = "spdqn"


class PADDPG(DeepAgent):
    """PA-DDPG (Hausknecht & Stone 2016): DDPG whose actor outputs action scores and all
    parameters (``docs/deep.md`` §4.6, §6).

    The reference stores every transition as non-terminal (``docs/deep.md`` §6.2), and so do the
    default presets ``{domain}-paddpg``; ``fixed_terminals=True`` picks the corrected
    ``{domain}-paddpg-fixed``, which stores each transition's end as the P-DQN agents do.
    """

    ALGORITHM = "paddpg"

    def __init__(
        self,
        env: Any = None,
        *,
        fixed_terminals: bool | None = None,
        preset: str | None = None,
        seed: int = 0,
        **overrides: Any,
    ) -> None:
        """See :class:`DeepAgent`; ``fixed_terminals`` cannot be given with ``preset``."""
        if fixed_terminals is not None and preset is not None:
            raise ValueError("give fixed_terminals or preset, not both: a preset fixes how it stores terminals")
        if fixed_terminals is not None and not isinstance(fixed_terminals, (bool, np.bool_)):
            raise TypeError(f"fixed_terminals must be True or False, got {fixed_terminals!r}")
        self._schedule = "fixed" if fixed_terminals else None
        super().__init__(env, preset=preset, seed=seed, **overrides)

    def _default_preset(self, env: EnvKey, schedule: str | None = None) -> str:
        return super()._default_preset(env, self._schedule)


AGENT_CLASSES: tuple[type[BaseAgent], ...] = (QPAMDP, DirectEnac, FixedSarsa, PDQN, MPDQN, SPDQN, PADDPG)
"""The agent classes, one per algorithm."""


def presets() -> list[dict[str, Any]]:
    """Every built-in preset, as ``pamdp presets`` lists them: one dict each with ``name``,
    ``description``, ``family``, ``algorithm``, ``env_id``, ``n_actuators`` (the number of
    actuators of a Hard Move preset, to give ``gymnasium.make(env_id, n_actuators=…)``; ``None``
    for the other domains), ``episodes`` (its default budget) and ``min_episodes`` (the shortest
    run that reaches the algorithm's first update); the agent class of a preset is the one whose
    ``ALGORITHM`` is its ``algorithm``."""
    return [
        {**{k: v for k, v in p.items() if k not in ("domain", "variant")}, "env_id": _env_id(p["domain"], p["variant"])}
        for p in _core.presets()
    ]


def load_agent(path: str | os.PathLike[str], seed: int | None = None, env: Any = None) -> BaseAgent:
    """The agent saved in ``path`` as an instance of its algorithm's class (see
    :meth:`BaseAgent.load`; an agent of an environment of your own needs that environment,
    ``env``, see :meth:`DeepAgent.load`)."""
    core, bridge = _load_core(path, seed, env)
    return _class_for(core.algorithm)._load_into(core, bridge)


def _load_core(path: str | os.PathLike[str], seed: int | None, env: Any) -> tuple[AnyCore, EnvBridge | None]:
    """The Rust agent saved in ``path`` (with ``env`` for one of an environment of your own) and
    the bridge to that environment."""
    seed = None if seed is None else check_seed(seed)
    if env is None:
        return _core.CoreAgent.load(os.fspath(path), seed), None
    if not is_own_env(env):
        raise TypeError(
            "env is for agents of an environment of your own (a gymnasium.Env that is not one of pamdp's); "
            f"got {type(env).__name__}: load agents of pamdp's environments without env"
        )
    spaces = param_spaces(env)
    bridge = EnvBridge(env, spaces)
    core = _core.CoreEnvAgent.load(
        os.fspath(path), bridge, spaces.observation_bounds, spaces.param_bounds, bridge.max_episode_steps, seed
    )
    return core, bridge


def env_key(env: Any) -> EnvKey:
    """The ``(domain, variant, n_actuators)`` of a registered id (with its default number of
    actuators) or of an environment made from one."""
    if isinstance(env, str):
        if env not in ENV_VARIANTS:
            raise ValueError(f"unknown environment {env!r}; the pamdp environments are {', '.join(ENV_VARIANTS)}")
        return _core_key(_core.CoreEnv(*ENV_VARIANTS[env]))
    core = getattr(getattr(env, "unwrapped", env), "core", None)
    if not isinstance(core, _core.CoreEnv):
        own = (
            " (the deep agents PDQN, MPDQN, SPDQN and PADDPG also train on one of your own)" if is_own_env(env) else ""
        )
        raise TypeError(
            f"env must be a pamdp environment id or an environment made from one{own}, got {type(env).__name__}"
        )
    return _core_key(core)


def _core_key(core: _core.CoreEnv | _core.CoreAgent) -> EnvKey:
    """The environment of a core environment or of a core agent's preset."""
    return core.domain, core.variant, core.n_actuators


def _describe(env: EnvKey) -> str:
    """``env``'s registered id, with its number of actuators where it is not the default."""
    domain, variant, n_actuators = env
    env_id = _env_id(domain, variant)
    if n_actuators == _core.CoreEnv(domain, variant).n_actuators:
        return env_id
    return f"{env_id} with n_actuators={n_actuators}"


def _own_env_id(env: Any) -> str:
    """An environment of your own's id: its ``spec.id``, or its class's qualified name."""
    spec = getattr(env, "spec", None)
    if spec is not None and getattr(spec, "id", None):
        return str(spec.id)
    unwrapped = getattr(env, "unwrapped", env)
    return f"{type(unwrapped).__module__}.{type(unwrapped).__qualname__}"


def _env_id(domain: DomainName, variant: VariantName) -> str:
    return next(env_id for env_id, dv in ENV_VARIANTS.items() if dv == (domain, variant))


def _class_for(algorithm: str) -> type[BaseAgent]:
    return next(cls for cls in AGENT_CLASSES if cls.ALGORITHM == algorithm)


def _qpamdp_k(k: Any) -> str | None:
    """``k`` as ``"1"``, ``"inf"`` or ``None`` (the variant's default)."""
    if k is None:
        return None
    if isinstance(k, str) and k.strip().lower() in ("inf", "infinity", "∞"):
        return "inf"
    if isinstance(k, (int, float, np.integer, np.floating)) and not isinstance(k, (bool, np.bool_)):
        if k == 1:
            return "1"
        if k == math.inf:
            return "inf"
    raise ValueError(
        f"k must be 1 or math.inf (Q-PAMDP(1) or Q-PAMDP(∞)), got {k!r}; for other schedules use overrides"
    )


def _check_count(name: str, value: Any, limit: int = 2**64) -> int:
    """``value`` as an ``int`` if it is an integer in ``[0, limit)`` (the core's ``u64`` counts)."""
    count = as_integer(value)
    if count is None:
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    if count < 0:
        raise ValueError(f"{name} must not be negative, got {count}")
    if count >= limit:
        raise ValueError(f"{name} must be below {limit:_}, got {count}")
    return count


def _check_size(size: Any) -> tuple[int, int] | None:
    """``size`` as ``(width, height)`` if it is ``None`` or a pair of integers that fit the core's
    32 bits (the core checks the range it draws)."""
    if size is None:
        return None
    if not isinstance(size, (tuple, list)) or len(size) != 2:
        raise TypeError(f"size must be None or (width, height), got {size!r}")
    width, height = (_check_count(name, v, 2**32) for name, v in zip(("width", "height"), size, strict=True))
    return width, height


def _overrides_json(overrides: dict[str, Any]) -> str | None:
    """The keyword overrides as the JSON object the core merges (numpy scalars as numbers)."""
    return json.dumps(overrides, default=_json_scalar, allow_nan=False) if overrides else None


def _json_scalar(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"override values must be JSON values (numbers, strings, lists, dicts), got {type(value).__name__}")
