"""``C3dFile.force_plates()`` against ``c3dcut export --forces`` (the same library): every
value of every plate on a corpus file, NaN exactly where the CSV cell is empty, and the
options (plates, frames, baseline, cop_threshold) as the CLI's flags."""

import math
import subprocess

import numpy as np
import pytest

import c3dcut

WALK = "opensim-walking2.c3d"
QUANTITIES = [("force", "F"), ("moment", "M"), ("cop", "COP"), ("free_moment", "T")]


def forces_csv(cli, path, *args):
    done = subprocess.run(
        [str(cli), "export", str(path), "--forces", *args], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    header = lines[0].split(",")
    rows = [[float(c) if c else math.nan for c in l.split(",")] for l in lines[1:]]
    return header, np.array(rows, dtype=np.float64)


def assert_like_csv(plates, header, rows):
    """Each plate's arrays are the CSV's columns: the CSV prints float32 digits."""
    assert [p.number for p in plates] == sorted(
        {int(h[2 : h.index("_")]) for h in header[3:]}
    )
    for p in plates:
        for attr, short in QUANTITIES:
            values = getattr(p, attr)
            assert values.dtype == np.float64 and values.shape == (len(rows), 3)
            for k, axis in enumerate("xyz"):
                column = rows[:, header.index(f"FP{p.number}_{short}{axis}")]
                np.testing.assert_array_equal(
                    values[:, k].astype(np.float32), column.astype(np.float32)
                )


@pytest.fixture(scope="module")
def walk(corpus):
    return c3dcut.open(corpus / WALK)


def test_every_value_is_the_cli_exports(cli, corpus, walk):
    plates = walk.force_plates()
    assert len(plates) == 2 and all(isinstance(p, c3dcut.ForcePlate) for p in plates)
    header, rows = forces_csv(cli, corpus / WALK)
    assert len(rows) == walk.frame_count * walk.analog_samples_per_frame == 9992
    assert_like_csv(plates, header, rows)
    p = plates[0]
    assert (p.number, p.type, p.channels) == (1, 2, [1, 2, 3, 4, 5, 6])
    assert plates[1].channels == [7, 8, 9, 10, 11, 12]
    assert p.corners.shape == (4, 3) and p.corners.dtype == np.float64
    np.testing.assert_allclose(p.centre, p.corners.mean(axis=0))
    assert p.origin.shape == (3,)
    assert np.isnan(p.cop).any() and not np.isnan(p.cop).all()
    assert (np.isnan(p.cop) == np.isnan(p.free_moment)).all()
    assert not np.isnan(p.force).any()
    assert repr(p).startswith("<ForcePlate 1 type 2")


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({"plates": [2]}, ["--plates", "2"]),
        ({"frames": (600, 700)}, ["--frames", "600..700"]),
        ({"baseline": True, "cop_threshold": "20"}, ["--baseline", "--cop-threshold", "20"]),
        ({"cop_threshold": 20.0}, ["--cop-threshold", "20"]),
        ({"cop_threshold": "1%", "plates": [1]}, ["--cop-threshold", "1%", "--plates", "1"]),
    ],
)
def test_options_are_the_clis_flags(cli, corpus, walk, kwargs, flags):
    header, rows = forces_csv(cli, corpus / WALK, *flags)
    assert_like_csv(walk.force_plates(**kwargs), header, rows)


def test_a_window_keeps_the_whole_files_threshold(walk):
    whole = walk.force_plates()[1]
    part = walk.force_plates([2], frames=(600, 700))[0]
    spf = walk.analog_samples_per_frame
    start = (600 - walk.first_frame) * spf
    np.testing.assert_array_equal(part.cop, whole.cop[start : start + 101 * spf])


def test_a_file_without_plates_gives_none(sample):
    assert c3dcut.open(sample).force_plates() == []


def test_bad_requests_raise_value_error(walk, sample):
    with pytest.raises(ValueError, match="no force plate 3"):
        walk.force_plates([3])
    with pytest.raises(ValueError, match="cop_threshold"):
        walk.force_plates(cop_threshold="five")
    with pytest.raises(ValueError, match="frames"):
        walk.force_plates(frames=(0, 5000))
    with pytest.raises(ValueError):
        c3dcut.open(sample).force_plates([1])


def test_the_librarys_warnings_are_python_warnings(walk):
    # walking2's FORCE_PLATFORM:ZERO is [1, 0]: the baseline falls back to the first frames.
    with pytest.warns(UserWarning, match="ZERO"):
        walk.force_plates(baseline=True)


def test_the_readmes_force_plate_example_prints_what_it_shows(corpus, tmp_path):
    import re
    import shutil
    import sys

    from conftest import REPO

    section = (REPO / "README.md").read_text().split("## Force plates and OpenSim", 1)[1]
    section = section.split("\n## ", 1)[0]
    code, shown = re.findall(r"```python\n(.*?)```\n\n```text\n(.*?)```", section, re.S)[0]
    shutil.copy(corpus / WALK, tmp_path / "walk.c3d")
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, check=True, capture_output=True, text=True
    )
    assert out.stdout == shown
    assert "ZERO" in out.stderr, "the baseline's fallback is a warning"
