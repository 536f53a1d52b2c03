"""The time axis: ``times()``, ``analog_times()``, ``frame_numbers()`` and ``analog_units``,
on the file's clock (time 0 is frame 0 in a file numbered from 0, frame 1 otherwise), equal
to the ``time`` and ``frame`` columns of the CLI's ``export`` once parsed, on the sample, on
a file numbered from 0 and on one numbered from 10."""

import csv
import io
import subprocess

import numpy as np
import pytest

import c3dcut


def export_columns(cli, path, *args):
    """The ``frame`` and ``time`` columns of ``c3dcut export PATH ARGS`` (CSV), parsed."""
    out = subprocess.run(
        [str(cli), "export", str(path), *args], check=True, capture_output=True, text=True
    ).stdout
    rows = list(csv.reader(io.StringIO(out)))
    header, rows = rows[0], rows[1:]
    frames = np.array([int(r[header.index("frame")]) for r in rows], dtype=np.int64)
    times = np.array([float(r[header.index("time")]) for r in rows], dtype=np.float64)
    return frames, times


@pytest.fixture
def numbered_from_10(sample, tmp_path):
    """The sample's frames 10..2500, cropped by c3dcut: a file numbered from 10."""
    out = tmp_path / "from10.c3d"
    c3dcut.crop(sample, out, (10, None))
    return out


@pytest.fixture
def numbered_from_0(sample, tmp_path):
    """The sample numbered from 0, as OptiTrack numbers its files: header words 4 and 5 (the
    first and last frame) of a copy set to 0 and 2499, then the whole file rewritten by
    c3dcut's writer (float32), which keeps a first frame of 0."""
    data = bytearray(sample.read_bytes())
    word = lambda n: (n).to_bytes(2, "little")
    assert data[6:10] == word(1) + word(2500), "the sample's frames are 1..2500"
    data[6:10] = word(0) + word(2499)
    patched = tmp_path / "patched.c3d"
    patched.write_bytes(bytes(data))
    out = tmp_path / "from0.c3d"
    c3dcut.convert(patched, out, storage="float32")
    return out


@pytest.fixture(params=["sample", "numbered_from_0", "numbered_from_10"])
def numbered(request):
    return request.getfixturevalue(request.param)


def test_times_equal_the_export_time_column(cli, numbered):
    f = c3dcut.open(numbered)
    frames, times = export_columns(cli, numbered)
    t = f.times()
    assert t.dtype == np.float64 and t.shape == (f.frame_count,)
    np.testing.assert_array_equal(t, times)
    n = f.frame_numbers()
    assert n.dtype == np.int64
    np.testing.assert_array_equal(n, frames)
    assert n[0] == f.first_frame and n[-1] == f.last_frame
    # A window: the same values, numbered as in the file.
    a, b = f.first_frame + 5, f.first_frame + 104
    np.testing.assert_array_equal(f.times(frames=(a, b)), times[5:105])
    np.testing.assert_array_equal(f.frame_numbers(frames=(a, b)), frames[5:105])
    wa, wb = export_columns(cli, numbered, "--frames", f"{a}..{b}")
    np.testing.assert_array_equal(f.times(frames=(a, b)), wb)


def test_analog_times_equal_the_export_analog_time_column(cli, numbered):
    f = c3dcut.open(numbered)
    frames, times = export_columns(cli, numbered, "--analog")
    t = f.analog_times()
    assert t.dtype == np.float64
    assert t.shape == (f.frame_count * f.analog_samples_per_frame,) == f.analogs()[0].shape
    np.testing.assert_array_equal(t, times)
    a, b = f.first_frame + 5, f.first_frame + 14
    window = f.analog_times(frames=(a, b))
    assert window.shape == f.analogs("FORCE", frames=(a, b)).shape == (100,)
    np.testing.assert_array_equal(window, times[50:150])


def test_the_clock_rule(sample, numbered_from_0, numbered_from_10):
    """Time 0 is frame 0 in a file numbered from 0, frame 1 otherwise: ``(n - 1) / rate``
    would be a frame off in the first. ``first_frame``'s docstring says so."""
    doc = " ".join(c3dcut.C3dFile.first_frame.__doc__.split())
    assert "time 0 is frame 0 in a file numbered from 0, and frame 1 otherwise" in doc
    zero, ten, one = (c3dcut.open(p) for p in (numbered_from_0, numbered_from_10, sample))
    assert (zero.first_frame, ten.first_frame, one.first_frame) == (0, 10, 1)
    assert zero.times()[0] == 0.0 and zero.frame_numbers()[0] == 0
    assert ten.times()[0] == 9 / 100 and one.times()[0] == 0.0
    np.testing.assert_array_equal(zero.times(), zero.frame_numbers() / zero.point_rate)
    np.testing.assert_array_equal(ten.times(), (ten.frame_numbers() - 1) / ten.point_rate)
    # The events are on the same clock.
    for f in (zero, ten, one):
        for e in f.events:
            if f.first_frame <= e["frame"] <= f.last_frame:
                at = f.times(frames=(e["frame"], e["frame"]))[0]
                assert abs(at - e["time_s"]) <= 0.5 / f.point_rate, e


def test_analog_units(sample, corpus):
    assert c3dcut.open(sample).analog_units == ["N"]
    # No ANALOG:UNITS at all: "" for each of the 6 channels.
    f = c3dcut.open(corpus / "c3dorg-s28-dynamic.C3D")
    assert "UNITS" not in f.parameters["ANALOG"]
    assert f.analog_units == [""] * len(f.analog_labels) == [""] * 6
    # 30 units for 32 channels: the last two are "".
    with pytest.warns(c3dcut.C3dWarning):
        f = c3dcut.open(corpus / "c3dorg-s18-bad_parameter_section.c3d")
    units = f.parameters["ANALOG"]["UNITS"]
    assert len(units) == 30 and len(f.analog_units) == 32
    assert f.analog_units[:30] == [u.strip() for u in units] and f.analog_units[30:] == ["", ""]


def test_times_of_a_window_outside_the_file(sample):
    with pytest.raises(ValueError, match="not within the file's frames 1..2500"):
        c3dcut.open(sample).times(frames=(0, 10))
