"""``point_data()``: a read-only view into the file's map, for Intel float32 files."""

import numpy as np
import pytest

import c3dcut


@pytest.fixture
def float_file(sample, tmp_path):
    out = tmp_path / "float.c3d"
    c3dcut.convert(sample, out, processor="intel", storage="float32")
    return out


def test_point_data_views_the_map_without_copying(float_file):
    f = c3dcut.open(float_file)
    a, b = f.point_data(), f.point_data()
    assert a.shape == (f.frame_count, len(f.point_labels), 4) and a.dtype == np.float32
    assert np.shares_memory(a, b), "two views of one map"
    assert a.base is not None and a.base is not f, "the array keeps the map alive, not the file object"
    assert not a.flags.writeable and not a.flags.owndata
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1.0


def test_point_data_holds_the_decoded_points(float_file):
    f = c3dcut.open(float_file)
    raw, pts = f.point_data(), f.points()
    valid = raw[:, :, 3] >= 0
    np.testing.assert_array_equal(raw[:, :, :3][valid], pts[valid])
    assert np.isnan(pts[~valid]).all()


def test_point_data_outlives_its_file_object(float_file):
    view = c3dcut.open(float_file).point_data()
    # The file object is gone from Python's names but lives on as the array's base.
    assert np.isfinite(view[:, :, :3]).any()


def test_point_data_refuses_other_encodings_and_says_why(sample, tmp_path):
    with pytest.raises(ValueError, match=r"needs an Intel float32 file; this one is intel int16"):
        c3dcut.open(sample).point_data()
    dec = tmp_path / "dec.c3d"
    c3dcut.convert(sample, dec, processor="dec", storage="float32")
    with pytest.raises(ValueError, match=r"DEC \(VAX\) floats are not IEEE"):
        c3dcut.open(dec).point_data()
