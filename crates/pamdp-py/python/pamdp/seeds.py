"""Seeds: every seed pamdp takes is an integer in ``[0, 2**64)``, the range of the Rust core's
``u64`` seeds, whether it seeds an environment, a vector environment's copies or an agent."""

from __future__ import annotations

from typing import Any

import numpy as np

SEED_LIMIT = 2**64
"""Seeds lie below this."""


def as_integer(value: Any) -> int | None:
    """``value`` as an ``int`` if it is a Python or numpy integer, else ``None``: not a bool, and
    not a ``numpy.timedelta64``, which numpy counts among its integers."""
    if isinstance(value, (bool, np.bool_, np.timedelta64)) or not isinstance(value, (int, np.integer)):
        return None
    return int(value)


def check_seed(seed: Any, name: str = "seed") -> int:
    """``seed`` as an ``int``, if it is a (numpy) integer in ``[0, SEED_LIMIT)``.

    A non-integer raises ``TypeError``, an integer outside the range ``ValueError``.
    """
    value = as_integer(seed)
    if value is None:
        raise TypeError(f"{name} must be an integer, got {type(seed).__name__}")
    if not 0 <= value < SEED_LIMIT:
        raise ValueError(f"{name} must lie in [0, 2**64), got {value}")
    return value


def draw_seed(rng: np.random.Generator) -> int:
    """A seed drawn uniformly from ``[0, SEED_LIMIT)`` (for an unseeded first reset)."""
    return int(rng.integers(0, SEED_LIMIT, dtype=np.uint64))
