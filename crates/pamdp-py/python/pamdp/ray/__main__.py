"""``python -m pamdp.ray run CONFIG``: ``pamdp run`` on a Ray cluster (see :mod:`pamdp.ray`)."""

from __future__ import annotations

import argparse
import sys

from pamdp._core import Error
from pamdp.ray import METRICS, run_experiment


def main(argv: list[str] | None = None) -> int:
    """Parses the command line, runs the experiment and prints where its results are."""
    parser = argparse.ArgumentParser(prog="python -m pamdp.ray", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run an experiment config (or sweep) on a Ray cluster")
    run.add_argument("config", help="the experiment config (TOML)")
    run.add_argument("--runs", type=int, help="runs (overrides the config's `runs`)")
    run.add_argument("--episodes", type=int, help="training episodes per run (overrides the config's)")
    run.add_argument("--seed", type=int, help="the master seed (overrides the config's)")
    run.add_argument("--out", help="the results directory (default: results/NAME)")
    run.add_argument("--address", help="the cluster: auto, HOST:PORT or ray://HOST:PORT (default: a new local one)")
    run.add_argument("--force", action="store_true", help="replace results of a different config")
    run.add_argument("--save-agents", action="store_true", help="also save every run's trained agent")
    run.add_argument("--max-retries", type=int, default=3, help="restarts of a run whose worker died (default 3)")
    run.add_argument("--scheduler", choices=["asha"], help="a sweep's early-stopping scheduler (default: none)")
    run.add_argument("--metric", choices=METRICS, default=METRICS[0], help="what the scheduler maximises")
    run.add_argument("--storage-path", help="Ray Tune's own storage (a sweep's trial logs)")
    args = parser.parse_args(argv)
    try:
        result = run_experiment(
            args.config,
            args.out,
            address=args.address,
            runs=args.runs,
            episodes=args.episodes,
            seed=args.seed,
            force=args.force,
            save_agents=args.save_agents,
            max_retries=args.max_retries,
            scheduler=args.scheduler,
            metric=args.metric,
            storage_path=args.storage_path,
        )
    except (Error, OSError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    if "points" in result:
        for name, point in result["points"].items():
            _print_summary(name, point)
        print(f"{result['name']}: {len(result['points'])} points compared in {result['report'][-1]}")
    else:
        _print_summary(result["name"], result)
    return 0


def _print_summary(name: str, summary: dict[str, object]) -> None:
    computed, skipped = summary["computed"], summary["skipped"]
    assert isinstance(computed, list) and isinstance(skipped, list)
    print(
        f"{name}: {len(computed)} runs computed, {len(skipped)} already complete; {summary['runs']} runs complete "
        f"in {summary['dir']} ({summary['seconds']:.1f} s)"
    )


if __name__ == "__main__":
    sys.exit(main())
