"""A folder of trials cut on Dask: a per-file options table (the sample, and the corpus's
treadmill walk, wheelchair racing and knee-flexion trials, each with its own options) run on
a ``distributed.LocalCluster`` of two worker processes, and compared through pandas with
one CLI ``cut --summary`` run per row, concatenated: the strings equal, the numbers equal as
float64. Also ``summary_rows`` itself."""

import subprocess

import numpy as np
import pytest

import c3dcut
import workers

pd = pytest.importorskip("pandas")

#: Each file with its own options: the keyword arguments of ``c3dcut.cut``.
TABLE = [
    ("SAMPLE", {"marker": "LFIN", "reference": "ERGO"}),
    ("gaitalytics-treadmill_events.c3d", {"marker": "LKneeAngles", "signal": "x", "at_events": "Foot Strike", "context": "Left"}),
    ("kinetics-racing_propulsion.c3d", {"marker": "GloveL1", "signal": "x"}),
    ("biobuddy-right_knee_functional.c3d", {"marker": "RLM", "reference": "RGT", "boundary": "max", "lowpass": 6.0}),
]

STRINGS = ["file", "flags", "events"]


def table(sample, corpus):
    return [(str(sample if name == "SAMPLE" else corpus / name), options) for name, options in TABLE]


def cli_flags(options):
    """The CLI's flags for ``cut``'s keyword arguments (``at_events`` → ``--at-events``)."""
    flags = []
    for key, value in options.items():
        flags += ["--" + key.replace("_", "-"), str(value)]
    return flags


def cli_summary(cli, rows, tmp_path):
    """One ``c3dcut cut PATH ... --summary`` run per row, the CSVs concatenated."""
    parts = []
    for k, (path, options) in enumerate(rows):
        out = tmp_path / f"summary{k}.csv"
        subprocess.run(
            [str(cli), "cut", path, *cli_flags(options), "--no-files", "--summary", str(out)],
            check=True,
            capture_output=True,
        )
        parts.append(pd.read_csv(out, dtype=str, keep_default_na=False))
    return pd.concat(parts, ignore_index=True)


def assert_same_table(ours, theirs):
    """Strings equal; every other column equal as float64 (an empty cell is NaN); the
    outlier column's ``true``/``false`` are the booleans."""
    assert list(ours.columns) == list(theirs.columns)
    assert len(ours) == len(theirs)
    for column in theirs.columns:
        if column in STRINGS:
            assert ours[column].tolist() == theirs[column].tolist(), column
        elif column == "outlier":
            assert ours[column].tolist() == (theirs[column] == "true").tolist()
        else:
            expected = theirs[column].replace("", np.nan).astype(np.float64)
            got = ours[column].astype(np.float64)
            np.testing.assert_array_equal(got.to_numpy(), expected.to_numpy(), err_msg=column)


def test_summary_rows_equal_the_cli_summary(cli, sample, corpus, tmp_path):
    rows = table(sample, corpus)
    ours = pd.DataFrame([r for row in rows for r in workers.summary(row)])
    theirs = cli_summary(cli, rows, tmp_path)
    assert_same_table(ours, theirs)
    # Every file gives phases, and the text cells are exercised.
    assert ours.groupby("file").size().to_dict() == theirs.groupby("file").size().to_dict()
    assert len(set(ours["file"])) == 4
    assert (ours["flags"] != "").any() and (ours["events"] != "").any()


def test_summary_rows_of_a_list_of_results(sample):
    one = c3dcut.cut(sample, "LFIN", "ERGO")
    rows = c3dcut.summary_rows([one, one])
    assert rows == c3dcut.summary_rows(one) * 2
    assert list(rows[0]) == [
        "file", "phase", "start_frame", "end_frame", "frames", "duration_s", "max", "min",
        "mean", "rate_per_min", "rms_from_mean", "outlier", "flags", "events",
    ]
    assert rows[4]["flags"] == "gap 12 frames bridged"
    with pytest.raises(TypeError, match="expected a result of c3dcut.cut"):
        c3dcut.summary_rows([one, 3])


def test_a_folder_cut_on_a_local_cluster(cli, sample, corpus, tmp_path):
    distributed = pytest.importorskip("distributed")
    db = pytest.importorskip("dask.bag")
    rows = table(sample, corpus)
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        # As the README shows it: a bag of (path, options), cut on the workers.
        bag = db.from_sequence(rows, npartitions=len(rows)).map(workers.summary).flatten()
        summary = pd.DataFrame(bag.compute())
        # The work ran in the workers' processes, not here.
        pids = client.run(lambda: __import__("os").getpid())
        assert len(pids) == 2
        # C3dFile objects travel to the workers too (pickled as their path and stamp).
        digests = client.gather(client.map(workers.digest, [c3dcut.open(p) for p, _ in rows]))
    assert_same_table(summary, cli_summary(cli, rows, tmp_path))
    assert digests == [workers.digest(c3dcut.open(p)) for p, _ in rows]
