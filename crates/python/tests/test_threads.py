"""A thread pool over a folder: one C3dFile per file, and one file shared by every thread.
The decoding runs with the GIL released; the results are those of a lone run."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import c3dcut

# A pool over the corpus: its files' vendor quirks are expected warnings here.
pytestmark = pytest.mark.filterwarnings("ignore::c3dcut.C3dWarning")


@pytest.fixture
def folder(sample, tmp_path):
    """The sample in the six encodings, and crops of it."""
    for processor in ["intel", "dec", "mips"]:
        for storage in ["int16", "float32"]:
            c3dcut.convert(sample, tmp_path / f"{processor}-{storage}.c3d", processor, storage)
    for k in range(4):
        c3dcut.crop(sample, tmp_path / f"crop{k}.c3d", (1 + 500 * k, 600 + 500 * k))
    return tmp_path


def summary(path):
    f = c3dcut.open(path)
    return path.name, f.frame_count, f.points(), f.analogs()


def test_a_pool_reads_a_folder_as_a_loop_does(folder):
    paths = sorted(folder.glob("*.c3d"))
    assert len(paths) == 10
    alone = [summary(p) for p in paths]
    with ThreadPoolExecutor(max_workers=4) as pool:
        pooled = list(pool.map(summary, paths))
    for (n1, c1, p1, a1), (n2, c2, p2, a2) in zip(alone, pooled):
        assert (n1, c1) == (n2, c2)
        np.testing.assert_array_equal(p1, p2)
        np.testing.assert_array_equal(a1, a2)


def test_one_file_object_serves_many_threads(folder):
    f = c3dcut.open(folder / "intel-float32.c3d")
    expected = f.points()
    ranges = [(1 + 100 * k, 100 + 100 * k) for k in range(20)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parts = list(pool.map(lambda r: f.points(frames=r), ranges))
        views = list(pool.map(lambda _: f.point_data(), range(8)))
    for (first, last), part in zip(ranges, parts):
        np.testing.assert_array_equal(part, expected[first - 1 : last])
    assert all(np.shares_memory(views[0], v) for v in views[1:])


def test_a_pool_over_the_corpus(corpus):
    paths = sorted(corpus.glob("*.c3d")) + sorted(corpus.glob("*.C3D"))
    assert len(paths) >= 50

    def read(p):
        try:
            f = c3dcut.open(p)
        except c3dcut.C3dError as e:
            return p.name, "error", str(e)
        return p.name, f.frame_count, float(np.nansum(f.points())), float(np.nansum(f.analogs()))

    alone = [read(p) for p in paths]
    with ThreadPoolExecutor(max_workers=4) as pool:
        pooled = list(pool.map(read, paths))
    assert pooled == alone
    assert sum(1 for r in alone if r[1] != "error") >= 50


def test_decoding_releases_the_gil(corpus):
    """While one thread decodes, another runs Python: its ticks fall inside the decoding
    calls, which they could not if the calls held the GIL."""
    import bisect
    import threading
    import time

    f = c3dcut.open(corpus / "gaitalytics-treadmill_events.c3d")
    calls, ticks, done = [], [], threading.Event()

    def decode():
        for _ in range(20):
            t0 = time.perf_counter()
            f.points()
            f.analogs()
            calls.append((t0, time.perf_counter()))
        done.set()

    worker = threading.Thread(target=decode)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.0002)
    worker.join()
    starts = [a for a, _ in calls]
    inside = 0
    for t in ticks:
        k = bisect.bisect_right(starts, t) - 1
        inside += k >= 0 and t < calls[k][1]
    assert inside >= 10, f"{inside} of {len(ticks)} ticks while {len(calls)} calls decoded"


THREADED = """
import hashlib, sys
import c3dcut

h = hashlib.sha256()
for path in sys.argv[1:]:
    f = c3dcut.open(path)
    for a in (f.points(), f.residuals(), f.cameras(), f.analogs(), f.points(f.point_labels[::-1][:3], frames=(f.first_frame + 1, f.last_frame - 1))):
        h.update(a.tobytes())
print(h.hexdigest())
"""


@pytest.mark.parametrize("threads", ["2", "3", "7"])
def test_threaded_decoding_gives_the_same_arrays(sample, corpus, threads):
    """Large reads are decoded on several threads, each filling its frames' rows: forced
    onto N threads for small files too (``C3DCUT_THREADS``), the arrays are those of one."""
    import os
    import subprocess
    import sys

    files = [sample, corpus / "gaitalytics-treadmill_events.c3d", corpus / "c3dorg-s17-128analogchannels.c3d"]

    def digest(n):
        env = dict(os.environ, C3DCUT_THREADS=n)
        out = subprocess.run([sys.executable, "-c", THREADED, *map(str, files)], env=env, check=True, capture_output=True, text=True)
        return out.stdout.strip()

    assert digest(threads) == digest("1")
