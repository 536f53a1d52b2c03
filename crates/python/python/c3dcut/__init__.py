"""Fast C3D motion-capture files in numpy, and the cut into phases.

``c3dcut.open(path)`` maps a file and reads its header and parameters; its frames are
decoded into numpy arrays only when asked for, with the GIL released, so a thread pool reads
several files at once, and a ``C3dFile`` pickles (as its path), so a process pool or Dask
takes it too. ``crop`` and ``convert`` write files byte for byte where they can; ``cut``
finds the strokes or cycles of a movement and returns the report that ``c3dcut cut --json``
prints, ``summary_rows`` the rows of its ``--summary`` table. What is off in a file but can
be read is emitted as a ``C3dWarning``.

>>> import c3dcut
>>> f = c3dcut.open("samples/rowing.c3d")
>>> f.points(["LFIN", "ERGO"]).shape
(2500, 2, 3)
"""

from ._c3dcut import (
    C3dError,
    C3dFile,
    C3dWarning,
    ForcePlate,
    __version__,
    convert,
    crop,
    cut,
    events,
    open,
    summary_rows,
    write_events,
)
from ._types import (
    AtEvents,
    Boundary,
    ComparedPhase,
    Comparison,
    CutResult,
    DetectedEvent,
    Event,
    FileEvent,
    FileWarning,
    FrameRange,
    Phase,
    PhaseEvent,
    PhaseFlag,
    PhaseLocal,
    PhaseSpread,
    Spread,
    SummaryRow,
    Totals,
)

__all__ = [
    "AtEvents",
    "Boundary",
    "C3dError",
    "C3dFile",
    "C3dWarning",
    "ComparedPhase",
    "Comparison",
    "CutResult",
    "DetectedEvent",
    "Event",
    "FileEvent",
    "FileWarning",
    "ForcePlate",
    "FrameRange",
    "Phase",
    "PhaseEvent",
    "PhaseFlag",
    "PhaseLocal",
    "PhaseSpread",
    "Spread",
    "SummaryRow",
    "Totals",
    "__version__",
    "convert",
    "crop",
    "cut",
    "events",
    "open",
    "summary_rows",
    "write_events",
]
