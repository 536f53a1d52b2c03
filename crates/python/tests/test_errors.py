"""Errors: the exception types, and their words: the keyword arguments of Python, never the
CLI's options."""

import re
import sys

import numpy as np
import pytest

import c3dcut


def test_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "nope.c3d"
    with pytest.raises(FileNotFoundError) as e:
        c3dcut.open(missing)
    assert e.value.filename == str(missing)


def test_a_folder_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        c3dcut.open(tmp_path)


def test_not_c3d_is_a_c3d_error_with_offset_and_path(tmp_path):
    bad = tmp_path / "notes.c3d"
    bad.write_bytes(b"x" * 600)
    with pytest.raises(c3dcut.C3dError) as e:
        c3dcut.open(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.offset == 1 and e.value.path == str(bad)
    assert str(e.value).startswith(f"{bad}: expected the C3D key 0x50 in header byte 1")


def test_truncated_file_is_a_c3d_error_at_the_end(sample, tmp_path):
    cut = tmp_path / "truncated.c3d"
    cut.write_bytes(sample.read_bytes()[:700])
    with pytest.raises(c3dcut.C3dError) as e:
        c3dcut.open(cut)
    assert isinstance(e.value.offset, int) and 512 <= e.value.offset <= 700
    at = e.value.offset
    assert f"at byte {at}" in str(e.value) or f"at byte {at:#x}" in str(e.value)


def test_c3d_error_defaults():
    assert issubclass(c3dcut.C3dError, ValueError)
    assert c3dcut.C3dError.offset is None and c3dcut.C3dError.path is None


def test_frames_outside_the_file(sample):
    f = c3dcut.open(sample)
    msg = f"{sample}: frames 0..10 are not within the file's frames 1..2500"
    with pytest.raises(ValueError, match="^" + msg.replace(".", r"\.") + "$"):
        f.points(frames=(0, 10))
    with pytest.raises(ValueError, match="frames 20..10 are not within"):
        c3dcut.crop(sample, "x.c3d", (20, 10))


def test_unknown_names(sample):
    f = c3dcut.open(sample)
    with pytest.raises(ValueError, match='no marker "LFNI"'):
        f.points(["LFIN", "LFNI"])
    with pytest.raises(ValueError, match='no analog channel "FZ"'):
        f.analogs("FZ")


def test_wrong_types_are_type_errors(sample):
    f = c3dcut.open(sample)
    with pytest.raises(TypeError):
        f.points(frames=5)
    with pytest.raises(TypeError):
        f.points(markers=3)
    with pytest.raises(TypeError):
        c3dcut.open(42)


def test_bad_convert_options_name_the_possible_values(sample, tmp_path):
    with pytest.raises(ValueError, match=r"invalid value 'vax' for 'processor' \[possible values: intel, dec, mips\]"):
        c3dcut.convert(sample, tmp_path / "o.c3d", processor="vax")
    with pytest.raises(ValueError, match=r"\[possible values: int16, float32\]"):
        c3dcut.convert(sample, tmp_path / "o.c3d", storage="float64")


def test_never_writes_over_its_input(sample, tmp_path):
    copy = tmp_path / "in.c3d"
    copy.write_bytes(sample.read_bytes())
    with pytest.raises(ValueError, match="refusing to write over an input file"):
        c3dcut.crop(copy, copy, (1, 10))
    assert copy.read_bytes() == sample.read_bytes()
    assert list(tmp_path.iterdir()) == [copy], "no temporary file left behind"


WALK = "gaitalytics-treadmill_events.c3d"


def error_paths(sample, tmp_path, walk):
    """Calls that must raise, each with the exception type it must raise."""
    f = c3dcut.open(sample)
    closed = c3dcut.open(sample)
    closed.close()
    exists = tmp_path / "exists.c3d"
    exists.write_bytes(b"")
    not_c3d = tmp_path / "notes.c3d"
    not_c3d.write_bytes(b"x" * 600)
    S = sample
    return [
        (FileNotFoundError, lambda: c3dcut.open(tmp_path / "missing.c3d")),
        (c3dcut.C3dError, lambda: c3dcut.open(not_c3d)),
        (TypeError, lambda: c3dcut.open(42)),
        (TypeError, lambda: f.points(5)),
        (TypeError, lambda: f.points([5])),
        (TypeError, lambda: f.points(frames=5)),
        (TypeError, lambda: f.points(frames=(1, "a"))),
        (TypeError, lambda: f.analogs(3.0)),
        (TypeError, lambda: f.times(frames=[1, 2, 3])),
        (ValueError, lambda: f.points("NOPE")),
        (ValueError, lambda: f.residuals(["LFIN", "LFNI"])),
        (ValueError, lambda: f.analogs("FZ")),
        (ValueError, lambda: f.points(frames=(0, 10))),
        (ValueError, lambda: f.analog_times(frames=(20, 10))),
        (ValueError, lambda: c3dcut.open(sample).point_data()),
        (ValueError, lambda: closed.points()),
        (ValueError, lambda: closed.frame_count),
        (FileExistsError, lambda: c3dcut.crop(S, exists, (1, 10))),
        (FileExistsError, lambda: c3dcut.convert(S, exists, storage="float32")),
        (ValueError, lambda: c3dcut.crop(S, S, (1, 10), force=True)),
        (ValueError, lambda: c3dcut.crop(S, tmp_path / "o.c3d", (10, 1))),
        (ValueError, lambda: c3dcut.convert(S, tmp_path / "o.c3d", processor="vax")),
        (ValueError, lambda: c3dcut.convert(S, tmp_path / "o.c3d", storage="float64")),
        (ValueError, lambda: c3dcut.cut(S, "LFIM", "ERGO")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGA")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN")),
        (ValueError, lambda: c3dcut.cut(S, signal="speed")),
        (ValueError, lambda: c3dcut.cut(S, reference="ERGO", signal="speed")),
        (ValueError, lambda: c3dcut.cut(S)),
        (ValueError, lambda: c3dcut.cut(S, "Subject:LFIN", "ERGO")),
        (ValueError, lambda: f.points("LFIN", index=1)),
        (TypeError, lambda: f.points(["LFIN"], index=0)),
        (ValueError, lambda: f.force_plates(plates=[3])),
        (TypeError, lambda: f.force_plates(cop_threshold=[5])),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", signal="planar:xy")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", signal="angle")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", signal="analog:")),
        (ValueError, lambda: c3dcut.cut(S, signal="analog:FZ")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", method="fast")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", boundary="mid")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", method="paper", lowpass=5.0)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", at_events="Catch", hysteresis=0.1)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", at_events="Catch", method="paper")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", context="Left")),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", min_phase=-1.0)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", lowpass=-1.0)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", max_gap=-1.0)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", hysteresis=5.0)),
        (ValueError, lambda: c3dcut.cut(S, "LFIN", "ERGO", frames=(0, 10))),
        (TypeError, lambda: c3dcut.cut(S, "LFIN", "ERGO", frames=5)),
        (TypeError, lambda: c3dcut.cut(S, 5)),
        (TypeError, lambda: c3dcut.cut(S, "LFIN", "ERGO", smooth=3)),
        (ValueError, lambda: c3dcut.cut(walk, "LHEE", signal="y", at_events="Foot Strike")),
        (ValueError, lambda: c3dcut.cut(walk, at_events="Left Foot Strike", context="Right")),
        (TypeError, lambda: c3dcut.summary_rows(5)),
        (ValueError, lambda: c3dcut.events(S)),
        (ValueError, lambda: c3dcut.events(S, detector="plates")),
        (ValueError, lambda: c3dcut.events(S, detector="fast")),
        (ValueError, lambda: c3dcut.events(S, threshold=-1.0)),
        (ValueError, lambda: c3dcut.events(walk, heel=("LHEEL", "RHEEL"))),
        (ValueError, lambda: c3dcut.events(walk, pelvis="NOPE", detector="markers")),
        (FileExistsError, lambda: c3dcut.write_events(S, exists, [{"label": "Catch", "time_s": 1.0}])),
    ]


