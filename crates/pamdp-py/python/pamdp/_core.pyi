"""Type stubs of the Rust extension module ``pamdp._core``."""

import os
from collections.abc import Callable, Sequence
from typing import Any, Final, final, overload

import numpy as np
from numpy.typing import NDArray
from typing_extensions import Self

from pamdp.envs import DomainName, VariantName

__all__ = [
    "HARD_MOVE_ACTUATORS",
    "VERSION",
    "AgentFileError",
    "CoreAgent",
    "CoreEnv",
    "CoreEnvAgent",
    "CoreVecEnv",
    "DirectoryLock",
    "Error",
    "ReplayMismatch",
    "ResetNeeded",
    "TrainingError",
    "close_experiment",
    "compute_run",
    "open_experiment",
    "open_sweep",
    "presets",
    "resolve_experiment",
    "run_experiment",
    "store_run",
    "write_sweep_report",
]

HARD_MOVE_ACTUATORS: Final[int]
"""Hard Move's default number of actuators."""

VERSION: Final[str]
"""The version of the Rust core (every Ray worker must run the same)."""

class Error(Exception):
    """The base class of pamdp's own errors (bad input raises ValueError or TypeError instead)."""

class ResetNeeded(Error):
    """``step`` was called before ``reset`` or after the episode ended."""

class ReplayMismatch(Error):
    """A replayed step consumed a different number of noise draws than were recorded for it."""

class AgentFileError(Error):
    """An agent file that cannot be used: not a pamdp agent file, corrupted, or written by a newer pamdp."""

class TrainingError(Error):
    """Training could not go on: a non-finite TD error or gradient, a failed eNAC solve, an environment error."""

@final
class CoreEnv:
    """One environment of any domain (no Gymnasium API: see ``pamdp.envs``)."""

    def __new__(
        cls, domain: DomainName, variant: VariantName = "gym-port", seed: int = 0, n_actuators: int | None = None
    ) -> Self:
        """``n_actuators`` is Hard Move's (``None``: the default); any other domain must leave it ``None``."""
    @property
    def domain(self) -> DomainName: ...
    @property
    def variant(self) -> VariantName: ...
    @property
    def n_actuators(self) -> int | None: ...
    @property
    def action_names(self) -> list[str]: ...
    @property
    def param_bounds(self) -> list[tuple[list[float], list[float]]]: ...
    @property
    def observation_bounds(self) -> tuple[list[float], list[float]]: ...
    @property
    def max_episode_steps(self) -> int | None: ...
    @property
    def frame_size(self) -> tuple[int, int]: ...
    def reset(self, seed: int | None = None) -> NDArray[np.float32]: ...
    def reset_to_state(self, state: list[float], noise: list[list[float]] | None = None) -> NDArray[np.float32]: ...
    def step(self, action: Any) -> tuple[NDArray[np.float32], float, bool, bool, int, NDArray[np.float64]]:
        """Carries out ``action``, ``(index, params)`` in the ``Tuple`` or the ``OneOf`` layout.

        Returns ``(obs, reward, terminated, truncated, frames, executed_params)``; the executed
        parameters are padded with zeros to the longest action's dimension."""
    def state(self) -> list[float]: ...
    def outcome(self) -> tuple[str, bool] | None: ...
    def render(self) -> bytes:
        """RGB bytes, ``height × width × 3``, rows from the top."""

@final
class CoreVecEnv:
    """N copies of one environment of any domain (no Gymnasium API: see ``pamdp.vector``)."""

    def __new__(
        cls,
        domain: DomainName,
        variant: VariantName = "gym-port",
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        num_threads: int = 1,
        n_actuators: int | None = None,
    ) -> Self: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def frame_size(self) -> tuple[int, int]: ...
    def reset(self, seeds: list[int | None]) -> NDArray[np.float32]: ...
    def step(
        self, actions: Any
    ) -> tuple[
        NDArray[np.float32],
        NDArray[np.float64],
        NDArray[np.bool_],
        NDArray[np.bool_],
        NDArray[np.int64],
        NDArray[np.float64],
        NDArray[np.bool_],
        NDArray[np.bool_],
        list[str],
    ]:
        """Carries out one action per copy, in any layout of ``pamdp.vector``.

        Returns ``(obs, rewards, terminated, truncated, frames, executed, was_reset, success, labels)``."""
    def render(self, index: int) -> bytes: ...

