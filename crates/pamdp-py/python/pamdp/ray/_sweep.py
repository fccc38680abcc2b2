"""The Ray Tune driver of a sweep: one trial per (point, run) pair still to compute."""

from __future__ import annotations

import contextlib
import math
import os
import time
from typing import Any

import ray
from ray import tune
from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

from pamdp import _core
from pamdp._core import Error
from pamdp.ray import _worker
from pamdp.ray._progress import Progress


class _ProgressCallback(tune.Callback):
    """Prints ``pamdp run``'s progress lines as trials end."""

    def __init__(self, progress: Progress, episodes: int) -> None:
        self.progress, self.episodes = progress, episodes

    def on_trial_complete(self, iteration: int, trials: list[Any], trial: Any, **info: Any) -> None:
        self.progress.run_finished(self.episodes)


def client_connected() -> bool:
    """Whether this process is connected to its cluster through Ray Client (``ray://``)."""
    from ray.util.client import ray as client

    return bool(client.is_connected())  # type: ignore[no-untyped-call]  # Ray Client is untyped


def scheduler_for(scheduler: Any, *, metric: str, episodes: int, every: int) -> Any:
    """The Tune scheduler ``scheduler`` names: ``None`` (FIFO: every trial runs its budget),
    ``"asha"`` (ASHA over the training episodes, rungs from the first evaluation on), or a
    scheduler object, used as given."""
    if scheduler is None or not isinstance(scheduler, str):
        return scheduler
    if scheduler != "asha":
        raise ValueError(f"unknown scheduler {scheduler!r}: use None, 'asha' or a ray.tune scheduler object")
    if every <= 0:
        raise ValueError("scheduler 'asha' needs evaluations during training: set the config's evaluation.every")
    from ray.tune.schedulers import ASHAScheduler

    return ASHAScheduler(
        time_attr="at_episode", metric=metric, mode="max", max_t=episodes, grace_period=every, reduction_factor=2
    )


def run_sweep(
    resolved: dict[str, Any],
    dir: str,
    *,
    force: bool,
    save_agents: bool,
    progress: bool,
    max_retries: int,
    scheduler: Any,
    metric: str,
    storage_path: str | None,
) -> dict[str, Any]:
    """Runs the resolved sweep ``resolved`` (from ``_core.resolve_experiment``) into ``dir``
    through Ray Tune and returns the sweep's summary: ``name``, ``dir``, ``report`` (the files of
    the comparison) and ``points`` (each point's summary, as ``pamdp.run_experiment`` gives)."""
    if metric not in _worker.METRICS:
        raise ValueError(f"metric must be one of {_worker.METRICS}, got {metric!r}")
    if client_connected():
        raise ValueError(
            "a sweep cannot run through Ray Client (ray://): its trials store their runs on the driver's node, "
            "which a client is not; run the driver on the cluster (address='auto' on the head)"
        )
    first = resolved["experiments"][0]
    tune_scheduler = scheduler_for(scheduler, metric=metric, episodes=first["episodes"], every=first["evaluate_every"])
    start = time.monotonic()
    _core.open_sweep(resolved["sweep"], dir, force)
    experiments = resolved["experiments"]
    configs = {e["point"]: e["config"] for e in experiments}
    dirs = {e["point"]: os.path.join(dir, e["point"]) for e in experiments}
    # Every point's directory stays locked against other pamdp writers until it is closed.
    with contextlib.ExitStack() as locks:
        pending: dict[str, list[int]] = {}
        for e in experiments:
            to_compute, lock = _core.open_experiment(e["config"], dirs[e["point"]], force, save_agents)
            locks.enter_context(lock)
            pending[e["point"]] = to_compute
        trials = [{"point": point, "run": run} for point, runs in pending.items() for run in runs]
        total = sum(e["runs"] for e in experiments)
        reporter = Progress(resolved["name"], len(trials), total, first["episodes"], enabled=progress)
        outcomes: dict[tuple[str, int], dict[str, Any]] = {}
        failures: dict[tuple[str, int], str] = {}
        if trials:
            sink: Any = (
                ray.remote(_worker.ResultSink)
                .options(
                    num_cpus=0,
                    scheduling_strategy=NodeAffinitySchedulingStrategy(
                        ray.get_runtime_context().get_node_id(), soft=False
                    ),
                )
                .remote()
            )
            trainable = tune.with_resources(
                tune.with_parameters(
                    _worker.sweep_trial,
                    driver_version=_core.VERSION,
                    configs=configs,
                    dirs=dirs,
                    save_agents=save_agents,
                    sink=sink,
                ),
                {"cpu": 1},
            )
            tuner = tune.Tuner(
                trainable,
                param_space={"trial": tune.grid_search(trials)},
                tune_config=tune.TuneConfig(
                    scheduler=tune_scheduler,
                    # A scheduler carries its own metric; Tune refuses it twice.
                    metric=metric if scheduler is None else None,
                    mode="max" if scheduler is None else None,
                    # A trial's actor goes on to the next trial: no new worker process per trial.
                    reuse_actors=True,
                ),
                run_config=tune.RunConfig(
                    storage_path=storage_path,
                    verbose=0,
                    failure_config=tune.FailureConfig(max_failures=max_retries),
                    callbacks=[_ProgressCallback(reporter, first["episodes"])],
                ),
            )
            grid = tuner.fit()
            for result in (grid[i] for i in range(len(grid))):
                trial = (result.config or {})["trial"]
                key = (trial["point"], trial["run"])
                if result.error is not None:
                    failures[key] = f"point {key[0]} run {key[1]}: {result.error}"
                outcomes[key] = dict(result.metrics or {})
            ray.kill(sink)
        reporter.line()
        points: dict[str, Any] = {}
        for e in experiments:
            point = e["point"]
            runs = {run: outcomes.get((point, run), {}) for run in pending[point]}
            # A trial that neither completed nor failed was stopped by the scheduler.
            stopped = [
                (run, int(o.get("at_episode", 0)))
                for run, o in runs.items()
                if not o.get("complete", False) and (point, run) not in failures
            ]
            stopped_runs = {run for run, _ in stopped}
            seconds = sum(float(o.get("time_total_s", 0.0)) for o in runs.values())
            points[point] = _core.close_experiment(
                e["config"],
                dirs[point],
                seconds=seconds if math.isfinite(seconds) else 0.0,
                computed=[run for run in runs if run not in stopped_runs and (point, run) not in failures],
                skipped=[run for run in range(e["runs"]) if run not in runs],
                stopped=stopped,
            )
    report = _core.write_sweep_report(resolved["sweep"], dir)
    if failures:
        raise Error(f"{len(failures)} trials of sweep {resolved['name']} failed: " + "; ".join(failures.values()))
    return {
        "name": resolved["name"],
        "dir": dir,
        "report": report,
        "points": points,
        "seconds": time.monotonic() - start,
    }
