"""Functions that the process-pool and Dask tests run in other processes (a module of its own,
so that a spawned worker can import them by name)."""

import hashlib

import c3dcut


def digest(f):
    """``(frame_count, sha256 of the points and analogs)`` of an open ``C3dFile``."""
    h = hashlib.sha256()
    h.update(f.points().tobytes())
    h.update(f.analogs().tobytes())
    return f.frame_count, h.hexdigest()


def summary(row):
    """The ``cut --summary`` rows of one ``(path, options)`` row of a table."""
    path, options = row
    return c3dcut.summary_rows(c3dcut.cut(path, **options))
