"""A user's own Gymnasium environment as the deep agents train on it (:class:`EnvBridge`).

The deep agents (:class:`pamdp.PDQN`, :class:`pamdp.MPDQN`, :class:`pamdp.SPDQN`,
:class:`pamdp.PADDPG`) train on any :class:`gymnasium.Env` with a parameterized action space,
stepped through Python:

* the action space is ``Tuple(Discrete(K), Tuple(Box_0, …, Box_{K-1}))`` (as gym-platform and
  gym-goal), ``Tuple(Discrete(K), Box_0, …, Box_{K-1})`` (as MP-DQN's flattening wrappers leave
  it) or Gymnasium's ``OneOf((Box_0, …, Box_{K-1}))``: one 1-D ``Box`` of finite bounds per
  discrete action (possibly of shape ``(0,)``, but not all of them), with a floating dtype;
* the observation space is a 1-D ``Box`` of finite bounds.

The agents scale the observations from the declared bounds onto ``[-1, 1]`` and act with
parameters in ``[-1, 1]``, mapped back onto each action's box, as cycraig/MP-DQN's wrappers do
for Platform and Goal (``docs/deep.md`` §1). The chosen action's parameters are clipped into its
box before ``step`` (as the gym ports clip them); in the ``Tuple`` layouts the other actions'
slots hold zeros clipped into their boxes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pamdp import _core

Layout = Literal["nested", "flat", "oneof"]
"""How the environment takes an action ``(k, x_k)``: ``(k, (x_0, …, x_{K-1}))``, ``(k, x_0, …,
x_{K-1})`` or ``(k, x_k)``."""

Bounds = tuple[list[float], list[float]]
"""A box's ``(low, high)`` as lists of floats."""

_ONE_OF: Any = getattr(spaces, "OneOf", None)


def is_own_env(env: Any) -> bool:
    """Whether ``env`` is a Gymnasium environment that is not one of pamdp's own."""
    if not isinstance(env, gym.Env):
        return False
    return not isinstance(getattr(env.unwrapped, "core", None), _core.CoreEnv)


@dataclass(frozen=True)
class ParamSpaces:
    """The spaces of an environment the deep agents can train on."""

    layout: Layout
    """How the environment takes actions."""
    boxes: tuple[spaces.Box, ...]
    """Each discrete action's parameter box."""
    observation: spaces.Box
    """The observation space."""

    @property
    def observation_bounds(self) -> Bounds:
        """The observation space's ``(low, high)``."""
        return _bounds(self.observation)

    @property
    def param_bounds(self) -> list[Bounds]:
        """Each action's parameter ``(low, high)``."""
        return [_bounds(box) for box in self.boxes]


def _bounds(box: spaces.Box) -> Bounds:
    return np.asarray(box.low, np.float64).tolist(), np.asarray(box.high, np.float64).tolist()


def _describe(space: Any) -> str:
    return f"{type(space).__name__} {space}" if isinstance(space, gym.Space) else repr(space)


def _check_box(box: Any, what: str, *, floating: bool) -> spaces.Box:
    """``box`` as a 1-D ``Box`` with finite bounds, or the error saying why it is not one."""
    if not isinstance(box, spaces.Box):
        raise TypeError(f"{what} must be a gymnasium.spaces.Box, got {_describe(box)}")
    if len(box.shape) != 1:
        raise ValueError(f"{what} must be a 1-D Box, got shape {box.shape}")
    if floating and not np.issubdtype(box.dtype, np.floating):
        raise ValueError(f"{what} must have a floating dtype, got {box.dtype}")
    low, high = np.asarray(box.low, np.float64), np.asarray(box.high, np.float64)
    bad = np.flatnonzero(~(np.isfinite(low) & np.isfinite(high)))
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{what} must have finite bounds (the deep agents scale by them), but index {i} is "
            f"[{low[i]}, {high[i]}]; give the Box finite bounds, e.g. through an observation wrapper"
        )
    bad = np.flatnonzero(~(low < high))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{what} needs low < high in every dimension, but index {i} is [{low[i]}, {high[i]}]")
    return box


def _check_discrete(space: Any, count: int) -> None:
    if not isinstance(space, spaces.Discrete):
        raise TypeError(f"the action space's first element must be a Discrete space, got {_describe(space)}")
    if int(space.start) != 0:
        raise ValueError(f"the action space's Discrete must start at 0, got start={space.start}")
    if int(space.n) != count:
        raise ValueError(
            f"the action space's Discrete({space.n}) must have one action per parameter Box, "
            f"but there are {count} Boxes"
        )


def _shape_help() -> str:
    oneof = ", or OneOf((Box_0, ..., Box_{K-1}))" if _ONE_OF is not None else ""
    return f"Tuple(Discrete(K), Tuple(Box_0, ..., Box_{{K-1}})), Tuple(Discrete(K), Box_0, ..., Box_{{K-1}}){oneof}"


