"""Courses: obstacle segments (walls included) and the start poses run on them."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from coevo import limits

_COURSES = Path(__file__).parent / "courses"


class CourseError(ValueError):
    """Segments, a start pose or a course file that cannot be used; says which and where."""


def check_segments(segments, where: str = "segments") -> np.ndarray:
    """Return ``segments`` as a C-contiguous ``(n, 4)`` float64 array, or raise CourseError."""
    try:
        arr = np.asarray(segments, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as e:
        raise CourseError(f"{where}: not an array of numbers ({e})") from None
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise CourseError(f"{where}: segments must have shape (n, 4) as (x1, y1, x2, y2), "
                          f"got shape {arr.shape}")
    if len(arr) > limits.MAX_SEGMENTS:
        raise CourseError(f"{where}: {len(arr)} segments, above the maximum "
                          f"{limits.MAX_SEGMENTS:_}")
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise CourseError(f"{where}: segment {i} is not finite: {arr[i].tolist()}")
    return np.ascontiguousarray(arr)


def check_pose(start, where: str = "start") -> tuple[float, float, float]:
    """Return ``start`` as a finite ``(x, y, heading)`` tuple, or raise CourseError."""
    try:
        vals = [float(v) for v in start]
    except (TypeError, ValueError, OverflowError):
        raise CourseError(f"{where}: a pose is (x, y, heading) numbers, got {start!r}") from None
    if len(vals) != 3:
        raise CourseError(f"{where}: a pose is (x, y, heading), got {len(vals)} numbers")
    if not all(math.isfinite(v) for v in vals):
        raise CourseError(f"{where}: pose is not finite: {vals}")
    return vals[0], vals[1], vals[2]


def _finite_number(v) -> bool:
    """A JSON value that is a finite number (not a bool; an int too large for a double is
    not)."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        return False
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


#: Columns of a motion array, one row per segment (docs/dynamics.md): an oscillation of unit
#: direction ``(dx, dy)``, amplitude ``A`` and period ``P`` steps, phase ``phi`` in [0, 1);
#: a blink of period ``Q`` steps, duty ``D`` in (0, 1], phase ``psi`` in [0, 1). ``P = 0``:
#: no oscillation (then ``dx, dy, A, phi`` are 0); ``Q = 0``: no blink (``D, psi`` 0).
MOTION_COLUMNS = ("dx", "dy", "amplitude", "period", "phase", "blink_period", "duty",
                  "blink_phase")


def check_motion(motion, n: int, where: str = "motion") -> np.ndarray | None:
    """``motion`` as a C-contiguous read-only ``(n, 8)`` float64 array (columns
    :data:`MOTION_COLUMNS`), or None when no segment moves or blinks; CourseError naming
    ``where`` and the segment otherwise."""
    if motion is None:
        return None
    try:
        arr = np.array(motion, dtype=np.float64, copy=True)
    except (TypeError, ValueError, OverflowError) as e:
        raise CourseError(f"{where}: not an array of numbers ({e})") from None
    if arr.ndim != 2 or arr.shape != (n, 8):
        raise CourseError(f"{where}: motion must have shape ({n}, 8), one row of "
                          f"{', '.join(MOTION_COLUMNS)} per segment, got shape {arr.shape}")
    for i, row in enumerate(arr.tolist()):
        dx, dy, amp, per, ph, bq, duty, bph = row
        bad = None
        if not all(math.isfinite(v) for v in row):
            bad = "is not finite"
        elif per < 0 or bq < 0:
            bad = "has a negative period"
        elif per > 0 and not (amp >= 0 and 0 <= ph < 1 and abs(math.hypot(dx, dy) - 1) < 1e-9):
            bad = ("oscillation needs a unit direction, amplitude >= 0 and phase in [0, 1), "
                   f"got direction ({dx}, {dy}), amplitude {amp}, phase {ph}")
        elif per == 0 and (dx, dy, amp, ph) != (0.0, 0.0, 0.0, 0.0):
            bad = "has oscillation values but period 0 (no oscillation)"
        elif bq > 0 and not (0 < duty <= 1 and 0 <= bph < 1):
            bad = f"blink needs duty in (0, 1] and phase in [0, 1), got duty {duty}, phase {bph}"
        elif bq == 0 and (duty, bph) != (0.0, 0.0):
            bad = "has blink values but blink period 0 (no blink)"
        if bad:
            raise CourseError(f"{where}: segment {i} motion {bad}")
    if not (arr[:, 3] > 0).any() and not (arr[:, 5] > 0).any():
        return None
    arr = np.ascontiguousarray(arr + 0.0)
    arr.setflags(write=False)
    return arr


