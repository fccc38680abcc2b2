"""Gymnasium vector environments: N copies of a domain stepped by the Rust core in one call.

``gymnasium.make_vec("pamdp/Platform-v0", num_envs=64)`` builds one (the registered
``vector_entry_point``); the copies' results equal those of N single environments made by
``gymnasium.make`` and reset with seeds ``seed, seed + 1, …`` (``SyncVectorEnv``'s rule), with
next-step autoreset: a copy whose episode ended is reset by the following ``step``, which
ignores its action and reports reward 0, ``terminated = truncated = False``.

Actions, in either action format:

* ``(indices, params)``: ``indices`` of shape ``(n,)``; ``params`` either the batched ``Tuple``
  layout — one ``(n, d_a)`` array per discrete action, of which each copy's chosen action's row
  is read — or one ``(n, max_d)`` array holding each copy's parameters (padded at the end);
* the batched ``OneOf`` layout: a sequence of ``n`` pairs ``(index, params)``.

``infos`` holds ``frames`` (simulator frames per copy) and ``executed_params`` (``(n, max_d)``,
padded with zeros), both masked out for copies that were reset, and, for copies whose episode
ended in the step, ``is_success`` and ``outcome``; each key has its Gymnasium ``_key`` mask, as
``SyncVectorEnv`` would build them from the single environments' infos.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from pamdp import _core
from pamdp.envs import HARD_MOVE_ACTUATORS, ActionFormat, DomainName, PamdpEnv, VariantName, check_n_actuators
from pamdp.seeds import as_integer, check_seed, draw_seed


class PamdpVectorEnv(VectorEnv):
    """``num_envs`` copies of a parameterized-action environment, backed by ``CoreVecEnv``.

    ``num_threads`` threads step the copies (the GIL is released meanwhile); each copy has its
    own random stream, so the results are the same whatever the number of threads.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        domain: DomainName,
        num_envs: int = 1,
        variant: VariantName = "gym-port",
        action_format: ActionFormat = "tuple",
        render_mode: str | None = None,
        max_episode_steps: int | None = None,
        num_threads: int = 1,
        n_actuators: int | None = None,
    ) -> None:
        """``num_envs`` copies of ``domain`` in ``variant`` with ``n_actuators`` (Hard Move only),
        as :class:`pamdp.envs.PamdpEnv` takes them, truncated after ``max_episode_steps``."""
        num_threads = _positive_int("num_threads", num_threads)
        self.num_envs = _positive_int("num_envs", num_envs)
        if max_episode_steps is not None:
            max_episode_steps = _positive_int("max_episode_steps", max_episode_steps, 2**32)
        n_actuators = check_n_actuators(n_actuators)
        single = PamdpEnv(domain, variant, action_format, render_mode, n_actuators)
        self.core = _core.CoreVecEnv(
            domain, variant, self.num_envs, max_episode_steps, num_threads, n_actuators=n_actuators
        )
        self.action_format = action_format
        self.render_mode = render_mode
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seeded = False

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode in every copy.

        ``seed`` is an integer (copy ``i`` is seeded with ``seed + i``), a list of one seed or
        ``None`` per copy, or ``None`` (continue every copy's stream; the first reset then draws
        random seeds). ``options`` must be ``None`` or empty.
        """
        if options:
            raise ValueError(f"reset takes no options, got {sorted(options)}")
        seeds = self._seeds(seed)
        # Gymnasium's own seeding takes only Python integers (not numpy ones).
        super().reset(seed=seeds[0] if as_integer(seed) is not None else None)
        return self.core.reset(seeds), {}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One decision in every copy; see the module docs for the accepted action layouts."""
        obs, rewards, terminated, truncated, frames, executed, was_reset, success, labels = self.core.step(actions)
        stepped = ~was_reset
        infos: dict[str, Any] = {
            "frames": frames,
            "_frames": stepped,
            "executed_params": executed,
            "_executed_params": stepped,
        }
        if labels:
            ended = terminated | truncated
            outcome = np.full(self.num_envs, None, dtype=object)
            outcome[ended] = labels
            infos.update(is_success=success, _is_success=ended, outcome=outcome, _outcome=ended)
        return obs, rewards, terminated, truncated, infos

    def render(self) -> tuple[np.ndarray, ...] | None:
        """Every copy's current state as ``(height, width, 3)`` uint8 images, in ``rgb_array`` mode."""
        if self.render_mode is None:
            return None
        width, height = self.core.frame_size
        return tuple(
            np.frombuffer(self.core.render(i), dtype=np.uint8).reshape(height, width, 3) for i in range(self.num_envs)
        )

    def close_extras(self, **kwargs: Any) -> None:
        """Releases nothing: the simulators hold no outside resources."""

    def _seeds(self, seed: int | list[int | None] | None) -> list[int | None]:
        if seed is None:
            if self._seeded:
                return [None] * self.num_envs
            self._seeded = True
            rng = np.random.default_rng()
            return [draw_seed(rng) for _ in range(self.num_envs)]
        if as_integer(seed) is not None:
            first = check_seed(seed)
            seeds: list[int | None] = [check_seed(first + i, f"seed + {i}") for i in range(self.num_envs)]
        elif isinstance(seed, (list, tuple)) and len(seed) == self.num_envs:
            seeds = [None if s is None else check_seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
        else:
            raise ValueError(f"seed must be an integer, None or a list of {self.num_envs} seeds, got {seed!r}")
        # Only seeds that were all accepted count as the first seeding.
        self._seeded = True
        return seeds


def _positive_int(name: str, value: Any, limit: int = 2**64) -> int:
    """``value`` as an ``int`` if it is an integer from 1 to ``limit - 1`` (the core's range)."""
    count = as_integer(value)
    if count is None or not 1 <= count < limit:
        raise ValueError(f"{name} must be a positive integer below {_power_of_two(limit)}, got {value!r}")
    return count


def _power_of_two(limit: int) -> str:
    """``limit`` as ``2**k`` where it is a power of two."""
    k = limit.bit_length() - 1
    return f"2**{k}" if limit == 1 << k else str(limit)


class GoalVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Robot Soccer Goal."""

    def __init__(
        self, num_envs: int = 1, variant: VariantName = "gym-port", action_format: ActionFormat = "tuple", **kwargs: Any
    ):
        super().__init__("goal", num_envs, variant, action_format, **kwargs)


class PlatformVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Platform."""

    def __init__(
        self, num_envs: int = 1, variant: VariantName = "gym-port", action_format: ActionFormat = "tuple", **kwargs: Any
    ):
        super().__init__("platform", num_envs, variant, action_format, **kwargs)


class MovingVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Moving."""

    def __init__(self, num_envs: int = 1, action_format: ActionFormat = "tuple", **kwargs: Any):
        super().__init__("moving", num_envs, action_format=action_format, **kwargs)


class SlidingVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Sliding."""

    def __init__(self, num_envs: int = 1, action_format: ActionFormat = "tuple", **kwargs: Any):
        super().__init__("sliding", num_envs, action_format=action_format, **kwargs)


class HardGoalVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Hard Goal."""

    def __init__(self, num_envs: int = 1, action_format: ActionFormat = "tuple", **kwargs: Any):
        super().__init__("hard-goal", num_envs, action_format=action_format, **kwargs)


class CatchPointVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Catch Point."""

    def __init__(self, num_envs: int = 1, action_format: ActionFormat = "tuple", **kwargs: Any):
        super().__init__("catch-point", num_envs, action_format=action_format, **kwargs)


class HardMoveVectorEnv(PamdpVectorEnv):
    """``num_envs`` copies of Hard Move with ``n_actuators`` actuators."""

    def __init__(
        self,
        num_envs: int = 1,
        n_actuators: int = HARD_MOVE_ACTUATORS,
        action_format: ActionFormat = "tuple",
        **kwargs: Any,
    ):
        super().__init__("hard-move", num_envs, action_format=action_format, n_actuators=n_actuators, **kwargs)


__all__ = [
    "CatchPointVectorEnv",
    "GoalVectorEnv",
    "HardGoalVectorEnv",
    "HardMoveVectorEnv",
    "MovingVectorEnv",
    "PamdpVectorEnv",
    "PlatformVectorEnv",
    "SlidingVectorEnv",
]
