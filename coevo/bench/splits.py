"""Benchmark courses: drawing one from a family and a seed, the frozen splits, training draws.

A benchmark course is a course file (``arena``, ``walls``, ``segments``, ``starts``) plus its
``family``, ``params``, ``seed``, ``coverage_max`` and ``witnesses`` (for each start, the
per-step net turns that survive it: docs/benchmark.md). :func:`make_course` draws one,
deterministically from ``(family, seed)``: it redraws the layout (attempt 0, 1, ...) until
it passes the checks and every start has a witness.

Seed ranges: the published splits use :data:`SPLIT_SEEDS` (test from 100 000, validation
from 200 000), training draws :data:`TRAIN_BASE` and above (:func:`train_course`), so no
training course is a split's course. The files, not the generators, are the authority of a
published split (a numpy release may change the draws): :data:`VERSIONS` pins each
version's manifest of file digests, and a version once published is never rewritten.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from coevo.analysis.suite import check_starts, interior, layout_config
from coevo.bench.families import CORRIDOR_FAMILIES, DIGITS, FAMILIES
from coevo.bench.planner import free_run, plan
from coevo.engine.numba_engine import replay_turns
from coevo.engine.trial import CAUSES, RADIUS, STEP_LIMIT
from coevo.layouts.validity import check_layout, point_segment_distance
from coevo.world.course import Course, CourseError, box_walls, load_course

ROOT = Path(__file__).parent
#: Least distance from a start to any segment, walls included: in corridor families (whose
#: corridors are 2-3 wide) and in the others (the held-out suite's clearance).
START_CLEARANCE = {"corridor": 0.9, "other": 2.0}
#: Least free run straight ahead of a start (body lengths): a critter is not started facing
#: a wall it cannot react to (a random heading across a corridor 2-3 wide would be one).
START_RUN = 4.0
#: Least distance between two starts of a course (or a fifth of the arena, if less).
START_SEPARATION = 4.0
#: Coverage cells that count as full coverage at most: two thirds of the 150 body lengths a
#: whole trial travels (see :func:`coverage_max`).
COVERAGE_CAP = 100
#: Starts per course.
STARTS = 3

#: The splits' first seeds; course ``k`` of a family in a split has seed ``first + k``.
SPLIT_SEEDS = {"test": 100_000, "validation": 200_000}
#: Training draws use seeds from here up (``train_course(family, index)``: TRAIN_BASE + index).
TRAIN_BASE = 1_000_000
#: Courses per family in each split (64 in all).
COMPOSITION = {"ring": 8, "network": 8, "maze": 7, "rooms": 7, "clutter-low": 4,
               "clutter-mid": 4, "clutter-high": 4, "posts": 7, "open": 7, "mirrored": 8}
#: Published versions and the SHA-256 of their manifest (``<version>/MANIFEST.json``).
VERSIONS: dict[str, str] = {
    "bench-v1": "52ff23f0f8ee44b74d53512eaa378079e7efe808dbe172aaa15c37aa28521dd9",
}
#: The current version.
CURRENT = "bench-v1"


class BenchError(CourseError):
    """A benchmark course or split that cannot be used; says which and why."""


@dataclass(frozen=True, eq=False)
class BenchCourse:
    """A course with its family, parameters, seed, per-course coverage maximum and one
    witness (a list of per-step net turns) per start."""

    course: Course
    family: str
    params: dict
    seed: int
    coverage_max: int
    witnesses: tuple[tuple[float, ...], ...]

    @property
    def name(self) -> str:
        return self.course.name

    def to_json(self) -> str:
        """The course file: one segment, start or witness per line, numbers as short as
        they read back exactly (a zero turn as ``0``)."""
        c = self.course

        def num(v: float) -> str:
            v = float(v)
            return "0" if v == 0 else (str(int(v)) if v.is_integer() else repr(v))

        def row(vals) -> str:
            return "[" + ",".join(num(v) for v in vals) + "]"

        head = {"name": c.name, "family": self.family, "seed": self.seed,
                "params": self.params, "arena": list(c.arena), "walls": False,
                "coverage_max": self.coverage_max}
        lines = [f" {json.dumps(k)}: {json.dumps(v)}," for k, v in head.items()]
        lines.append(' "segments": [\n  ' + ",\n  ".join(row(s) for s in c.segments.tolist())
                     + "],")
        lines.append(' "starts": [' + ", ".join(row(s) for s in c.starts.tolist()) + "],")
        lines.append(' "witnesses": [\n  ' + ",\n  ".join(row(w) for w in self.witnesses)
                     + "]")
        return "{\n" + "\n".join(lines) + "\n}\n"


# --------------------------------------------------------------------------- checks

def replay(bc: BenchCourse, i: int, engine: str = "numba") -> tuple[int, str]:
    """``(steps, cause)`` of start ``i``'s witness replayed as stored by one engine
    (``numba`` or ``reference``)."""
    start = tuple(map(float, bc.course.starts[i]))
    turns = np.asarray(bc.witnesses[i], dtype=np.float64)
    if engine == "numba":
        n, cause = replay_turns(bc.course.segments, *start, turns)
        return int(n), CAUSES[int(cause)]
    if engine == "reference":
        from coevo.engine.reference import replay_reference
        return replay_reference(turns, bc.course.segments, start)
    raise ValueError(f"engine must be 'numba' or 'reference', got {engine!r}")


def _start_problem(c: Course, family: str) -> str | None:
    """None if every start is clear of every segment (walls included) by the family's
    clearance and off the line of every segment (by 0.05), else a reason."""
    if family not in CORRIDOR_FAMILIES:
        return check_starts(c)
    xy = c.starts[:, :2]
    if point_segment_distance(xy, c.segments).min() < START_CLEARANCE["corridor"]:
        return "wall_clearance"
    a, d = c.segments[:, :2], c.segments[:, 2:] - c.segments[:, :2]
    length = np.hypot(d[:, 0], d[:, 1])
    rel = xy[:, None, :] - a[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        off = np.abs(rel[..., 0] * d[None, :, 1] - rel[..., 1] * d[None, :, 0]) / length
    if (off[:, length > 0] < 0.05).any():
        return "start_on_line"
    return None


def _run_problem(c: Course) -> str | None:
    """``"start_run"`` if a start faces a segment nearer than :data:`START_RUN`."""
    if (free_run(c.segments, c.starts) < START_RUN).any():
        return "start_run"
    return None


def check_bench_course(bc: BenchCourse, engines: tuple[str, ...] = ("numba",)) -> str | None:
    """None if the course is in the benchmark's rules, else the first failing reason:
    ``too_few_starts``, ``outside_arena``, a start reason (:func:`_start_problem`,
    :func:`_run_problem`), for
    families that are not corridors the layout rules (without the escape circle: the
    witnesses prove survival), ``family``, ``witness_count``, ``witness_length`` or
    ``witness_dies``."""
    c = bc.course
    if len(c.starts) != STARTS:
        return "too_few_starts"
    if bc.family not in FAMILIES:
        return "family"
    x0, y0, x1, y1 = c.arena
    s = c.segments
    if (np.minimum(s[:, 0], s[:, 2]) < x0).any() or (np.maximum(s[:, 0], s[:, 2]) > x1).any() \
            or (np.minimum(s[:, 1], s[:, 3]) < y0).any() \
            or (np.maximum(s[:, 1], s[:, 3]) > y1).any():
        return "outside_arena"
    why = _start_problem(c, bc.family) or _run_problem(c)
    if why:
        return why
    if bc.family not in CORRIDOR_FAMILIES:
        cfg = dataclasses.replace(layout_config(c, escape_circle=False), min_free_area=50.0)
        why = check_layout(interior(c), cfg)
        if why:
            return why
    if len(bc.witnesses) != len(c.starts):
        return "witness_count"
    for i, w in enumerate(bc.witnesses):
        if len(w) != STEP_LIMIT:
            return "witness_length"
        for eng in engines:
            if replay(bc, i, eng) != (STEP_LIMIT, "survived"):
                return "witness_dies"
    return None


def free_region(segments: np.ndarray, arena, starts) -> object:
    """The part of the centre's free space (the arena shrunk by the body radius, less every
    segment buffered by it) connected to the starts, as Shapely geometry."""
    x0, y0, x1, y1 = arena
    free = shapely.box(x0 + RADIUS, y0 + RADIUS, x1 - RADIUS, y1 - RADIUS)
    if len(segments):
        lines = shapely.multilinestrings([[(a, b), (c, d)] for a, b, c, d in segments.tolist()])
        free = free.difference(lines.buffer(RADIUS, quad_segs=8))
    parts = list(free.geoms) if hasattr(free, "geoms") else [free]
    pts = shapely.points(np.asarray(starts)[:, :2])
    keep = [p for p in parts if shapely.intersects(p, pts).any()]
    return shapely.union_all(keep) if keep else shapely.Polygon()


def coverage_max(segments: np.ndarray, arena, starts, cap: int = COVERAGE_CAP) -> int:
    """The coverage cells that count as full coverage on a course: the unit cells (laid
    from the arena's corner, as the engines count them) that meet the free region connected
    to the starts, at most ``cap``."""
    region = free_region(segments, arena, starts)
    x0, y0, x1, y1 = arena
    nx, ny = int(math.ceil(x1 - x0)), int(math.ceil(y1 - y0))
    gx, gy = np.meshgrid(np.arange(nx) + x0, np.arange(ny) + y0)
    cells = shapely.box(gx.ravel(), gy.ravel(), gx.ravel() + 1.0, gy.ravel() + 1.0)
    shapely.prepare(region)
    return int(min(cap, int(shapely.intersects(region, cells).sum())))


# --------------------------------------------------------------------------- drawing

def family_code(family: str) -> int:
    """A stable integer of a family's name, part of its courses' seed entropy."""
    return zlib.crc32(family.encode())


def _rng(family: str, seed: int, attempt: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        [family_code(family), int(seed), int(attempt)])))


def _place_starts(c: Course, family: str, region, rng: np.random.Generator,
                  tries: int = 60) -> tuple[list, list] | None:
    """Three starts drawn uniformly in ``region`` (or the arena), each clear, apart from
    the others, and with a witness the engine confirms; None if they cannot be found."""
    x0, y0, x1, y1 = c.arena
    side = min(x1 - x0, y1 - y0)
    sep = min(START_SEPARATION, side / 5)
    kind = "corridor" if family in CORRIDOR_FAMILIES else "other"
    clear = START_CLEARANCE[kind]
    if region is not None:
        shapely.prepare(region)
    starts: list[list[float]] = []
    witnesses: list[list[float]] = []
    for _ in range(tries):
        if len(starts) == STARTS:
            break
        for _ in range(200):
            x = round(float(rng.uniform(x0, x1)), DIGITS)
            y = round(float(rng.uniform(y0, y1)), DIGITS)
            h = round(float(rng.uniform(0, 1)), DIGITS)
            if region is not None and not shapely.contains_xy(region, x, y):
                continue
            if point_segment_distance(np.array([[x, y]]), c.segments).min() < clear:
                continue
            if any(math.hypot(x - s[0], y - s[1]) < sep for s in starts):
                continue
            trial = Course(c.name, c.segments, np.array([[x, y, h]]), arena=c.arena)
            if _start_problem(trial, family) or _run_problem(trial):
                continue
            break
        else:
            return None
        w = plan(c.segments, (x, y, h))
        if w is None:
            continue
        n, cause = replay_turns(c.segments, x, y, h, np.asarray(w))
        if n == STEP_LIMIT and cause == 0:
            starts.append([x, y, h])
            witnesses.append(w)
    return (starts, witnesses) if len(starts) == STARTS else None


def make_course(family: str, seed: int, small: bool | None = None,
                max_attempts: int = 40) -> BenchCourse:
    """The benchmark course of ``family`` and ``seed`` (``small``: an arena of side 24 or
    less; default: for even seeds). Deterministic; raises BenchError when no attempt gives
    a course that passes :func:`check_bench_course`."""
    if family not in FAMILIES:
        raise BenchError(f"unknown family {family!r}; families: {', '.join(FAMILIES)}")
    small = (seed % 2 == 0) if small is None else small
    for attempt in range(max_attempts):
        rng = _rng(family, seed, attempt)
        d = FAMILIES[family](rng, small)
        segs = np.vstack([box_walls(0.0, 0.0, d.side, d.side), d.segments.reshape(-1, 4)])
        name = f"{family}-{seed}"
        c = Course(name, segs, np.zeros((0, 3)), arena=(0.0, 0.0, d.side, d.side))
        got = _place_starts(c, family, d.region, rng)
        if got is None:
            continue
        starts, wit = got
        c = Course(name, segs, np.asarray(starts), arena=c.arena)
        params = {**d.params, "small": bool(small), "attempt": attempt}
        bc = BenchCourse(c, family, params, int(seed),
                         coverage_max(segs, c.arena, c.starts),
                         tuple(tuple(w) for w in wit))
        if check_bench_course(bc) is None:
            return bc
    raise BenchError(f"{family} seed {seed}: no valid course in {max_attempts} attempts")


def train_course(family: str, index: int) -> BenchCourse:
    """Training course ``index`` (>= 0) of ``family``: seed ``TRAIN_BASE + index``, a range
    no published split draws from."""
    if isinstance(index, bool) or not isinstance(index, int | np.integer) or index < 0:
        raise BenchError(f"train_course: index must be an integer >= 0, got {index!r}")
    return make_course(family, TRAIN_BASE + int(index))


def sample_train(rng: np.random.Generator, n: int, families=None) -> list[BenchCourse]:
    """``n`` training courses: each family uniformly (of ``families``, default all) and an
    index uniform in ``[0, 2**40)``, from the Generator passed in."""
    fams = list(FAMILIES if families is None else families)
    out = []
    for _ in range(n):
        f = fams[int(rng.integers(len(fams)))]
        out.append(train_course(f, int(rng.integers(0, 2**40))))
    return out


def split_plan(split: str) -> list[tuple[str, int]]:
    """``(family, seed)`` of every course of a split, in order."""
    try:
        first = SPLIT_SEEDS[split]
    except KeyError:
        raise BenchError(f"unknown split {split!r}; splits: {', '.join(SPLIT_SEEDS)}") from None
    return [(f, first + k) for f, n in COMPOSITION.items() for k in range(n)]


# --------------------------------------------------------------------------- files

def _split_dir(name: str) -> tuple[str, str, Path]:
    version, _, split = name.partition("/")
    if version not in VERSIONS and not (ROOT / version).is_dir():
        raise BenchError(f"unknown benchmark {version!r}; published: "
                         f"{', '.join(sorted(VERSIONS)) or 'none'}")
    if split not in SPLIT_SEEDS:
        raise BenchError(f"{name!r}: a split is 'VERSION/test' or 'VERSION/validation'")
    return version, split, ROOT / version / split


def read_course(path: str | Path) -> BenchCourse:
    """A benchmark course file (see :meth:`BenchCourse.to_json`)."""
    path = Path(path)
    c = load_course(path)
    data = json.loads(path.read_text())
    for key in ("family", "params", "seed", "coverage_max", "witnesses"):
        if key not in data:
            raise BenchError(f"{path}: a benchmark course needs {key!r}")
    wit = data["witnesses"]
    if not isinstance(wit, list) or not all(isinstance(w, list) for w in wit):
        raise BenchError(f"{path}: 'witnesses' must be a list of lists of turns")
    cm = data["coverage_max"]
    if isinstance(cm, bool) or not isinstance(cm, int) or cm < 1:
        raise BenchError(f"{path}: 'coverage_max' must be a positive integer, got {cm!r}")
    return BenchCourse(c, str(data["family"]), dict(data["params"]), int(data["seed"]), cm,
                       tuple(tuple(float(v) for v in w) for w in wit))


def load_split(name: str) -> list[BenchCourse]:
    """The courses of a published split, ``"bench-v1/test"`` or ``"bench-v1/validation"``,
    in their plan's order."""
    version, split, folder = _split_dir(name)
    files = sorted(folder.glob("*.json"))
    if not files:
        raise BenchError(f"{name}: no course files in {folder}")
    order = {f"{f}-{s}": i for i, (f, s) in enumerate(split_plan(split))}
    courses = [read_course(p) for p in files]
    return sorted(courses, key=lambda bc: order.get(bc.name, len(order)))


def manifest(version: str) -> dict:
    """``{relative path: sha256}`` of every course file of a version's folder."""
    root = ROOT / version
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.glob("*/*.json"))}