def param_spaces(env: Any) -> ParamSpaces:
    """The spaces of ``env`` if the deep agents can train on it; else a ``TypeError`` (a space of
    the wrong kind) or ``ValueError`` (the right kind, but unusable: multi-dimensional, infinite
    bounds, a count that does not match) naming the problem."""
    if not isinstance(env, gym.Env):
        raise TypeError(f"env must be a gymnasium.Env, got {type(env).__name__}")
    action_space = env.action_space
    layout: Layout
    if _ONE_OF is not None and isinstance(action_space, _ONE_OF):
        layout, boxes = "oneof", tuple(action_space.spaces)
    elif isinstance(action_space, spaces.Tuple) and len(action_space.spaces) >= 2:
        first, *rest = action_space.spaces
        if len(rest) == 1 and isinstance(rest[0], spaces.Tuple):
            layout, boxes = "nested", tuple(rest[0].spaces)
        else:
            layout, boxes = "flat", tuple(rest)
        _check_discrete(first, len(boxes))
    else:
        raise TypeError(
            f"the action space must be a parameterized action space, {_shape_help()}, "
            f"one Box per discrete action; got {_describe(action_space)}"
        )
    if not boxes:
        raise ValueError("the action space has no actions")
    checked = tuple(_check_box(box, f"the parameter space of action {k}", floating=True) for k, box in enumerate(boxes))
    if not any(box.shape[0] for box in checked):
        raise ValueError(
            "no action has parameters (every Box has shape (0,)): the deep agents need at least one parameter"
        )
    observation = _check_box(env.observation_space, "the observation space", floating=False)
    return ParamSpaces(layout, checked, observation)


class EnvBridge:
    """Steps a user's environment for the Rust core (``pamdp._core.CoreEnvAgent``): actions
    ``(index, params)`` in, float64 observations out, checked on the way."""

    def __init__(self, env: gym.Env[Any, Any], spaces_: ParamSpaces) -> None:
        self.env = env
        self.spaces = spaces_
        self._dtypes = tuple(box.dtype for box in spaces_.boxes)
        self._pads = tuple(
            np.clip(np.zeros(box.shape, np.float64), box.low, box.high).astype(box.dtype) for box in spaces_.boxes
        )
        self._obs_dim = int(spaces_.observation.shape[0])

    @property
    def max_episode_steps(self) -> int | None:
        """The environment's registered step limit, if it has one."""
        spec = getattr(self.env, "spec", None)
        steps = getattr(spec, "max_episode_steps", None)
        return int(steps) if steps is not None and steps >= 0 else None

    def _observation(self, obs: Any) -> np.ndarray:
        try:
            values = np.ascontiguousarray(obs, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(f"the environment's observation is not a numeric array: {err}") from err
        if values.shape != (self._obs_dim,):
            raise ValueError(
                f"the environment's observation has shape {values.shape}, but its observation space has "
                f"shape ({self._obs_dim},)"
            )
        if not np.isfinite(values).all():
            raise ValueError(f"the environment's observation is not finite: {values.tolist()}")
        return values

    def reset(self, seed: int | None) -> np.ndarray:
        """The first observation of a new episode (``seed`` reseeds the environment)."""
        obs, _ = self.env.reset(seed=seed)
        return self._observation(obs)

    def action(self, index: int, params: np.ndarray) -> Any:
        """The environment's action for action ``index`` with (already clipped) ``params``."""
        chosen = params.astype(self._dtypes[index])
        if self.spaces.layout == "oneof":
            return (index, chosen)
        slots = (*self._pads[:index], chosen, *self._pads[index + 1 :])
        return (index, slots) if self.spaces.layout == "nested" else (index, *slots)

    def env_action(self, index: int, params: Any) -> Any:
        """The environment's action for action ``index`` with ``params`` clipped into its box (what
        ``predict`` gives for one observation)."""
        box = self.spaces.boxes[index]
        return self.action(index, np.clip(np.asarray(params, np.float64), box.low, box.high))

    def step(self, index: int, params: np.ndarray) -> tuple[np.ndarray, float, bool, bool, bool | None]:
        """``(obs, reward, terminated, truncated, success)``; ``success`` is the ``info``'s
        ``is_success`` at the end of an episode (``None`` while it runs or if absent)."""
        obs, reward, terminated, truncated, info = self.env.step(self.action(index, params))
        value = float(reward)
        if not np.isfinite(value):
            raise ValueError(f"the environment's reward is not finite: {value}")
        done = bool(terminated) or bool(truncated)
        success = info.get("is_success") if done and isinstance(info, dict) else None
        return (
            self._observation(obs),
            value,
            bool(terminated),
            bool(truncated),
            None if success is None else bool(success),
        )
