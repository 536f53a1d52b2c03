"""OpenSim as a real client of ``c3dcut export --trc`` and ``--mot``: OpenSim 4.6's own readers
(``TimeSeriesTableVec3`` for TRC, ``Storage`` for MOT) read the files the CLI writes for the
corpus's ``opensim-walking2.c3d``, every row with the numbers of our CSV export, and the files
are compared with the standards OpenSim's own C3D reader is tested against
(``$C3D_CORPUS/opensim/``, from opensim-core's tests)."""

import math
import subprocess

import numpy as np
import pytest

opensim = pytest.importorskip(
    "opensim", reason="OpenSim's Python package is not installed (pip install opensim==4.6)"
)

WALK = "opensim-walking2.c3d"


@pytest.fixture(scope="module")
def walk(corpus):
    return corpus / WALK


def export(cli, *args):
    """Runs ``c3dcut export`` and returns its stderr; it must succeed."""
    done = subprocess.run(
        [str(cli), "export", *map(str, args)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    return done.stderr


def read_csv(path):
    """A CSV export as (header, float array), empty cells as NaN."""
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        rows = [
            [float(c) if c else math.nan for c in line.rstrip("\n").split(",")]
            for line in f
        ]
    return header, np.array(rows, dtype=np.float64)


def vec3_table(table):
    """A ``TimeSeriesTableVec3`` as (labels, times, (rows, markers, 3) array)."""
    labels = list(table.getColumnLabels())
    times = np.array(table.getIndependentColumn())
    # Each step held in a name: SWIG's getMatrix() is a view into the flattened table, which
    # must outlive it (a temporary would be freed under it).
    flat = table.flatten()
    values = np.array(flat.getMatrix().to_numpy(), dtype=np.float64)
    return labels, times, values.reshape(len(times), len(labels), 3)


def test_opensim_reads_every_frame_of_our_trc_as_our_export(cli, walk, tmp_path):
    trc, csv = tmp_path / "walk.trc", tmp_path / "walk.csv"
    export(cli, walk, "--trc", "-o", trc)
    export(cli, walk, "-o", csv)
    header, ours = read_csv(csv)
    labels, times, xyz = vec3_table(opensim.TimeSeriesTableVec3(str(trc)))
    names = [h[:-2] for h in header[2::3]]
    assert labels == names and len(labels) == 44
    assert len(times) == len(ours) == 1249
    # The same decimal text on both sides: equal doubles, not merely close ones.
    np.testing.assert_array_equal(times, ours[:, 1])
    np.testing.assert_array_equal(xyz.reshape(len(times), -1), ours[:, 2:])
    assert np.isnan(xyz).any(), "walking2 has occluded markers: empty cells read as NaN"
    table = opensim.TimeSeriesTableVec3(str(trc))
    assert table.getTableMetaDataAsString("Units") == "mm"
    assert table.getTableMetaDataAsString("DataRate") == "250"
    assert table.getTableMetaDataAsString("OrigDataStartFrame") == "1"


def sig5(v):
    """One unit in the 5th significant digit of ``v``, the standard's last digit. Not half a
    unit: the standard was rounded twice (56.681496 is 56.682 there, through 56.6815)."""
    return 10.0 ** (math.floor(math.log10(abs(v))) - 4) if v else 0.0


def test_our_trc_matches_opensims_marker_standard(cli, walk, corpus, tmp_path):
    trc = tmp_path / "walk.trc"
    export(cli, walk, "--trc", "-o", trc)
    labels, times, xyz = vec3_table(opensim.TimeSeriesTableVec3(str(trc)))
    std = corpus / "opensim" / "std_walking2_markers.trc"
    s_labels, s_times, s_xyz = vec3_table(opensim.TimeSeriesTableVec3(str(std)))
    assert sorted(s_labels) == sorted(labels)
    compared = 0
    for i, t in enumerate(s_times):
        (k,) = np.flatnonzero(np.abs(times - t) < 1e-9)  # rows matched by time
        for m, name in enumerate(s_labels):
            want, got = s_xyz[i, m], xyz[k, labels.index(name)]
            assert np.isnan(want).all() == np.isnan(got).all(), (t, name, want, got)
            if np.isnan(want).any():
                continue
            for w, g in zip(want, got):
                # The standard has 5 significant digits; ours agree to its last one.
                assert abs(w - g) <= sig5(w) * 1.000001, (t, name, want, got)
                compared += 1
    # Every value the standard has was compared (126 rows: every 10th frame, and the last).
    assert len(s_times) == 126 and compared == np.isfinite(s_xyz).sum() > 8000