def test_no_message_names_a_cli_option(sample, tmp_path, corpus):
    """Python's errors name keyword arguments (``context="Right"``, ``pass force=True``),
    never a CLI option (``--context``)."""
    messages = []
    for kind, call in error_paths(sample, tmp_path, corpus / WALK):
        with pytest.raises(kind) as e:
            call()
        messages.append(str(e.value))
    cli_words = [m for m in messages if re.search(r"--[A-Za-z]", m)]
    assert cli_words == [], cli_words
    assert len(messages) >= 45


def test_the_errors_name_the_keywords(sample, tmp_path, corpus):
    walk = corpus / WALK
    with pytest.raises(ValueError, match=r'name them with heel=\{"L": "NAME", "R": "NAME"\}$'):
        c3dcut.events(sample)
    with pytest.raises(ValueError, match=r'^.*: the "Foot Strike" events have 2 contexts: Right ×11, Left ×11; choose one: context="Right", or at_events="Right Foot Strike"$'):
        c3dcut.cut(walk, "LHEE", signal="y", at_events="Foot Strike")
    with pytest.raises(ValueError, match=r'at_events="Left Foot Strike" names the context "Left", but context="Right"$'):
        c3dcut.cut(walk, at_events="Left Foot Strike", context="Right")
    with pytest.raises(ValueError, match=r": min_phase=-1 is invalid: expected >= 0$"):
        c3dcut.cut(sample, "LFIN", "ERGO", min_phase=-1.0)
    with pytest.raises(ValueError, match=r": max_gap=-1 is invalid"):
        c3dcut.cut(sample, "LFIN", "ERGO", max_gap=-1.0)
    with pytest.raises(ValueError, match=r'signal="speed" needs marker= \(the moving marker\)$'):
        c3dcut.cut(sample, reference="ERGO", signal="speed")
    with pytest.raises(ValueError, match=r": nothing to cut: neither a signal nor events; pass marker= \(and reference=, for a distance\) or at_events=$"):
        c3dcut.cut(sample)
    out = tmp_path / "o.c3d"
    c3dcut.crop(sample, out, (1, 10))
    with pytest.raises(FileExistsError, match=r"^" + re.escape(f"{out}: already exists (pass force=True to overwrite)") + "$"):
        c3dcut.crop(sample, out, (1, 10))


