"""Experiments and sweeps on a Ray cluster, with the results ``pamdp run`` writes on one machine.

::

    import pamdp.ray

    pamdp.ray.run_experiment("configs/paper/goal-qpamdp1.toml", address="auto")

Each run is one Ray task (``num_cpus=1``) that computes the run in Rust with the GIL released
and returns its files; the driver writes them atomically into the results directory, skips runs
already complete there (an interrupted experiment resumes), and writes the summaries. ``runs/``,
``eval/``, ``agents/``, ``summary.csv`` and ``eval_summary.csv`` are byte-identical to ``pamdp
run``'s for the same config; a worker that dies is retried by Ray, with the same result.

A config with a ``[sweep]`` table runs through Ray Tune: one trial per (point, run) pair, each
reporting its greedy evaluations (so a scheduler such as ASHA can stop poor trials early) and
storing its run in the point's results directory ``DIR/<point>/``; a trial stopped early is
recorded as stopped in the point's manifest and left out of its summaries.

Every node of the cluster needs the same ``pamdp`` wheel as the driver (``pip install`` it on
every node, or ship it with a runtime environment): ``docs/cluster.md``. From the shell::

    python -m pamdp.ray run CONFIG [--runs N] [--episodes N] [--seed S] [--out DIR] [--address HOST:PORT]
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import ray

from pamdp import _core
from pamdp.experiments import config_argument
from pamdp.ray._driver import run_one_experiment
from pamdp.ray._sweep import run_sweep
from pamdp.ray._worker import METRICS

__all__ = ["METRICS", "run_experiment"]


def run_experiment(
    config: str | os.PathLike[str] | dict[str, Any],
    out: str | os.PathLike[str] | None = None,
    *,
    address: str | None = None,
    runs: int | None = None,
    episodes: int | None = None,
    seed: int | None = None,
    force: bool = False,
    save_agents: bool = False,
    progress: bool = True,
    max_retries: int = 3,
    scheduler: Any = None,
    metric: str = "greedy_mean_return",
    storage_path: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Runs an experiment config on a Ray cluster, as ``pamdp run`` does on one machine.

    ``config``, ``out``, ``runs``, ``episodes``, ``seed``, ``force`` and ``save_agents`` mean what
    they mean to :func:`pamdp.run_experiment` and ``pamdp run``. ``address`` is the cluster's:
    ``None`` (the one this process is connected to, else a new local one), ``"auto"``,
    ``"HOST:PORT"`` or ``"ray://HOST:PORT"`` (Ray Client: experiments only, as a sweep's trials
    store their runs on the driver's node); a connection made here is closed at the end.
    ``progress`` prints runs done / total and the ETA to standard error; ``max_retries`` is how
    often a run (a trial) whose worker died is started again.

    A sweep (a config with ``[sweep]``) runs through Ray Tune; ``scheduler`` is ``None`` (every
    trial runs its budget), ``"asha"`` (ASHA on ``metric``, ``"greedy_mean_return"`` or
    ``"greedy_success_rate"``, over the training episodes, from the first evaluation on) or a
    ``ray.tune`` scheduler object; ``storage_path`` is Tune's own (default: Tune's).

    Returns, for one experiment, the summary :func:`pamdp.run_experiment` returns; for a sweep, a
    dict with ``name``, ``dir``, ``report`` (the comparison's files), ``seconds`` and ``points``
    (each point's summary by its name). Raises what :func:`pamdp.run_experiment` raises, and
    :class:`pamdp.Error` if a run or trial failed.
    """
    if max_retries < 0:
        raise ValueError(f"max_retries must be at least 0, got {max_retries}")
    text, from_file = config_argument(config)
    resolved = _core.resolve_experiment(text, from_file=from_file, runs=runs, episodes=episodes, seed=seed)
    dir = os.fspath(out) if out is not None else str(Path("results") / resolved["name"])
    connected_here = not ray.is_initialized()
    if connected_here:
        # A new local cluster needs no dashboard; an existing one keeps its own settings.
        ray.init(
            address=address,
            configure_logging=False,
            log_to_driver=False,
            include_dashboard=False if address is None else None,
        )
    try:
        if resolved["sweep"] is None:
            return run_one_experiment(
                resolved["experiments"][0],
                dir,
                force=force,
                save_agents=save_agents,
                progress=progress,
                max_retries=max_retries,
            )
        return run_sweep(
            resolved,
            dir,
            force=force,
            save_agents=save_agents,
            progress=progress,
            max_retries=max_retries,
            scheduler=scheduler,
            metric=metric,
            storage_path=None if storage_path is None else os.fspath(storage_path),
        )
    finally:
        if connected_here:
            ray.shutdown()
