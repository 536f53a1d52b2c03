#!/usr/bin/env python3
"""Checks that ezc3d and py-c3d read our files as we say they are.

    python check.py --c3dcut BIN WORKDIR [--corpus DIR]

WORKDIR holds .c3d files and expected.json (written by `cargo run --example interop_files`).
A file listed in expected.json is compared with the values of the model it was written from; any
other .c3d file in WORKDIR (crops and conversions made by `c3dcut`) is compared with what our own
reader says it holds (`c3dcut info --json`, `c3dcut export --csv`, `c3dcut params --json`).

With --corpus, every corpus file that ezc3d or py-c3d reads (its `reference/<file>.json` has a
reader section without "error") is converted with `c3dcut convert` into each of the six
encodings and cropped with `c3dcut crop` to its middle half; each result is read by both peer
readers and compared with what our reader says the *source* holds (the crop's events excepted:
they come from our reader on the crop). Both readers also read the source itself: a deviation on
our file is excused only when that reader shows the same deviation (or fails) on the source, or
when it is one of the known faults below and the reader's values are exactly what that fault
predicts.

Every file is also checked for self-consistency through each reader's own view of its header and
parameters (the writer's derived values): POINT:USED, RATE, SCALE (sign = storage), FRAMES,
LONG_FRAMES, TRIAL:ACTUAL_START/END_FIELD, DATA_START against header word 9 and the file's size,
ANALOG:USED / RATE against header words 3 and 10, and no py-c3d warning about any of them.

One line per file and reader: `ok`, `ok (...)` with what was excused and why, `skipped: reason`
or `FAIL: detail`. The last line is `N passed, M failed, K skipped`; exit status 1 when M > 0.

Known faults of the peer readers (see ../shared/c3d-corpus/README.md), applied here and nowhere
else, each shown by the reader's values matching the fault's prediction:
- ezc3d reads no MIPS file: skipped.
- ezc3d mishandles files of more than 65535 frames: it takes POINT:FRAMES = 0xFFFF to mean "read
  to the end of the file" and counts the 512-byte block padding as extra frames. Its count must
  be the frames that fit between DATA_START and the end of the file.
- ezc3d takes the absolute value of ANALOG:OFFSET and ignores ANALOG:FORMAT UNSIGNED: on channels
  with a negative offset word (and in unsigned files) its values must be (raw - |OFFSET|) x SCALE
  x GEN_SCALE, raw read as signed.
- py-c3d computes the first frame from TRIAL:ACTUAL_START_FIELD with x65535 instead of x65536:
  when that field's high word is not 0, its first frame must be low + high x 65535.
- py-c3d's `point_labels` / `analog_labels` and its analog transform read only LABELS, SCALE and
  OFFSET (255 entries); the continuations LABELS2, SCALE2, OFFSET2 ... are read here through its
  own parameter API (labels) or by giving it the full arrays (analog transform). That is not a
  skip: the data are still decoded by py-c3d.
"""

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np

try:
    import ezc3d
except ImportError:  # reported per file
    ezc3d = None
try:
    import c3d as pyc3d
except ImportError:
    pyc3d = None

ENCODINGS = [(p, s) for p in ("intel", "dec", "mips") for s in ("int16", "float32")]


# ---------------------------------------------------------------------------------------------
# What the file should hold


def run(binary, *args):
    out = subprocess.run([binary, *args], check=True, capture_output=True, text=True)
    return out.stdout


def param_values(params, group, name):
    """The values of GROUP:NAME, NAME2, NAME3 ... from `c3dcut params --json`, concatenated."""
    for g in params["groups"]:
        if g["name"].upper() != group:
            continue
        by_name = {p["name"].upper(): p for p in g["parameters"]}
        if name not in by_name:
            return None
        vals = []
        k = 1
        while True:
            p = by_name.get(name if k == 1 else f"{name}{k}")
            if p is None:
                break
            v = p["values"]
            vals.extend(v if isinstance(v, list) else [v])
            k += 1
        return vals
    return None


def as_int16(v):
    return ((int(v) + 32768) % 65536) - 32768


def facts(binary, path):
    """Parameters that decide tolerances and which known faults apply, read by our reader."""
    params = json.loads(run(binary, "params", path, "--json"))
    scale = param_values(params, "POINT", "SCALE")
    offsets = param_values(params, "ANALOG", "OFFSET") or []
    scales = param_values(params, "ANALOG", "SCALE") or []
    gen = param_values(params, "ANALOG", "GEN_SCALE")
    fmt = param_values(params, "ANALOG", "FORMAT")
    start = param_values(params, "TRIAL", "ACTUAL_START_FIELD")
    flat = lambda v: v[0] if isinstance(v, list) else v  # noqa: E731
    frames_type = next((q["type"] for g in params["groups"] if g["name"].upper() == "POINT"
                        for q in g["parameters"] if q["name"].upper() == "FRAMES"), None)
    gen = float(flat(gen[0])) if gen else 1.0
    return {
        "point_scale": abs(float(flat(scale[0]))) if scale else 1.0,
        "analog_offsets": [as_int16(float(o)) for o in offsets],
        "analog_scales": [float(s) * gen for s in scales],
        "analog_unsigned": bool(fmt) and str(flat(fmt[0])).strip().upper() == "UNSIGNED",
        "frames_float": frames_type == "float",
        "trial_start": ([int(start[0]) & 0xFFFF, int(start[1]) & 0xFFFF]
                        if start and len(start) > 1 else None),
    }


