"""The docstrings' examples run as written (in a folder holding a copy of samples/), and
every public function and method has one."""

import doctest
import shutil

import pytest

import c3dcut
from conftest import REPO

PUBLIC = [
    c3dcut,
    c3dcut.open,
    c3dcut.crop,
    c3dcut.convert,
    c3dcut.cut,
    c3dcut.summary_rows,
    c3dcut.events,
    c3dcut.write_events,
    c3dcut.C3dFile,
    c3dcut.C3dFile.close,
    c3dcut.C3dFile.analog_units,
    c3dcut.C3dFile.frame_numbers,
    c3dcut.C3dFile.times,
    c3dcut.C3dFile.analog_times,
    c3dcut.C3dFile.points,
    c3dcut.C3dFile.residuals,
    c3dcut.C3dFile.cameras,
    c3dcut.C3dFile.analogs,
    c3dcut.C3dFile.point_data,
    c3dcut.C3dFile.force_plates,
]


@pytest.mark.parametrize("obj", PUBLIC, ids=lambda o: getattr(o, "__qualname__", o.__name__))
def test_docstring_examples_run(obj, tmp_path, monkeypatch):
    shutil.copytree(REPO / "samples", tmp_path / "samples")
    monkeypatch.chdir(tmp_path)
    finder = doctest.DocTestFinder(recurse=False)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    tests = finder.find(obj, name=getattr(obj, "__qualname__", obj.__name__), globs={"c3dcut": c3dcut})
    examples = sum(len(t.examples) for t in tests)
    assert examples > 0, f"{obj} has no example in its docstring"
    for t in tests:
        runner.run(t)
    result = runner.summarize(verbose=False)
    assert result.failed == 0
