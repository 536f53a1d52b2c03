"""Process pools: a ``C3dFile`` pickles as (absolute path, size, mtime_ns) and refuses a file
that changed since; ``close()`` and ``with``; the map is released only once no read is
running and no ``point_data()`` view is alive."""

import gc
import multiprocessing
import os
import pickle
import threading
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import c3dcut
from workers import digest


@pytest.fixture
def copy(sample, tmp_path):
    out = tmp_path / "rowing.c3d"
    out.write_bytes(sample.read_bytes())
    return out


def mapped(path):
    """Whether this process maps the file at ``path`` (Linux's /proc/self/maps)."""
    with open("/proc/self/maps") as maps:
        return any(line.rstrip().endswith(" " + str(path)) for line in maps)


def test_pickles_as_path_size_and_mtime(copy, monkeypatch):
    monkeypatch.chdir(copy.parent)
    f = c3dcut.open(copy.name)
    reopen, args = f.__reduce__()
    st = os.stat(copy)
    assert args == (str(copy.resolve()), st.st_size, st.st_mtime_ns)
    assert len(pickle.dumps(f)) < 500, "the path and the stamp, not the data"
    g = pickle.loads(pickle.dumps(f))
    assert isinstance(g, c3dcut.C3dFile) and g is not f
    assert g.path == str(copy.resolve())
    np.testing.assert_array_equal(g.points(), f.points())
    assert g.events == f.events and g.parameters.keys() == f.parameters.keys()


def test_unpickling_a_changed_file_raises(copy):
    blob = pickle.dumps(c3dcut.open(copy))
    data = copy.read_bytes()
    copy.write_bytes(data + b"\0" * 512)
    with pytest.raises(c3dcut.C3dError, match=r"changed after this C3dFile was pickled \(its size changed from \d+ to \d+ bytes\)") as e:
        pickle.loads(blob)
    assert e.value.path == str(copy)
    # The same size, written again later: the modification time tells.
    copy.write_bytes(data)
    blob = pickle.dumps(c3dcut.open(copy))
    st = os.stat(copy)
    os.utime(copy, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000_000))
    with pytest.raises(c3dcut.C3dError, match="its modification time changed"):
        pickle.loads(blob)
    copy.unlink()
    with pytest.raises(FileNotFoundError):
        pickle.loads(blob)


def test_a_process_pool_takes_the_file_objects(sample, tmp_path):
    paths = [sample]
    for storage, processor in [("float32", "intel"), ("int16", "dec"), ("float32", "mips")]:
        out = tmp_path / f"{processor}-{storage}.c3d"
        c3dcut.convert(sample, out, processor=processor, storage=storage)
        paths.append(out)
    c3dcut.crop(sample, tmp_path / "part.c3d", (300, 1200))
    paths.append(tmp_path / "part.c3d")
    files = [c3dcut.open(p) for p in paths]
    here = [digest(f) for f in files]
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=spawn) as pool:
        there = [fut.result() for fut in [pool.submit(digest, f) for f in files]]
    assert there == here
    assert [n for n, _ in here] == [2500, 2500, 2500, 2500, 901]


def test_with_closes_and_every_call_then_raises(sample):
    with c3dcut.open(sample) as f:
        assert not f.closed and f.frame_count == 2500
    assert f.closed
    properties = [
        name
        for name, v in vars(c3dcut.C3dFile).items()
        if not name.startswith("_") and not callable(v) and name not in ("path", "closed")
    ]
    methods = [
        name
        for name, v in vars(c3dcut.C3dFile).items()
        if not name.startswith("_") and callable(v) and name != "close"
    ]
    assert {"first_frame", "events", "parameters", "analog_units"} <= set(properties)
    assert {"points", "analogs", "times", "analog_times", "frame_numbers", "point_data"} <= set(methods)
    for name in properties:
        with pytest.raises(ValueError, match="the C3dFile is closed"):
            getattr(f, name)
    for name in methods:
        with pytest.raises(ValueError, match="the C3dFile is closed"):
            getattr(f, name)()
    with pytest.raises(ValueError, match="the C3dFile is closed"):
        pickle.dumps(f)
    with pytest.raises(ValueError, match="the C3dFile is closed"):
        with f:
            pass
    f.close()  # twice: nothing
    assert f.path == str(sample) and "(closed)" in repr(f)


def test_the_map_is_released_once_no_view_is_alive(sample, tmp_path):
    path = tmp_path / "float.c3d"
    c3dcut.convert(sample, path, storage="float32")
    f = c3dcut.open(path)
    assert mapped(path)
    f.close()
    gc.collect()
    assert not mapped(path), "closed, with no view: unmapped"

    f = c3dcut.open(path)
    view = f.point_data()
    expected = view.copy()
    f.close()
    gc.collect()
    assert mapped(path), "a view is alive: still mapped"
    np.testing.assert_array_equal(view, expected)
    del view
    gc.collect()
    assert not mapped(path)

    with c3dcut.open(path) as f:
        view = f.point_data()
    del f
    gc.collect()
    assert mapped(path) and np.isfinite(view[:, :, :3]).any()
    del view
    gc.collect()
    assert not mapped(path)


def test_close_while_another_thread_reads(sample, tmp_path):
    """A read that has begun runs to its end on the map it took; the calls after close()
    raise ValueError; nothing crashes."""
    path = tmp_path / "float.c3d"
    c3dcut.convert(sample, path, storage="float32")
    f = c3dcut.open(path)
    expected = f.points()
    started, results, errors = threading.Event(), [], []

    def read():
        while True:
            try:
                started.set()
                results.append(f.points())
            except ValueError as e:
                errors.append(str(e))
                return

    threads = [threading.Thread(target=read) for _ in range(3)]
    for t in threads:
        t.start()
    started.wait()
    while len(results) < 3:
        pass
    f.close()
    for t in threads:
        t.join()
    assert len(errors) == 3 and all("closed" in e for e in errors)
    assert all(np.array_equal(r, expected, equal_nan=True) for r in results)
    gc.collect()
    assert not mapped(path)
