"""The README's Python example runs as printed."""

import os
import re
from pathlib import Path

README = Path(__file__).resolve().parents[3] / "README.md"


def test_the_readme_python_example_runs(tmp_path):
    section = README.read_text().split("\n## Python\n", 1)[1]
    example = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert "pamdp.QPAMDP" in example and "render_episode" in example
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        namespace: dict = {}
        exec(compile(example, str(README), "exec"), namespace)
    finally:
        os.chdir(cwd)
    assert namespace["agent"].trained_episodes >= 20_000
    assert namespace["frame"].shape == (200, 720, 3)
    assert (tmp_path / "platform-episode" / "episode.gif").is_file()
