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

# OpenSim logs to ./opensim.log unless told not to: no file left in the checkout.
opensim.Logger.removeFileSink()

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


def storage_table(path):
    """An OpenSim ``Storage`` (a .mot or .sto) as (labels without time, times, values)."""
    st = opensim.Storage(str(path))
    names = st.getColumnLabels()
    labels = [names.get(i) for i in range(names.getSize())]
    assert labels[0] == "time"
    times = opensim.ArrayDouble()
    st.getTimeColumn(times)
    columns = []
    for label in labels[1:]:
        column = opensim.ArrayDouble()
        st.getDataColumn(label, column)
        columns.append([column.get(i) for i in range(column.getSize())])
    t = np.array([times.get(i) for i in range(times.getSize())])
    return labels[1:], t, np.array(columns, dtype=np.float64).T


def read_mot_text(path):
    """The MOT's numbers as its text holds them, for comparison with what OpenSim read."""
    with open(path) as f:
        lines = f.read().splitlines()
    body = lines[lines.index("endheader") + 1 :]
    return body[0].split("\t"), np.array([[float(c) for c in l.split("\t")] for l in body[1:]])


@pytest.fixture(scope="module")
def grf(cli, walk, tmp_path_factory):
    """walking2's MOT and its `export --forces` CSV."""
    tmp = tmp_path_factory.mktemp("grf")
    mot, csv = tmp / "walk.mot", tmp / "forces.csv"
    export(cli, walk, "--mot", "-o", mot)
    export(cli, walk, "--forces", "-o", csv)
    return mot, csv


def test_opensim_reads_every_row_of_our_mot_as_our_export(grf):
    mot, csv = grf
    labels, times, values = storage_table(mot)
    header, text_values = read_mot_text(mot)
    assert labels == header[1:] and len(labels) == 18
    assert labels[:9] == [
        "ground_force_1_vx", "ground_force_1_vy", "ground_force_1_vz",
        "ground_force_1_px", "ground_force_1_py", "ground_force_1_pz",
        "ground_torque_1_x", "ground_torque_1_y", "ground_torque_1_z",
    ]
    assert len(times) == len(text_values) == 9992  # every analog sample
    np.testing.assert_array_equal(times, text_values[:, 0])
    np.testing.assert_array_equal(values, text_values[:, 1:])
    names, ours = read_csv(csv)
    np.testing.assert_array_equal(times, ours[:, 2])
    for n in (1, 2):
        col = lambda q: ours[:, names.index(f"FP{n}_{q}")]
        mcol = lambda q: values[:, labels.index(q.format(n=n))]
        loaded = ~np.isnan(col("COPx"))
        assert loaded.any() and not loaded.all()
        for k, axis in enumerate("xyz"):
            # The force as written in both: the same float32 digits.
            np.testing.assert_array_equal(
                mcol(f"ground_force_{{n}}_v{axis}")[loaded], col(f"F{axis}")[loaded]
            )
            # mm and N·mm in the CSV, m and N·m in the MOT (both float32 digits).
            for mot_label, csv_label in (
                (f"ground_force_{{n}}_p{axis}", f"COP{axis}"),
                (f"ground_torque_{{n}}_{axis}", f"T{axis}"),
            ):
                np.testing.assert_allclose(
                    mcol(mot_label)[loaded] * 1000, col(csv_label)[loaded], rtol=2e-7, atol=1e-9
                )
        # Below the COP threshold, all nine values of that plate are 0.
        for q in ("ground_force_{n}_v", "ground_force_{n}_p", "ground_torque_{n}_"):
            for axis in "xyz":
                assert (mcol(q + axis)[~loaded] == 0).all()


def matched_rows(times, std_times):
    """Our row for each of the standard's rows, matched by time."""
    rows = [np.flatnonzero(np.abs(times - t) < 1e-9) for t in std_times]
    assert all(len(r) == 1 for r in rows)
    return np.array([r[0] for r in rows])


