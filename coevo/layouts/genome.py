"""The layout genome: interior obstacle segments of a fixed walled arena, and its configuration.

A :class:`Layout` is only its interior segments; the arena's four walls belong to the
configuration (:class:`LayoutConfig`) and are added when the layout is run
(:meth:`Layout.with_walls`, :meth:`Layout.to_course`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from coevo import limits
from coevo.layouts import compiled
from coevo.world.course import (
    Course,
    CourseError,
    box_walls,
    check_motion,
    check_segments,
    motion_entries,
    motion_row,
)

#: The critter's body radius (docs/model.md); a start must be at least this far from the walls.
BODY_RADIUS = 0.5

_PROBABILITIES = ("p_crossover", "p_move_endpoint", "p_move_segment", "p_rotate_segment",
                  "p_add", "p_delete", "p_oscillate", "p_blink", "p_mutate_motion")


@dataclass(frozen=True)
class LayoutConfig:
    """Bounds, validity rules and variation rates of the layout pool (TOML table ``[layouts]``).

    Lengths are in body lengths, angles in revolutions. ``starts`` are the poses every layout
    is run from; ``start_clearance`` keeps every segment that far from each start's (x, y);
    ``min_free_area`` is the least area of the critter centre's free region connected to
    each start. With ``escape_circle`` a critter must be able to survive from each start by
    turning at the limit every step, to one side or the other (the "perfect controller can
    always survive" of the validity rules, docs/coevolution.md, for a critter that cannot
    turn on the spot). With
    ``random_starts`` N > 0 every layout is run from N start poses of its own, drawn at its
    birth uniformly from its free space (each valid under the same rules as ``starts``:
    clearance, free area, turning and escape circles), instead of the configured
    ``starts`` (which then only bound the breeding, as before). The ``p_*``
    are per-offspring probabilities, applied in the order listed
    (crossover first). ``max_tries`` bounds the draws of :func:`random_layout` and
    :func:`breed_layout`.

    Moving layouts (docs/dynamics.md; all off by default, and then no draw differs from a static
    run's): a new segment (initial or added) oscillates with probability ``p_oscillate``
    (direction uniform, amplitude uniform in ``(0, max_amplitude]``, period uniform in
    ``[min_period, max_period]`` steps, phase uniform) and blinks with probability
    ``p_blink`` (period as above, duty uniform in ``[min_duty, 1]``, phase uniform);
    ``p_mutate_motion`` redraws one segment's motion by the same rule. Validity then holds
    at every time: see :mod:`coevo.layouts.validity`.
    """

    arena: tuple[float, float, float, float] = (0.0, 0.0, 40.0, 40.0)
    starts: tuple[tuple[float, float, float], ...] = ((20.0, 4.0, 0.25),)
    min_segments: int = 1
    max_segments: int = 12
    min_length: float = 1.0
    max_length: float = 12.0
    max_material: float = 60.0
    start_clearance: float = 2.0
    min_free_area: float = 200.0
    escape_circle: bool = True
    random_starts: int = 0
    p_crossover: float = 0.5
    p_move_endpoint: float = 0.5
    p_move_segment: float = 0.3
    p_rotate_segment: float = 0.3
    p_add: float = 0.2
    p_delete: float = 0.2
    sigma_move: float = 1.0
    sigma_rotate: float = 0.05
    max_tries: int = 10_000
    p_oscillate: float = 0.0
    p_blink: float = 0.0
    p_mutate_motion: float = 0.0
    max_amplitude: float = 2.0
    min_period: float = 20.0
    max_period: float = 100.0
    min_duty: float = 0.5

    def __post_init__(self) -> None:
        def number(name: str, value) -> float:
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating
                                                             | np.integer):
                raise ValueError(f"layouts.{name} must be a number, got {value!r}")
            v = float(value)
            if not math.isfinite(v):
                raise ValueError(f"layouts.{name} must be finite, got {value!r}")
            return v

        def integer(name: str, value) -> int:
            if isinstance(value, bool) or not isinstance(value, int | np.integer):
                raise ValueError(f"layouts.{name} must be an integer, got {value!r}")
            return int(value)

        try:
            arena = tuple(number(f"arena[{i}]", v) for i, v in enumerate(self.arena))
        except TypeError:
            raise ValueError(f"layouts.arena must be [x0, y0, x1, y1], got {self.arena!r}") \
                from None
        if len(arena) != 4:
            raise ValueError(f"layouts.arena must be 4 numbers [x0, y0, x1, y1], got {arena}")
        x0, y0, x1, y1 = arena
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"layouts.arena must have x0 < x1 and y0 < y1, got {arena}")
        object.__setattr__(self, "arena", arena)

        starts = []
        try:
            raw_starts = list(self.starts)
        except TypeError:
            raise ValueError(f"layouts.starts must be a list of [x, y, heading], "
                             f"got {self.starts!r}") from None
        if not raw_starts:
            raise ValueError("layouts.starts must hold at least one start pose")
        for i, s in enumerate(raw_starts):
            try:
                pose = tuple(number(f"starts[{i}]", v) for v in s)
            except TypeError:
                raise ValueError(f"layouts.starts[{i}] must be [x, y, heading], got {s!r}") \
                    from None
            if len(pose) != 3:
                raise ValueError(f"layouts.starts[{i}] must be 3 numbers [x, y, heading], "
                                 f"got {s!r}")
            x, y, _ = pose
            r = BODY_RADIUS
            if not (x0 + r <= x <= x1 - r and y0 + r <= y <= y1 - r):
                raise ValueError(f"layouts.starts[{i}] ({x}, {y}) must lie inside the arena "
                                 f"{arena} at least {r} (the critter's radius) from the walls")
            starts.append(pose)
        object.__setattr__(self, "starts", tuple(starts))

        if not isinstance(self.escape_circle, bool):
            raise ValueError(f"layouts.escape_circle must be true or false, got "
                             f"{self.escape_circle!r}")
        for name in ("min_segments", "max_segments", "max_tries", "random_starts"):
            object.__setattr__(self, name, integer(name, getattr(self, name)))
        for name in ("min_length", "max_length", "max_material", "start_clearance",
                     "min_free_area", "sigma_move", "sigma_rotate", *_PROBABILITIES,
                     "max_amplitude", "min_period", "max_period", "min_duty"):
            object.__setattr__(self, name, number(name, getattr(self, name)))

        if not 0 <= self.min_segments <= self.max_segments:
            raise ValueError(f"layouts: need 0 <= min_segments <= max_segments, got "
                             f"{self.min_segments} and {self.max_segments}")
        if self.max_segments < 1:
            raise ValueError("layouts.max_segments must be at least 1")
        if not 0 < self.min_length <= self.max_length:
            raise ValueError(f"layouts: need 0 < min_length <= max_length, got "
                             f"{self.min_length} and {self.max_length}")
        if self.min_length > max(x1 - x0, y1 - y0):
            raise ValueError(f"layouts.min_length {self.min_length} does not fit in the arena "
                             f"{arena}")
        if self.max_material < self.min_segments * self.min_length:
            raise ValueError(f"layouts.max_material {self.max_material} is less than "
                             f"min_segments * min_length = "
                             f"{self.min_segments * self.min_length}: no layout can be valid")
        for name in ("start_clearance", "min_free_area", "sigma_move", "sigma_rotate"):
            if getattr(self, name) < 0:
                raise ValueError(f"layouts.{name} must be >= 0, got {getattr(self, name)}")
        for name in _PROBABILITIES:
            p = getattr(self, name)
            if not 0.0 <= p <= 1.0:
                raise ValueError(f"layouts.{name} is a probability, must be in [0, 1], got {p}")
        if self.max_amplitude < 0:
            raise ValueError(f"layouts.max_amplitude must be >= 0, got {self.max_amplitude}")
        if not 0 < self.min_period <= self.max_period:
            raise ValueError(f"layouts: need 0 < min_period <= max_period, got "
                             f"{self.min_period} and {self.max_period}")
        if not 0 < self.min_duty <= 1:
            raise ValueError(f"layouts.min_duty must be in (0, 1], got {self.min_duty}")
        if self.random_starts < 0:
            raise ValueError(f"layouts.random_starts must be >= 0, got {self.random_starts}")
        if self.max_tries < 1:
            raise ValueError(f"layouts.max_tries must be at least 1, got {self.max_tries}")
        limits.check_max("layouts.max_tries", self.max_tries, limits.MAX_TRIES)
        limits.check_max("layouts.max_segments", self.max_segments, limits.MAX_SEGMENTS - 4)
        limits.check_max("layouts.starts", len(self.starts), limits.MAX_STARTS)

    @property
    def moving(self) -> bool:
        """Whether layouts may move or blink (some motion probability is above 0)."""
        return self.p_oscillate > 0 or self.p_blink > 0 or self.p_mutate_motion > 0

    @property
    def start_xy(self) -> np.ndarray:
        """``(m, 2)`` start positions."""
        return np.asarray([s[:2] for s in self.starts], dtype=np.float64)


#: above this many rows a key sorts with NumPy's lexsort (the compiled insertion sort is
#: for the few rows of a bred layout)
_SMALL_SORT = 64


def _canonical_key(rows: np.ndarray) -> str:
    """``rows`` (a segment in columns 0..3, then anything that travels with it) in canonical
    form (:func:`coevo.layouts.compiled.canonical`), as a str of its bytes (latin-1, one
    character per byte: a hashable str, as the pools' keys are)."""
    small = len(rows) <= _SMALL_SORT
    out = compiled.canonical(rows, small)
    if not small:
        out = out[np.lexsort(out.T[::-1])]
    return out.tobytes().decode("latin-1")


@dataclass(frozen=True, eq=False)
class Layout:
    """Interior obstacle segments ``(k, 4)`` ``(x1, y1, x2, y2)``, float64, read-only.

    Walls are not part of the genome. Identity is by :attr:`key` (equal segment sets, in any
    order and direction, have the same key); ``==`` is object identity.
    """

    segments: np.ndarray
    starts: np.ndarray | None = None  # (m, 3) poses of its own (``random_starts``), or None
    motion: np.ndarray | None = None  # (k, 8) per segment (MOTION_COLUMNS), or None: static
    _walls: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.starts is not None:
            st = np.array(self.starts, dtype=np.float64, copy=True).reshape(-1, 3)
            st.setflags(write=False)
            object.__setattr__(self, "starts", st)
        arr = np.array(self.segments, dtype=np.float64, copy=True)
        if arr.size == 0:
            arr = arr.reshape(0, 4)
        # our own copy, C-contiguous (check_segments makes one of a strided copy)
        segs = check_segments(arr, "layout")
        segs.setflags(write=False)
        object.__setattr__(self, "segments", segs)
        if self.motion is not None:
            mot = np.asarray(self.motion, dtype=np.float64)
            if mot.size == 0:
                mot = mot.reshape(0, 8)
            object.__setattr__(self, "motion", check_motion(mot, len(segs), "layout"))

    @classmethod
    def from_checked(cls, segments: np.ndarray) -> Layout:
        """A static layout without starts that takes ``segments`` as it is: for the
        breeding code, whose arrays are already ``(k, 4)`` float64, C-contiguous, finite,
        at most ``MAX_SEGMENTS`` rows and its own (made read-only here, not copied).
        ``Layout(...)`` checks and copies twice, which cost more than the breeding."""
        lay = object.__new__(cls)
        segments.setflags(write=False)
        # the fields __init__ would set (frozen: through __dict__, as object.__setattr__ does)
        lay.__dict__.update(segments=segments, starts=None, motion=None, _walls={})
        return lay

    @property
    def count(self) -> int:
        return int(self.segments.shape[0])

    @property
    def lengths(self) -> np.ndarray:
        s = self.segments
        return np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1])

    @property
    def material(self) -> float:
        """Total length of the segments."""
        return float(self.lengths.sum())

    @property
    def key(self) -> str:
        """The identity of the layout (computed once): equal for equal segment sets, in any
        order and direction (-0.0 as 0.0), a moving layout's motion rows travelling with
        their segments; a static and a moving layout never share one, unless both are
        empty. The bytes of the canonical rows as a str (not for reading): comparing
        float64 bits of finite values is comparing the values, at a fraction of the cost
        of printing them."""
        k = self.__dict__.get("_key")
        if k is None:
            if self.count == 0:
                k = ""
            elif self.motion is None:
                k = _canonical_key(self.segments)
            else:  # the tag keeps 3 moving rows' bytes from 9 static ones'
                k = "m" + _canonical_key(np.hstack([self.segments, self.motion]))
            object.__setattr__(self, "_key", k)
        return k

    @property
    def moving(self) -> bool:
        return self.motion is not None

    def __repr__(self) -> str:
        return f"Layout({self.count} segments, material {self.material:.3g})"

    def __reduce__(self):
        # pickle (checkpoints) and deepcopy rebuild through __init__: read-only again
        return (type(self), (np.array(self.segments),
                             None if self.starts is None else np.array(self.starts),
                             None if self.motion is None else np.array(self.motion)))

    def with_walls(self, arena) -> np.ndarray:
        """``(k + 4, 4)``: the four walls of ``arena`` (``box_walls``), then the segments.

        C-contiguous and read-only; the same array is returned for the same arena, so a
        batch of trials on one layout packs its course once.
        """
        arena = tuple(float(v) for v in arena)
        arr = self._walls.get(arena)
        if arr is None:
            arr = np.ascontiguousarray(np.vstack([box_walls(*arena), self.segments]))
            arr.setflags(write=False)
            self._walls[arena] = arr
        return arr

    def walled_motion(self) -> np.ndarray | None:
        """``(k + 4, 8)``: the motion rows of :meth:`with_walls` (walls never move), or None."""
        if self.motion is None:
            return None
        return np.vstack([np.zeros((4, 8)), self.motion])

    def walled_world(self, arena):
        """What a trial runs on: :meth:`with_walls`, or for a moving layout a Course of it
        with its motion (cached per arena, so that a batch packs it once)."""
        if self.motion is None:
            return self.with_walls(arena)
        arena = tuple(float(v) for v in arena)
        c = self._walls.get(("course", arena))
        if c is None:
            c = self._walls[("course", arena)] = Course(
                name="layout", segments=self.with_walls(arena), starts=np.zeros((0, 3)),
                arena=arena, motion=self.walled_motion())
        return c

    def run_starts(self, cfg: LayoutConfig) -> np.ndarray:
        """The poses this layout is run from: its own, else the configured ones."""
        if self.starts is not None:
            return self.starts
        return np.asarray(cfg.starts, dtype=np.float64).reshape(-1, 3)

    def to_course(self, cfg: LayoutConfig, name: str) -> Course:
        """A :class:`Course` of the segments with the walls, run from its starts."""
        return Course(name=name, segments=self.with_walls(cfg.arena),
                      starts=self.run_starts(cfg), arena=cfg.arena, motion=self.walled_motion())

    def to_json(self, cfg: LayoutConfig, name: str) -> str:
        """A course JSON (walls included, ``"walls": false``) that ``coevo.course(path)``
        loads back exactly (floats are written by ``repr``)."""
        data = {"name": name, "arena": list(cfg.arena), "walls": False,
                "segments": self.with_walls(cfg.arena).tolist(),
                "starts": self.run_starts(cfg).tolist()}
        if self.motion is not None:
            data["motion"] = motion_entries(self.walled_motion(), self.count + 4)
        return json.dumps(data, indent=1)

    @classmethod
    def from_json_text(cls, text: str, cfg: LayoutConfig, where: str = "<layout>") -> Layout:
        """Read a layout from course JSON text (or a bare list of segments).

        Walls of ``cfg.arena`` are dropped; ``starts`` in the text are ignored (the
        configuration's are used); an optional ``motion`` list (one entry per segment, as
        in a course file) is kept for the segments that are not walls. Raises CourseError
        naming ``where`` and, for a bad segment, its index in the file's list.
        """
        raw_motion = None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise CourseError(f"{where}: not valid JSON ({e})") from None
        if isinstance(data, dict):
            if "segments" not in data:
                raise CourseError(f"{where}: a layout file is a course object with a "
                                  "'segments' list")
            raw = data["segments"]
            raw_motion = data.get("motion")
            if raw_motion is not None and (not isinstance(raw_motion, list)
                                           or len(raw_motion) != len(raw)):
                raise CourseError(f"{where}: 'motion' must be a list with one entry per "
                                  "segment (null for a static one)")
            if "arena" in data:
                arena = data["arena"]
                ok = (isinstance(arena, list) and len(arena) == 4
                      and all(isinstance(v, int | float) and not isinstance(v, bool)
                              for v in arena))
                if not ok or tuple(float(v) for v in arena) != cfg.arena:
                    raise CourseError(f"{where}: arena {arena!r} is not the configured "
                                      f"arena {list(cfg.arena)}")
        else:
            raw = data
        if not isinstance(raw, list):
            raise CourseError(f"{where}: 'segments' must be a list of [x1, y1, x2, y2]")
        x0, y0, x1, y1 = cfg.arena
        walls = {tuple(w) for w in box_walls(*cfg.arena).tolist()}
        walls |= {(w[2], w[3], w[0], w[1]) for w in walls}
        keep = []
        keep_motion = []
        for i, s in enumerate(raw):
            if not isinstance(s, list):
                raise CourseError(f"{where}: segment {i} must be a list of 4 numbers "
                                  f"[x1, y1, x2, y2], got {s!r}")
            if len(s) != 4:
                raise CourseError(f"{where}: segment {i} must have 4 coordinates "
                                  f"[x1, y1, x2, y2], got {len(s)}: {s!r}")
            if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in s):
                raise CourseError(f"{where}: segment {i} has a value that is not a number: "
                                  f"{s!r}")
            v = [float(c) for c in s]
            if not all(math.isfinite(c) for c in v):
                raise CourseError(f"{where}: segment {i} is not finite: {s!r}")
            if not (x0 <= min(v[0], v[2]) and max(v[0], v[2]) <= x1
                    and y0 <= min(v[1], v[3]) and max(v[1], v[3]) <= y1):
                raise CourseError(f"{where}: segment {i} {v} lies outside the arena "
                                  f"{list(cfg.arena)}")
            row = (motion_row(raw_motion[i], f"{where}: segment {i} motion")
                   if raw_motion is not None else [0.0] * 8)
            if tuple(v) not in walls:
                keep.append(v)
                keep_motion.append(row)
            elif any(row):
                raise CourseError(f"{where}: segment {i} motion: walls never move")
        motion = np.asarray(keep_motion, dtype=np.float64).reshape(-1, 8) \
            if raw_motion is not None else None
        return cls(np.asarray(keep, dtype=np.float64).reshape(-1, 4), motion=motion)


def load_layout(path: str | Path, cfg: LayoutConfig) -> Layout:
    """Read a layout file (course JSON, as :meth:`Layout.to_json` writes); see
    :meth:`Layout.from_json_text`."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise CourseError(f"{path}: no such layout file") from None
    return Layout.from_json_text(text, cfg, str(path))