def motion_row(entry, where: str) -> list[float]:
    """One segment's motion row from its JSON object (None: static). The object has an
    optional ``"oscillate": {"direction": [dx, dy], "amplitude": A, "period": P, "phase":
    phi}`` and an optional ``"blink": {"period": Q, "duty": D, "phase": psi}`` (phases
    default to 0, the duty to 0.5); the direction is normalised."""
    row = [0.0] * 8
    if entry is None:
        return row
    if not isinstance(entry, dict) or not set(entry) <= {"oscillate", "blink"}:
        raise CourseError(f"{where}: a motion entry is null or an object with 'oscillate' "
                          f"and/or 'blink', got {entry!r}")
    osc = entry.get("oscillate")
    if osc is not None:
        if not isinstance(osc, dict) or not set(osc) <= {"direction", "amplitude", "period",
                                                         "phase"} \
                or not {"direction", "amplitude", "period"} <= set(osc):
            raise CourseError(f"{where}: 'oscillate' is {{\"direction\": [dx, dy], "
                              f"\"amplitude\": A, \"period\": P[, \"phase\": phi]}}, "
                              f"got {osc!r}")
        d = osc["direction"]
        if not (isinstance(d, list) and len(d) == 2 and all(_finite_number(v) for v in d)):
            raise CourseError(f"{where}: oscillate direction must be 2 finite numbers, got {d!r}")
        norm = math.hypot(float(d[0]), float(d[1]))
        vals = [osc["amplitude"], osc["period"], osc.get("phase", 0.0)]
        if not all(_finite_number(v) for v in vals):
            raise CourseError(f"{where}: oscillate amplitude, period and phase must be finite "
                              f"numbers, got {vals!r}")
        amp, per, ph = (float(v) for v in vals)
        if norm == 0 or amp < 0 or per <= 0 or not 0 <= ph < 1:
            raise CourseError(f"{where}: oscillate needs a non-zero direction, amplitude >= 0, "
                              f"period > 0 and phase in [0, 1), got {osc!r}")
        row[0:5] = [float(d[0]) / norm, float(d[1]) / norm, amp, per, ph]
    blink = entry.get("blink")
    if blink is not None:
        if not isinstance(blink, dict) or not set(blink) <= {"period", "duty", "phase"} \
                or "period" not in blink:
            raise CourseError(f"{where}: 'blink' is {{\"period\": Q[, \"duty\": D, "
                              f"\"phase\": psi]}}, got {blink!r}")
        vals = [blink["period"], blink.get("duty", 0.5), blink.get("phase", 0.0)]
        if not all(_finite_number(v) for v in vals):
            raise CourseError(f"{where}: blink period, duty and phase must be finite numbers, "
                              f"got {vals!r}")
        q, duty, ph = (float(v) for v in vals)
        if q <= 0 or not 0 < duty <= 1 or not 0 <= ph < 1:
            raise CourseError(f"{where}: blink needs period > 0, duty in (0, 1] and phase in "
                              f"[0, 1), got {blink!r}")
        row[5:8] = [q, duty, ph]
    return row


def motion_entries(motion: np.ndarray | None, n: int) -> list:
    """The JSON ``"motion"`` list of a motion array (None per static segment)."""
    out: list = []
    for i in range(n):
        if motion is None or (motion[i, 3] == 0 and motion[i, 5] == 0):
            out.append(None)
            continue
        dx, dy, amp, per, ph, q, duty, bph = motion[i].tolist()
        e: dict = {}
        if per > 0:
            e["oscillate"] = {"direction": [dx, dy], "amplitude": amp, "period": per,
                              "phase": ph}
        if q > 0:
            e["blink"] = {"period": q, "duty": duty, "phase": bph}
        out.append(e)
    return out


def swept_box(segments: np.ndarray, motion: np.ndarray | None) -> np.ndarray:
    """``(n, 4)`` ``(xmin, ymin, xmax, ymax)`` of every position of each segment."""
    s = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    lo = np.minimum(s[:, 0:2], s[:, 2:4])
    hi = np.maximum(s[:, 0:2], s[:, 2:4])
    if motion is not None:
        reach = np.abs(motion[:, 0:2]) * motion[:, 2:3]
        lo, hi = lo - reach, hi + reach
    return np.hstack([lo, hi])


