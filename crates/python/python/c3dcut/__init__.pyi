"""Type stubs for c3dcut: fast C3D files in numpy, and the cut into phases."""

import os
from types import TracebackType
from typing import Any, Dict, List, Optional, Sequence, Tuple, Type, Union, final

import numpy as np
import numpy.typing as npt


from ._types import AtEvents as AtEvents
from ._types import Boundary as Boundary
from ._types import ComparedPhase as ComparedPhase
from ._types import Comparison as Comparison
from ._types import CutResult as CutResult
from ._types import DetectedEvent as DetectedEvent
from ._types import Event as Event
from ._types import FileEvent as FileEvent
from ._types import FileWarning as FileWarning
from ._types import FrameRange as FrameRange
from ._types import Phase as Phase
from ._types import PhaseEvent as PhaseEvent
from ._types import PhaseFlag as PhaseFlag
from ._types import PhaseLocal as PhaseLocal
from ._types import PhaseSpread as PhaseSpread
from ._types import Spread as Spread
from ._types import SummaryRow as SummaryRow
from ._types import Totals as Totals

__version__: str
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

_StrPath = Union[str, "os.PathLike[str]"]
_ParameterValue = Union[npt.NDArray[Any], str, List[str]]

class C3dError(ValueError):
    """A file that is not a readable C3D file (or cannot be written as asked)."""

    path: Optional[str]
    offset: Optional[int]

class C3dWarning(UserWarning):
    """What was off in a file that could still be read: ``'{path}: {message} [{code}]'``."""

    code: str
    offset: Optional[int]
    path: str

@final
class C3dFile:
    """A C3D file opened by :func:`open`; frames decode only when asked for. Closed by
    ``close()`` or a ``with`` block; pickled as its path, size and modification time."""

    @property
    def path(self) -> str: ...
    @property
    def closed(self) -> bool: ...
    def close(self) -> None: ...
    def __enter__(self) -> "C3dFile": ...
    def __exit__(
        self,
        *_args: Union[Optional[Type[BaseException]], Optional[BaseException], Optional[TracebackType]],
    ) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, int, int]]: ...
    @property
    def first_frame(self) -> int:
        """The first frame's number; time 0 is frame 0 in a file numbered from 0, else 1."""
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
    def analog_units(self) -> List[str]: ...
    @property
    def point_units(self) -> str: ...
    @property
    def processor(self) -> str: ...
    @property
    def storage(self) -> str: ...
    @property
    def events(self) -> List[FileEvent]: ...
    @property
    def warnings(self) -> List[FileWarning]: ...
    @property
    def parameters(self) -> Dict[str, Dict[str, _ParameterValue]]: ...
    def frame_numbers(self, frames: Optional[FrameRange] = None) -> npt.NDArray[np.int64]:
        """int64 ``(frames,)``, numbered as in the file."""
    def times(self, frames: Optional[FrameRange] = None) -> npt.NDArray[np.float64]:
        """float64 ``(frames,)`` seconds on the file's clock (``export``'s time column)."""
    def analog_times(self, frames: Optional[FrameRange] = None) -> npt.NDArray[np.float64]:
        """float64 ``(frames × analog_samples_per_frame,)``, aligned with ``analogs()``."""
    def points(
        self,
        markers: Optional[Union[str, Sequence[str]]] = None,
        frames: Optional[FrameRange] = None,
        *,
        index: Optional[int] = None,
    ) -> npt.NDArray[np.float32]:
        """float32 ``(frames, markers, 3)`` (``(frames, 3)`` for a bare ``str``), NaN where
        a sample is invalid."""
    def residuals(
        self,
        markers: Optional[Union[str, Sequence[str]]] = None,
        frames: Optional[FrameRange] = None,
        *,
        index: Optional[int] = None,
    ) -> npt.NDArray[np.float32]:
        """float32 ``(frames, markers)`` (``(frames,)`` for a bare ``str``)."""
    def cameras(
        self,
        markers: Optional[Union[str, Sequence[str]]] = None,
        frames: Optional[FrameRange] = None,
        *,
        index: Optional[int] = None,
    ) -> npt.NDArray[np.uint8]:
        """uint8 ``(frames, markers)``: bit k set when camera k + 1 saw the point."""
    def analogs(
        self,
        channels: Optional[Union[str, Sequence[str]]] = None,
        frames: Optional[FrameRange] = None,
        *,
        index: Optional[int] = None,
    ) -> npt.NDArray[np.float64]:
        """float64 ``(channels, samples)`` (``(samples,)`` for a bare ``str``):
        (raw − OFFSET) × SCALE × GEN_SCALE."""
    def point_data(self) -> npt.NDArray[np.float32]:
        """Read-only zero-copy view ``(frames, points, 4)`` of an Intel float32 file's map."""
    def force_plates(
        self,
        plates: Optional[Sequence[int]] = None,
        frames: Optional[FrameRange] = None,
        *,
        baseline: bool = False,
        cop_threshold: Optional[Union[str, float]] = None,
    ) -> List["ForcePlate"]:
        """Each good plate's values at every analog sample, as ``export --forces``;
        ``cop_threshold`` ``None`` is ``"5%"``. Bad plates are emitted as ``C3dWarning``."""

