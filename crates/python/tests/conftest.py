"""Shared fixtures: the repository's files, the corpus of vendor files, the CLI binary."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SAMPLE = REPO / "samples" / "rowing.c3d"


def corpus_dir():
    """The shared corpus: ``$C3D_CORPUS``, or ``../shared/c3d-corpus`` beside the checkout."""
    env = os.environ.get("C3D_CORPUS")
    path = Path(env) if env else REPO.parent / "shared" / "c3d-corpus"
    return path if (path / "MANIFEST.tsv").is_file() else None


@pytest.fixture(scope="session")
def corpus():
    path = corpus_dir()
    if path is None:
        pytest.skip(
            "no C3D corpus: set C3D_CORPUS to the shared corpus folder (with MANIFEST.tsv) "
            "to run the comparisons with ezc3d and py-c3d"
        )
    return path


@pytest.fixture(scope="session")
def cli():
    """The c3dcut binary: ``$C3DCUT_BIN``, or the debug build of this checkout (built once)."""
    env = os.environ.get("C3DCUT_BIN")
    if env:
        return Path(env)
    if shutil.which("cargo") is None:
        pytest.skip("no cargo to build the c3dcut CLI (or set C3DCUT_BIN)")
    subprocess.run(
        ["cargo", "build", "--quiet", "--bin", "c3dcut"], cwd=REPO, check=True
    )
    return REPO / "target" / "debug" / "c3dcut"


@pytest.fixture
def sample():
    return SAMPLE
