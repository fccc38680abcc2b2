"""What runs on the Ray cluster's workers: one run of an experiment, one trial of a sweep, and the
actor that stores trials' files on the driver's machine. Workers import this module from the
installed ``pamdp`` wheel, so every node needs the same version as the driver."""

from __future__ import annotations

from typing import Any

from pamdp import _core
from pamdp._core import Error

#: Names what a trial reports to Tune: the greedy evaluation after ``at_episode`` training episodes.
METRICS = ("greedy_mean_return", "greedy_success_rate")


def check_version(driver_version: str) -> None:
    """Refuses to compute on a worker whose pamdp differs from the driver's."""
    if _core.VERSION != driver_version:
        raise Error(
            f"this Ray worker has pamdp {_core.VERSION} but the driver {driver_version}: install the same "
            "pamdp wheel on every node (docs/cluster.md)"
        )


def compute_run(driver_version: str, config: str, run: int, save_agents: bool) -> dict[str, Any]:
    """Computes run ``run`` of the resolved config ``config`` (in Rust, the GIL released) and
    returns its files and timing (``_core.compute_run``)."""
    check_version(driver_version)
    return _core.compute_run(config, run, save_agents)


class ResultSink:
    """A Ray actor on the driver's node that stores the files trials send it into the sweep's
    results directories, so that trials on any node write where the driver reads."""

    def store(self, dir: str, run: int, files: list[tuple[str, bytes]]) -> None:
        """Stores run ``run``'s files in ``dir`` (atomically, checked)."""
        _core.store_run(dir, run, files)


def sweep_trial(
    trial_config: dict[str, Any],
    *,
    driver_version: str,
    configs: dict[str, str],
    dirs: dict[str, str],
    save_agents: bool,
    sink: Any,
) -> None:
    """A Tune function trainable: run ``trial_config["trial"]["run"]`` of the sweep point
    ``trial_config["trial"]["point"]``, reporting every greedy evaluation during training (so a
    scheduler can stop it), then — once the run's files are stored — the final evaluation with
    ``complete`` set."""
    import ray
    from ray import tune

    check_version(driver_version)
    point, run = trial_config["trial"]["point"], trial_config["trial"]["run"]

    def report(at_episode: int, mean_return: float, success_rate: float) -> None:
        tune.report({"at_episode": at_episode, METRICS[0]: mean_return, METRICS[1]: success_rate, "complete": False})

    result = _core.compute_run(configs[point], run, save_agents, report)
    ray.get(sink.store.remote(dirs[point], run, result["files"]))
    final = result["final"]
    tune.report(
        {
            "at_episode": final["at_episode"],
            METRICS[0]: final["mean_return"],
            METRICS[1]: final["success_rate"],
            "complete": True,
        }
    )