@final
class ForcePlate:
    """One force plate of :meth:`C3dFile.force_plates`, lab frame, POINT:UNITS."""

    @property
    def number(self) -> int: ...
    @property
    def type(self) -> int: ...
    @property
    def channels(self) -> List[int]:
        """1-based, as FORCE_PLATFORM:CHANNEL stores them."""
    @property
    def corners(self) -> npt.NDArray[np.float64]:
        """``(4, 3)``."""
    @property
    def origin(self) -> npt.NDArray[np.float64]:
        """``(3,)``, FORCE_PLATFORM:ORIGIN as stored."""
    @property
    def centre(self) -> npt.NDArray[np.float64]:
        """``(3,)``, the mean of the corners."""
    @property
    def force(self) -> npt.NDArray[np.float64]:
        """``(samples, 3)``, N."""
    @property
    def moment(self) -> npt.NDArray[np.float64]:
        """``(samples, 3)``, N × POINT:UNITS about ``centre``."""
    @property
    def cop(self) -> npt.NDArray[np.float64]:
        """``(samples, 3)``, POINT:UNITS; NaN below the COP threshold."""
    @property
    def free_moment(self) -> npt.NDArray[np.float64]:
        """``(samples, 3)``, N × POINT:UNITS; NaN below the COP threshold."""

def open(path: _StrPath) -> C3dFile:
    """Maps and parses the file; raises FileNotFoundError, C3dError; emits C3dWarning."""

def crop(path: _StrPath, out: _StrPath, frames: FrameRange, *, force: bool = False) -> None:
    """Writes frames ``first..last`` of ``path`` to ``out``, byte for byte."""

def convert(
    path: _StrPath,
    out: _StrPath,
    processor: Optional[str] = None,
    storage: Optional[str] = None,
    *,
    force: bool = False,
) -> None:
    """Writes ``path`` to ``out`` as ``processor`` ("intel", "dec", "mips") and/or
    ``storage`` ("int16", "float32")."""

def cut(
    path: _StrPath,
    marker: Optional[str] = None,
    reference: Optional[str] = None,
    *,
    signal: str = "distance",
    method: str = "robust",
    boundary: str = "min",
    at_events: Optional[str] = None,
    context: Optional[str] = None,
    frames: Optional[FrameRange] = None,
    out_dir: Optional[_StrPath] = None,
    lowpass: Optional[float] = None,
    min_phase: Optional[float] = None,
    hysteresis: Optional[float] = None,
    max_gap: Optional[float] = None,
    skip_flagged: bool = False,
    force: bool = False,
) -> CutResult:
    """The report ``c3dcut cut PATH --json`` prints, as a dict; phase files only into
    ``out_dir``."""

def summary_rows(result: Union[CutResult, List[CutResult]]) -> List[SummaryRow]:
    """The rows of ``c3dcut cut --summary`` for one result or a list of them."""

#: ``(left, right)`` or ``{"L": left, "R": right}``.
_Sides = Union[Tuple[str, str], Dict[str, str]]

def events(
    path: _StrPath,
    *,
    detector: str = "auto",
    threshold: float = 20.0,
    heel: Optional[_Sides] = None,
    toe: Optional[_Sides] = None,
    pelvis: Optional[Union[str, Sequence[str]]] = None,
    frames: Optional[FrameRange] = None,
) -> List[DetectedEvent]:
    """The gait events ``c3dcut events PATH --json`` lists, in time order."""

def write_events(
    path: _StrPath,
    out: _StrPath,
    events: Optional[Sequence[Dict[str, Any]]] = None,
    *,
    replace: bool = False,
    force: bool = False,
) -> List[DetectedEvent]:
    """Writes ``path`` with ``events`` (detected when ``None``) added to its EVENT group to
    ``out``; returns the events written."""