def run_experiment(
    config: str,
    *,
    from_file: bool,
    out: str | None = None,
    runs: int | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    jobs: int | None = None,
    force: bool = False,
    save_agents: bool = False,
    progress: bool = False,
) -> dict[str, Any]:
    """Runs an experiment config (a TOML path if ``from_file``, else JSON text); see ``pamdp.run_experiment``."""

def resolve_experiment(
    config: str, *, from_file: bool, runs: int | None = None, episodes: int | None = None, seed: int | None = None
) -> dict[str, Any]:
    """Resolves a config (every point of a sweep): ``name``, ``label``, ``sweep`` and ``experiments``."""

def open_experiment(config: str, dir: str, force: bool, save_agents: bool) -> tuple[list[int], DirectoryLock]:
    """Opens a results directory for a resolved config; returns the runs still to compute and the
    directory's lock, to hold until it is closed."""

@final
class DirectoryLock:
    """The lock on a results directory: no other pamdp process writes it while this is held."""

    def release(self) -> None:
        """Releases the lock."""
    def __enter__(self) -> Self: ...
    def __exit__(self, *exception: object) -> None: ...

def compute_run(
    config: str,
    run: int,
    save_agents: bool,
    on_evaluation: Callable[[int, float, float], object] | None = None,
) -> dict[str, Any]:
    """Computes one run with the GIL released: ``files``, ``episodes``, ``seconds`` and ``final``."""

def store_run(dir: str, run: int, files: Sequence[tuple[str, bytes]]) -> None:
    """Stores a run's files (from ``compute_run``) in a results directory, atomically."""

def close_experiment(
    config: str,
    dir: str,
    *,
    seconds: float,
    computed: Sequence[int],
    skipped: Sequence[int],
    stopped: Sequence[tuple[int, int]] = ...,
) -> dict[str, Any]:
    """Writes the summaries and the manifest of a results directory; returns its summary."""

def open_sweep(sweep: str, dir: str, force: bool) -> None:
    """Makes a directory a resolved sweep's (``sweep.json``)."""

def write_sweep_report(sweep: str, dir: str) -> list[str]:
    """Writes a sweep's ``sweep.csv``, ``report.md`` and figures; returns the files written."""

def presets() -> list[dict[str, Any]]:
    """Every built-in preset: ``name``, ``description``, ``family``, ``algorithm``, ``domain``,
    ``variant``, ``n_actuators``, ``episodes``, ``min_episodes``."""