def segments_at(segments: np.ndarray, motion: np.ndarray | None, t: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """``(positions (n, 4), on (n,) bool)`` of the segments at time ``t`` (docs/dynamics.md), by
    the engines' formula (for figures; the engines each hold their own copy)."""
    from coevo.world.geometry import heading_vector

    segs = np.array(segments, dtype=np.float64).reshape(-1, 4)
    on = np.ones(len(segs), dtype=bool)
    if motion is None:
        return segs, on
    for i, (dx, dy, amp, per, ph, q, duty, bph) in enumerate(motion.tolist()):
        if per > 0.0:
            off = amp * heading_vector(t / per + ph)[1]
            segs[i] += (off * dx, off * dy, off * dx, off * dy)
        if q > 0.0:
            b = t / q + bph
            on[i] = (b - math.floor(b)) < duty
    return segs, on


def box_walls(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """The four wall segments of the rectangle ``[x0, x1] x [y0, y1]``."""
    return np.array([[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]],
                    dtype=np.float64)


def starts_on_segment_lines(c: Course, tol: float = 1e-9) -> list[tuple[tuple, list]]:
    """``(start, segment)`` pairs where a start lies on a segment's line (within ``tol`` of
    the segment's length): some ray from that start then runs along the segment or its
    extension, a coincidence that the model's tolerances decide and a calibrated course
    avoids (docs/bilateral.md, target 3)."""
    out = []
    for s in c.starts.tolist():
        for seg in c.segments.tolist():
            (x1, y1, x2, y2), (x, y) = seg, s[:2]
            cross = (x2 - x1) * (y - y1) - (y2 - y1) * (x - x1)
            if abs(cross) <= tol * math.hypot(x2 - x1, y2 - y1):
                out.append((tuple(s), seg))
    return out


@dataclass(frozen=True, eq=False)
class Course:
    """A world of line segments (walls included) and its start poses.

    ``segments`` is ``(n, 4)`` float64 ``(x1, y1, x2, y2)``; ``starts`` is ``(m, 3)``
    ``(x, y, heading in revolutions)``; ``arena`` is the walled box ``(x0, y0, x1, y1)``.
    ``motion`` is None (a static course) or ``(n, 8)``, one row per segment (columns
    :data:`MOTION_COLUMNS`, docs/dynamics.md); a motion with no moving or blinking row is None.
    """

    name: str
    segments: np.ndarray
    starts: np.ndarray
    arena: tuple[float, float, float, float] = (0.0, 0.0, 40.0, 40.0)
    meta: dict = field(default_factory=dict)
    motion: np.ndarray | None = None

    def __post_init__(self) -> None:
        segs = check_segments(self.segments, f"course {self.name!r}")
        object.__setattr__(self, "motion", check_motion(self.motion, len(segs),
                                                        f"course {self.name!r}"))
        starts = np.asarray(self.starts, dtype=np.float64).reshape(-1, 3)
        for i, s in enumerate(starts):
            check_pose(s, f"course {self.name!r} start {i}")
        segs.setflags(write=False)
        starts = np.ascontiguousarray(starts)
        starts.setflags(write=False)
        object.__setattr__(self, "segments", segs)
        object.__setattr__(self, "starts", starts)

    @property
    def cases(self) -> list[tuple[Course, tuple[float, float, float]]]:
        """The fitness cases of this course: one ``(course, start)`` per start pose."""
        return [(self, tuple(map(float, s))) for s in self.starts]

    @property
    def moving(self) -> bool:
        """Whether any segment moves or blinks."""
        return self.motion is not None

    def to_json(self) -> str:
        return json.dumps({"name": self.name, "arena": list(self.arena), "walls": False,
                           "segments": self.segments.tolist(), "starts": self.starts.tolist(),
                           **({"motion": motion_entries(self.motion, len(self.segments))}
                              if self.motion is not None else {}),
                           **({"meta": self.meta} if self.meta else {})}, indent=1)


def load_course(path: str | Path) -> Course:
    """Read a course JSON: ``{"segments": [[x1,y1,x2,y2], ...], "starts": [[x,y,h], ...]}``.

    ``arena`` (x0, y0, x1, y1) is optional; with ``"walls": false`` the segments are taken as
    given, otherwise the arena's four walls are added when the file lists only the interior.
    ``motion`` is optional: a list as long as ``segments``, each entry null (static) or an
    object (see :func:`motion_row`); walls added here never move, and every position of a
    moving segment must lie in the arena.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise CourseError(f"{path}: no such course file") from None
    except UnicodeDecodeError as e:
        raise CourseError(f"{path}: not UTF-8 text (byte {e.start}); a course file is JSON "
                          "text") from None
    except json.JSONDecodeError as e:
        raise CourseError(f"{path}: not valid JSON ({e})") from None
    except RecursionError:
        raise CourseError(f"{path}: JSON nested too deeply") from None
    if not isinstance(data, dict) or "segments" not in data:
        raise CourseError(f"{path}: a course file is an object with a 'segments' list")
    raw = data["segments"]
    if not isinstance(raw, list):
        raise CourseError(f"{path}: 'segments' must be a list of [x1, y1, x2, y2]")
    for i, s in enumerate(raw):
        if not isinstance(s, list | tuple) or len(s) != 4:
            raise CourseError(f"{path}: segment {i} must be 4 numbers [x1, y1, x2, y2], got {s!r}")
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in s):
            raise CourseError(f"{path}: segment {i} has a value that is not a number: {s!r}")
        if not all(_finite_number(v) for v in s):
            raise CourseError(f"{path}: segment {i} is not finite: {s!r}")
    segs = check_segments(np.asarray(raw, dtype=np.float64).reshape(-1, 4), f"{path}")
    raw_arena = data.get("arena", [0.0, 0.0, 40.0, 40.0])
    if not (isinstance(raw_arena, list) and len(raw_arena) == 4
            and all(_finite_number(v) for v in raw_arena)):
        raise CourseError(f"{path}: 'arena' must be 4 finite numbers [x0, y0, x1, y1], "
                          f"got {raw_arena!r}")
    arena = tuple(float(v) for v in raw_arena)
    x0, y0, x1, y1 = arena
    outside = ((np.minimum(segs[:, 0], segs[:, 2]) < x0) | (np.maximum(segs[:, 0], segs[:, 2]) > x1)
               | (np.minimum(segs[:, 1], segs[:, 3]) < y0)
               | (np.maximum(segs[:, 1], segs[:, 3]) > y1))
    if outside.any():
        i = int(np.flatnonzero(outside)[0])
        raise CourseError(f"{path}: segment {i} {segs[i].tolist()} lies outside the arena "
                          f"{list(arena)}")
    motion = None
    if data.get("motion") is not None:
        raw_m = data["motion"]
        if not isinstance(raw_m, list) or len(raw_m) != len(segs):
            raise CourseError(f"{path}: 'motion' must be a list of {len(segs)} entries, one per "
                              "segment (null for a static one)")
        motion = np.asarray([motion_row(e, f"{path}: segment {i} motion")
                             for i, e in enumerate(raw_m)], dtype=np.float64).reshape(-1, 8)
        box = swept_box(segs, motion)
        out = ((box[:, 0] < x0) | (box[:, 1] < y0) | (box[:, 2] > x1) | (box[:, 3] > y1))
        if out.any():
            i = int(np.flatnonzero(out)[0])
            raise CourseError(f"{path}: segment {i} motion: the segment leaves the arena "
                              f"{list(arena)} (its positions reach {box[i].tolist()})")
    if data.get("walls", "auto") is not False:
        walls = box_walls(*arena)
        have = {tuple(s) for s in segs.tolist()}
        missing = [w for w in walls if tuple(w.tolist()) not in have]
        if missing:
            segs = np.vstack([np.asarray(missing), segs])
            if motion is not None:
                motion = np.vstack([np.zeros((len(missing), 8)), motion])
    starts = data.get("starts", [])
    if not isinstance(starts, list):
        raise CourseError(f"{path}: 'starts' must be a list of [x, y, heading]")
    if len(starts) > limits.MAX_STARTS:
        raise CourseError(f"{path}: {len(starts)} starts, above the maximum "
                          f"{limits.MAX_STARTS:_}")
    for i, s in enumerate(starts):
        if not isinstance(s, list) or not all(_finite_number(v) for v in s):
            raise CourseError(f"{path}: start {i} must be 3 numbers [x, y, heading], got {s!r}")
        check_pose(s, f"{path}: start {i}")
    meta = data.get("meta", {})
    if not isinstance(meta, dict):
        raise CourseError(f"{path}: 'meta' must be an object")
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise CourseError(f"{path}: 'name' must be a string")
    return Course(name=name, segments=segs,
                  starts=np.asarray(starts, dtype=np.float64).reshape(-1, 3), arena=arena,
                  meta=dict(meta), motion=motion)


def course(name_or_path: str | Path) -> Course:
    """A shipped course by name (``"bilateral"``) or a course JSON file by path."""
    s = str(name_or_path)
    shipped = _COURSES / f"{s.lower()}.json"
    if "/" not in s and not s.endswith(".json"):
        if shipped.exists():
            return load_course(shipped)
        names = sorted(p.stem for p in _COURSES.glob("*.json"))
        raise CourseError(f"unknown course {s!r}; shipped courses: {', '.join(names)}")
    return load_course(s)


def shipped_courses() -> list[str]:
    """The names of the courses that ship with the package."""
    return sorted(p.stem for p in _COURSES.glob("*.json"))
