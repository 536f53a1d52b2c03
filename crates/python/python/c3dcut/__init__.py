"""Fast C3D motion-capture files in numpy, and the cut into phases.

``c3dcut.open(path)`` maps a file and reads its header and parameters; its frames are
decoded into numpy arrays only when asked for, with the GIL released, so a thread pool reads
several files at once. ``crop`` and ``convert`` write files byte for byte where they can;
``cut`` finds the strokes or cycles of a movement and returns the report that
``c3dcut cut --json`` prints.

>>> import c3dcut
>>> f = c3dcut.open("samples/rowing.c3d")
>>> f.points(["LFIN", "ERGO"]).shape
(2500, 2, 3)
"""

from ._c3dcut import C3dError, C3dFile, __version__, convert, crop, cut, open
from ._c3dcut import events, write_events

__all__ = ["C3dError", "C3dFile", "__version__", "convert", "crop", "cut", "open"]
__all__ += ["events", "write_events"]
