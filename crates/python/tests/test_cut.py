"""``c3dcut.cut`` returns what ``c3dcut cut --json`` prints, key for key and value for value,
and writes the same phase files."""

import json
import subprocess

import pytest

import c3dcut


def cli_json(cli, *args):
    out = subprocess.run(
        [str(cli), "cut", *map(str, args), "--json"], check=True, capture_output=True
    )
    return json.loads(out.stdout)


def test_cut_equals_the_cli_json_on_the_sample(cli, sample):
    path = str(sample)
    theirs = cli_json(cli, path, "--marker", "LFIN", "--reference", "ERGO", "--no-files")
    ours = c3dcut.cut(path, "LFIN", "ERGO")
    assert ours == theirs
    assert list(ours) == list(theirs), "the same keys in the same order"
    assert len(ours["phases"]) == 9


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({"method": "paper"}, ["--method", "paper"]),
        ({"boundary": "max"}, ["--boundary", "max"]),
        ({"frames": (500, 1500)}, ["--frames", "500..1500"]),
        ({"frames": (None, 1200), "lowpass": 6.0}, ["--frames", "..1200", "--lowpass", "6"]),
        ({"signal": "planar:xy", "max_gap": 0.5}, ["--signal", "planar:xy", "--max-gap", "0.5"]),
        ({"signal": "speed", "min_phase": 1.0}, ["--signal", "speed", "--min-phase", "1"]),
    ],
)
def test_cut_options_equal_the_cli_flags(cli, sample, kwargs, flags):
    path = str(sample)
    theirs = cli_json(cli, path, "-m", "LFIN", "-r", "ERGO", *flags, "--no-files")
    assert c3dcut.cut(path, "LFIN", "ERGO", **kwargs) == theirs


def test_cut_at_events_equals_the_cli_on_the_sample(cli, sample):
    path = str(sample)
    theirs = cli_json(cli, path, "--at-events", "Catch", "--context", "General", "-m", "LFIN", "-r", "ERGO", "--no-files")
    assert c3dcut.cut(path, "LFIN", "ERGO", at_events="Catch", context="General") == theirs


def test_cut_at_events_on_the_treadmill_walk(cli, corpus):
    walk = str(corpus / "gaitalytics-treadmill_events.c3d")
    theirs = cli_json(
        cli, walk, "--at-events", "Foot Strike", "--context", "Left", "-m", "LKneeAngles", "--signal", "x", "--no-files"
    )
    ours = c3dcut.cut(walk, "LKneeAngles", at_events="Foot Strike", context="Left", signal="x")
    assert ours == theirs
    assert len(ours["phases"]) == 10, "the 10 cycles between 11 Left Foot Strikes"
    # Without a marker, only the durations: still the CLI's report.
    theirs = cli_json(cli, walk, "--at-events", "Left Foot Strike", "--no-files")
    assert c3dcut.cut(walk, at_events="Left Foot Strike") == theirs


def test_cut_writes_the_phase_files_the_cli_writes(cli, sample, tmp_path):
    ours_dir, cli_dir = tmp_path / "ours", tmp_path / "cli"
    report = c3dcut.cut(sample, "LFIN", "ERGO", out_dir=ours_dir)
    cli_json(cli, sample, "-m", "LFIN", "-r", "ERGO", "-o", cli_dir)
    names = sorted(p.name for p in ours_dir.iterdir())
    assert names == sorted(p.name for p in cli_dir.iterdir())
    assert len(names) == len(report["phases"]) == 9
    for name in names:
        assert (ours_dir / name).read_bytes() == (cli_dir / name).read_bytes(), name
    first = c3dcut.open(ours_dir / names[0])
    assert (first.first_frame, first.last_frame) == (105, 356)
    with pytest.raises(FileExistsError, match=r"already exists \(pass force=True to overwrite\)$"):
        c3dcut.cut(sample, "LFIN", "ERGO", out_dir=ours_dir)
    c3dcut.cut(sample, "LFIN", "ERGO", out_dir=ours_dir, force=True)


def test_cut_without_out_dir_writes_nothing(sample, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    c3dcut.cut(sample, "LFIN", "ERGO")
    assert list(tmp_path.iterdir()) == []
    assert not (sample.parent / "rowing_phases").exists()


def test_cut_errors_name_the_keyword_arguments(sample):
    with pytest.raises(ValueError, match=r'no moving marker "LFIM"; closest: LFIN'):
        c3dcut.cut(sample, "LFIM", "ERGO")
    with pytest.raises(ValueError, match="lowpass tunes the robust method; the paper's method has no options"):
        c3dcut.cut(sample, "LFIN", "ERGO", method="paper", lowpass=5.0)
    with pytest.raises(ValueError, match=r"invalid value 'fast' for 'method' \[possible values: paper, robust\]"):
        c3dcut.cut(sample, "LFIN", "ERGO", method="fast")
    with pytest.raises(ValueError, match="'at_events' cannot be used with 'hysteresis'"):
        c3dcut.cut(sample, "LFIN", "ERGO", at_events="Catch", hysteresis=0.1)
    with pytest.raises(ValueError, match="'context' needs 'at_events'"):
        c3dcut.cut(sample, "LFIN", "ERGO", context="Left")
    with pytest.raises(ValueError, match=r'signal="distance" needs reference= \(the static reference marker\)$'):
        c3dcut.cut(sample, "LFIN")
    with pytest.raises(ValueError, match="invalid value 'angle' for 'signal'"):
        c3dcut.cut(sample, "LFIN", "ERGO", signal="angle")
    with pytest.raises(TypeError, match="unexpected keyword argument 'smooth'"):
        c3dcut.cut(sample, "LFIN", "ERGO", smooth=3)
    with pytest.raises(FileNotFoundError):
        c3dcut.cut(sample.parent / "missing.c3d", "LFIN", "ERGO")
