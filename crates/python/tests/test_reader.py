"""The reader on the bundled sample: attributes, arrays, selections, and agreement with the
CLI's ``export`` (the same scaling of points and analog channels)."""

import csv
import io
import subprocess

import numpy as np
import pytest

import c3dcut


def test_attributes_of_the_sample(sample):
    f = c3dcut.open(sample)
    assert (f.first_frame, f.last_frame, f.frame_count) == (1, 2500, 2500)
    assert (f.point_rate, f.analog_rate, f.analog_samples_per_frame) == (100.0, 1000.0, 10)
    assert f.point_labels == ["LFIN", "RFIN", "ERGO", "SEAT"]
    assert f.analog_labels == ["FORCE"]
    assert (f.point_units, f.processor, f.storage) == ("mm", "intel", "int16")
    assert f.warnings == []
    assert f.path == str(sample)
    assert "2500 frames" in repr(f)


def test_open_takes_str_and_pathlike(sample):
    assert c3dcut.open(str(sample)).frame_count == c3dcut.open(sample).frame_count


def test_events_are_dicts_in_time_order(sample):
    events = c3dcut.open(sample).events
    assert events, "the sample has catch events"
    assert set(events[0]) == {"label", "context", "time_s", "frame", "source"}
    times = [e["time_s"] for e in events]
    assert times == sorted(times)
    assert {e["source"] for e in events} == {"header", "parameters"}
    catch = [e for e in events if e["label"] == "Catch"]
    assert catch and all(e["context"] == "General" for e in catch)


def test_parameters_are_arrays_strings_and_lists(sample):
    p = c3dcut.open(sample).parameters
    assert list(p)[:2] == ["POINT", "ANALOG"]
    assert p["POINT"]["UNITS"] == "mm"
    assert p["POINT"]["LABELS"] == ["LFIN", "RFIN", "ERGO", "SEAT"]
    rate = p["POINT"]["RATE"]
    assert isinstance(rate, np.ndarray) and rate.dtype == np.float32 and float(rate) == 100.0
    assert p["POINT"]["USED"].dtype == np.int16 and int(p["POINT"]["USED"]) == 4
    assert p["ANALOG"]["SCALE"].shape == (1,)


def test_points_shape_dtype_and_selection(sample):
    f = c3dcut.open(sample)
    pts = f.points()
    assert pts.shape == (2500, 4, 3) and pts.dtype == np.float32
    two = f.points(["ERGO", "lfin"], frames=(100, 199))
    assert two.shape == (100, 2, 3)
    np.testing.assert_array_equal(two[:, 0], pts[99:199, 2])
    np.testing.assert_array_equal(two[:, 1], pts[99:199, 0])
    # A bare name drops the name axis; a list keeps it.
    np.testing.assert_array_equal(f.points("SEAT"), pts[:, 3])
    np.testing.assert_array_equal(f.points(["SEAT"]), pts[:, 3:4])
    assert f.points(frames=(None, 10)).shape == (10, 4, 3)
    assert f.points(frames=(2491, None)).shape == (10, 4, 3)


def test_residuals_and_cameras(sample):
    f = c3dcut.open(sample)
    res, cams = f.residuals(), f.cameras()
    assert res.shape == cams.shape == (2500, 4)
    assert res.dtype == np.float32 and cams.dtype == np.uint8
    valid = ~np.isnan(f.points()[:, :, 0])
    np.testing.assert_array_equal(~np.isnan(res), valid)


def export_csv(cli, *args):
    out = subprocess.run([cli, "export", *map(str, args)], check=True, capture_output=True)
    return list(csv.reader(io.StringIO(out.stdout.decode())))


def test_points_equal_the_cli_export(cli, sample):
    rows = export_csv(cli, sample)
    header, rows = rows[0], rows[1:]
    f = c3dcut.open(sample)
    pts = f.points()
    assert len(rows) == f.frame_count
    for label_index, label in enumerate(f.point_labels):
        col = header.index(f"{label}_x")
        theirs = np.array(
            [[float(r[col + k]) if r[col + k] else np.nan for k in range(3)] for r in rows],
            dtype=np.float32,
        )
        np.testing.assert_array_equal(pts[:, label_index], theirs)


def test_analogs_are_scaled_as_the_cli_export_scales_them(cli, sample):
    rows = export_csv(cli, sample, "--analog")
    header, rows = rows[0], rows[1:]
    f = c3dcut.open(sample)
    a = f.analogs()
    assert a.shape == (1, 25000) and a.dtype == np.float64
    theirs = np.array([float(r[header.index("FORCE")]) for r in rows], dtype=np.float32)
    # The CLI prints the float32 nearest each value (scales are stored as float32).
    np.testing.assert_array_equal(a[0].astype(np.float32), theirs)
    part = f.analogs("FORCE", frames=(11, 20))
    np.testing.assert_array_equal(part, a[0, 100:200])
    np.testing.assert_array_equal(f.analogs(["FORCE"], frames=(11, 20)), a[:, 100:200])


def test_crop_keeps_the_frames_and_their_numbers(sample, tmp_path):
    out = tmp_path / "part.c3d"
    assert c3dcut.crop(sample, out, (100, 199)) is None
    part, whole = c3dcut.open(out), c3dcut.open(sample)
    assert (part.first_frame, part.last_frame, part.frame_count) == (100, 199, 100)
    np.testing.assert_array_equal(part.points(), whole.points(frames=(100, 199)))
    np.testing.assert_array_equal(part.analogs(), whole.analogs(frames=(100, 199)))


@pytest.mark.parametrize("processor", ["intel", "dec", "mips"])
def test_convert_keeps_the_values(sample, tmp_path, processor):
    out = tmp_path / f"{processor}.c3d"
    c3dcut.convert(sample, out, processor=processor, storage="float32")
    conv, orig = c3dcut.open(out), c3dcut.open(sample)
    assert (conv.processor, conv.storage) == (processor, "float32")
    np.testing.assert_array_equal(conv.points(), orig.points())
    np.testing.assert_allclose(conv.analogs(), orig.analogs(), rtol=1e-6, atol=1e-9)


def test_convert_without_options_copies_the_file(sample, tmp_path):
    out = tmp_path / "copy.c3d"
    c3dcut.convert(sample, out)
    assert out.read_bytes() == sample.read_bytes()