def test_our_mot_matches_opensims_grf_standards(grf, corpus):
    """Rows matched by time. The MOT (m, N·m, converted back to mm and N·mm) where a plate is
    loaded: force 1e-3 N, COP 1e-3 mm, free moment 1e-3 N·mm, against
    ``std_cop_walking2_grfs.sto``; below the threshold the MOT's values are 0 and the
    standard's are not, so those rows are the CSV's: its force at every row, and its moment
    about the plate's centre (float32 digits of ~1e5 N·mm) against ``std_walking2_grfs.sto``."""
    mot, csv = grf
    labels, times, values = storage_table(mot)
    names, ours = read_csv(csv)
    s_labels, s_times, s_cop = storage_table(corpus / "opensim" / "std_cop_walking2_grfs.sto")
    c_labels, c_times, s_centre = storage_table(corpus / "opensim" / "std_walking2_grfs.sto")
    assert c_labels == s_labels
    np.testing.assert_array_equal(s_times, c_times)
    rows = matched_rows(times, s_times)
    ours, values = ours[rows], values[rows]
    every = np.ones(len(rows), dtype=bool)
    compared = 0
    for n in (1, 2):
        loaded = ~np.isnan(ours[:, names.index(f"FP{n}_COPx")])
        every &= loaded
        for k, axis in enumerate("xyz"):
            std_cop = lambda q: s_cop[:, s_labels.index(f"{q}{n}_{k + 1}")]
            mot = lambda q: values[:, labels.index(q.format(n=n, a=axis))]
            assert np.abs(mot("ground_force_{n}_v{a}") - std_cop("f"))[loaded].max() <= 1e-3
            cop = mot("ground_force_{n}_p{a}") * 1000
            assert np.abs(cop - std_cop("p"))[loaded].max() <= 1e-3, (n, axis)
            torque = mot("ground_torque_{n}_{a}") * 1000
            assert np.abs(torque - std_cop("m"))[loaded].max() <= 1e-3, (n, axis)
            force = ours[:, names.index(f"FP{n}_F{axis}")]
            assert np.abs(force - std_cop("f")).max() <= 1e-3
            std_m = s_centre[:, s_labels.index(f"m{n}_{k + 1}")]
            moment = ours[:, names.index(f"FP{n}_M{axis}")]
            assert np.abs(moment - std_m).max() <= 1e-6 * np.abs(std_m).max() + 1e-3
            compared += loaded.sum()
    # Both feet on the plates at once is rare in this walk: one standard row, compared above.
    assert every.sum() >= 1 and compared >= 3 * 15, compared


def test_the_readmes_external_loads_apply_our_mot(cli, walk, tmp_path, monkeypatch):
    """The README's ExternalLoads.xml, with the MOT its commands write, loads into a model
    with the two feet's bodies: each ExternalForce finds its columns, and OpenSim's force,
    point and torque at a sample's time are the MOT's values there."""
    from conftest import REPO

    readme = (REPO / "README.md").read_text()
    section = readme.split("## Force plates and OpenSim", 1)[1]
    xml = section.split("```xml\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "loads.xml").write_text(xml)
    export(cli, walk, "--mot", "--y-up", "-o", "walk_grf.mot")
    model = opensim.Model()
    for name in ("calcn_r", "calcn_l"):
        body = opensim.Body(name, 1.0, opensim.Vec3(0), opensim.Inertia(1, 1, 1))
        model.addBody(body)
        model.addJoint(opensim.FreeJoint(name + "_free", model.getGround(), body))
    loads = opensim.ExternalLoads("loads.xml", True)
    assert loads.getSize() == 2 and loads.getDataFileName() == "walk_grf.mot"
    model.addModelComponent(loads)
    model.initSystem()
    labels, times, values = storage_table(tmp_path / "walk_grf.mot")
    for k, (n, t) in enumerate([(1, 3.0), (2, 2.5)]):  # right on plate 1, left on plate 2
        force = loads.get(k)
        assert force.getAppliedToBodyName() == ("calcn_r", "calcn_l")[k]
        (row,) = np.flatnonzero(np.abs(times - t) < 1e-9)
        at = lambda q: [values[row, labels.index(f"{q.format(n=n)}{a}")] for a in "xyz"]
        assert at("ground_force_{n}_v")[1] > 200, "the foot is on the plate then"
        for got, want in (
            (force.getForceAtTime(t), at("ground_force_{n}_v")),
            (force.getPointAtTime(t), at("ground_force_{n}_p")),
            (force.getTorqueAtTime(t), at("ground_torque_{n}_")),
        ):
            np.testing.assert_allclose([got.get(i) for i in range(3)], want, atol=1e-6)
