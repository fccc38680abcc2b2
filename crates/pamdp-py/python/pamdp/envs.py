"""Gymnasium environments for the paper's two domains and the later literature's five,
simulated by the Rust core.

Observations are ``Box(float32)`` vectors; their bounds come from the Rust core (``±inf``
where a value is unbounded):

* Goal (both variants): the 14 raw state values
  ``[px, py, pvx, pvy, pθ, kx, ky, kvx, kvy, kθ, bx, by, bvx, bvy]`` — player, keeper and
  ball position and velocity, player and keeper orientation.
* Platform ``gym-port``: the 9 scaled features of the gym port, each in ``[0, 1]``.
* Platform ``original``: the 4 raw values ``[x, vx, enemy x, enemy dx]``.
* Moving and Sliding (gym-hybrid's ``Moving-v0``, ``Sliding-v0``): the 10 values
  ``[x, y, speed, cos θ, sin θ, target x, target y, d, flag, step/200]`` — the agent on the field
  ``[-1, 1]²``, its heading θ, the target circle's centre, the distance d to it and a flag that is
  1 within the target's radius 0.1.
* Hard Goal (HyAR): 17 values, Goal's 14 raw ones, the unit vector from the keeper to the ball and
  the keeper's projection onto the goal line, each scaled by the reference's boxes onto about
  ``[-1, 1]`` (unclipped: only the last three are bounded).
* Catch Point and Hard Move (HyAR's particle world): the 4 values ``[vx, vy, Lx − px, Ly − py]``,
  the agent's velocity and the landmark's offset from it (unbounded).

The later domains have no variants (their cores report the default, ``gym-port``). Hard Move
takes ``n_actuators`` (default :data:`HARD_MOVE_ACTUATORS`; HyAR evaluates 4, 6, 8 and 10, the
core accepts what ``pamdp_domains::EnvSpec::validate`` accepts, 1 to 12), with ``2**n_actuators``
discrete actions; any other domain given ``n_actuators`` raises ``ValueError``.
``docs/hybrid-domains.md`` describes the later domains' dynamics, rewards and endings.

Actions are ``(index, parameters)``. With ``action_format="tuple"`` (the default, as
gym-goal and gym-platform) the action space is
``Tuple(Discrete(k), Tuple(Box_0, …, Box_{k-1}))`` and only the chosen action's box is read;
with ``"oneof"`` it is ``OneOf((Box_0, …, Box_{k-1}))`` and actions are ``(index, params)``.
``step`` accepts both forms whatever the space (the Rust core reads them). Parameters outside
the box are handled as the domain does (the gym ports, Moving and Sliding clip them, Hard Goal
leaves them to Goal's own clip after its scaling, Catch Point and Hard Move use them as given);
non-finite ones raise ``ValueError``. An action without parameters (Moving's
and Sliding's ``break``) has a box of shape ``(0,)``.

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
from pamdp.seeds import as_integer, check_seed, draw_seed

DomainName = Literal["goal", "platform", "moving", "sliding", "hard-goal", "catch-point", "hard-move"]
"""A domain: the paper's Robot Soccer Goal or Platform, or a later one (``docs/hybrid-domains.md``)."""

VariantName = Literal["gym-port", "original"]
"""A variant: the gym ports (gym-goal, gym-platform, as MP-DQN uses them) or the paper author's code.
The later domains have none and report the default, ``gym-port``."""

PAPER_DOMAINS: tuple[DomainName, ...] = ("goal", "platform")
"""The paper's domains, the only ones with variants."""

HARD_MOVE_ACTUATORS: int = _core.HARD_MOVE_ACTUATORS
"""Hard Move's default number of actuators, 4 (HyAR's scripts' default)."""

ActionFormat = Literal["tuple", "oneof"]
"""An action format: Gymnasium's ``Tuple`` space (as gym-goal and gym-platform) or ``OneOf``."""

ACTION_FORMATS: tuple[ActionFormat, ...] = get_args(ActionFormat)
"""The accepted values of ``action_format``."""

ENV_VARIANTS: dict[str, tuple[DomainName, VariantName]] = {
    "pamdp/Goal-v0": ("goal", "gym-port"),
    "pamdp/Platform-v0": ("platform", "gym-port"),
    "pamdp/Goal-orig-v0": ("goal", "original"),
    "pamdp/Platform-orig-v0": ("platform", "original"),
    "pamdp/Moving-v0": ("moving", "gym-port"),
    "pamdp/Sliding-v0": ("sliding", "gym-port"),
    "pamdp/HardGoal-v0": ("hard-goal", "gym-port"),
    "pamdp/CatchPoint-v0": ("catch-point", "gym-port"),
    "pamdp/HardMove-v0": ("hard-move", "gym-port"),
}
"""The registered environment ids with their domain and variant (the later domains' the default,
``gym-port``; ``pamdp/HardMove-v0`` takes ``n_actuators``)."""


def env_class_name(domain: DomainName) -> str:
    """The name of ``domain``'s environment class without its ``Env`` suffix (``hard-goal`` →
    ``HardGoal``), as its registration's entry points name it."""
    return "".join(part.capitalize() for part in domain.split("-"))