def sample_frames(n):
    """Frame indices checked: both ends, their neighbours and six between."""
    picks = {0, 1, n // 3, n // 2, n - 2, n - 1} | {k * (n - 1) // 7 for k in range(8)}
    return sorted(i for i in picks if 0 <= i < n)


def derive(binary, path, extra=()):
    """The expectations of a file, from our own reader, at the sampled frames and `extra`."""
    info = json.loads(run(binary, "info", path, "--json"))
    n = info["frame_count"]
    wanted = set(sample_frames(n)) | {i for i in extra if 0 <= i < n}
    labels = info["point_labels"]
    alabels = info["analog_labels"]
    spf = info["analog_samples_per_frame"]
    points_at, analog_at = {}, {}
    if labels:
        rows = csv.reader(io.StringIO(run(binary, "export", path, "--csv")))
        header = next(rows)
        if len(header) != 2 + 3 * len(labels):
            raise RuntimeError(f"export has {len(header)} columns for {len(labels)} points")
        for i, row in enumerate(rows):
            if i in wanted:
                # By index: labels may repeat (MAC-Walk1 has two LKNE).
                frame = []
                for j in range(len(labels)):
                    cells = row[2 + 3 * j: 5 + 3 * j]
                    frame.append(None if cells[0] == "" else [float(c) for c in cells])
                points_at[str(i)] = frame
    if alabels and spf:
        rows = csv.reader(io.StringIO(run(binary, "export", path, "--analog", "--csv")))
        header = next(rows)
        if len(header) != 3 + len(alabels):
            raise RuntimeError(f"analog export has {len(header)} columns for {len(alabels)}")
        for k, row in enumerate(rows):
            i = k // spf
            if i in wanted:
                frame = analog_at.setdefault(str(i), [[] for _ in alabels])
                for c in range(len(alabels)):
                    frame[c].append(float(row[3 + c]))
    return {
        "file": os.path.basename(path),
        "processor": info["processor"],
        "storage": info["storage"],
        "first_frame": info["first_frame"],
        "frame_count": n,
        "point_rate": info["point_rate"],
        "analog_samples_per_frame": spf,
        "point_labels": labels,
        "analog_labels": alabels,
        "points_at": points_at,
        "analog_at": analog_at,
        "events": events_of(info),
        "source": "c3dcut",
    }


def events_of(info):
    return [{"label": e["label"], "context": e["context"], "time_s": e["time_s"]}
            for e in info["events"] if e["source"] == "parameters"]


def by_index(exp):
    """expected.json keys sampled values by label; the checks take them in label order."""
    exp["points_at"] = {k: [f[lb] for lb in exp["point_labels"]]
                        for k, f in exp["points_at"].items()}
    exp["analog_at"] = {k: [f[lb] for lb in exp["analog_labels"]]
                        for k, f in exp["analog_at"].items()}
    return exp


def shifted(exp, start, count):
    """The expectations of frames start .. start+count-1 of `exp` (a crop), keyed 0 ..; the
    frame sets hold only the sampled frames of the crop that `exp` has."""
    out = dict(exp)
    out["first_frame"] = exp["first_frame"] + start
    out["frame_count"] = count
    keep = sample_frames(count)
    out["points_at"] = {str(i): exp["points_at"][str(i + start)] for i in keep
                        if str(i + start) in exp["points_at"]}
    out["analog_at"] = {str(i): exp["analog_at"][str(i + start)] for i in keep
                        if str(i + start) in exp["analog_at"]}
    out["index_offset"] = start
    return out


# ---------------------------------------------------------------------------------------------
# What the peer readers find


def strip(labels):
    return [str(s).strip() for s in labels]


def scalar(v):
    a = np.asarray(v).ravel()
    return a[0].item() if a.size else None


def read_ezc3d(path, exp):
    c = ezc3d.c3d(path)
    P = c["parameters"]
    H = c["header"]
    pts = c["data"]["points"]  # 4 x points x frames, NaN where invalid
    ana = c["data"]["analogs"]  # 1 x channels x (frames * spf), scaled

    def continued(group, name):
        out, k = [], 1
        while True:
            key = name if k == 1 else f"{name}{k}"
            if group not in P or key not in P[group]:
                return out
            out.extend(strip(P[group][key]["value"]))
            k += 1

    def param(name):
        group, key = name.split(":")
        if group not in P or key not in P[group]:
            return None
        return np.asarray(P[group][key]["value"])

    spf = exp["analog_samples_per_frame"]
    if pts.shape[1] > 0:
        n = pts.shape[2]
    elif ana.shape[1] > 0:
        n = ana.shape[2] // max(spf, 1)
    else:
        n = 0

    def points(i):
        if i >= pts.shape[2]:
            return None
        return [None if np.any(np.isnan(pts[:3, j, i])) else [float(v) for v in pts[:3, j, i]]
                for j in range(pts.shape[1])]

    def analog(i):
        if (i + 1) * spf > ana.shape[2]:
            return None
        return [[float(v) for v in ana[0, ch, i * spf:(i + 1) * spf]] for ch in range(ana.shape[1])]

    events = []
    if "EVENT" in P and "LABELS" in P["EVENT"]:
        labels = strip(P["EVENT"]["LABELS"]["value"])
        contexts = strip(P["EVENT"].get("CONTEXTS", {"value": [""] * len(labels)})["value"])
        times = np.asarray(P["EVENT"]["TIMES"]["value"], float).reshape(2, -1)
        used = int(P["EVENT"]["USED"]["value"][0]) if "USED" in P["EVENT"] else len(labels)
        for k in range(used):
            events.append((labels[k], contexts[k] if k < len(contexts) else "",
                           60.0 * times[0, k] + times[1, k]))
    hp, ha = H["points"], H["analogs"]
    return {
        # ezc3d's header first_frame is 0-based: frame 1 of the file is 0.
        "first_frame": int(hp["first_frame"]) + 1,
        "frame_count": int(n),
        "point_labels": continued("POINT", "LABELS"),
        "analog_labels": continued("ANALOG", "LABELS"),
        "points": points,
        "analog": analog,
        "events": events,
        "param": param,
        # ezc3d's header object is its own reading of words 2-12 (frames 0-based).
        "header": {"point_count": int(hp["size"]), "rate": float(hp["frame_rate"]),
                   "first": int(hp["first_frame"]) + 1, "last": int(hp["last_frame"]) + 1,
                   "analog_channels": int(ha["size"]), "analog_rate": float(ha["frame_rate"])},
        "warnings": [],
    }


class UncheckedReader(pyc3d.Reader if pyc3d else object):
    """py-c3d's reader without its header/parameter checks (for a check no file can pass)."""

    def _check_metadata(self):
        pass


def rate_check_unsolvable(rate, spf):
    """py-c3d wants float32(ANALOG:RATE) / float32(POINT:RATE) == word 10 exactly. For some
    rates no float32 ANALOG:RATE passes (200.3 Hz x 13): True when none within 64 units in the
    last place of the product does."""
    r = np.float32(rate)
    a = np.float32(r * np.float32(spf))
    bits = int(a.view(np.uint32))
    return spf > 0 and not any(np.uint32(bits + k).view(np.float32) / r == spf
                               for k in range(-64, 65))


def read_pyc3d(path, exp, notes, unchecked=False):
    with open(path, "rb") as handle, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = (UncheckedReader if unchecked else pyc3d.Reader)(handle)

        def continued(group, name):
            out, k = [], 1
            while True:
                p = r.get(f"{group}:{name}" if k == 1 else f"{group}:{name}{k}")
                if p is None:
                    return out
                out.extend(strip(p.string_array))
                k += 1

        def continued_numbers(group, name, kind):
            out, k = [], 1
            while True:
                p = r.get(f"{group}:{name}" if k == 1 else f"{group}:{name}{k}")
                if p is None:
                    return np.asarray(out)
                out.extend(getattr(p, kind).ravel().tolist())
                k += 1

        def param(name):
            p = r.get(name)
            if p is None:
                return None
            if p.bytes_per_element == 4:
                return p.float_array if p.dimensions else np.array([p.float_value])
            if p.bytes_per_element == 2:
                return p.int16_array if p.dimensions else np.array([p.int16_value])
            return None

        point_labels = continued("POINT", "LABELS")
        analog_labels = continued("ANALOG", "LABELS")
        if len(point_labels) > 255 or len(analog_labels) > 255:
            notes.append("labels past 255 read from LABELS2 through py-c3d's parameter API "
                         "(its point_labels/analog_labels stop at LABELS)")
        if r.analog_used > 255:
            # py-c3d 0.6.0 reads ANALOG:SCALE / OFFSET only (255 entries) and fails to
            # broadcast them; give it the full arrays, from its own parameter parsing.
            scales = continued_numbers("ANALOG", "SCALE", "float_array")[: r.analog_used]
            kind = "uint16_array" if r.analog_format_unsigned else "int16_array"
            offsets = continued_numbers("ANALOG", "OFFSET", kind)[: r.analog_used]
            gen = r.get("ANALOG:GEN_SCALE")
            gen = gen.float_value if gen is not None else 1.0
            spf_ = r.analog_per_frame
            s = np.broadcast_to((scales * gen)[:, None], (r.analog_used, spf_))
            o = np.broadcast_to(offsets.astype(int)[:, None], (r.analog_used, spf_))
            r.get_analog_transform = lambda: (s, o)
            notes.append("py-c3d given ANALOG:SCALE2/OFFSET2 (it reads only SCALE/OFFSET)")
        wanted = {int(k) for k in exp["points_at"]} | {int(k) for k in exp["analog_at"]}
        frames = {}
        n = 0
        count = r.frame_count
        for i, (_, p, a) in enumerate(r.read_frames(copy=False)):
            n += 1
            if i in wanted:
                frames[i] = (p.copy(), np.array(a, float).copy())
        first = r.first_frame
        events = []
        lab = r.get("EVENT:LABELS")
        if lab is not None:
            labels = strip(lab.string_array)
            ctx = r.get("EVENT:CONTEXTS")
            contexts = strip(ctx.string_array) if ctx is not None else [""] * len(labels)
            times = np.asarray(r.get("EVENT:TIMES").float_array, float).reshape(-1, 2)
            used = r.get("EVENT:USED")
            used = used.int16_value if used is not None else len(labels)
            for k in range(used):
                events.append((labels[k], contexts[k] if k < len(contexts) else "",
                               60.0 * times[k, 0] + times[k, 1]))
        h = r.header
        header = {"point_count": int(h.point_count), "rate": float(h.frame_rate),
                  "first": int(h.first_frame), "last": int(h.last_frame),
                  "analog_words": int(h.analog_count), "spf": int(h.analog_per_frame),
                  "scale": float(h.scale_factor), "data_start": int(h.data_block)}
        params = {name: param(name) for name in (
            "POINT:USED", "POINT:RATE", "POINT:SCALE", "POINT:FRAMES", "POINT:LONG_FRAMES",
            "POINT:DATA_START", "TRIAL:ACTUAL_START_FIELD", "TRIAL:ACTUAL_END_FIELD",
            "ANALOG:USED", "ANALOG:RATE")}
        ws = [str(w.message).split("\n")[0].strip() for w in caught]

    def points(i):
        if i not in frames:
            return None
        p = frames[i][0]
        return [None if p[j, 3] < 0 else [float(v) for v in p[j, :3]] for j in range(p.shape[0])]

    def analog(i):
        if i not in frames:
            return None
        a = frames[i][1]
        return [[float(v) for v in a[ch]] for ch in range(a.shape[0])] if a.size else []

    return {
        "first_frame": int(first),
        "frame_count": int(min(n, count)),
        # What it says (frame_count) must be what it yields (read_frames).
        "claimed_count": int(count),
        "point_labels": point_labels,
        "analog_labels": analog_labels,
        "points": points,
        "analog": analog,
        "events": events,
        "param": params.get,
        "header": header,
        "warnings": ws,
    }


# ---------------------------------------------------------------------------------------------
# Comparing


class Problem:
    """One deviation: `key` names what was compared (source frame indices), `got` what the
    reader gave (to tell whether it does the same on the source)."""

    def __init__(self, key, text, got=None):
        self.key, self.text, self.got = key, text, got

    def same_as(self, other):
        if self.key != other.key:
            return False
        return same_values(self.got, other.got)


def same_values(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, (list, tuple)):
        return (isinstance(b, (list, tuple)) and len(a) == len(b)
                and all(same_values(x, y) for x, y in zip(a, b)))
    if isinstance(a, float) or isinstance(b, float):
        try:
            return abs(float(a) - float(b)) <= 1e-3 * max(abs(float(a)), abs(float(b)), 1.0)
        except (TypeError, ValueError):
            return False
    return a == b


def close(a, b, atol, rtol):
    return abs(a - b) <= max(rtol * max(abs(a), abs(b)), atol)


def ezc3d_predicted(e, c, f, int16):
    """ezc3d's value for an expected analog value `e` of channel c, by its known fault: offset
    taken as |OFFSET word|, unsigned int16 samples read as signed."""
    s = f["analog_scales"][c] if c < len(f["analog_scales"]) else 1.0
    o = f["analog_offsets"][c] if c < len(f["analog_offsets"]) else 0
    if s == 0:
        return e
    true_off = (o & 0xFFFF) if f["analog_unsigned"] else o
    raw = e / s + true_off  # int16: within half a count of the word written
    if int16 and f["analog_unsigned"] and raw >= 32767.5:
        raw -= 65536
    return (raw - abs(o)) * s


def compare(exp, got, f, reader, excused, geometry):
    """Problems found; `excused` collects what a known fault, shown, explains."""
    problems = []
    off = exp.get("index_offset", 0)
    n = exp["frame_count"]
    long_file = n > 65535 or exp["first_frame"] + n - 1 > 65535
    want_first, want_n = exp["first_frame"], n
    if reader == "py-c3d" and f["trial_start"] and f["trial_start"][1]:
        lo, hi = f["trial_start"]
        fault_first = lo + hi * 65535
        if got["first_frame"] == fault_first and fault_first != want_first:
            excused.append(f"first frame {fault_first} = TRIAL:ACTUAL_START_FIELD low + high "
                           f"x 65535 (known fault of py-c3d)")
            want_n = n + want_first - fault_first
            want_first = fault_first
    if reader == "ezc3d" and long_file and geometry:
        to_end = geometry["frames_to_end"]
        if got["frame_count"] == to_end and to_end != n:
            excused.append(f"frame count {to_end} = the frames to the end of the file, padding "
                           f"included (known fault: ezc3d reads past 65535 frames to EOF)")
            want_n = to_end
    if got.get("claimed_count", got["frame_count"]) != got["frame_count"]:
        problems.append(Problem(("claimed_count",), f"frame_count {got['claimed_count']}, but "
                                f"{got['frame_count']} frames read", got["claimed_count"]))
    if got["frame_count"] != want_n:
        problems.append(Problem(("frame_count",), f"frame count {got['frame_count']}, expected {n}",
                                got["frame_count"]))
    if got["first_frame"] != want_first:
        problems.append(Problem(("first_frame",), f"first frame {got['first_frame']}, expected "
                                f"{exp['first_frame']}", got["first_frame"]))
    for kind in ("point_labels", "analog_labels"):
        extra = len(got[kind]) - len(exp[kind])
        if extra > 0 and got[kind][: len(exp[kind])] == exp[kind]:
            # The file's LABELS array is longer than USED (kept as the source had it); the
            # peer returns every entry, we only the USED ones: the spec's meaning.
            excused.append(f"{extra} {kind} past POINT/ANALOG:USED ignored")
        elif got[kind] != exp[kind]:
            diff = next((k for k, (a, b) in enumerate(zip(got[kind], exp[kind])) if a != b),
                        min(len(got[kind]), len(exp[kind])))
            problems.append(Problem((kind,), f"{kind}: {len(got[kind])} labels, expected "
                                    f"{len(exp[kind])}; first difference at {diff}: "
                                    f"{got[kind][diff:diff + 2]} vs {exp[kind][diff:diff + 2]}",
                                    got[kind]))
    int16 = exp["storage"] == "int16"
    # int16: within half the written scale; float: the same float32 (1 ulp for arithmetic).
    # (py-c3d multiplies in float32: add its rounding, 2 ulp.)
    patol, prtol = (0.5 * f["point_scale"] * 1.001 + 1e-6, 0.0) if int16 else (1e-30, 2.4e-7)
    labels = exp["point_labels"]
    for key, frame in sorted(exp["points_at"].items(), key=lambda kv: int(kv[0])):
        i = int(key)
        if i >= got["frame_count"]:
            continue  # the count differs: reported above
        pts = got["points"](i)
        if pts is None or len(pts) != len(labels):
            problems.append(Problem(("points", i + off), f"frame {i}: no points or "
                                    f"{len(pts) if pts else 0} for {len(labels)}",
                                    None if pts is None else len(pts)))
            continue
        for j, label in enumerate(labels):
            e, g = frame[j], pts[j]
            if (e is None) != (g is None) or (e is not None and not all(
                    close(a, b, patol + (2.4e-7 * abs(b) if int16 else 0.0), prtol)
                    for a, b in zip(g, e))):
                problems.append(Problem(("point", i + off, j), f"frame {i} {label}: "
                                        f"{'invalid' if g is None else g}, expected "
                                        f"{'invalid' if e is None else e}"
                                        f" (tolerance {patol if int16 else prtol:g})", g))
    nch = len(exp["analog_labels"])
    scales = f["analog_scales"]
    fault_channels = set()
    for key, frame in sorted(exp["analog_at"].items(), key=lambda kv: int(kv[0])):
        i = int(key)
        if i >= got["frame_count"]:
            continue
        a = got["analog"](i)
        if a is None or len(a) != nch:
            problems.append(Problem(("analog", i + off), f"frame {i}: no analog samples or "
                                    f"{len(a) if a else 0} channels for {nch}",
                                    None if a is None else len(a)))
            continue
        for c, label in enumerate(exp["analog_labels"]):
            e, g = frame[c], a[c]
            s = abs(scales[c]) if c < len(scales) else 1.0
            atol = (0.5 * s * 1.001 if int16 else 0.0) + 1e-6 * s + 1e-30
            # The expected values are our export's shortest f32 text: known to half an f32 ulp
            # (2.4e-7 relative covers it), which adds to the half step as for the points.
            f32 = 2.4e-7 if int16 else 0.0
            ok = len(e) == len(g) and all(close(x, y, atol + f32 * abs(y), 1e-6)
                                          for x, y in zip(g, e))
            if not ok and reader == "ezc3d" and len(e) == len(g) and (
                    f["analog_unsigned"] or (c < len(f["analog_offsets"])
                                             and f["analog_offsets"][c] < 0)):
                pred = [ezc3d_predicted(x, c, f, int16) for x in e]
                if all(close(x, y, atol + f32 * abs(y), 1e-6) for x, y in zip(g, pred)):
                    fault_channels.add(label)
                    ok = True
            if not ok:
                problems.append(Problem(("analog", i + off, c),
                                        f"frame {i} analog {label}: {g}, expected {e}", g))
    if fault_channels:
        excused.append(f"analog values of {len(fault_channels)} channels = (raw - |OFFSET|) x "
                       f"scale{', raw signed' if f['analog_unsigned'] else ''} (known fault: "
                       f"ezc3d takes |ANALOG:OFFSET|"
                       f"{' and ignores FORMAT UNSIGNED' if f['analog_unsigned'] else ''})")
    want_events = sorted((e["label"], e["context"], round(e["time_s"], 3)) for e in exp["events"])
    got_events = sorted((lb, cx, round(t, 3)) for lb, cx, t in got["events"])
    if want_events != got_events:
        problems.append(Problem(("events",), f"events: {got_events[:4]}"
                                f"{'...' if len(got_events) > 4 else ''} ({len(got_events)}), "
                                f"expected {want_events[:4]} ({len(want_events)})", got_events))
    return problems


def consistency(got, exp, path, storage, written_by):
    """Self-consistency of the file's derived values, through one reader's view. `written_by`
    is "writer" (c3dcut convert: every value derived) or "editor" (crop: frame values)."""
    problems = []
    p = got["param"]
    H = got["header"]

    def first_value(name):
        v = p(name)
        return None if v is None or np.asarray(v).size == 0 else scalar(v)

    n, first = exp["frame_count"], exp["first_frame"]
    last = first + n - 1
    used = first_value("POINT:USED")
    rate = first_value("POINT:RATE")
    scale = first_value("POINT:SCALE")
    frames = first_value("POINT:FRAMES")
    long_frames = first_value("POINT:LONG_FRAMES")
    data_start = first_value("POINT:DATA_START")
    a_used = first_value("ANALOG:USED") or 0
    a_rate = first_value("ANALOG:RATE")
    spf = exp["analog_samples_per_frame"]

    def bad(code, what):
        problems.append(Problem(("consistency", code), "inconsistent: " + what, code))

    long = n >= 65535 or last >= 65535
    if long and "spf" not in H:
        pass  # ezc3d replaces POINT:FRAMES by its own count on long files (its known fault)
    elif frames is None:
        bad("frames", "no POINT:FRAMES")
    elif not long and int(frames) & 0xFFFF != n:
        bad("frames", f"POINT:FRAMES {frames} for {n} frames")
    elif long and not (int(frames) & 0xFFFF == 65535 or float(frames) == n):
        bad("frames", f"POINT:FRAMES {frames} for {n} frames (> 65535: 65535 or the float count)")
    if long_frames is not None and int(round(float(long_frames))) != n:
        bad("long-frames", f"POINT:LONG_FRAMES {long_frames} for {n} frames")
    for name, want in (("TRIAL:ACTUAL_START_FIELD", first), ("TRIAL:ACTUAL_END_FIELD", last)):
        v = p(name)
        if v is not None and np.asarray(v).size >= 2:
            w = [int(x) & 0xFFFF for x in np.asarray(v).ravel()[:2]]
            if w[0] + 65536 * w[1] != want:
                bad("trial", f"{name} {w} = {w[0] + 65536 * w[1]}, expected {want}")
    if "first" in H and H["first"] != min(first, 65535):
        bad("header-first", f"header first frame {H['first']}, expected {first}")
    # (No frames: last = first - 1, an empty range.)
    if "last" in H and H["last"] != min(last, 65535) and not long:
        bad("header-last", f"header last frame {H['last']}, expected {last}")
    if "data_start" in H:
        if data_start is None or int(data_start) & 0xFFFF != H["data_start"]:
            bad("data-start", f"POINT:DATA_START {data_start} != header word 9 {H['data_start']}")
        else:
            word = 2 if storage == "int16" else 4
            frame_bytes = (4 * int(used or 0) + H["analog_words"]) * word
            begin = (H["data_start"] - 1) * 512
            size = os.path.getsize(path)
            need = begin + n * frame_bytes
            if size < need or (written_by == "writer" and size >= need + 512):
                bad("size", f"file of {size} bytes for {n} frames of {frame_bytes} bytes from byte "
                    f"{begin} (DATA_START {H['data_start']})")
    for w in got["warnings"]:
        if any(k in w for k in ("inconsistent", "end of file", "incomplete reading",
                                "no pointer available")):
            bad("warning", f"py-c3d warns: {w}")
    if written_by != "writer":
        return problems
    if used is None or int(used) != len(exp["point_labels"]) or H["point_count"] != int(used):
        bad("used", f"POINT:USED {used}, header {H['point_count']}, {len(exp['point_labels'])} points")
    if rate is None or float(rate) != H["rate"]:
        bad("rate", f"POINT:RATE {rate} != header rate {H['rate']}")
    if scale is None or (scale < 0) != (storage == "float32") or scale == 0:
        bad("scale", f"POINT:SCALE {scale} for {storage} storage")
    elif "scale" in H and H["scale"] != float(scale):
        bad("scale", f"POINT:SCALE {scale} != header scale {H['scale']}")
    if "spf" in H:
        if H["analog_words"] != int(a_used) * H["spf"]:
            bad("word-3", f"header word 3 {H['analog_words']} != ANALOG:USED {a_used} x word 10 {H['spf']}")
        if int(a_used) == 0 and (H["spf"] != 0 or (a_rate not in (None, 0.0))):
            bad("no-channels", f"no channels, but header word 10 {H['spf']} and ANALOG:RATE {a_rate}")
        # The float32 nearest the product (what a float32 parameter can hold).
        if a_rate is not None and rate is not None and (
                np.float32(a_rate) != np.float32(np.float32(rate) * np.float32(H["spf"]))):
            bad("analog-rate", f"ANALOG:RATE {a_rate} != POINT:RATE {rate} x word 10 {H['spf']}")
        if int(a_used) and H["spf"] != spf:
            bad("word-10", f"header word 10 {H['spf']}, {spf} samples per frame")
    if "analog_channels" in H:  # ezc3d's own header
        if H["analog_channels"] != int(a_used):
            bad("ezc3d-analog", f"ezc3d header analog size {H['analog_channels']} != ANALOG:USED {a_used}")
        # (ezc3d computes its rate in double from word 10: equal to float32 precision.)
        if int(a_used) and a_rate is not None and not close(H["analog_rate"], float(a_rate),
                                                            0.0, 1e-6):
            bad("ezc3d-analog", f"ezc3d header analog rate {H['analog_rate']} != ANALOG:RATE {a_rate}")
    return problems


# ---------------------------------------------------------------------------------------------
# Running


class Tally:
    def __init__(self):
        self.passed = self.failed = self.skipped = 0

    def line(self, tag, status, detail=""):
        print(f"{tag}: {status}" + (f": {detail}" if detail and status != "ok" else
                                     (f" ({detail})" if detail else "")), flush=True)
        if status == "ok":
            self.passed += 1
        elif status == "skipped":
            self.skipped += 1
        else:
            self.failed += 1


def read_with(reader, path, exp):
    notes = []
    if reader == "ezc3d":
        return read_ezc3d(path, exp), notes
    return read_pyc3d(path, exp, notes), notes


def geometry_of(binary, path):
    """The frames between DATA_START and the end of the file (what ezc3d reads on long files)."""
    info = json.loads(run(binary, "params", path, "--json"))
    ds = param_values(info, "POINT", "DATA_START")
    scale = param_values(info, "POINT", "SCALE")
    used = param_values(info, "POINT", "USED")
    a_used = param_values(info, "ANALOG", "USED") or [0]
    inf = json.loads(run(binary, "info", path, "--json"))
    word = 4 if float(scale[0]) < 0 else 2
    frame_bytes = (4 * int(used[0]) + int(a_used[0]) * inf["analog_samples_per_frame"]) * word
    size = os.path.getsize(path)
    return {"frames_to_end": (size - (int(ds[0]) - 1) * 512) // max(frame_bytes, 1)}


def check_file(tally, binary, path, exp, tag_of, written_by, source_reads=None):
    """Reads `path` with both readers, compares with `exp`, prints a line per reader.
    `source_reads`: per reader, (error or None, problems) from reading the source, to tell the
    reader's own deviations from ours."""
    try:
        f = facts(binary, path)
        geometry = geometry_of(binary, path) if exp["frame_count"] >= 65535 else None
    except Exception as e:  # our own tools failed on our own file
        for reader in ("ezc3d", "py-c3d"):
            tally.line(tag_of(reader), "FAIL", f"c3dcut could not describe it: {e}")
        return
    for reader in ("ezc3d", "py-c3d"):
        tag = tag_of(reader)
        if reader == "ezc3d" and exp["processor"] == "mips":
            tally.line(tag, "skipped", "known fault: ezc3d reads no MIPS file")
            continue
        if (ezc3d if reader == "ezc3d" else pyc3d) is None:
            tally.line(tag, "FAIL", f"{reader} is not installed")
            continue
        src = (source_reads or {}).get(reader)
        excused = []
        try:
            got, notes = read_with(reader, path, exp)
        except AssertionError as e:
            # py-c3d's rate check compares float32 values exactly; some rates have no float32
            # ANALOG:RATE that passes it. Shown by trying every nearby float32; then read with
            # its checks off, and everything else is still compared.
            rate, spf = exp.get("point_rate"), exp["analog_samples_per_frame"]
            if (reader == "py-c3d" and "inconsistent analog rate" in str(e) and rate
                    and rate_check_unsolvable(rate, spf)):
                notes = [f"py-c3d's exact float32 check ANALOG:RATE / POINT:RATE == {spf} has "
                         f"no solution at {rate} Hz (no float32 rate passes it): read with its "
                         f"checks off"]
                got = read_pyc3d(path, exp, notes, unchecked=True)
            else:
                err = f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
                if src is not None and src[0] is not None:
                    tally.line(tag, "skipped", f"{reader} fails on the source too ({src[0]}); "
                               f"on ours: {err}")
                else:
                    tally.line(tag, "FAIL", err)
                continue
        except Exception as e:
            err = f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
            if reader == "ezc3d" and f["frames_float"] and "FRAMES parameter is not an INT" in err:
                # The FloatFrames style (opt-in); long-70000-long-frames-only.c3d differs from
                # it only in POINT:FRAMES (int16 65535 + LONG_FRAMES) and ezc3d reads that one.
                tally.line(tag, "skipped", f"ezc3d takes only an int16 POINT:FRAMES, this one "
                           f"is a float ({err})")
                continue
            if src is not None and src[0] is not None:
                tally.line(tag, "skipped", f"{reader} fails on the source too ({src[0]}); "
                           f"on ours: {err}")
            else:
                tally.line(tag, "FAIL", err)
            continue
        problems = compare(exp, got, f, reader, excused, geometry)
        problems += consistency(got, exp, path, exp["storage"], written_by)
        if reader == "ezc3d" and src is not None:
            problems = ezc3d_stride(path, exp, got, f, problems, src[1], excused)
        if src is not None:
            src_err, src_problems = src
            if src_err is not None:
                notes.append(f"reads ours, not the source ({src_err})")
            kept = []
            same = 0
            for pr in problems:
                if pr.key[0] == "consistency":
                    # The crop copies what it does not update: a quirk of the source stays.
                    if written_by == "editor" and any(pr.key == q.key for q in src_problems):
                        excused.append(f"as in the source, kept by the crop: {pr.text}")
                    else:
                        kept.append(pr)
                elif any(pr.same_as(q) for q in src_problems):
                    same += 1
                    if same <= 3:
                        excused.append(f"same on the source: {pr.text}")
                else:
                    kept.append(pr)
            if same > 3:
                excused.append(f"... {same} deviations, each the same on the source")
            problems = kept
        if problems:
            texts = [pr.text for pr in problems[:6]]
            if len(problems) > 6:
                texts.append(f"... {len(problems)} problems in all")
            tally.line(tag, "FAIL", "; ".join(texts))
        else:
            tally.line(tag, "ok", "; ".join(excused + notes))


def ezc3d_stride(path, exp, got, f, problems, src_problems, excused):
    """ezc3d takes no analog channels from a file without ANALOG:RATE (c3dorg-s28-dynamic: 6
    channels): its frames are then too short and its point values come from the wrong bytes.
    Excused when the source shows the same channel count and every deviating point value is
    what the file holds at ezc3d's own frame stride (Intel files)."""
    H = got["header"]
    nch = len(exp["analog_labels"])
    if H.get("analog_channels", nch) == nch or exp["processor"] != "intel":
        return problems
    counts = [q for q in problems if q.key[0] == "analog" and len(q.key) == 2]
    if not counts or not all(any(q.same_as(s) for s in src_problems) for q in counts):
        return problems
    with open(path, "rb") as fh:
        data = fh.read()
    data_start = int.from_bytes(data[16:18], "little")
    npts = len(exp["point_labels"])
    int16 = exp["storage"] == "int16"
    word = 2 if int16 else 4
    ez_spf = round(H["analog_rate"] / H["rate"]) if H["rate"] else 0
    stride = (4 * npts + H["analog_channels"] * ez_spf) * word
    off = exp.get("index_offset", 0)
    kept, shown = [], 0
    for q in problems:
        if q.key[0] == "point" and len(q.key) == 3:
            i, j = q.key[1] - off, q.key[2]
            at = (data_start - 1) * 512 + i * stride
            if at + 4 * npts * word <= len(data):
                raw = np.frombuffer(data, "<i2" if int16 else "<f4", count=4 * npts,
                                    offset=at).reshape(npts, 4).astype(float)
                xyz = raw[j, :3] * (f["point_scale"] if int16 else 1.0)
                g = q.got
                if (g is None and raw[j, 3] < 0) or (g is not None and raw[j, 3] >= 0 and all(
                        close(a, b, 1e-6, 1e-6) for a, b in zip(g, xyz))):
                    shown += 1
                    continue
        if q.key[0] == "analog" and len(q.key) == 2:
            continue  # the channel count: the same on the source
        kept.append(q)
    if len(kept) == len(problems) - len(counts) - shown and shown:
        excused.append(f"ezc3d reads {H['analog_channels']} of the {nch} analog channels, as on "
                       f"the source (no ANALOG:RATE), so its frames are {stride} bytes: its "
                       f"{shown} deviating point values are the file's bytes at that stride")
        return kept
    return problems


def read_source(binary, path, exp, reader):
    """(error or None, problems) of `reader` on a corpus file itself."""
    if (ezc3d if reader == "ezc3d" else pyc3d) is None:
        return ("not installed", [])
    if reader == "ezc3d" and exp["processor"] == "mips":
        return ("reads no MIPS file", [])
    try:
        got, _ = read_with(reader, path, exp)
    except Exception as e:
        return (f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}", [])
    f = facts(binary, path)
    return (None, compare(exp, got, f, reader, [], None)
            + consistency(got, exp, path, exp["storage"], "editor"))


def corpus_files(corpus):
    """Corpus files with a reference that ezc3d or py-c3d reads, and those with none."""
    ref_dir = os.path.join(corpus, "reference")
    readable, unread = [], []
    for name in sorted(os.listdir(corpus), key=str.lower):
        if not name.lower().endswith(".c3d"):
            continue
        ref_path = os.path.join(ref_dir, name + ".json")
        if not os.path.exists(ref_path):
            unread.append((name, "no reference/*.json"))
            continue
        with open(ref_path) as fh:
            ref = json.load(fh)
        ok = [r for r, key in (("ezc3d", "ezc3d"), ("py-c3d", "pyc3d"))
              if isinstance(ref.get(key), dict) and "error" not in ref[key]]
        if ok:
            readable.append((name, ok))
        else:
            errs = "; ".join(f"{r}: {str((ref.get(k) or {}).get('error', '?'))[:70]}"
                             for r, k in (("ezc3d", "ezc3d"), ("py-c3d", "pyc3d")))
            unread.append((name, f"neither peer reader reads the source ({errs})"))
    return readable, unread


def check_corpus(tally, binary, corpus, tmp, only=None):
    readable, unread = corpus_files(corpus)
    if only:
        readable = [(n, r) for n, r in readable if only.lower() in n.lower()]
        unread = [(n, r) for n, r in unread if only.lower() in n.lower()]
    for name, why in unread:
        tally.line(f"corpus {name}", "skipped", why)
    conversions = crops = 0
    for name, readers in readable:
        src = os.path.join(corpus, name)
        t0 = time.time()
        try:
            info = json.loads(run(binary, "info", src, "--json"))
            n, first = info["frame_count"], info["first_frame"]
            # The crop: the middle half (frames numbered as in the file).
            q = n // 4 if n >= 4 else 0
            a, b = first + q, first + n - 1 - q
            crop_samples = [i + q for i in sample_frames(b - a + 1)]
            exp = derive(binary, src, crop_samples)
        except Exception as e:
            tally.line(f"corpus {name}", "FAIL", f"c3dcut could not describe the source: {e}")
            continue
        source_reads = {r: read_source(binary, src, exp, r) for r in ("ezc3d", "py-c3d")}
        jobs = [(f"{p}-{s}", ["convert", src, "--processor", p, "--storage", s],
                 dict(exp, processor=p, storage=s), "writer") for p, s in ENCODINGS]
        if n:
            jobs.append((f"crop-{a}-{b}", ["crop", src, "--frames", f"{a}..{b}"],
                         shifted(exp, q, b - a + 1), "editor"))
        for label, args, want, by in jobs:
            out = os.path.join(tmp, f"{os.path.splitext(name)[0]}-{label}.c3d")

            def tag_of(reader, label=label, want=want):
                return (f"{reader:6} {name} -> {label} [{want['frame_count']} frames, "
                        f"expected from the source]")
            try:
                run(binary, *args, "-o", out, "--force")
            except subprocess.CalledProcessError as e:
                for reader in ("ezc3d", "py-c3d"):
                    tally.line(tag_of(reader), "FAIL", f"c3dcut {args[0]} failed: "
                               f"{e.stderr.strip()[:200]}")
                continue
            if by == "editor":
                conv_info = json.loads(run(binary, "info", out, "--json"))
                want = dict(want, events=events_of(conv_info))
                crops += 1
            else:
                conversions += 1
            check_file(tally, binary, out, want, tag_of, by, source_reads)
            os.remove(out)
        print(f"# {name}: read by {', '.join(readers)} in the reference; "
              f"{time.time() - t0:.1f} s", flush=True)
    print(f"# corpus: {len(readable)} files read by a peer reader ({len(unread)} not), "
          f"{conversions} conversions, {crops} crops")


# ---------------------------------------------------------------------------------------------
# Files with events written by `c3dcut events` (events-*.c3d, each with an events-*.json that
# names its source and lists the events written)


def whole_ezc3d(path):
    """ezc3d's points, analog and EVENT-group events (label, context, seconds) of a file."""
    c = ezc3d.c3d(path)
    P = c["parameters"]
    events = []
    if "EVENT" in P and "LABELS" in P["EVENT"]:
        labels = strip(P["EVENT"]["LABELS"]["value"])
        contexts = strip(P["EVENT"]["CONTEXTS"]["value"]) if "CONTEXTS" in P["EVENT"] else []
        times = np.asarray(P["EVENT"]["TIMES"]["value"], float).reshape(2, -1)
        used = int(P["EVENT"]["USED"]["value"][0]) if "USED" in P["EVENT"] else len(labels)
        events = [(labels[k], contexts[k] if k < len(contexts) else "",
                   60.0 * times[0, k] + times[1, k]) for k in range(used)]
    return c["data"]["points"][:3], c["data"]["analogs"], events


def whole_pyc3d(path):
    """py-c3d's points, analog and EVENT-group events of a file."""
    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = pyc3d.Reader(handle)
        pts, ana = [], []
        for _, p, a in r.read_frames():
            pts.append(np.array(p, float))
            ana.append(np.array(a, float))
        events = []
        lab = r.get("EVENT:LABELS")
        if lab is not None:
            labels = strip(lab.string_array)
            ctx = r.get("EVENT:CONTEXTS")
            contexts = strip(ctx.string_array) if ctx is not None else []
            times = np.asarray(r.get("EVENT:TIMES").float_array, float).reshape(-1, 2)
            used = r.get("EVENT:USED")
            used = used.int16_value if used is not None else len(labels)
            events = [(labels[k], contexts[k] if k < len(contexts) else "",
                       60.0 * times[k, 0] + times[k, 1]) for k in range(used)]
    return np.array(pts), np.array(ana), events


def events_problems(src, out, written):
    """What differs between a reader's view of the source and of the written file: the points
    and analog values must be equal (NaN where the source has NaN), the events the source's
    plus those written, labels and contexts exactly, times to 0.5 ms."""
    problems = []
    for what, a, b in (("points", src[0], out[0]), ("analog", src[1], out[1])):
        if a.shape != b.shape:
            problems.append(f"{what}: shape {b.shape}, the source's is {a.shape}")
        elif not np.array_equal(a, b, equal_nan=True):
            n = int(np.sum(~((a == b) | (np.isnan(a) & np.isnan(b)))))
            problems.append(f"{what}: {n} values differ from the source's")
    want = sorted(src[2] + [(e["label"], e["context"], e["time_s"]) for e in written],
                  key=lambda e: (e[2], e[0], e[1]))
    got = sorted(out[2], key=lambda e: (e[2], e[0], e[1]))
    if len(want) != len(got):
        problems.append(f"{len(got)} events, expected {len(want)}")
    for w, g in zip(want, got):
        if w[:2] != g[:2] or abs(w[2] - g[2]) > 0.0005:
            problems.append(f"event {g}, expected {w}")
            break
    return problems


def check_events_files(tally, workdir):
    """Each events-*.c3d against its source, through both readers."""
    for name in sorted(os.listdir(workdir)):
        if not (name.startswith("events-") and name.endswith(".json")):
            continue
        with open(os.path.join(workdir, name)) as fh:
            spec = json.load(fh)
        out = os.path.join(workdir, name[:-5] + ".c3d")
        written = spec["events"]
        for reader, read in (("ezc3d", whole_ezc3d), ("py-c3d", whole_pyc3d)):
            tag = f"{reader:6} {os.path.basename(out)} [{len(written)} events written into " \
                  f"{os.path.basename(spec['source'])}]"
            if (ezc3d if reader == "ezc3d" else pyc3d) is None:
                tally.line(tag, "FAIL", f"{reader} is not installed")
                continue
            try:
                problems = events_problems(read(spec["source"]), read(out), written)
            except Exception as e:
                tally.line(tag, "FAIL", f"{type(e).__name__}: {e}")
                continue
            if problems:
                tally.line(tag, "FAIL", "; ".join(problems))
            else:
                tally.line(tag, "ok")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--c3dcut", required=True, help="the c3dcut binary")
    ap.add_argument("--corpus", help="also convert and crop every readable file of this corpus")
    ap.add_argument("--only", help="corpus files whose name contains this (for a quick look)")
    ap.add_argument("workdir")
    args = ap.parse_args()
    binary = os.path.abspath(args.c3dcut)
    manifest = {}
    mpath = os.path.join(args.workdir, "expected.json")
    if os.path.exists(mpath):
        with open(mpath) as fh:
            manifest = {e["file"]: by_index(e) for e in json.load(fh)["files"]}
    files = sorted(n for n in os.listdir(args.workdir) if n.lower().endswith(".c3d"))
    missing = sorted(set(manifest) - set(files))
    tally = Tally()
    t0 = time.time()
    print(f"ezc3d {getattr(ezc3d, '__version__', '?')}, py-c3d "
          f"{getattr(pyc3d, '__version__', '?')}, numpy {np.__version__}")
    if pyc3d is not None:
        # Why the writer leaves ANALOG:RATE out rather than writing 0.0 (see README.md).
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            zero = pyc3d.c3d.DEC_to_IEEE(np.uint32(0))
        print(f"# py-c3d decodes a DEC scalar parameter 0.0 as {zero:g}")
    for name in missing:
        tally.line(name, "FAIL", "listed in expected.json but not made")
    for name in files:
        path = os.path.join(args.workdir, name)
        try:
            exp = manifest.get(name) or derive(binary, path)
        except Exception as e:  # our own tools failed on our own file
            tally.line(name, "FAIL", f"c3dcut could not describe it: {e}")
            continue
        source = "model" if name in manifest else "c3dcut"
        by = "writer" if name in manifest or name.startswith("conv-") else "editor"

        def tag_of(reader, name=name, exp=exp, source=source):
            return (f"{reader:6} {name} [{exp['processor']} {exp['storage']}, "
                    f"{exp['frame_count']} frames, expected from {source}]")
        check_file(tally, binary, path, exp, tag_of, by)
    check_events_files(tally, args.workdir)
    if args.corpus:
        with tempfile.TemporaryDirectory(dir=args.workdir) as tmp:
            check_corpus(tally, binary, args.corpus, tmp, args.only)
    print(f"# {time.time() - t0:.0f} s")
    print(f"{tally.passed} passed, {tally.failed} failed, {tally.skipped} skipped")
    return 1 if tally.failed else 0


if __name__ == "__main__":
    sys.exit(main())
