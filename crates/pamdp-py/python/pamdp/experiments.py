"""Experiments from Python: the same configs, seeds and results directories as ``pamdp run``."""

from __future__ import annotations

import json
import os
from typing import Any

from pamdp import _core
from pamdp.seeds import as_integer, check_seed


def run_experiment(
    config: str | os.PathLike[str] | dict[str, Any],
    out: str | os.PathLike[str] | None = None,
    *,
    runs: int | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    jobs: int | None = None,
    force: bool = False,
    save_agents: bool = False,
    progress: bool = False,
) -> dict[str, Any]:
    """Runs an experiment exactly as ``pamdp run`` does and returns its summary.

    ``config`` is the path of a TOML config (``configs/paper/*.toml`` are the paper's) or a
    dict of the same fields, e.g. ``{"name": "mine", "preset": "goal-qpamdp1-orig", "runs": 4,
    "episodes": 5000, "overrides": {"algorithm": {"sarsa": {"lambda": 0.5}}}}``. Results go to
    ``out`` (default ``results/NAME``); runs already complete there are kept (an interrupted
    experiment resumes), and a directory holding another config's results is refused unless
    ``force``. ``runs``, ``episodes`` and ``seed`` override the config's; ``jobs`` is the number
    of worker threads (default: every core); ``progress`` prints a line per finished run to
    standard error. Training runs in Rust with the GIL released; Ctrl-C stops it (the finished
    runs are kept).

    Returns a dict: ``name``, ``label``, ``dir``, ``runs`` (complete runs), ``episodes``, ``seed``,
    ``computed`` and ``skipped`` (run indices), ``seconds``; ``curve`` (numpy arrays per episode
    index: ``episode``, ``n``, ``cumulative_mean`` and ``cumulative_se`` — the paper's metric —
    and ``window_mean``, ``window_se``); ``evaluations`` (the greedy evaluations: ``at_episode``,
    ``n``, ``mean_return``, ``mean_return_se``, ``success_rate``, ``success_rate_se``); and
    ``final`` (the last point of both). Standard errors are NaN where fewer than two runs
    contribute.

    Raises ``FileNotFoundError`` for a missing config file, ``ValueError`` for a malformed config
    or a bad value (naming the key), ``TypeError`` for a config of another type, and
    :class:`pamdp.Error` for results that do not fit (another config's) or a failed run.
    """
    text, from_file = config_argument(config)
    return _core.run_experiment(
        text,
        from_file=from_file,
        out=None if out is None else os.fspath(out),
        runs=_optional_count("runs", runs),
        episodes=_optional_count("episodes", episodes),
        seed=None if seed is None else check_seed(seed),
        jobs=_optional_count("jobs", jobs),
        force=force,
        save_agents=save_agents,
        progress=progress,
    )


def _optional_count(name: str, value: Any) -> int | None:
    """``value`` as an ``int`` if it is ``None`` or an integer in ``[0, 2**64)``, the core's range
    (the core says which counts must be positive)."""
    if value is None:
        return None
    count = as_integer(value)
    if count is None:
        raise TypeError(f"{name} must be an integer or None, got {type(value).__name__}")
    if not 0 <= count < 2**64:
        raise ValueError(f"{name} must lie in [0, 2**64), got {count}")
    return count


def config_argument(config: str | os.PathLike[str] | dict[str, Any]) -> tuple[str, bool]:
    """A config argument as the core takes it: ``(path, True)`` for a file, ``(JSON, False)`` for
    a dict of the config's fields; ``TypeError`` for anything else."""
    if isinstance(config, dict):
        return json.dumps(config), False
    if isinstance(config, (str, os.PathLike)):
        return os.fspath(config), True
    raise TypeError(f"config must be a path or a dict, got {type(config).__name__}")
