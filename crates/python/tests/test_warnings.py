"""Damage surfaces: ``open``, ``crop``, ``convert`` and ``cut`` emit each of the file's
warnings once per call as a ``C3dWarning`` (a ``UserWarning`` with ``.code``, ``.offset``,
``.path``); the methods of an open file emit nothing; the cut's report starts its
``warnings`` with the file's and names the truncation; its duration is never -0.0."""

import math
import warnings

import pytest

import c3dcut


@pytest.fixture
def truncated(sample, tmp_path):
    """The first 3000 bytes of the sample: 28 of its 2500 frames."""
    out = tmp_path / "truncated.c3d"
    out.write_bytes(sample.read_bytes()[:3000])
    return out


def caught(call):
    """What `call` returns, and the warnings it emitted (every one, none filtered)."""
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        result = call()
    return result, [w for w in seen]


def test_open_emits_each_warning_once(truncated):
    f, seen = caught(lambda: c3dcut.open(truncated))
    assert f.frame_count == 28
    assert len(f.warnings) == 1 and len(seen) == 1
    w, expected = seen[0], f.warnings[0]
    assert w.category is c3dcut.C3dWarning and issubclass(c3dcut.C3dWarning, UserWarning)
    warning = w.message
    assert isinstance(warning, c3dcut.C3dWarning)
    assert (warning.code, warning.offset, warning.path) == (expected["code"], expected["offset"], str(truncated))
    assert str(warning) == f"{truncated}: {expected['message']} [{expected['code']}]"
    assert warning.code == "frame-count" and "holds 28" in str(warning)
    assert w.filename == __file__, "the warning points at the caller's line"


def test_methods_of_an_open_file_emit_nothing(truncated):
    f, _ = caught(lambda: c3dcut.open(truncated))
    _, seen = caught(lambda: (f.points(), f.analogs(), f.times(), f.warnings, f.events, f.parameters, f.point_labels))
    assert seen == []


def test_crop_convert_and_cut_emit_them_once_per_call(truncated, tmp_path):
    calls = [
        lambda: c3dcut.crop(truncated, tmp_path / "part.c3d", (1, 10), force=True),
        lambda: c3dcut.convert(truncated, tmp_path / "conv.c3d", storage="float32", force=True),
        lambda: c3dcut.cut(truncated, "LFIN", "ERGO"),
    ]
    for call in calls:
        for _ in range(2):
            _, seen = caught(call)
            assert [(type(w.message), w.message.code) for w in seen] == [(c3dcut.C3dWarning, "frame-count")]
    # The output of a crop is whole: no warning.
    _, seen = caught(lambda: c3dcut.open(tmp_path / "part.c3d"))
    assert seen == []


def test_the_default_filter_shows_it(truncated):
    with warnings.catch_warnings(record=True) as seen:
        warnings.resetwarnings()
        warnings.simplefilter("default")
        c3dcut.open(truncated)
    assert len(seen) == 1
    with pytest.warns(c3dcut.C3dWarning, match=r"truncated\.c3d: the file is truncated: it claims 2500 frames but the data section holds 28; reading 28 \[frame-count\]"):
        c3dcut.open(truncated)


def test_warnings_as_errors_raise(truncated):
    with warnings.catch_warnings():
        warnings.simplefilter("error", c3dcut.C3dWarning)
        with pytest.raises(c3dcut.C3dWarning):
            c3dcut.open(truncated)


def test_the_cut_report_starts_with_the_read_warnings(truncated):
    f, _ = caught(lambda: c3dcut.open(truncated))
    report, seen = caught(lambda: c3dcut.cut(truncated, "LFIN", "ERGO"))
    assert [w.message.code for w in seen] == ["frame-count"]
    assert report["warnings"][: len(f.warnings)] == f.warnings
    truncation = report["warnings"][0]
    assert truncation["code"] == "frame-count" and truncation["offset"] == f.warnings[0]["offset"]
    assert truncation["message"].startswith("the file is truncated: it claims 2500 frames")
    assert "holds 28" in truncation["message"]
    assert report["totals"]["phases"] == 0
    duration = report["totals"]["duration_s"]
    assert duration == 0.0 and math.copysign(1.0, duration) == 1.0, "never -0.0"


def test_a_whole_file_emits_nothing(sample):
    _, seen = caught(lambda: (c3dcut.open(sample), c3dcut.cut(sample, "LFIN", "ERGO")))
    assert seen == []


def test_events_emit_the_files_warnings_too(truncated, tmp_path):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        with pytest.raises(ValueError, match="no left heel marker"):
            c3dcut.events(truncated)
    assert [(type(w.message), w.message.code) for w in seen] == [(c3dcut.C3dWarning, "frame-count")]
    _, seen = caught(
        lambda: c3dcut.write_events(truncated, tmp_path / "marked.c3d", [{"label": "Catch", "time_s": 0.1}])
    )
    assert [w.message.code for w in seen][:1] == ["frame-count"]
    assert all(isinstance(w.message, c3dcut.C3dWarning) for w in seen)
