"""The shapes of c3dcut's results, as ``TypedDict``s: what ``C3dFile.events`` and
``C3dFile.warnings`` list, and the report ``c3dcut.cut`` returns (the JSON ``c3dcut cut
--json`` prints). They exist at runtime only for type checkers and ``isinstance``-free
annotations: the values are plain ``dict``s.

Keys that a result may leave out are in ``total=False`` mix-ins (``_PhaseOptional`` …), so
that this works on Python 3.9 without ``typing_extensions``.
"""

from typing import Any, Dict, List, Optional, Tuple, TypedDict

#: ``(first, last)``, inclusive, numbered as in the file; ``None`` is the file's first or last.
FrameRange = Tuple[Optional[int], Optional[int]]


class FileEvent(TypedDict):
    """One of a file's events (``C3dFile.events``), its time on the file's clock."""

    label: str
    context: str
    time_s: float
    frame: int
    source: str  # "header" or "parameters"


class Event(FileEvent):
    """``FileEvent``'s former name, kept for old code: the same keys, so either annotates
    ``C3dFile.events``. (A subclass rather than ``Event = FileEvent``: type checkers' stub
    tests cannot check an alias of a ``TypedDict``.)"""


class DetectedEvent(TypedDict):
    """A gait event found by ``c3dcut.events`` (or written by ``write_events``), its time on
    the file's clock (it may fall between frames; ``frame`` is the nearest)."""

    label: str  # "Foot Strike" or "Foot Off" (or the label asked for)
    context: str  # "Left", "Right", or "" when a plate's foot is unknown
    time_s: float
    frame: int
    detector: str  # "plate", "markers" (or "signal")
    plate: Optional[int]


class FileWarning(TypedDict):
    """What was off in a file but could be read (``C3dFile.warnings``, a cut's
    ``warnings``): a stable ``code``, the ``message`` and the byte ``offset`` (or ``None``)."""

    code: str
    message: str
    offset: Optional[int]


class Boundary(TypedDict):
    """A boundary of a cut: the frame holding it and its time on the file's clock."""

    frame: int
    time_s: float


class _PhaseFlagOptional(TypedDict, total=False):
    frames: int
    median_frames: int
    start: int
    seconds: float


class PhaseFlag(_PhaseFlagOptional):
    """What is unusual about a phase: ``kind`` is ``"long_gap"``, ``"interpolated_gap"``
    (with ``frames``), ``"long"`` (with ``median_frames``) or ``"rest"`` (with ``start``,
    ``frames``, ``seconds``)."""

    kind: str


class PhaseLocal(TypedDict):
    """The robust method's local threshold and period at a phase."""

    midline: float
    band: float
    period_s: float
    min_phase_s: float


class PhaseEvent(TypedDict):
    """One of the file's events inside a phase, and where in it (0 to 100 %)."""

    label: str
    context: str
    frame: int
    time_s: float
    percent: float


class _PhaseOptional(TypedDict, total=False):
    local: PhaseLocal


class Phase(_PhaseOptional):
    """One phase of a cut, frames numbered as in the file. The statistics are ``None`` for a
    cut at events without a signal."""

    phase: int
    start_frame: int
    end_frame: int
    start_time_s: float
    end_time_s: float
    frames: int
    max: Optional[float]
    min: Optional[float]
    mean: Optional[float]
    range: Optional[float]
    duration_s: float
    finish_frame: Optional[int]
    drive_s: Optional[float]
    recovery_s: Optional[float]
    drive_recovery_ratio: Optional[float]
    rate_per_min: Optional[float]
    valid_frames: Optional[int]
    flags: List[PhaseFlag]
    rms_from_mean: Optional[float]
    outlier: bool
    file: Optional[str]
    events: List[PhaseEvent]


class ComparedPhase(TypedDict):
    """A phase's curve against the mean curve."""

    phase: int
    rms_from_mean: float
    correlation: Optional[float]
    outlier: bool


class Spread(TypedDict):
    """The spread of one statistic over the phases (``None`` without a phase)."""

    n: int
    mean: Optional[float]
    sd: Optional[float]
    cv: Optional[float]


class PhaseSpread(TypedDict):
    """The spread of the durations and of each phase statistic."""

    duration_s: Spread
    max: Spread
    min: Spread
    mean: Spread


class Comparison(TypedDict):
    """The phases' time-normalised curves compared: the mean and SD curves at ``points``
    points, each phase's distance from the mean, the outliers."""

    points: int
    mean: List[float]
    sd: List[float]
    phases: List[ComparedPhase]
    outliers: List[int]
    outlier_threshold: Optional[float]
    outlier_rule: str
    most_typical: Optional[int]
    least_typical: Optional[int]
    spread: PhaseSpread


class Totals(TypedDict):
    """The totals over a cut's phases."""

    phases: int
    frames: int
    duration_s: float
    mean_duration_s: Optional[float]
    rate_per_min: Optional[float]
    flagged: int
    outliers: int


class AtEvents(TypedDict):
    """A cut at events: the label and context cut at, and the frames of those events."""

    label: str
    context: Optional[str]
    frames: List[int]
    outside: int
    duplicates: int


class _CutResultOptional(TypedDict, total=False):
    sampling: str
    window: List[int]


class CutResult(_CutResultOptional):
    """What ``c3dcut.cut`` returns: the report ``c3dcut cut --json`` prints for the file.
    ``sampling`` is there when the signal's samples are finer than the frames, ``window``
    for a cut of ``frames=(first, last)``."""

    file: str
    signal: Optional[str]
    units: str
    rate_hz: float
    method: str
    boundary: str
    midline: Optional[float]
    sample_rate_hz: float
    samples_per_frame: int
    boundaries: List[Boundary]
    at_events: Optional[AtEvents]
    first_frame: int
    frame_count: int
    phases: List[Phase]
    comparison: Optional[Comparison]
    totals: Totals
    warnings: List[FileWarning]
    params: Optional[Dict[str, Any]]
    out_dir: Optional[str]


class SummaryRow(TypedDict):
    """One row of ``c3dcut cut --summary`` (``c3dcut.summary_rows``)."""

    file: str
    phase: int
    start_frame: int
    end_frame: int
    frames: int
    duration_s: float
    max: Optional[float]
    min: Optional[float]
    mean: Optional[float]
    rate_per_min: Optional[float]
    rms_from_mean: Optional[float]
    outlier: bool
    flags: str
    events: str