def test_wrong_types_say_what_was_expected(sample):
    """The message says what was expected; PyO3 adds the argument's name as a note
    (``while processing 'markers'``), which pytest's ``match`` also sees."""
    f = c3dcut.open(sample)
    with pytest.raises(TypeError, match=r"^expected a name \(str\) or a list of names \(list of str\), got int") as e:
        f.points(5)
    if sys.version_info >= (3, 11):  # exception notes came in 3.11
        assert e.value.__notes__ == ["while processing 'markers'"]
    with pytest.raises(TypeError, match=r"got a list holding int"):
        f.cameras(["LFIN", 2])
    with pytest.raises(TypeError, match=r"^expected \(first, last\): a tuple of two frame numbers \(int or None\), got int"):
        f.analogs(frames=5)
    with pytest.raises(TypeError, match=r"got str at position 1"):
        f.times(frames=(1, "10"))
    with pytest.raises(TypeError, match=r"got tuple"):
        f.frame_numbers(frames=(1, 2, 3))
    # Lists are pairs too, as are None at either end.
    assert f.points("LFIN", frames=[1, 10]).shape == (10, 3)
    assert f.points("LFIN", frames=(None, 10)).shape == (10, 3)


def test_a_name_matching_several_labels_lists_their_positions(corpus):
    dup = corpus / "kinetics-duplicate_labels.c3d"
    f = c3dcut.open(dup)
    assert [i for i, label in enumerate(f.point_labels) if label == "T8"] == [0, 46, 47]
    with pytest.raises(ValueError, match=r'marker "T8" is ambiguous: it matches T8 \(position 0\), T8 \(position 46\), T8 \(position 47\); pick one with index=k \(0-based\)'):
        f.points("T8")
    with pytest.raises(ValueError, match="is ambiguous"):
        f.residuals([f.point_labels[1], "T8"])
    whole = f.points()
    for k, at in enumerate([0, 46, 47]):
        np.testing.assert_array_equal(f.points("T8", index=k), whole[:, at], err_msg=str(k))
        np.testing.assert_array_equal(f.cameras("T8", index=k), f.cameras()[:, at])
    with pytest.raises(ValueError, match=r'marker "T8" has no occurrence 3 \(from 0\): it matches 3 labels'):
        f.points("T8", index=3)
    with pytest.raises(TypeError, match="index= picks one occurrence of a single name"):
        f.points(["T8"], index=0)
    # The cut finds it ambiguous too, in the CLI's words for the CLI and in Python's here.
    with pytest.raises(ValueError, match=r'moving marker "T8" is ambiguous'):
        c3dcut.cut(dup, "T8", signal="z")
    # A name that matches one label takes index=0 only.
    assert f.points(f.point_labels[1], index=0).shape == (f.frame_count, 3)


def test_a_made_up_subject_prefix_is_an_unknown_name(sample):
    f = c3dcut.open(sample)
    with pytest.raises(ValueError, match=r'no marker "Subject:LFIN"; closest: LFIN'):
        f.points("Subject:LFIN")
    with pytest.raises(ValueError, match=r'no moving marker "Nobody:LFIN"; closest: LFIN'):
        c3dcut.cut(sample, "Nobody:LFIN", "ERGO")


def test_a_swapped_pair_of_letters_gets_the_closest_label(sample):
    with pytest.raises(ValueError, match=r'no marker "LFNI"; closest: LFIN \(of 4 markers; c3dcut.open\(path\).point_labels lists them\)$'):
        c3dcut.open(sample).points(["LFNI"])
