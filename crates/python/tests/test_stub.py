"""The stub (``c3dcut/__init__.pyi``) matches the module: mypy's stubtest, run on the
installed package from outside the checkout, finds nothing, with no allowlist (the private
extension module ``c3dcut._c3dcut`` is checked through the names ``c3dcut`` re-exports)."""

import subprocess
import sys

import pytest


def test_stubtest_finds_nothing(tmp_path):
    pytest.importorskip("mypy", reason="mypy is not installed (CI installs mypy==2.5.0)")
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "c3dcut", "--mypy-config-file", "/dev/null"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.startswith("Success: no issues found"), run.stdout
