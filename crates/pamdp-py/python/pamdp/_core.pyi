"""Type stubs of the Rust extension module ``pamdp._core``."""

import os
from collections.abc import Callable, Sequence
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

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

class CoreEnv:
    """One Goal or Platform environment (no Gymnasium API: see ``pamdp.envs``)."""

    def __init__(self, domain: str, variant: str = "gym-port", seed: int = 0) -> None: ...
    @property
    def domain(self) -> str: ...
    @property
    def variant(self) -> str: ...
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
    def step(
        self, index: int, params: ArrayLike
    ) -> tuple[NDArray[np.float32], float, bool, bool, int, NDArray[np.float64]]:
        """Returns ``(obs, reward, terminated, truncated, frames, executed_params)``; the executed
        parameters are padded with zeros to the longest action's dimension."""
    def state(self) -> list[float]: ...
    def outcome(self) -> tuple[str, bool] | None: ...
    def render(self) -> bytes:
        """RGB bytes, ``height × width × 3``, rows from the top."""

class CoreVecEnv:
    """N copies of one Goal or Platform environment (no Gymnasium API: see ``pamdp.vector``)."""

    def __init__(
        self,
        domain: str,
        variant: str = "gym-port",
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        num_threads: int = 1,
    ) -> None: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def frame_size(self) -> tuple[int, int]: ...
    def reset(self, seeds: list[int | None]) -> NDArray[np.float32]: ...
    def step(
        self, indices: ArrayLike, params: list[ArrayLike]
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
        """Returns ``(obs, rewards, terminated, truncated, frames, executed, was_reset, success, labels)``."""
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

class CoreAgent:
    """One of the paper's learners (no stable-baselines3 API: see ``pamdp.agents``)."""

    def __init__(self, preset: str, seed: int = 0, overrides_json: str | None = None) -> None: ...
    def learn(
        self, episodes: int, callback: Callable[[dict[str, Any]], bool | None] | None = None
    ) -> dict[str, np.ndarray]:
        """Columns ``episode`` (int64), ``phase`` (str), ``return`` (float64), ``success`` (bool),
        ``decisions`` and ``frames`` (int64)."""
    @overload
    def predict(self, obs: Sequence[float], deterministic: bool = True) -> tuple[int, np.ndarray]: ...
    @overload
    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[Any, np.ndarray]:
        """``(index, params)`` for one observation, ``(indices, params)`` for a 2-D batch."""
    def render_episode(
        self, out_dir: str, seed: int = 0, deterministic: bool = True, size: tuple[int, int] | None = None
    ) -> dict[str, Any]:
        """Writes ``episode.png``, ``episode.svg``, ``episode.gif`` and ``trajectory.csv``."""
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @staticmethod
    def load(path: str | os.PathLike[str], seed: int = 0) -> CoreAgent: ...
    @property
    def preset_name(self) -> str: ...
    @property
    def preset_json(self) -> str: ...
    @property
    def algorithm(self) -> str:
        """``"qpamdp"``, ``"direct-enac"`` or ``"fixed-sarsa"``."""
    @property
    def domain(self) -> str: ...
    @property
    def variant(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def trained_episodes(self) -> int: ...
    @property
    def observation_dim(self) -> int: ...
    @property
    def num_actions(self) -> int: ...
    @property
    def param_dims(self) -> list[int]: ...
    @property
    def omega(self) -> np.ndarray:
        """Shape ``(num_actions, num_features)``."""
    @property
    def theta(self) -> list[np.ndarray]:
        """One 1-D array per discrete action."""
