"""Type stubs for c3dcut: fast C3D files in numpy, and the cut into phases."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

StrPath = Union[str, "os.PathLike[str]"]
#: ``(first, last)``, inclusive, numbered as in the file; ``None`` is the file's first or last.
FrameRange = Tuple[Optional[int], Optional[int]]
Names = Union[str, Sequence[str]]
ParameterValue = Union[npt.NDArray[Any], str, List[str]]

class Event(TypedDict):
    label: str
    context: str
    time_s: float
    frame: int
    source: str  # "header" or "parameters"

class Warning(TypedDict):
    code: str
    message: str
    offset: Optional[int]

class C3dError(ValueError):
    """A file that is not a readable C3D file (or cannot be written as asked)."""

    path: Optional[str]
    offset: Optional[int]

class C3dFile:
    """A C3D file opened by :func:`open`; frames decode only when asked for."""

    @property
    def path(self) -> str: ...
    @property
    def first_frame(self) -> int: ...
    @property
    def last_frame(self) -> int: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def point_rate(self) -> float: ...
    @property
    def analog_rate(self) -> float: ...
    @property
    def analog_samples_per_frame(self) -> int: ...
    @property
    def point_labels(self) -> List[str]: ...
    @property
    def analog_labels(self) -> List[str]: ...
    @property
    def point_units(self) -> str: ...
    @property
    def processor(self) -> str: ...
    @property
    def storage(self) -> str: ...
    @property
    def events(self) -> List[Event]: ...
    @property
    def warnings(self) -> List[Warning]: ...
    @property
    def parameters(self) -> Dict[str, Dict[str, ParameterValue]]: ...
    def points(
        self, markers: Optional[Names] = None, frames: Optional[FrameRange] = None
    ) -> npt.NDArray[np.float32]:
        """float32 ``(frames, points, 3)``, NaN where a sample is invalid."""
    def residuals(
        self, markers: Optional[Names] = None, frames: Optional[FrameRange] = None
    ) -> npt.NDArray[np.float32]:
        """float32 ``(frames, points)``, NaN where a sample is invalid."""
    def cameras(
        self, markers: Optional[Names] = None, frames: Optional[FrameRange] = None
    ) -> npt.NDArray[np.uint8]:
        """uint8 ``(frames, points)``: bit k set when camera k + 1 saw the point."""
    def analogs(
        self, channels: Optional[Names] = None, frames: Optional[FrameRange] = None
    ) -> npt.NDArray[np.float64]:
        """float64 ``(channels, samples)``: (raw − OFFSET) × SCALE × GEN_SCALE."""
    def point_data(self) -> npt.NDArray[np.float32]:
        """Read-only zero-copy view ``(frames, points, 4)`` of an Intel float32 file's map."""

def open(path: StrPath) -> C3dFile:
    """Maps and parses the file; raises FileNotFoundError, C3dError."""

def crop(path: StrPath, out: StrPath, frames: FrameRange) -> None:
    """Writes frames ``first..last`` of ``path`` to ``out``, byte for byte."""

def convert(
    path: StrPath,
    out: StrPath,
    processor: Optional[str] = None,
    storage: Optional[str] = None,
) -> None:
    """Writes ``path`` to ``out`` as ``processor`` ("intel", "dec", "mips") and/or
    ``storage`` ("int16", "float32")."""

def cut(
    path: StrPath,
    marker: Optional[str] = None,
    reference: Optional[str] = None,
    *,
    signal: str = "distance",
    method: str = "robust",
    boundary: str = "min",
    at_events: Optional[str] = None,
    context: Optional[str] = None,
    frames: Optional[FrameRange] = None,
    out_dir: Optional[StrPath] = None,
    lowpass: Optional[float] = None,
    min_phase: Optional[float] = None,
    hysteresis: Optional[float] = None,
    max_gap: Optional[float] = None,
    skip_flagged: bool = False,
    force: bool = False,
) -> Dict[str, Any]:
    """The report ``c3dcut cut PATH --json`` prints, as a dict; phase files only into
    ``out_dir``."""

class DetectedEvent(TypedDict):
    label: str  # "Foot Strike" or "Foot Off"
    context: str  # "Left", "Right", or "" when a plate's foot is unknown
    time_s: float
    frame: int
    detector: str  # "plate", "markers" (or "signal")
    plate: Optional[int]

#: ``(left, right)`` or ``{"L": left, "R": right}``.
Sides = Union[Tuple[str, str], Dict[str, str]]

def events(
    path: StrPath,
    *,
    detector: str = "auto",
    threshold: float = 20.0,
    heel: Optional[Sides] = None,
    toe: Optional[Sides] = None,
    pelvis: Optional[Names] = None,
    frames: Optional[FrameRange] = None,
) -> List[DetectedEvent]:
    """The gait events ``c3dcut events PATH --json`` lists, in time order."""

def write_events(
    path: StrPath,
    out: StrPath,
    events: Optional[Sequence[Dict[str, Any]]] = None,
    *,
    replace: bool = False,
    force: bool = False,
) -> List[DetectedEvent]:
    """Writes ``path`` with ``events`` (detected when ``None``) added to its EVENT group to
    ``out``; returns the events written."""
