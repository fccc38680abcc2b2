"""``pamdp.run_experiment`` killed with SIGKILL at random moments — while it starts, while runs
compute, while their files are written, while the summaries are — and started again until it
completes gives exactly the results of a run that was never interrupted."""

from __future__ import annotations

import json
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

CONFIG = {
    "name": "py-interrupted",
    "preset": "goal-fixed-sarsa-orig",
    "runs": 24,
    "episodes": 300,
    "seed": 11,
    "checkpoint_every": 100,
    "evaluation": {"every": 100, "episodes": 5},
}
"""Many short runs, each saving a checkpoint every 100 episodes (from which a killed run
resumes), so that much of the time goes to writing files: uninterrupted, the whole experiment
takes a second or two."""

SCRIPT = "import json, sys, pamdp; pamdp.run_experiment(json.loads(sys.argv[1]), sys.argv[2], jobs=2, save_agents=True)"
"""What each process runs: the experiment into a directory on two threads, saving every run's
agent."""

KILLS = 20
"""How many kills must land while the process is still running."""


def start(out: Path, log: Path) -> subprocess.Popen[bytes]:
    with log.open("ab") as err:
        return subprocess.Popen(
            [sys.executable, "-c", SCRIPT, json.dumps(CONFIG), str(out)], stdout=subprocess.DEVNULL, stderr=err
        )


RESULTS = ("runs", "eval", "agents", "summary.csv", "eval_summary.csv")
"""What must not depend on the interruptions (``manifest.json`` records times, ``checkpoints/``
is scratch)."""


def results(root: Path) -> dict[str, bytes]:
    """The results' files under ``root`` by relative path."""
    return {
        str(path.relative_to(root)): path.read_bytes()
        for path in sorted(root.rglob("*"))
        if path.is_file() and path.relative_to(root).parts[0] in RESULTS
    }


def complete_runs(out: Path) -> int:
    return sum(1 for run in range(CONFIG["runs"]) if (out / "eval" / f"run-{run:03d}.csv").is_file())


def test_killed_and_resumed_experiments_equal_an_uninterrupted_one(tmp_path: Path) -> None:
    log = tmp_path / "stderr.log"
    whole = tmp_path / "whole"
    began = time.monotonic()
    assert start(whole, log).wait(timeout=120) == 0, log.read_text()
    duration = time.monotonic() - began
    expected = results(whole)
    assert {name.split("/")[0] for name in expected} == set(RESULTS)
    assert sum(name.startswith("agents/") for name in expected) == CONFIG["runs"]

    # Rounds: a directory is started again and again, each process killed after a delay drawn
    # from [0, the uninterrupted duration), until one completes it; a round's first kills land
    # while runs compute and write their files, its last ones while the summaries are written
    # or the process starts. Then the next round, on a fresh directory, until enough kills have
    # landed.
    rng = random.Random(20_260_115)
    landed, partial, rounds, attempts = 0, 0, 0, 0
    while landed < KILLS:
        rounds += 1
        resumed = tmp_path / f"resumed-{rounds}"
        while True:
            attempts += 1
            assert attempts <= 20 * KILLS, f"only {landed} kills landed in {attempts - 1} attempts"
            process = start(resumed, log)
            try:
                code = process.wait(timeout=rng.uniform(0.0, duration))
            except subprocess.TimeoutExpired:
                process.send_signal(signal.SIGKILL)
                code = process.wait(timeout=60)
            # A kill that came after the process had exited is no kill: its status tells which.
            if code != -signal.SIGKILL:
                assert code == 0, log.read_text()
                break  # this process completed the directory
            landed += 1
            partial += 0 < complete_runs(resumed) < CONFIG["runs"]
        # And once more, uninterrupted, on the completed directory (it recomputes nothing).
        assert start(resumed, log).wait(timeout=120) == 0, log.read_text()
        got = results(resumed)
        assert sorted(got) == sorted(expected), f"round {rounds}: other files (a left-over temporary?)"
        differing = [name for name in expected if got[name] != expected[name]]
        assert not differing, f"round {rounds}: {differing} differ ({landed} kills so far, {partial} mid-experiment)"
        assert not list(resumed.rglob("*.tmp")), f"round {rounds}: a temporary file was left behind"
    assert landed >= KILLS
    assert partial > 0, "no kill landed between the first and the last run's completion"
