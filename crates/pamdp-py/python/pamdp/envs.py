"""Gymnasium environments for the paper's two domains, simulated by the Rust core.

Observations are ``Box(float32)`` vectors; their bounds come from the Rust core (``±inf``
where a value is unbounded):

* Goal (both variants): the 14 raw state values
  ``[px, py, pvx, pvy, pθ, kx, ky, kvx, kvy, kθ, bx, by, bvx, bvy]`` — player, keeper and
  ball position and velocity, player and keeper orientation.
* Platform ``gym-port``: the 9 scaled features of the gym port, each in ``[0, 1]``.
* Platform ``original``: the 4 raw values ``[x, vx, enemy x, enemy dx]``.

Actions are ``(index, parameters)``. With ``action_format="tuple"`` (the default, as
gym-goal and gym-platform) the action space is
``Tuple(Discrete(k), Tuple(Box_0, …, Box_{k-1}))`` and only the chosen action's box is read;
with ``"oneof"`` it is ``OneOf((Box_0, …, Box_{k-1}))`` and actions are ``(index, params)``.
``step`` accepts both forms whatever the space (the Rust core reads them). Parameters outside
the box are handled as the variant does (clipped by the gym port); non-finite ones raise
``ValueError``.

``step``'s ``info`` holds ``frames`` (simulator frames the decision ran), ``executed_params``
(the parameters as executed, padded with zeros to the longest action's dimension so that
Gymnasium's vector environments can stack them) and, once the episode ends, ``outcome`` and
``is_success``.
"""

from __future__ import annotations

from typing import Any, Literal, SupportsFloat, get_args

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pamdp import _core
from pamdp.seeds import check_seed, draw_seed

DomainName = Literal["goal", "platform"]
"""A domain: Robot Soccer Goal or Platform."""

VariantName = Literal["gym-port", "original"]
"""A variant: the gym ports (gym-goal, gym-platform, as MP-DQN uses them) or the paper author's code."""

ActionFormat = Literal["tuple", "oneof"]
"""An action format: Gymnasium's ``Tuple`` space (as gym-goal and gym-platform) or ``OneOf``."""

ACTION_FORMATS: tuple[ActionFormat, ...] = get_args(ActionFormat)
"""The accepted values of ``action_format``."""

ENV_VARIANTS: dict[str, tuple[DomainName, VariantName]] = {
    "pamdp/Goal-v0": ("goal", "gym-port"),
    "pamdp/Platform-v0": ("platform", "gym-port"),
    "pamdp/Goal-orig-v0": ("goal", "original"),
    "pamdp/Platform-orig-v0": ("platform", "original"),
}
"""The registered environment ids with their domain and variant."""


class PamdpEnv(gym.Env):
    """A parameterized-action environment backed by :class:`pamdp._core.CoreEnv`."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        domain: DomainName,
        variant: VariantName = "gym-port",
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
    ) -> None:
        if action_format not in ACTION_FORMATS:
            raise ValueError(f"action_format must be one of {ACTION_FORMATS}, got {action_format!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.core = _core.CoreEnv(domain, variant)
        self.action_format = action_format
        self.render_mode = render_mode
        self._boxes = tuple(
            spaces.Box(np.asarray(low, np.float32), np.asarray(high, np.float32), dtype=np.float32)
            for low, high in self.core.param_bounds
        )
        low, high = self.core.observation_bounds
        self.observation_space = spaces.Box(np.asarray(low, np.float32), np.asarray(high, np.float32), dtype=np.float32)
        self.action_space = self._make_action_space()
        self._seeded = False

    @property
    def action_names(self) -> list[str]:
        """The discrete actions' names, in index order."""
        return self.core.action_names

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode; ``seed`` reseeds the simulator, ``None`` continues its stream.

        ``options`` is accepted for the Gymnasium API and must be ``None`` or empty.
        """
        if seed is not None:
            seed = check_seed(seed)
        super().reset(seed=seed)
        if options:
            raise ValueError(f"reset takes no options, got {sorted(options)}")
        if seed is None and not self._seeded:
            seed = draw_seed(self.np_random)
        self._seeded = self._seeded or seed is not None
        return self.core.reset(seed), {}

    def reset_to_state(self, state: Any, noise: list[list[float]] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode from the raw simulator ``state`` (the golden files' layout).

        ``noise`` lists the unit draws each step consumes (``docs/domains.md`` §4.1, §4.4); ``None``
        runs the noise-free dynamics. A step whose draws do not fit raises
        :class:`pamdp.ReplayMismatch`. The next :meth:`reset` returns to the seeded stream,
        which the replayed episode does not touch.
        """
        values = np.asarray(state, dtype=np.float64).reshape(-1).tolist()
        return self.core.reset_to_state(values, noise), {}

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Carries out ``(index, parameters)`` in either action format."""
        obs, reward, terminated, truncated, frames, executed = self.core.step(action)
        info: dict[str, Any] = {"frames": frames, "executed_params": executed}
        outcome = self.core.outcome()
        if outcome is not None:
            info["outcome"] = outcome[0]
            info["is_success"] = outcome[1]
        return obs, reward, terminated, truncated, info

    def state(self) -> np.ndarray:
        """The complete raw simulator state (float64)."""
        return np.asarray(self.core.state())

    def render(self) -> np.ndarray | None:
        """The current state as an ``(height, width, 3)`` uint8 image in ``rgb_array`` mode."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; create the env with render_mode='rgb_array'")
            return None
        width, height = self.core.frame_size
        return np.frombuffer(self.core.render(), dtype=np.uint8).reshape(height, width, 3)

    def close(self) -> None:
        """Releases nothing: the simulator holds no outside resources."""

    def _make_action_space(self) -> spaces.Space[Any]:
        if self.action_format == "oneof":
            return spaces.OneOf(self._boxes)
        return spaces.Tuple((spaces.Discrete(len(self._boxes)), spaces.Tuple(self._boxes)))


class GoalEnv(PamdpEnv):
    """Robot Soccer Goal: kick-to ``(x, y)``, shoot-goal-left ``(h)``, shoot-goal-right ``(h)``."""

    def __init__(
        self, variant: VariantName = "gym-port", action_format: ActionFormat = "tuple", render_mode: str | None = None
    ):
        super().__init__("goal", variant, action_format, render_mode)


class PlatformEnv(PamdpEnv):
    """Platform: run ``(power)``, hop ``(dx)``, leap ``(dx)``."""

    def __init__(
        self, variant: VariantName = "gym-port", action_format: ActionFormat = "tuple", render_mode: str | None = None
    ):
        super().__init__("platform", variant, action_format, render_mode)
