"""Seeds: every seed pamdp takes is an integer in ``[0, 2**64)``, the range of the Rust core's
``u64`` seeds, whether it seeds an environment, a vector environment's copies or an agent."""

from __future__ import annotations

from typing import Any

import numpy as np

SEED_LIMIT = 2**64
"""Seeds lie below this."""


def check_seed(seed: Any, name: str = "seed") -> int:
    """``seed`` as an ``int``, if it is a (numpy) integer in ``[0, SEED_LIMIT)``.

    A non-integer raises ``TypeError``, an integer outside the range ``ValueError``.
    """
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(seed).__name__}")
    if not 0 <= seed < SEED_LIMIT:
        raise ValueError(f"{name} must lie in [0, 2**64), got {seed}")
    return int(seed)


def draw_seed(rng: np.random.Generator) -> int:
    """A seed drawn uniformly from ``[0, SEED_LIMIT)`` (for an unseeded first reset)."""
    return int(rng.integers(0, SEED_LIMIT, dtype=np.uint64))
