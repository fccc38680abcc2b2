"""``pamdp.run_experiment``: configs from files and dicts, the summary, resuming, bad input."""

import math
from pathlib import Path

import numpy as np
import pytest

import pamdp

REPO = Path(__file__).resolve().parents[3]

SMALL = {
    "name": "py-small",
    "preset": "goal-fixed-sarsa-orig",
    "runs": 3,
    "episodes": 300,
    "seed": 5,
    "evaluation": {"every": 100, "episodes": 20},
}


def test_a_dict_config_runs_and_returns_the_summary(tmp_path):
    result = pamdp.run_experiment(SMALL, tmp_path / "out", jobs=2)
    assert (result["name"], result["runs"], result["episodes"], result["seed"]) == ("py-small", 3, 300, 5)
    assert result["computed"] == [0, 1, 2] and result["skipped"] == []
    curve = result["curve"]
    assert curve["episode"].tolist() == list(range(300))
    assert (curve["n"] == 3).all()
    assert np.isfinite(curve["cumulative_se"]).all()
    evals = result["evaluations"]
    assert evals["at_episode"].tolist() == [100, 200, 300]
    assert result["final"]["cumulative_mean"] == curve["cumulative_mean"][-1]
    assert result["final"]["greedy_success_rate"] == evals["success_rate"][-1]
    assert (tmp_path / "out" / "summary.csv").is_file() and (tmp_path / "out" / "manifest.json").is_file()


def test_results_do_not_depend_on_jobs_and_a_second_call_resumes(tmp_path):
    one = pamdp.run_experiment(SMALL, tmp_path / "a", jobs=1)
    two = pamdp.run_experiment(SMALL, tmp_path / "b", jobs=2)
    np.testing.assert_array_equal(one["curve"]["cumulative_mean"], two["curve"]["cumulative_mean"])
    again = pamdp.run_experiment(SMALL, tmp_path / "a")
    assert again["computed"] == [] and again["skipped"] == [0, 1, 2]
    assert (tmp_path / "a" / "runs" / "run-000.csv").read_bytes() == (
        tmp_path / "b" / "runs" / "run-000.csv"
    ).read_bytes()


def test_a_config_file_with_overrides_from_the_call(tmp_path):
    result = pamdp.run_experiment(
        REPO / "configs" / "paper" / "platform-qpamdp1.toml", tmp_path / "p", runs=2, episodes=10_100, jobs=2
    )
    assert (result["runs"], result["episodes"], result["label"]) == (2, 10_100, "Q-PAMDP(1)")
    assert 0.0 < result["final"]["cumulative_mean"] < 1.0
    assert not math.isnan(result["final"]["cumulative_se"])


@pytest.mark.parametrize(
    ("config", "error", "message"),
    [
        ({**SMALL, "preset": "goal-nothing"}, ValueError, "unknown preset `goal-nothing`"),
        ({**SMALL, "runz": 3}, ValueError, "runz"),
        ({**SMALL, "overrides": {"algorithm": {"sarsa": {"lamda": 0.2}}}}, ValueError, "algorithm.sarsa.lamda"),
        ({**SMALL, "runs": "many"}, ValueError, "key `runs`"),
        ({**SMALL, "runs": 0}, ValueError, "runs"),
        (3, TypeError, "config must be a path or a dict"),
        ({**SMALL, "sweep": {"algorithm": {"sarsa": {"lambda": [0.1, 0.5]}}}}, ValueError, "is a sweep"),
        ({**SMALL, "sweep": {"algorithm": {"sarsa": {"lambda": 0.1}}}}, ValueError, "expected a list of values"),
    ],
)
def test_bad_configs_raise_clear_errors(tmp_path, config, error, message):
    with pytest.raises(error, match=message):
        pamdp.run_experiment(config, tmp_path / "bad")


def test_a_missing_file_and_a_directory_of_another_config(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"nowhere\.toml"):
        pamdp.run_experiment(tmp_path / "nowhere.toml")
    pamdp.run_experiment(SMALL, tmp_path / "d", jobs=2)
    other = {**SMALL, "seed": 6}
    with pytest.raises(pamdp.Error, match="holds results of a different config"):
        pamdp.run_experiment(other, tmp_path / "d")
    assert pamdp.run_experiment(other, tmp_path / "d", force=True)["seed"] == 6


def test_ctrl_c_stops_the_runs_and_keeps_what_finished(tmp_path, sigint_after):
    # One run takes seconds: had the signal been seen only after the runs, their files would exist.
    long = {**SMALL, "name": "py-long", "preset": "goal-qpamdp1-orig", "runs": 4, "episodes": 200_000}
    sigint_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        pamdp.run_experiment(long, tmp_path / "stopped", jobs=1)
    assert not list((tmp_path / "stopped" / "runs").glob("*.csv")), "the run in progress is not written"
