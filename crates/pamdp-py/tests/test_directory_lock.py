"""The lock a Ray driver holds on a results directory between opening and closing it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import pamdp
from pamdp import _core

CONFIG = {"name": "locked", "preset": "goal-fixed-sarsa-orig", "runs": 2, "episodes": 50}


def _resolved() -> str:
    resolved = _core.resolve_experiment(json.dumps(CONFIG), from_file=False)
    config: str = resolved["experiments"][0]["config"]
    return config


def test_an_opened_directory_refuses_other_writers_until_released(tmp_path: Path) -> None:
    config = _resolved()
    pending, lock = _core.open_experiment(config, str(tmp_path), False, False)
    assert pending == [0, 1]
    with pytest.raises(pamdp.Error, match="another pamdp process is writing this results directory"):
        _core.open_experiment(config, str(tmp_path), False, False)
    # Another process is refused too (the lock is the operating system's).
    script = (
        "import pamdp, sys\n"
        f"try:\n    pamdp.run_experiment({CONFIG!r}, out={str(tmp_path)!r})\n"
        "except pamdp.Error as e:\n    print(e); sys.exit(3)\n"
    )
    other = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert other.returncode == 3, other.stdout + other.stderr
    assert "another pamdp process" in other.stdout
    lock.release()
    lock.release()
    with _core.open_experiment(config, str(tmp_path), False, False)[1]:
        pass
    pamdp.run_experiment(CONFIG, out=str(tmp_path))
