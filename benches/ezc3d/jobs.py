"""The jobs benches/compare.sh times c3dcut on, done the way a lab does them with ezc3d + numpy.

    python jobs.py info FILE
    python jobs.py export FILE OUT.csv
    python jobs.py cut FILE MARKER REFERENCE OUT_DIR

`cut` is the paper's method as c3dcut implements it (global midline, the minimum of each run
below it bounded by crossings on both sides, phases from one minimum to the next, both ends
included) and writes each phase with ezc3d; `export` writes frame, time and x, y, z per
marker (empty cells for invalid points) like `c3dcut export`.
"""

import os
import sys

import ezc3d
import numpy as np


def info(path):
    c = ezc3d.c3d(path)  # ezc3d has no header-only read
    h = c["header"]["points"]
    p = c["parameters"]["POINT"]
    print(
        f"{path}: {p['USED']['value'][0]} points, {h['last_frame'] - h['first_frame'] + 1} "
        f"frames at {h['frame_rate']} Hz, {c['parameters']['ANALOG']['USED']['value'][0]} "
        "analog channels"
    )


def export(path, out):
    c = ezc3d.c3d(path)
    pts = c["data"]["points"]  # 4 x markers x frames
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    rate = c["header"]["points"]["frame_rate"]
    first = c["header"]["points"]["first_frame"] + 1
    frames = pts.shape[2]
    xyz = pts[:3].transpose(2, 1, 0).reshape(frames, -1)
    invalid = np.repeat(np.isnan(pts[0]).T, 3, axis=1)
    number = np.arange(first, first + frames)
    table = np.column_stack([number, (number - 1) / rate, xyz])
    header = ",".join(["frame", "time"] + [f"{l}_{a}" for l in labels for a in "xyz"])
    cells = np.char.mod("%.9g", table)
    cells[:, 2:][invalid] = ""
    with open(out, "w") as f:
        f.write(header + "\n")
        for row in cells:
            f.write(",".join(row) + "\n")


def cut(path, marker, reference, out_dir):
    c = ezc3d.c3d(path)
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    pts = c["data"]["points"]
    m, r = labels.index(marker), labels.index(reference)
    d = np.linalg.norm(pts[:3, m, :] - pts[:3, r, :], axis=0)
    mid = (np.nanmax(d) + np.nanmin(d)) / 2
    below = d < mid
    edges = np.flatnonzero(np.diff(below.astype(np.int8)))
    starts = edges[below[edges + 1]] + 1  # above -> below
    ends = edges[~below[edges + 1]]  # below -> above
    minima = []
    for s in starts:
        e = ends[ends >= s]
        if len(e):
            minima.append(s + int(np.nanargmin(d[s : e[0] + 1])))
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.splitext(os.path.basename(path))[0]
    analogs = c["data"]["analogs"]
    spf = analogs.shape[2] // pts.shape[2] if pts.shape[2] else 1
    width = max(2, len(str(len(minima) - 1)))
    # One loaded file, its data replaced by each phase's slice before writing (ezc3d rebuilds
    # the residuals it derives from the points when they are gone).
    for k, (a, b) in enumerate(zip(minima, minima[1:]), start=1):
        if "meta_points" in c["data"]:
            del c["data"]["meta_points"]
        c["data"]["points"] = pts[:, :, a : b + 1]
        c["data"]["analogs"] = analogs[:, :, a * spf : (b + 1) * spf]
        c.write(os.path.join(out_dir, f"{stem}_phase{k:0{width}d}.c3d"))
    print(f"{path}: {max(len(minima) - 1, 0)} phases")


if __name__ == "__main__":
    job, args = sys.argv[1], sys.argv[2:]
    {"info": info, "export": export, "cut": cut}[job](*args)