@final
class CoreAgent:
    """A training session of any learner (no stable-baselines3 API: see ``pamdp.agents``)."""

    def __new__(cls, preset: str, seed: int = 0, overrides_json: str | None = None) -> Self: ...
    @staticmethod
    def preset_for(
        algorithm: str,
        domain: DomainName,
        variant: VariantName,
        schedule: str | None = None,
        n_actuators: int | None = None,
    ) -> str:
        """The built-in preset of ``algorithm`` on ``domain`` in ``variant`` with ``n_actuators`` (Hard
        Move's; ``schedule``: ``"1"`` or ``"inf"``, or PA-DDPG's ``"fixed"``)."""
    def learn(
        self,
        episodes: int,
        callback: Callable[[dict[str, Any]], bool | None] | None = None,
        reset: bool = True,
        progress: bool = False,
    ) -> dict[str, np.ndarray]:
        """Columns ``episode`` (int64), ``phase`` (str), ``return`` (float64), ``success`` (bool),
        ``decisions`` and ``frames`` (int64)."""
    @overload
    def predict(self, obs: Sequence[float], deterministic: bool = True) -> tuple[int, np.ndarray]: ...
    @overload
    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[Any, np.ndarray]:
        """``(index, params)`` for one observation, ``(indices, params)`` for a 2-D batch."""
    def evaluate(self, episodes: int) -> dict[str, Any]:
        """``episodes``, ``mean_return``, ``success_rate``, ``mean_decisions`` of greedy episodes."""
    def render_episode(
        self, out_dir: str, seed: int = 0, deterministic: bool = True, size: tuple[int, int] | None = None
    ) -> dict[str, Any]:
        """Writes ``episode.png``, ``episode.svg``, ``episode.gif`` and ``trajectory.csv``."""
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @staticmethod
    def load(path: str | os.PathLike[str], seed: int | None = None) -> CoreAgent: ...
    @property
    def preset_name(self) -> str: ...
    @property
    def preset_json(self) -> str: ...
    @property
    def algorithm(self) -> str:
        """``"qpamdp"``, ``"direct-enac"``, ``"fixed-sarsa"``, ``"pdqn"``, ``"mpdqn"``, ``"spdqn"`` or ``"paddpg"``."""
    @property
    def family(self) -> str:
        """The learner family, e.g. ``"linear"``."""
    @property
    def domain(self) -> DomainName: ...
    @property
    def variant(self) -> VariantName: ...
    @property
    def n_actuators(self) -> int | None: ...
    @property
    def seed(self) -> int: ...
    @property
    def trained_episodes(self) -> int: ...
    @property
    def episodes(self) -> int: ...
    @property
    def observation_dim(self) -> int: ...
    @property
    def num_actions(self) -> int: ...
    @property
    def param_dims(self) -> list[int]: ...
    @property
    def weights(self) -> dict[str, np.ndarray]:
        """Copies of the learned weights by name (linear: ``omega`` and ``theta[a]``)."""

@final
class CoreEnvAgent:
    """A deep agent on a user's own Gymnasium environment (no stable-baselines3 API: see ``pamdp.agents``)."""

    def __new__(
        cls,
        bridge: Any,
        preset: str,
        observation_bounds: tuple[list[float], list[float]],
        param_bounds: list[tuple[list[float], list[float]]],
        max_episode_steps: int | None = None,
        seed: int = 0,
        overrides_json: str | None = None,
    ) -> Self: ...
    def learn(
        self,
        episodes: int,
        callback: Callable[[dict[str, Any]], bool | None] | None = None,
        reset: bool = True,
        progress: bool = False,
    ) -> dict[str, np.ndarray]:
        """As ``CoreAgent.learn``, stepping the environment through ``bridge``."""
    @overload
    def predict(self, obs: Sequence[float], deterministic: bool = True) -> tuple[int, np.ndarray]: ...
    @overload
    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[Any, np.ndarray]:
        """``(index, params)`` for one observation, ``(indices, params)`` for a 2-D batch."""
    def evaluate(self, episodes: int) -> dict[str, Any]:
        """``episodes``, ``mean_return``, ``success_rate``, ``mean_decisions`` of greedy episodes on the environment."""
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @staticmethod
    def load(
        path: str | os.PathLike[str],
        bridge: Any,
        observation_bounds: tuple[list[float], list[float]],
        param_bounds: list[tuple[list[float], list[float]]],
        max_episode_steps: int | None = None,
        seed: int | None = None,
    ) -> CoreEnvAgent: ...
    @property
    def preset_name(self) -> str: ...
    @property
    def preset_json(self) -> str: ...
    @property
    def algorithm(self) -> str:
        """``"pdqn"``, ``"mpdqn"``, ``"spdqn"`` or ``"paddpg"``."""
    @property
    def family(self) -> str:
        """``"deep"``."""
    @property
    def seed(self) -> int: ...
    @property
    def trained_episodes(self) -> int: ...
    @property
    def episodes(self) -> int: ...
    @property
    def observation_dim(self) -> int: ...
    @property
    def num_actions(self) -> int: ...
    @property
    def param_dims(self) -> list[int]: ...
    @property
    def weights(self) -> dict[str, np.ndarray]:
        """Copies of the networks' weights by name (``q0.0.weight``, ``param.0.bias``, …)."""
