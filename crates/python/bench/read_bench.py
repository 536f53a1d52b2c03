"""Reading a big trial into numpy: c3dcut against ezc3d and py-c3d, side by side in one run.

    cargo run --release --example make_trial          # writes target/trial.c3d (135 MB)
    python crates/python/bench/read_bench.py target/trial.c3d

Each reader runs in a fresh subprocess (so that its peak memory is its own) on the file,
which is read once first so that every reader finds it in the page cache:
- c3dcut: ``c3dcut.open(p)``, then ``.points()`` (float32, NaN where invalid) and
  ``.analogs()`` (float64, scaled), each timed, best of ``--repeat`` runs; as it runs by
  default (a read this large on every core, up to 4), and as ``c3dcut-1`` on one thread
  (``C3DCUT_THREADS=1``), as the other two run;
- ezc3d: ``ezc3d.c3d(p)``, which reads the points and analogs (float64) in one call;
- py-c3d: ``c3d.Reader(f).read_frames()``, every frame stacked into the same two arrays.
The ratios are the other reader's time over c3dcut's open + points + analogs. Peak memory
is the process's peak resident set (``ru_maxrss``) over its size once the modules were
imported; c3dcut's includes the pages of the file it mapped (file-backed, shared with the
page cache, ``RssFile`` below), the others' are all their own allocations.
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path


def rss_kb(field):
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    return 0


def peak_kb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def run_c3dcut(path, repeat):
    import c3dcut

    base = peak_kb()
    best = {}
    for _ in range(repeat):
        t0 = time.perf_counter()
        f = c3dcut.open(path)
        t1 = time.perf_counter()
        pts = f.points()
        t2 = time.perf_counter()
        an = f.analogs()
        t3 = time.perf_counter()
        times = {"open": t1 - t0, "points": t2 - t1, "analogs": t3 - t2, "total": t3 - t0}
        best = {k: min(v, best.get(k, v)) for k, v in times.items()}
        nbytes = pts.nbytes + an.nbytes
        shape = {"points": pts.shape, "analogs": an.shape}
        if _ < repeat - 1:
            del f, pts, an
    return best, base, nbytes, shape


def run_ezc3d(path, repeat):
    import ezc3d

    base = peak_kb()
    t0 = time.perf_counter()
    c = ezc3d.c3d(str(path))
    t1 = time.perf_counter()
    pts, an = c["data"]["points"], c["data"]["analogs"]
    return {"total": t1 - t0}, base, pts.nbytes + an.nbytes, {"points": pts.shape, "analogs": an.shape}


def run_pyc3d(path, repeat):
    import c3d
    import numpy as np

    base = peak_kb()
    t0 = time.perf_counter()
    with open(path, "rb") as handle:
        reader = c3d.Reader(handle)
        points, analogs = [], []
        for _, p, a in reader.read_frames():
            points.append(p)
            analogs.append(a)
        pts, an = np.stack(points), np.concatenate(analogs, axis=1)
    t1 = time.perf_counter()
    return {"total": t1 - t0}, base, pts.nbytes + an.nbytes, {"points": pts.shape, "analogs": an.shape}


READERS = {"c3dcut": run_c3dcut, "c3dcut-1": run_c3dcut, "ezc3d": run_ezc3d, "py-c3d": run_pyc3d}


def one(name, path, repeat):
    times, base, nbytes, shape = READERS[name](path, repeat)
    print(
        json.dumps(
            {
                "reader": name,
                "times": times,
                "peak_mb": peak_kb() / 1024,
                "base_mb": base / 1024,
                "rss_anon_mb": rss_kb("RssAnon") / 1024,
                "rss_file_mb": rss_kb("RssFile") / 1024,
                "arrays_mb": nbytes / 2**20,
                "shape": shape,
            }
        )
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("path", type=Path, nargs="?", default=Path("target/trial.c3d"))
    ap.add_argument("--repeat", type=int, default=3, help="c3dcut runs (the best is kept)")
    ap.add_argument("--readers", default="c3dcut,c3dcut-1,ezc3d,py-c3d")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        return one(args.one, args.path, args.repeat)
    if not args.path.is_file():
        sys.exit(f"{args.path}: no such file; make it with `cargo run --release --example make_trial`")
    args.path.read_bytes()  # into the page cache, for every reader alike
    size = args.path.stat().st_size / 1e6
    results = {}
    for name in args.readers.split(","):
        # c3dcut-1: c3dcut decoding on one thread (its default for a large read is every
        # core up to 4).
        env = dict(os.environ, C3DCUT_THREADS="1") if name == "c3dcut-1" else None
        out = subprocess.run(
            [sys.executable, __file__, str(args.path), "--one", name, "--repeat", str(args.repeat)],
            check=True,
            capture_output=True,
            text=True,
            env=env,
        )
        results[name] = json.loads(out.stdout.strip().splitlines()[-1])
    ours = results["c3dcut"]["times"]["total"]
    print(f"{args.path} ({size:.0f} MB); python {sys.version.split()[0]}")
    print(f"{'reader':8} {'seconds':>8} {'× c3dcut':>9} {'peak MB':>8} {'over base':>9} {'RssFile':>8} {'arrays MB':>9}")
    for name, r in results.items():
        t = r["times"]["total"]
        print(
            f"{name:8} {t:8.3f} {t / ours:9.1f} {r['peak_mb']:8.0f} {r['peak_mb'] - r['base_mb']:9.0f} "
            f"{r['rss_file_mb']:8.0f} {r['arrays_mb']:9.0f}"
        )
    for name in ("c3dcut", "c3dcut-1"):
        if name in results:
            c = results[name]["times"]
            print(
                f"{name}: open {c['open'] * 1e3:.1f} ms, points() {c['points'] * 1e3:.0f} ms, "
                f"analogs() {c['analogs'] * 1e3:.0f} ms (best of {args.repeat})"
            )
    for name, r in results.items():
        print(f"  {name}: {r['shape']}")


if __name__ == "__main__":
    main()
