#!/usr/bin/env python3
"""Checks that ezc3d and py-c3d read our files as we say they are.

    python check.py --c3dcut BIN WORKDIR

WORKDIR holds .c3d files and expected.json (written by `cargo run --example interop_files`).
A file listed in expected.json is compared with the values of the model it was written from; any
other .c3d file in WORKDIR (crops and conversions made by `c3dcut`) is compared with what our own
reader says it holds (`c3dcut info --json`, `c3dcut export --csv`, `c3dcut params --json`).

Each file is read by both peer readers; every comparison prints one line per file and reader:
`ok`, `ok (...)` with the checks a known fault of that reader made us leave out, `skipped: reason`
or `FAIL: detail`. The last line is `N passed, M failed`; the exit status is 1 when M > 0.

Known faults of the peer readers (see ../shared/c3d-corpus/README.md), applied here and nowhere
else:
- ezc3d reads no MIPS file: skipped.
- ezc3d mishandles files of more than 65535 frames: it takes POINT:FRAMES = 0xFFFF to mean "read
  to the end of the file" and counts the 512-byte block padding as extra frames. Its frame count
  is not checked for such files; the frames it has are.
- ezc3d takes the absolute value of ANALOG:OFFSET and ignores ANALOG:FORMAT UNSIGNED: analog
  values are not checked on channels with a negative offset or in unsigned files.
- py-c3d computes the first frame from TRIAL:ACTUAL_START_FIELD with x65535 instead of x65536:
  the first frame (and so the count) is not checked when that field's high word is not 0.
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


def facts(binary, path):
    """Parameters that decide which known faults apply, read by our reader."""
    params = json.loads(run(binary, "params", path, "--json"))
    scale = param_values(params, "POINT", "SCALE")
    offsets = param_values(params, "ANALOG", "OFFSET") or []
    fmt = param_values(params, "ANALOG", "FORMAT")
    start = param_values(params, "TRIAL", "ACTUAL_START_FIELD")
    return {
        "point_scale": abs(float(scale[0])) if scale else 1.0,
        "analog_offsets": [float(o) for o in offsets],
        "analog_unsigned": bool(fmt) and str(fmt[0]).strip().upper() == "UNSIGNED",
        "trial_start_high": int(start[1]) & 0xFFFF if start and len(start) > 1 else 0,
    }


def sample_frames(n):
    return sorted({i for i in (0, 1, n // 3, n // 2, n - 2, n - 1) if 0 <= i < n})


def derive(binary, path):
    """The expectations of a file made by the CLI, from our own reader."""
    info = json.loads(run(binary, "info", path, "--json"))
    n = info["frame_count"]
    want = sample_frames(n)
    labels = info["point_labels"]
    alabels = info["analog_labels"]
    spf = info["analog_samples_per_frame"]
    points_at, analog_at = {}, {}
    if labels:
        rows = csv.reader(io.StringIO(run(binary, "export", path, "--csv")))
        header = next(rows)
        if len(header) != 2 + 3 * len(labels):
            raise RuntimeError(f"export has {len(header)} columns for {len(labels)} points")
        wanted = set(want)
        for i, row in enumerate(rows):
            if i in wanted:
                frame = {}
                for j, label in enumerate(labels):
                    cells = row[2 + 3 * j: 5 + 3 * j]
                    frame[label] = None if cells[0] == "" else [float(c) for c in cells]
                points_at[str(i)] = frame
    if alabels:
        rows = csv.reader(io.StringIO(run(binary, "export", path, "--analog", "--csv")))
        header = next(rows)
        if len(header) != 3 + len(alabels):
            raise RuntimeError(f"analog export has {len(header)} columns for {len(alabels)}")
        wanted = set(want)
        for k, row in enumerate(rows):
            i = k // spf
            if i in wanted:
                frame = analog_at.setdefault(str(i), {a: [] for a in alabels})
                for c, a in enumerate(alabels):
                    frame[a].append(float(row[3 + c]))
    events = [
        {"label": e["label"], "context": e["context"], "time_s": e["time_s"]}
        for e in info["events"]
        if e["source"] == "parameters"
    ]
    return {
        "file": os.path.basename(path),
        "processor": info["processor"],
        "storage": info["storage"],
        "first_frame": info["first_frame"],
        "frame_count": n,
        "analog_samples_per_frame": spf,
        "point_labels": labels,
        "analog_labels": alabels,
        "points_at": points_at,
        "analog_at": analog_at,
        "events": events,
        "source": "c3dcut",
    }


# ---------------------------------------------------------------------------------------------
# What the peer readers find


def strip(labels):
    return [str(s).strip() for s in labels]


def read_ezc3d(path, exp):
    c = ezc3d.c3d(path)
    P = c["parameters"]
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
    return {
        # ezc3d's header first_frame is 0-based: frame 1 of the file is 0.
        "first_frame": int(c["header"]["points"]["first_frame"]) + 1,
        "frame_count": int(n),
        "point_labels": continued("POINT", "LABELS"),
        "analog_labels": continued("ANALOG", "LABELS"),
        "points": points,
        "analog": analog,
        "events": events,
    }


def read_pyc3d(path, exp, notes):
    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = pyc3d.Reader(handle)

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
        for i, (_, p, a) in enumerate(r.read_frames()):
            n += 1
            if i in wanted:
                frames[i] = (p.copy(), np.array(a, float).copy())
        first = r.first_frame
        count = r.frame_count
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
    if n != count:
        notes.append(f"read_frames yielded {n} frames for frame_count {count}")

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
        "point_labels": point_labels,
        "analog_labels": analog_labels,
        "points": points,
        "analog": analog,
        "events": events,
    }


# ---------------------------------------------------------------------------------------------
# Comparing


def close(a, b, atol):
    return abs(a - b) <= max(1e-3 * max(abs(a), abs(b)), atol)


def compare(exp, got, f, reader, skipped):
    """Problems found, as strings; `skipped` collects the checks a known fault leaves out."""
    problems = []
    n = exp["frame_count"]
    long_file = n > 65535 or exp["first_frame"] + n - 1 > 65535
    if reader == "ezc3d" and long_file:
        if got["frame_count"] != n:
            skipped.append(f"frame count {got['frame_count']} not checked (known fault: ezc3d "
                           f"reads files over 65535 frames wrongly)")
    elif reader == "py-c3d" and f["trial_start_high"]:
        skipped.append("first frame not checked (known fault: py-c3d decodes "
                       "TRIAL:ACTUAL_START_FIELD with x65535)")
    else:
        if got["frame_count"] != n:
            problems.append(f"frame count {got['frame_count']}, expected {n}")
    if not (reader == "py-c3d" and f["trial_start_high"]):
        if got["first_frame"] != exp["first_frame"]:
            problems.append(f"first frame {got['first_frame']}, expected {exp['first_frame']}")
    for kind in ("point_labels", "analog_labels"):
        extra = len(got[kind]) - len(exp[kind])
        if extra > 0 and got[kind][: len(exp[kind])] == exp[kind]:
            # The file's LABELS array is longer than USED (kept as the source had it); the
            # peer returns every entry, we only the USED ones: the spec's meaning.
            skipped.append(f"{extra} {kind} past POINT/ANALOG:USED ignored")
        elif got[kind] != exp[kind]:
            diff = next((k for k, (a, b) in enumerate(zip(got[kind], exp[kind])) if a != b),
                        min(len(got[kind]), len(exp[kind])))
            problems.append(f"{kind}: {len(got[kind])} labels, expected {len(exp[kind])}; first "
                            f"difference at {diff}: {got[kind][diff:diff + 2]} vs "
                            f"{exp[kind][diff:diff + 2]}")
    int16 = exp["storage"] == "int16"
    patol = 0.5 * f["point_scale"] * 1.001 + 1e-6 if int16 else 1e-3
    labels = exp["point_labels"]
    bad = 0
    for key, frame in sorted(exp["points_at"].items(), key=lambda kv: int(kv[0])):
        i = int(key)
        if i >= got["frame_count"]:
            skipped.append(f"frame {i} not checked (the reader has {got['frame_count']})")
            continue
        pts = got["points"](i)
        if pts is None or len(pts) != len(labels):
            problems.append(f"frame {i}: no points or wrong point count")
            continue
        for j, label in enumerate(labels):
            if label not in frame:
                problems.append(f"expected values name no point {label!r}")
                break
            e, g = frame[label], pts[j]
            if (e is None) != (g is None):
                bad += 1
                if bad <= 5:
                    problems.append(f"frame {i} {label}: {'invalid' if g is None else g}, "
                                    f"expected {'invalid' if e is None else e}")
            elif e is not None and not all(close(a, b, patol) for a, b in zip(g, e)):
                bad += 1
                if bad <= 5:
                    problems.append(f"frame {i} {label}: {g}, expected {e} (tolerance {patol:g})")
    if bad > 5:
        problems.append(f"... {bad} point mismatches in all")
    achecked = list(range(len(exp["analog_labels"])))
    if reader == "ezc3d":
        if f["analog_unsigned"]:
            achecked = []
            skipped.append("analog values not checked (known fault: ezc3d ignores ANALOG:FORMAT "
                           "UNSIGNED)")
        neg = [c for c in achecked if c < len(f["analog_offsets"]) and f["analog_offsets"][c] < 0]
        if neg:
            achecked = [c for c in achecked if c not in neg]
            skipped.append(f"analog values of {len(neg)} channels with a negative offset not "
                           f"checked (known fault: ezc3d takes |ANALOG:OFFSET|)")
    bad = 0
    for key, frame in sorted(exp["analog_at"].items(), key=lambda kv: int(kv[0])):
        i = int(key)
        if i >= got["frame_count"] or not achecked:
            continue
        a = got["analog"](i)
        if a is None or len(a) != len(exp["analog_labels"]):
            problems.append(f"frame {i}: no analog samples or wrong channel count")
            continue
        for c in achecked:
            label = exp["analog_labels"][c]
            if label not in frame:
                problems.append(f"expected values name no channel {label!r}")
                break
            e, g = frame[label], a[c]
            if len(e) != len(g) or not all(close(x, y, 1e-3) for x, y in zip(g, e)):
                bad += 1
                if bad <= 5:
                    problems.append(f"frame {i} analog {label}: {g}, expected {e}")
    if bad > 5:
        problems.append(f"... {bad} analog mismatches in all")
    want_events = sorted((e["label"], e["context"], round(e["time_s"], 3)) for e in exp["events"])
    got_events = sorted((l, c, round(t, 3)) for l, c, t in got["events"])
    if want_events != got_events:
        problems.append(f"events: {got_events[:4]}{'...' if len(got_events) > 4 else ''} "
                        f"({len(got_events)}), expected {want_events[:4]} ({len(want_events)})")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--c3dcut", required=True, help="the c3dcut binary")
    ap.add_argument("workdir")
    args = ap.parse_args()
    binary = os.path.abspath(args.c3dcut)
    manifest = {}
    mpath = os.path.join(args.workdir, "expected.json")
    if os.path.exists(mpath):
        with open(mpath) as fh:
            manifest = {e["file"]: e for e in json.load(fh)["files"]}
    files = sorted(n for n in os.listdir(args.workdir) if n.lower().endswith(".c3d"))
    missing = sorted(set(manifest) - set(files))
    passed = failed = 0
    for name in missing:
        print(f"{name}: FAIL: listed in expected.json but not made")
        failed += 1
    print(f"ezc3d {getattr(ezc3d, '__version__', '?')}, py-c3d "
          f"{getattr(pyc3d, '__version__', '?')}, numpy {np.__version__}")
    for name in files:
        path = os.path.join(args.workdir, name)
        try:
            exp = manifest.get(name) or derive(binary, path)
            f = facts(binary, path)
        except Exception as e:  # our own tools failed on our own file
            print(f"{name}: FAIL: c3dcut could not describe it: {e}")
            failed += 1
            continue
        source = "model" if name in manifest else "c3dcut"
        for reader in ("ezc3d", "py-c3d"):
            tag = f"{reader:6} {name} [{exp['processor']} {exp['storage']}, " \
                  f"{exp['frame_count']} frames, expected from {source}]"
            if reader == "ezc3d" and exp["processor"] == "mips":
                print(f"{tag}: skipped: known fault: ezc3d reads no MIPS file")
                continue
            if (ezc3d if reader == "ezc3d" else pyc3d) is None:
                print(f"{tag}: FAIL: {reader} is not installed")
                failed += 1
                continue
            notes, skipped = [], []
            try:
                if reader == "ezc3d":
                    got = read_ezc3d(path, exp)
                else:
                    got = read_pyc3d(path, exp, notes)
                problems = compare(exp, got, f, reader, skipped)
            except Exception as e:
                problems = [f"{type(e).__name__}: {e}"]
            if problems:
                print(f"{tag}: FAIL: " + "; ".join(problems))
                failed += 1
            else:
                extra = "; ".join(skipped + notes)
                print(f"{tag}: ok" + (f" ({extra})" if extra else ""))
                passed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