def check_n_actuators(n_actuators: Any) -> int | None:
    """``n_actuators`` if it is ``None`` or an integer (the Rust core checks its range and its
    domain); ``TypeError`` otherwise."""
    if n_actuators is None:
        return None
    count = as_integer(n_actuators)
    if count is None:
        raise TypeError(f"n_actuators must be an integer, got {type(n_actuators).__name__}")
    if not -(2**63) <= count < 2**63:
        # Beyond the core's 64-bit integer: refused here, as the core refuses any other count it
        # has no Hard Move for.
        raise ValueError(f"invalid parameter `n_actuators`: must be from 1 to 12, not {count}")
    return count


def real_values(values: Any, name: str) -> np.ndarray:
    """``values`` as a float64 array, if they are real numbers: ``TypeError`` for complex numbers
    (whose imaginary part numpy would drop with a mere warning), records, dates and anything numpy
    cannot read as numbers, ``ValueError`` for an integer too large for a float64."""
    array = np.asarray(values)
    if array.dtype.kind in "cVMm" or (
        array.dtype.kind == "O" and any(isinstance(v, complex) or np.iscomplexobj(v) for v in array.ravel())
    ):
        raise TypeError(f"{name} must be real numbers, got an array of dtype {array.dtype}")
    try:
        return array.astype(np.float64)
    except OverflowError as err:
        raise ValueError(f"{name} holds a number too large for a float64: {err}") from None


class PamdpEnv(gym.Env):
    """A parameterized-action environment backed by :class:`pamdp._core.CoreEnv`."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        domain: DomainName,
        variant: VariantName = "gym-port",
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
        n_actuators: int | None = None,
    ) -> None:
        """``domain`` in ``variant`` (the paper's domains only), with ``n_actuators`` (Hard Move
        only; ``None``: :data:`HARD_MOVE_ACTUATORS`)."""
        if action_format not in ACTION_FORMATS:
            raise ValueError(f"action_format must be one of {ACTION_FORMATS}, got {action_format!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.core = _core.CoreEnv(domain, variant, n_actuators=check_n_actuators(n_actuators))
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
        if options:
            # Refused before anything is reseeded.
            raise ValueError(f"reset takes no options, got {_option_names(options)}")
        super().reset(seed=seed)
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
        values = real_values(state, "state").reshape(-1).tolist()
        draws = None if noise is None else [real_values(row, f"noise[{i}]").tolist() for i, row in enumerate(noise)]
        return self.core.reset_to_state(values, draws), {}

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


def _option_names(options: Any) -> Any:
    """The names of ``options`` for an error message (their repr where they are no dict)."""
    try:
        return sorted(options)
    except TypeError:
        return options


class GoalEnv(PamdpEnv):
    """Robot Soccer Goal: kick-to ``(x, y)``, shoot-goal-left ``(h)``, shoot-goal-right ``(h)``.

    ``n_actuators`` (here and in the other domains' classes but Hard Move's) is accepted only so
    that ``gym.make(id, n_actuators=…)`` raises the core's ``ValueError``: only Hard Move has
    actuators."""

    def __init__(
        self,
        variant: VariantName = "gym-port",
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
        n_actuators: int | None = None,
    ):
        super().__init__("goal", variant, action_format, render_mode, n_actuators)


class PlatformEnv(PamdpEnv):
    """Platform: run ``(power)``, hop ``(dx)``, leap ``(dx)``."""

    def __init__(
        self,
        variant: VariantName = "gym-port",
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
        n_actuators: int | None = None,
    ):
        super().__init__("platform", variant, action_format, render_mode, n_actuators)


class MovingEnv(PamdpEnv):
    """Moving (gym-hybrid): accelerate ``(a)``, turn ``(r)``, break ``()``; the agent moves along
    its heading."""

    def __init__(
        self, action_format: ActionFormat = "tuple", render_mode: str | None = None, n_actuators: int | None = None
    ):
        super().__init__("moving", "gym-port", action_format, render_mode, n_actuators)


class SlidingEnv(PamdpEnv):
    """Sliding (gym-hybrid): Moving's actions, the agent keeping a separate direction of travel
    (inertia)."""

    def __init__(
        self, action_format: ActionFormat = "tuple", render_mode: str | None = None, n_actuators: int | None = None
    ):
        super().__init__("sliding", "gym-port", action_format, render_mode, n_actuators)


class HardGoalEnv(PamdpEnv):
    """Hard Goal (HyAR): kick-to ``(x, y)`` and ten shots ``(t)``, five goal segments through each
    of Goal's two shots, every parameter nominally in ``[-1, 1]``."""

    def __init__(
        self, action_format: ActionFormat = "tuple", render_mode: str | None = None, n_actuators: int | None = None
    ):
        super().__init__("hard-goal", "gym-port", action_format, render_mode, n_actuators)


class CatchPointEnv(PamdpEnv):
    """Catch Point (HyAR): move ``(p)``, a push at the angle ``p·π`` from +y, and catch ``(p)``,
    which does not push."""

    def __init__(
        self, action_format: ActionFormat = "tuple", render_mode: str | None = None, n_actuators: int | None = None
    ):
        super().__init__("catch-point", "gym-port", action_format, render_mode, n_actuators)


class HardMoveEnv(PamdpEnv):
    """Hard Move (HyAR) with ``n_actuators`` actuators: ``2**n_actuators`` actions ``move-<bits>``,
    each switching a subset of them on with a strength ``(a)``."""

    def __init__(
        self,
        n_actuators: int = HARD_MOVE_ACTUATORS,
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
    ):
        super().__init__("hard-move", "gym-port", action_format, render_mode, n_actuators)
