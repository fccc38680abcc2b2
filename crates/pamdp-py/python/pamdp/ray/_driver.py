"""The Ray driver of an experiment: one Ray task per run, the files written by the driver."""

from __future__ import annotations

import time
from typing import Any

import ray

from pamdp import _core
from pamdp.ray import _worker
from pamdp.ray._progress import Progress


def run_one_experiment(
    experiment: dict[str, Any],
    dir: str,
    *,
    force: bool,
    save_agents: bool,
    progress: bool,
    max_retries: int,
) -> dict[str, Any]:
    """Runs the resolved experiment ``experiment`` (an entry of ``_core.resolve_experiment``) into
    ``dir`` on the connected cluster and returns its summary."""
    config = experiment["config"]
    start = time.monotonic()
    pending, lock = _core.open_experiment(config, dir, force, save_agents)
    # The directory stays locked against other pamdp writers until it is closed.
    with lock:
        skipped = [run for run in range(experiment["runs"]) if run not in pending]
        reporter = Progress(
            experiment["name"], len(pending), experiment["runs"], experiment["episodes"], enabled=progress
        )
        task = ray.remote(_worker.compute_run).options(num_cpus=1, max_retries=max_retries, retry_exceptions=False)
        refs = {task.remote(_core.VERSION, config, run, save_agents): run for run in pending}
        try:
            while refs:
                ready, _ = ray.wait(list(refs), num_returns=1, timeout=10.0)
                for ref in ready:
                    run = refs.pop(ref)
                    result = ray.get(ref)
                    _core.store_run(dir, run, result["files"])
                    reporter.run_finished(result["episodes"])
        except BaseException:
            for ref in refs:
                ray.cancel(ref, force=True)
            raise
        reporter.line()
        return _core.close_experiment(
            config, dir, seconds=time.monotonic() - start, computed=sorted(pending), skipped=skipped
        )
