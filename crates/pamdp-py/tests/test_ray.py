"""``pamdp.ray`` against a real Ray cluster: the bytes of a local run, a killed worker, an
interrupted driver, a sweep's points, and Tune schedulers that stop trials early.

The cluster is the one at ``PAMDP_RAY_ADDRESS`` (CI starts a head and a second node on this
machine, ``.ci/run``); without it these tests are skipped, unless ``PAMDP_REQUIRE_RAY=1`` (as in
CI) makes that a failure.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

ADDRESS = os.environ.get("PAMDP_RAY_ADDRESS")
REQUIRED = os.environ.get("PAMDP_REQUIRE_RAY") == "1"
if ADDRESS is None:
    if REQUIRED:
        raise RuntimeError("PAMDP_REQUIRE_RAY=1 but PAMDP_RAY_ADDRESS names no cluster")
    pytest.skip("no Ray cluster (set PAMDP_RAY_ADDRESS=HOST:PORT)", allow_module_level=True)

ray = pytest.importorskip("ray", reason="Ray is not installed (pip install 'ray[tune]')")

import pamdp  # noqa: E402
import pamdp.ray  # noqa: E402

# Ray's own modules warn about their deprecations on import and use; pamdp's must not.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::FutureWarning")

#: The manifest's fields that record when and where, not what.
TIMES = ("started_unix_s", "finished_unix_s", "wall_seconds")

SMALL = """
name = "ray-small"
preset = "goal-fixed-sarsa-orig"
runs = 4
episodes = {episodes}
seed = 7

