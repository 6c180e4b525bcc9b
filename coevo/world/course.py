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


def box_walls(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """The four wall segments of the rectangle ``[x0, x1] x [y0, y1]``."""
    return np.array([[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]],
                    dtype=np.float64)


@dataclass(frozen=True, eq=False)
class Course:
    """A world of line segments (walls included) and its start poses.

    ``segments`` is ``(n, 4)`` float64 ``(x1, y1, x2, y2)``; ``starts`` is ``(m, 3)``
    ``(x, y, heading in revolutions)``; ``arena`` is the walled box ``(x0, y0, x1, y1)``.
    """

    name: str
    segments: np.ndarray
    starts: np.ndarray
    arena: tuple[float, float, float, float] = (0.0, 0.0, 40.0, 40.0)
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        segs = check_segments(self.segments, f"course {self.name!r}")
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

    def to_json(self) -> str:
        return json.dumps({"name": self.name, "arena": list(self.arena),
                           "segments": self.segments.tolist(), "starts": self.starts.tolist(),
                           **({"meta": self.meta} if self.meta else {})}, indent=1)


def load_course(path: str | Path) -> Course:
    """Read a course JSON: ``{"segments": [[x1,y1,x2,y2], ...], "starts": [[x,y,h], ...]}``.

    ``arena`` (x0, y0, x1, y1) is optional; with ``"walls": false`` the segments are taken as
    given, otherwise the arena's four walls are added when the file lists only the interior.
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
    if data.get("walls", "auto") is not False:
        walls = box_walls(*arena)
        have = {tuple(s) for s in segs.tolist()}
        missing = [w for w in walls if tuple(w.tolist()) not in have]
        if missing:
            segs = np.vstack([np.asarray(missing), segs])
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
                  meta=dict(meta))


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
