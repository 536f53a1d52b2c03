"""The typed results: every name in ``__all__`` exists at runtime, and the TypedDicts name the
keys the results really have (required ones always, ``total=False`` ones sometimes)."""

import typing
import warnings

import c3dcut


def keys(td):
    """(required, optional) keys of a TypedDict, mix-ins included."""
    return set(td.__required_keys__), set(td.__optional_keys__)


def check(td, value, seen_optional):
    """``value`` has every required key of ``td`` and nothing it does not name; nested
    TypedDicts are checked too."""
    required, optional = keys(td)
    assert required <= set(value), (td.__name__, required - set(value))
    assert set(value) <= required | optional, (td.__name__, set(value) - required - optional)
    seen_optional.update((td.__name__, k) for k in optional & set(value))
    hints = typing.get_type_hints(td)
    for key, v in value.items():
        for kind in [hints[key], *typing.get_args(hints[key])]:
            if typing.get_origin(kind) in (list, typing.List):
                (item,) = typing.get_args(kind)
                if hasattr(item, "__required_keys__") and isinstance(v, list):
                    for x in v:
                        check(item, x, seen_optional)
            elif hasattr(kind, "__required_keys__") and isinstance(v, dict):
                check(kind, v, seen_optional)


def test_every_exported_name_exists():
    for name in c3dcut.__all__:
        assert hasattr(c3dcut, name), name
    assert "Warning" not in c3dcut.__all__, "no name shadows the builtin Warning"
    assert issubclass(c3dcut.C3dWarning, UserWarning)
    assert c3dcut.Event.__required_keys__ == c3dcut.FileEvent.__required_keys__


def test_the_cut_results_have_the_keys_their_types_name(sample, corpus, tmp_path):
    walk = corpus / "gaitalytics-treadmill_events.c3d"
    results = [
        c3dcut.cut(sample, "LFIN", "ERGO"),
        c3dcut.cut(sample, "LFIN", "ERGO", method="paper", frames=(200, 2000)),
        c3dcut.cut(sample, "LFIN", "ERGO", at_events="Catch", context="General", out_dir=tmp_path / "p"),
        c3dcut.cut(sample, signal="analog:FORCE"),
        c3dcut.cut(walk, at_events="Left Foot Strike"),
    ]
    seen = set()
    for r in results:
        check(c3dcut.CutResult, r, seen)
    # Each total=False key shows up in some result.
    assert {("CutResult", "window"), ("CutResult", "sampling"), ("Phase", "local")} <= seen
    flags = [f for r in results for p in r["phases"] for f in p["flags"]]
    assert flags and all(set(f) - {"kind"} <= c3dcut.PhaseFlag.__optional_keys__ for f in flags)


def test_the_file_facts_have_the_keys_their_types_name(sample, tmp_path):
    f = c3dcut.open(sample)
    for e in f.events:
        check(c3dcut.FileEvent, e, set())
    truncated = tmp_path / "t.c3d"
    truncated.write_bytes(sample.read_bytes()[:3000])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t = c3dcut.open(truncated)
    assert t.warnings
    for w in t.warnings:
        check(c3dcut.FileWarning, w, set())
    for row in c3dcut.summary_rows(c3dcut.cut(sample, "LFIN", "ERGO")):
        check(c3dcut.SummaryRow, row, set())