[evaluation]
every = {every}
episodes = 10
"""


def write_config(tmp_path: Path, episodes: int = 400, every: int = 100, extra: str = "") -> Path:
    path = tmp_path / "config.toml"
    path.write_text(SMALL.format(episodes=episodes, every=every) + extra)
    return path


def results(dir: Path) -> dict[str, bytes]:
    """Every file of a results directory but the manifest, by relative path."""
    files = {
        str(p.relative_to(dir)): p.read_bytes()
        for sub in ("runs", "eval", "agents")
        if (dir / sub).is_dir()
        for p in sorted((dir / sub).iterdir())
    }
    for name in ("summary.csv", "eval_summary.csv"):
        files[name] = (dir / name).read_bytes()
    return files


def manifest_without_times(dir: Path) -> dict[str, Any]:
    manifest = json.loads((dir / "manifest.json").read_text())
    for field in TIMES:
        manifest.pop(field)
    return manifest


def local_run(config: Path, out: Path, *, save_agents: bool = False) -> None:
    """``pamdp run`` (the binary ``PAMDP_BIN`` names, else the same Rust through Python)."""
    binary = os.environ.get("PAMDP_BIN")
    if binary:
        command = [binary, "run", str(config), "--out", str(out), "--jobs", "2"]
        subprocess.run(command + (["--save-agents"] if save_agents else []), check=True, capture_output=True)
    else:
        pamdp.run_experiment(config, out, jobs=2, save_agents=save_agents)


def assert_same_results(ray_dir: Path, local_dir: Path) -> None:
    assert results(ray_dir) == results(local_dir)
    assert manifest_without_times(ray_dir) == manifest_without_times(local_dir)


def driver(config: Path, out: Path, *extra: str) -> subprocess.Popen[bytes]:
    """``python -m pamdp.ray run`` in its own process."""
    command = [sys.executable, "-m", "pamdp.ray", "run", str(config), "--out", str(out), "--address", ADDRESS or ""]
    return subprocess.Popen([*command, *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def wait_for(condition: Any, timeout: float, what: str) -> Any:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = condition()
        if found:
            return found
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def running_task_pids() -> list[int]:
    """The worker processes computing a run now (Ray names them after the task)."""
    found = subprocess.run(["pgrep", "-f", "^ray::compute_run"], capture_output=True, text=True)
    return [int(pid) for pid in found.stdout.split()]


def test_an_experiment_on_the_cluster_writes_the_bytes_of_pamdp_run(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    config = write_config(tmp_path)
    result = pamdp.ray.run_experiment(config, tmp_path / "ray", address=ADDRESS, save_agents=True)
    assert (result["computed"], result["skipped"], result["runs"]) == ([0, 1, 2, 3], [], 4)
    progress = capfd.readouterr().err
    assert "ray-small: 4 of 4 runs to compute, 400 training episodes each" in progress, progress
    assert "ray-small: 4/4 runs, " in progress and " s elapsed, ETA 0 s" in progress, progress
    assert result["evaluations"]["at_episode"].tolist() == [100, 200, 300, 400]
    local_run(config, tmp_path / "local", save_agents=True)
    assert_same_results(tmp_path / "ray", tmp_path / "local")
    assert (tmp_path / "ray" / "agents" / "run-003.json").is_file()
    again = pamdp.ray.run_experiment(config, tmp_path / "ray", address=ADDRESS, save_agents=True, progress=False)
    assert (again["computed"], again["skipped"]) == ([], [0, 1, 2, 3])


def test_a_killed_worker_is_retried_and_the_results_are_the_same(tmp_path: Path) -> None:
    config = write_config(tmp_path, episodes=30_000, every=10_000)
    process = driver(config, tmp_path / "ray")
    pids = wait_for(running_task_pids, 120, "a worker computing a run")
    os.kill(pids[0], signal.SIGKILL)
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 0, stderr.decode()
    assert "4 runs computed, 0 already complete" in stdout.decode()
    local_run(config, tmp_path / "local")
    assert_same_results(tmp_path / "ray", tmp_path / "local")


def test_an_interrupted_driver_resumes_to_the_same_results(tmp_path: Path) -> None:
    config = write_config(tmp_path, episodes=30_000, every=10_000)
    out = tmp_path / "ray"
    process = driver(config, out)
    wait_for(lambda: list((out / "eval").glob("run-*.csv")) if (out / "eval").is_dir() else [], 120, "a stored run")
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=30)
    done = sorted(p.name for p in (out / "eval").glob("run-*.csv"))
    assert 1 <= len(done) < 4, done
    assert not (out / "summary.csv").exists(), "no summaries before every run is stored"
    result = pamdp.ray.run_experiment(config, out, address=ADDRESS, progress=False)
    assert len(result["skipped"]) == len(done) and len(result["computed"]) == 4 - len(done)
    local_run(config, tmp_path / "local")
    assert_same_results(out, tmp_path / "local")


SWEEP = """
[sweep]
algorithm.sarsa.gamma = [0.9, 0.99]
algorithm.sarsa.lambda = [0.1, 0.5]
"""

POINTS = [f"algorithm.sarsa.gamma={g},algorithm.sarsa.lambda={lam}" for g in (0.9, 0.99) for lam in (0.1, 0.5)]


def sweep_config(tmp_path: Path, runs: int) -> Path:
    config = write_config(tmp_path, episodes=300, extra=SWEEP)
    config.write_text(config.read_text().replace("runs = 4", f"runs = {runs}"))
    return config


def test_a_2x2_sweep_on_tune_writes_the_results_of_4_local_runs(tmp_path: Path) -> None:
    config = sweep_config(tmp_path, runs=1)
    result = pamdp.ray.run_experiment(config, tmp_path / "sweep", address=ADDRESS, progress=False)
    assert list(result["points"]) == POINTS
    for point in POINTS:
        gamma, lam = (float(part.split("=")[1]) for part in point.split(","))
        alone = {
            "name": f"ray-small/{point}",
            "label": point,
            "preset": "goal-fixed-sarsa-orig",
            "runs": 1,
            "episodes": 300,
            "seed": 7,
            "evaluation": {"every": 100, "episodes": 10},
            "overrides": {"algorithm": {"sarsa": {"gamma": gamma, "lambda": lam}}},
        }
        pamdp.run_experiment(alone, tmp_path / "local" / point, jobs=2)
        assert_same_results(tmp_path / "sweep" / point, tmp_path / "local" / point)
        assert result["points"][point]["computed"] == [0]
    csv = (tmp_path / "sweep" / "sweep.csv").read_text().splitlines()
    assert len(csv) == 5 and (tmp_path / "sweep" / "report.md").is_file()


class StopPoint(ray.tune.schedulers.FIFOScheduler):  # type: ignore[misc]
    """Stops every trial of one point at its first report, and lets the others run."""

    def __init__(self, point: str) -> None:
        super().__init__()
        self.point = point

    def on_trial_result(self, tune_controller: Any, trial: Any, result: dict[str, Any]) -> str:
        if trial.config["trial"]["point"] == self.point:
            return str(ray.tune.schedulers.TrialScheduler.STOP)
        return str(ray.tune.schedulers.TrialScheduler.CONTINUE)


def test_trials_stopped_early_are_recorded_and_left_out_of_the_summaries(tmp_path: Path) -> None:
    config = sweep_config(tmp_path, runs=1)
    out = tmp_path / "sweep"
    result = pamdp.ray.run_experiment(config, out, address=ADDRESS, scheduler=StopPoint(POINTS[1]), progress=False)
    stopped = json.loads((out / POINTS[1] / "manifest.json").read_text())["stopped"]
    assert stopped == [{"run": 0, "at_episode": 100}]
    assert result["points"][POINTS[1]]["runs"] == 0 and not list((out / POINTS[1] / "eval").glob("*.csv"))
    for point in (POINTS[0], POINTS[2], POINTS[3]):
        assert result["points"][point]["runs"] == 1
        assert "stopped" not in json.loads((out / point / "manifest.json").read_text())
    report = (out / "report.md").read_text()
    assert "| 0.9 | 0.5 | 0 | 1 | — | — | — |" in report, report
    resumed = pamdp.ray.run_experiment(config, out, address=ADDRESS, progress=False)
    assert resumed["points"][POINTS[1]]["computed"] == [0], "a later run computes the stopped runs"
    assert resumed["points"][POINTS[0]]["skipped"] == [0]


def test_a_sweep_with_asha_completes(tmp_path: Path) -> None:
    config = sweep_config(tmp_path, runs=1)
    out = tmp_path / "asha"
    result = pamdp.ray.run_experiment(config, out, address=ADDRESS, scheduler="asha", progress=False)
    total_complete = 0
    for point in POINTS:
        summary = result["points"][point]
        manifest = json.loads((out / point / "manifest.json").read_text())
        stopped = [s["run"] for s in manifest.get("stopped", [])]
        assert sorted(summary["computed"] + stopped) == [0], point
        assert summary["runs"] == len(summary["computed"])
        total_complete += summary["runs"]
    assert total_complete >= 1, "the best trials run to the end"
    assert (out / "report.md").is_file() and len((out / "sweep.csv").read_text().splitlines()) == 5


def test_bad_calls_are_refused_before_anything_runs(tmp_path: Path) -> None:
    config = write_config(tmp_path)
    with pytest.raises(ValueError, match="max_retries"):
        pamdp.ray.run_experiment(config, tmp_path / "x", address=ADDRESS, max_retries=-1)
    with pytest.raises(FileNotFoundError):
        pamdp.ray.run_experiment(tmp_path / "missing.toml", address=ADDRESS)
    with pytest.raises(ValueError, match="unknown scheduler"):
        pamdp.ray.run_experiment(sweep_config(tmp_path, 1), tmp_path / "y", address=ADDRESS, scheduler="hyperband")
