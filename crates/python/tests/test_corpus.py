"""Values against the corpus's two reference readers, ezc3d 1.7.2 and py-c3d 0.6.0
(``$C3D_CORPUS/reference/*.json``): on every file both read, every value on which the two
agree must be ours too. Where they disagree, one of them is wrong (the corpus README lists
their known faults) and the value is not compared here; the Rust corpus tests settle those
from the specification."""

import json
import math

import numpy as np
import pytest

import c3dcut

# The corpus holds files with vendor quirks: their warnings are expected here.
pytestmark = pytest.mark.filterwarnings("ignore::c3dcut.C3dWarning")

SCALARS = [
    "first_frame",
    "frame_count",
    "point_count",
    "point_rate",
    "analog_channels",
    "analog_rate",
    "analog_samples_per_frame",
]


def close(a, b):
    """Within 1e-3 relative (at least 1e-3 absolute), as the Rust corpus tests compare."""
    return abs(a - b) <= 1e-3 * max(abs(a), abs(b), 1.0)


def labels(values):
    return [str(v).rstrip() for v in values]


class Comparison:
    """The values of one file compared, and the mismatches found."""

    def __init__(self, name):
        self.name, self.values, self.mismatches = name, 0, []

    def check(self, what, ok, detail=""):
        self.values += 1
        if not ok:
            self.mismatches.append(f"{self.name}: {what}: {detail}")


def ours_of(f):
    return {
        "first_frame": f.first_frame,
        "frame_count": f.frame_count,
        "point_count": len(f.point_labels),
        "point_rate": f.point_rate,
        "analog_channels": len(f.analog_labels),
        "analog_rate": f.analog_rate,
        "analog_samples_per_frame": f.analog_samples_per_frame,
    }


def compare_file(path, ez, py):
    c = Comparison(path.name)
    f = c3dcut.open(path)
    ours = ours_of(f)
    for key in SCALARS:
        a, b = ez.get(key), py.get(key)
        if a is not None and b is not None and close(a, b):
            c.check(key, close(ours[key], a), f"ours {ours[key]} theirs {a}")
    params = f.parameters
    for key, group, mine in [
        ("point_labels", "POINT", f.point_labels),
        ("analog_labels", "ANALOG", f.analog_labels),
    ]:
        a, b = ez.get(key), py.get(key)
        if a == [] and "LABELS" not in params.get(group, {}):
            # The file has no labels: the readers give none, we number them (the corpus
            # README allows both).
            continue
        if a is not None and b is not None and labels(a) == labels(b):
            c.check(key, labels(mine) == labels(a), f"ours {mine} theirs {a}")
    pts = f.points()
    valid = ~np.isnan(pts[:, :, 0])
    for idx, e_xyz in (ez.get("points_at") or {}).items():
        p_xyz = (py.get("points_at") or {}).get(idx)
        i = int(idx)
        if p_xyz is None or i >= len(pts):
            continue
        for j in range(len(e_xyz[0])):
            e = [e_xyz[k][j] for k in range(3)]
            p = [p_xyz[k][j] for k in range(3)] if j < len(p_xyz[0]) else None
            if p is None or j >= pts.shape[1]:
                continue
            if all(v is None for v in e + p):
                c.check("points_at", not valid[i, j], f"frame index {i} point {j}: ours {pts[i, j]} theirs invalid")
            elif None not in e + p and all(close(a, b) for a, b in zip(e, p)):
                mine = pts[i, j]
                ok = valid[i, j] and all(close(float(m), a) for m, a in zip(mine, e))
                c.check("points_at", ok, f"frame index {i} point {j}: ours {mine} theirs {e}")
    e_valid, p_valid = ez.get("point_valid_frames"), py.get("point_valid_frames")
    if e_valid and p_valid:
        counts = valid.sum(axis=0)
        for j, (a, b) in enumerate(zip(e_valid, p_valid)):
            if a == b and j < len(counts):
                c.check("point_valid_frames", counts[j] == a, f"point {j}: ours {counts[j]} theirs {a}")
    e_means, p_means = ez.get("point_means"), py.get("point_means")
    if e_means and p_means:
        for k in range(3):
            for j, (a, b) in enumerate(zip(e_means[k], p_means[k])):
                if a is None or b is None or not close(a, b) or j >= pts.shape[1] or not valid[:, j].any():
                    continue
                mine = float(pts[valid[:, j], j, k].astype(np.float64).mean())
                c.check("point_means", close(mine, a), f"point {j} axis {k}: ours {mine} theirs {a}")
    analogs = f.analogs()
    spf = f.analog_samples_per_frame
    for idx, e_vals in (ez.get("analogs_at") or {}).items():
        p_vals = (py.get("analogs_at") or {}).get(idx)
        i = int(idx)
        if p_vals is None:
            continue
        for ch, (a, b) in enumerate(zip(e_vals, p_vals)):
            if a is None or b is None or not close(a, b):
                continue
            ok = ch < analogs.shape[0] and i * spf < analogs.shape[1]
            mine = float(analogs[ch, i * spf]) if ok else None
            c.check("analogs_at", ok and close(mine, a), f"frame index {i} channel {ch}: ours {mine} theirs {a}")
    e_means, p_means = ez.get("analog_means"), py.get("analog_means")
    if e_means and p_means:
        for ch, (a, b) in enumerate(zip(e_means, p_means)):
            if a is None or b is None or not close(a, b):
                continue
            ok = ch < analogs.shape[0] and analogs.shape[1] > 0
            mine = float(analogs[ch].mean()) if ok else None
            c.check("analog_means", ok and close(mine, a), f"channel {ch}: ours {mine} theirs {a}")
    return c


def test_values_agree_with_ezc3d_and_py_c3d_where_they_agree(corpus):
    compared, agreeing, values, mismatches = [], [], 0, []
    for ref in sorted((corpus / "reference").glob("*.json")):
        r = json.loads(ref.read_text())
        ez, py = r.get("ezc3d") or {}, r.get("pyc3d") or {}
        if "error" in ez or "error" in py or not ez or not py:
            continue
        c = compare_file(corpus / r["file"], ez, py)
        compared.append(c.name)
        values += c.values
        mismatches += c.mismatches
        if not c.mismatches:
            agreeing.append(c.name)
    print(
        f"\ncorpus: {len(compared)} files read by both ezc3d and py-c3d compared, "
        f"{len(agreeing)} agreeing on every value the two agree on ({values} values compared)"
    )
    assert len(compared) >= 40, f"only {len(compared)} reference files compared"
    assert not mismatches, "\n".join(mismatches[:40])
    assert len(agreeing) == len(compared)
