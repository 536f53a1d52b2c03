"""``c3dcut.events`` returns the events ``c3dcut events --json`` lists, and
``c3dcut.write_events`` writes the file ``c3dcut events -o`` writes (issue 23)."""

import json
import subprocess
import warnings

import pytest

import c3dcut

WALK = "btkdata-MAC_Gait.c3d"
VICON = "c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d"


def cli_events(cli, *args):
    out = subprocess.run(
        [str(cli), "events", *map(str, args), "--json"], check=True, capture_output=True
    )
    return json.loads(out.stdout)


@pytest.mark.parametrize("name", [WALK, VICON])
def test_events_equal_the_cli_json(cli, corpus, name):
    path = corpus / name
    theirs = cli_events(cli, path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ours = c3dcut.events(path)
    assert ours == theirs["events"]
    assert len(ours) >= 8
    assert {e["label"] for e in ours} == {"Foot Strike", "Foot Off"}
    assert all(list(e) == ["label", "context", "time_s", "frame", "detector", "plate"]
               for e in ours)


def test_options_equal_the_cli_flags(cli, corpus):
    path = corpus / WALK
    theirs = cli_events(cli, path, "--from", "markers", "--frames", "1..300",
                        "--heel", "L=LHEE,R=RHEE", "--threshold", "30")
    for heel in (("LHEE", "RHEE"), {"L": "LHEE", "R": "RHEE"}, {"right": "RHEE", "left": "LHEE"}):
        ours = c3dcut.events(path, detector="markers", frames=(None, 300), heel=heel,
                             threshold=30.0)
        assert ours == theirs["events"]


def test_bad_arguments_are_value_errors(corpus, sample):
    with pytest.raises(ValueError, match="'detector'"):
        c3dcut.events(corpus / WALK, detector="zeni")
    with pytest.raises(ValueError, match="both sides"):
        c3dcut.events(corpus / WALK, heel={"L": "LHEE"})
    with pytest.raises(ValueError, match="no left heel marker"):
        c3dcut.events(sample)
    with pytest.raises(ValueError, match="no force plates"):
        c3dcut.events(sample, detector="plates")


def test_write_events_writes_what_the_cli_writes(cli, corpus, tmp_path):
    path = corpus / WALK
    mine, theirs = tmp_path / "py.c3d", tmp_path / "cli.c3d"
    written = c3dcut.write_events(path, mine)
    subprocess.run([str(cli), "events", str(path), "-o", str(theirs)], check=True,
                   capture_output=True)
    assert mine.read_bytes() == theirs.read_bytes()
    assert written == c3dcut.events(path)
    back = [e for e in c3dcut.open(mine).events if e["source"] == "parameters"]
    assert [(e["label"], e["context"], e["frame"]) for e in back] == \
        [(e["label"], e["context"], e["frame"]) for e in written]
    # An existing output needs force=True; the input is never the output.
    with pytest.raises(FileExistsError):
        c3dcut.write_events(path, mine)
    c3dcut.write_events(path, mine, force=True)
    with pytest.raises(ValueError, match="input"):
        c3dcut.write_events(mine, mine, force=True)


def test_write_events_keeps_the_files_events_and_replaces_on_request(sample, tmp_path):
    out = tmp_path / "marked.c3d"
    own = c3dcut.open(sample).events
    near = [{"label": "Catch", "context": "General", "time_s": 1.06},
            {"label": "Catch", "context": "General", "time_s": 2.0}]
    with pytest.warns(UserWarning, match="kept-existing"):
        written = c3dcut.write_events(sample, out, near)
    assert [e["time_s"] for e in written] == [2.0]
    assert len(c3dcut.open(out).events) == len(own) + 1
    written = c3dcut.write_events(sample, out, near, replace=True, force=True)
    back = c3dcut.open(out).events
    assert [e["time_s"] for e in written] == [1.06, 2.0]
    # The header's Catc events went with the Catch ones.
    assert [(e["label"], e["source"]) for e in back] == [("Catch", "parameters")] * 2
    with pytest.raises(ValueError, match="255"):
        many = [{"label": "X", "time_s": k * 0.05} for k in range(300)]
        c3dcut.write_events(sample, out, many, force=True)
    with pytest.raises(ValueError, match="time_s"):
        c3dcut.write_events(sample, out, [{"label": "X"}], force=True)