def manifest_text(version: str) -> str:
    return json.dumps({"version": version, "files": manifest(version)}, indent=1) + "\n"


def check_frozen(version: str) -> str | None:
    """None if ``version`` is published and its files are exactly those of its manifest
    (same names, same SHA-256) and the manifest is the one :data:`VERSIONS` pins; else
    what differs."""
    if version not in VERSIONS:
        return f"{version} is not a published version"
    path = ROOT / version / "MANIFEST.json"
    if not path.is_file():
        return f"{path} is missing"
    text = path.read_bytes()
    if hashlib.sha256(text).hexdigest() != VERSIONS[version]:
        return f"{path} differs from the manifest published as {version}"
    files = json.loads(text)["files"]
    now = manifest(version)
    for name in sorted(set(files) | set(now)):
        if files.get(name) != now.get(name):
            return f"{version}/{name}: " + ("not in the manifest" if name not in files else
                                           "missing" if name not in now else "changed")
    return None


def write_split(version: str, split: str) -> list[Path]:
    """Draw every course of ``split`` and write it under ``<version>/<split>/`` (used once
    per version; a published version is never rewritten)."""
    if version in VERSIONS:
        raise BenchError(f"{version} is published and frozen: make a new version")
    folder = ROOT / version / split
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for family, seed in split_plan(split):
        bc = make_course(family, seed)
        p = folder / f"{bc.name}.json"
        p.write_text(bc.to_json())
        out.append(p)
    return out
