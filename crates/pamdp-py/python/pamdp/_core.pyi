"""Type stubs of the Rust extension module ``pamdp._core``."""

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

class Error(Exception):
    """The base class of pamdp's own errors (bad input raises ValueError or TypeError instead)."""

class ResetNeeded(Error):
    """``step`` was called before ``reset`` or after the episode ended."""

class ReplayMismatch(Error):
    """A replayed step consumed a different number of noise draws than were recorded for it."""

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
        self, domain: str, variant: str = "gym-port", num_envs: int = 1, max_episode_steps: int | None = None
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
