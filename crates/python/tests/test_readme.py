"""The README's Python example runs as written and prints the sample's 9 strokes."""

import re
import shutil
import subprocess
import sys

from conftest import REPO


def readme_example():
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1, "one Python example in the README's Python section"
    return blocks[0]


def test_the_readme_example_runs_and_prints_the_phases(tmp_path):
    code = readme_example()
    assert len(code.strip().splitlines()) <= 10
    shutil.copytree(REPO / "samples", tmp_path / "samples")
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, check=True, capture_output=True, text=True
    ).stdout.splitlines()
    assert out[0] == "2500 frames at 100.0 Hz: (2500, 1, 3)"
    phases = [line.split() for line in out[1:]]
    assert [p[0] for p in phases] == [str(k) for k in range(1, 10)]
    assert phases[0][1:3] == ["105", "356"]
    assert list(tmp_path.iterdir()) == [tmp_path / "samples"], "the example writes no file"
