"""The README's Python examples run as written: the first prints the sample's 9 strokes, the
second cuts a folder on a Dask cluster."""

import re
import shutil
import subprocess
import sys

import pytest

from conftest import REPO


def readme_examples():
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 2, "two Python examples in the README's Python section"
    return blocks


def test_the_readme_example_runs_and_prints_the_phases(tmp_path):
    code = readme_examples()[0]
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


def test_the_readme_dask_example_cuts_a_folder(tmp_path):
    pytest.importorskip("distributed")
    pytest.importorskip("pandas")
    code = readme_examples()[1]
    session = tmp_path / "session"
    session.mkdir()
    shutil.copy(REPO / "samples" / "rowing.c3d", session / "a.c3d")
    shutil.copy(REPO / "samples" / "rowing.c3d", session / "b.c3d")
    script = tmp_path / "folder_cut.py"
    script.write_text(code)
    out = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, check=True, capture_output=True, text=True
    ).stdout.splitlines()
    rows = [line.split() for line in out if line.startswith("session/")]
    assert rows == [["session/a.c3d", "9", "2.5"], ["session/b.c3d", "9", "2.5"]], out
