"""The held-out suite: shipped courses no experiment trains on, and reference critters.

Generalisation (docs/coevolution.md, "Analysis of the arms race") asks that champions of every
kind of run be scored on the same fixed work. :data:`SUITES` names the courses
(``coevo/world/courses/*.json``, the files are the authority); :func:`reference_critters`
reads the critter programs shipped in ``coevo/analysis/critters/``; :func:`evaluate` scores
programs on courses and :func:`evaluate_layouts` scores layouts by the reference critters.

Every course of a suite must be valid under the layout rules (:func:`check_course`), so
that, as for an evolved layout, a perfect controller can survive from every start.
"""

from __future__ import annotations

import importlib
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from coevo.engine.batch import programs_by_name, simulate_batch
from coevo.engine.trial import CAUSES, STEP_LIMIT
from coevo.lang.program import Program, parse
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.validity import check_layout, point_segment_distance
from coevo.pools.aggregators import AGGREGATORS
from coevo.world.course import Course, CourseError, box_walls, course

CRITTERS_DIR = Path(__file__).parent / "critters"
#: Where shipped course files live (read here only for their ``description``).
COURSES_DIR = Path(importlib.import_module("coevo.world.course").__file__).parent / "courses"

#: Courses that the suite needs and other branches of the project ship (not this module).
REQUIRED = ("bilateral", "open-40")

#: Suites by name. ``heldout`` is the one every run is compared on.
SUITES: dict[str, tuple[str, ...]] = {
    "heldout": ("bilateral", "open-40", "empty-box", "corridors", "slalom", "zigzag", "rooms",
                "narrow-passage", "clutter", "spiral", "maze", "pillars", "cul-de-sac"),
}

#: Courses checked without the project's ``escape_circle`` rule, and why. The calibrated
#: Bilateral is built so that circling in place dies from every start (docs/bilateral.md,
#: calibration constraint 1), which is exactly what that rule forbids; it is still checked under
#: the basic validity rules (free area, and a turning circle in the region of each start).
ESCAPE_EXEMPT: dict[str, str] = {
    "bilateral": "calibrated so that circling in place dies from every start",
}

#: Courses checked with a start clearance below the default, and why: the calibrated
#: Bilateral keeps the free width around its starts below a legal circle's (about 3.1 body
#: lengths), so no segment can be 2 away from every start (``docs/bilateral.md``). Its
#: clearance is its own least start-to-segment distance.
CLEARANCE_EXEMPT: dict[str, str] = {
    "bilateral": "the free width around its starts is below a legal circle's by design",
}

#: Least distance from a start to any segment, walls included (the layout rules' default
#: ``start_clearance``, extended here to the walls).
START_CLEARANCE = 2.0


# --------------------------------------------------------------------------- courses

def suite_courses(name: str = "heldout", *, missing: str = "error") -> list[Course]:
    """The courses of suite ``name``, in its order, each with its file's ``description``
    in ``meta``. ``missing="skip"`` leaves out courses not shipped (yet); the default
    raises CourseError naming them."""
    try:
        names = SUITES[name]
    except KeyError:
        raise CourseError(f"unknown suite {name!r}; suites: {', '.join(SUITES)}") from None
    if missing not in ("error", "skip"):
        raise ValueError(f"missing must be 'error' or 'skip', got {missing!r}")
    out, absent = [], []
    for n in names:
        try:
            c = course(n)
        except CourseError:
            absent.append(n)
            continue
        out.append(_with_description(c))
    if absent and missing == "error":
        raise CourseError(f"suite {name!r}: course(s) not shipped: {', '.join(absent)}")
    return out


def _with_description(c: Course) -> Course:
    if "description" in c.meta:
        return c
    path = COURSES_DIR / f"{c.name}.json"
    desc = json.loads(path.read_text()).get("description", "") if path.exists() else ""
    return Course(name=c.name, segments=c.segments, starts=c.starts, arena=c.arena,
                  meta={**c.meta, "description": desc})


def interior(c: Course) -> Layout:
    """The course's segments without the four walls of its arena, as a layout genome."""
    walls = {tuple(w) for w in box_walls(*c.arena).tolist()}
    walls |= {(w[2], w[3], w[0], w[1]) for w in walls}
    keep = [s for s in c.segments.tolist() if tuple(s) not in walls]
    return Layout(np.asarray(keep, dtype=np.float64).reshape(-1, 4))


def layout_config(c: Course, *, escape_circle: bool | None = None) -> LayoutConfig:
    """The layout rules a course is checked under: its arena and starts, the rules' default
    start clearance and free area, escape circle on (unless the course is exempt), and the
    count, length and material bounds opened to the course's own (they bound what the
    layout pool may breed, not what makes a course fair)."""
    lay = interior(c)
    lengths = lay.lengths
    x0, y0, x1, y1 = c.arena
    diag = math.hypot(x1 - x0, y1 - y0)
    if escape_circle is None:
        escape_circle = c.name not in ESCAPE_EXEMPT
    clearance = START_CLEARANCE
    if c.name in CLEARANCE_EXEMPT and lay.count:
        own = float(point_segment_distance(c.starts[:, :2], lay.segments).min())
        clearance = min(clearance, math.floor(own * 1000) / 1000)
    return LayoutConfig(
        arena=c.arena, starts=tuple(tuple(map(float, s)) for s in c.starts),
        min_segments=0, max_segments=max(1, lay.count),
        min_length=float(min(lengths.min(), 1.0)) if lay.count else 1.0,
        max_length=max(diag, float(lengths.max()) if lay.count else 0.0),
        max_material=max(1.0, float(lengths.sum()) + 1.0),
        start_clearance=clearance, escape_circle=escape_circle)


def check_course(c: Course) -> str | None:
    """None if the course is valid under the layout rules (:func:`layout_config`) and has
    at least 3 starts, else the first failing reason of
    :data:`coevo.layouts.validity.REASONS`, or ``"too_few_starts"``."""
    if len(c.starts) < 3:
        return "too_few_starts"
    return check_layout(interior(c), layout_config(c))


def check_starts(c: Course) -> str | None:
    """Stricter placement for the courses designed for the suite (not a layout rule: the
    old ``open-40`` breaks it on purpose): None, or ``"wall_clearance"`` (a start nearer
    than :data:`START_CLEARANCE` to a wall), or ``"start_on_line"`` (a start within 0.05
    of the line through a segment, where a look along it would hinge on one ulp:
    docs/bilateral.md, calibration constraint 3)."""
    xy = c.starts[:, :2]
    if point_segment_distance(xy, c.segments).min() < START_CLEARANCE:
        return "wall_clearance"
    a, d = c.segments[:, :2], c.segments[:, 2:] - c.segments[:, :2]
    length = np.hypot(d[:, 0], d[:, 1])
    ok = length > 0
    rel = xy[:, None, :] - a[None, ok]
    off = np.abs(rel[..., 0] * d[None, ok, 1] - rel[..., 1] * d[None, ok, 0]) / length[ok]
    if (off < 0.05).any():
        return "start_on_line"
    return None


def generate_clutter(seed: np.random.SeedSequence | None = None, *, count: int = 16,
                     arena=(0.0, 0.0, 40.0, 40.0), starts=None) -> Course:
    """Seeded random clutter: ``count`` segments of length 2 to 5, uniform positions and
    angles, each redrawn until the course so far passes :func:`check_course`.

    Run once to write ``courses/clutter.json`` (``SeedSequence(19940601)``); the file, not
    this function, is the authority (a numpy release may change the draws).
    """
    seed = np.random.SeedSequence(19940601) if seed is None else seed
    rng = np.random.Generator(np.random.PCG64(seed))
    if starts is None:
        starts = ((5.3, 5.7, 0.125), (34.6, 6.2, 0.375), (20.4, 33.8, 0.75), (18.6, 21.3, 0.6))
    x0, y0, x1, y1 = arena
    segs: list[list[float]] = []
    for _ in range(100 * count):
        if len(segs) == count:
            break
        length = rng.uniform(2.0, 5.0)
        ang = rng.uniform(0.0, 2 * math.pi)
        cx, cy = rng.uniform(x0 + 1, x1 - 1), rng.uniform(y0 + 1, y1 - 1)
        dx, dy = 0.5 * length * math.cos(ang), 0.5 * length * math.sin(ang)
        s = [round(cx - dx, 3), round(cy - dy, 3), round(cx + dx, 3), round(cy + dy, 3)]
        if min(s[0], s[2]) < x0 or max(s[0], s[2]) > x1 or min(s[1], s[3]) < y0 \
                or max(s[1], s[3]) > y1:
            continue
        trial = Course("clutter", np.vstack([box_walls(*arena), np.asarray([*segs, s])]),
                       np.asarray(starts), arena=tuple(arena))
        if check_course(trial) is None and check_starts(trial) is None:
            segs.append(s)
    return Course("clutter", np.vstack([box_walls(*arena), np.asarray(segs).reshape(-1, 4)]),
                  np.asarray(starts), arena=tuple(arena),
                  meta={"seed": seed.entropy, "count": count})


# --------------------------------------------------------------------------- critters

def read_program_file(path: str | Path) -> Program:
    """Parse a ``.lisp`` file (``;`` comments and all: ``coevo.parse`` skips them)."""
    return parse(Path(path).read_text(encoding="utf-8"))


def reference_critters() -> dict[str, Program]:
    """The shipped reference critters by file stem, sorted: a circler at the turn limit, a
    straight runner, a hand-written wall follower, and the committed bilat champions."""
    return {p.stem: read_program_file(p) for p in sorted(CRITTERS_DIR.glob("*.lisp"))}


# --------------------------------------------------------------------------- evaluation

class Evaluation(NamedTuple):
    """``trials``: one row per program, course and start; ``summary``: one per program and
    course (plus a ``(suite)`` row per program over all its trials), one column per
    aggregate of the trial scores."""

    trials: pd.DataFrame
    summary: pd.DataFrame


def summarize(trials: pd.DataFrame, aggregates: Iterable[str] = ("mean", "min"),
              by: str = "program", over: str = "course") -> pd.DataFrame:
    """Aggregate trial scores per ``by`` and ``over`` (and over the whole suite, as
    ``over == "(suite)"``): one column per aggregate, plus ``survived`` (the fraction of
    trials that lived all their steps) and ``trials``."""
    aggs = list(aggregates)
    for a in aggs:
        AGGREGATORS[a]  # noqa: B018 -- raises naming the registry's aggregators
    rows = []
    for keys, g in [*trials.groupby([by, over], sort=False),
                    *(((k, "(suite)"), g) for k, g in trials.groupby(by, sort=False))]:
        s = g["score"].to_numpy(dtype=np.float64)
        rows.append({by: keys[0], over: keys[1],
                     **{a: float(AGGREGATORS[a](s)) for a in aggs},
                     "survived": float((g["cause"] == "survived").mean()), "trials": len(g)})
    out = pd.DataFrame(rows, columns=[by, over, *aggs, "survived", "trials"])
    order = {k: i for i, k in enumerate(dict.fromkeys(trials[by]))}
    corder = {k: i for i, k in enumerate([*dict.fromkeys(trials[over]), "(suite)"])}
    return out.sort_values([by, over], key=lambda col: col.map(order if col.name == by
                                                               else corder),
                           ignore_index=True)


def evaluate(programs: Mapping[str, Program | str] | Sequence[Program | str],
             courses: Sequence[Course] | None = None, aggregates: Iterable[str] = ("mean", "min"),
             step_limit: int = STEP_LIMIT) -> Evaluation:
    """Every program on every start of every course (default: the held-out suite), in one
    :func:`coevo.simulate_batch` call.

    ``programs`` maps names to programs or Lisp text (a plain sequence is named by its
    text). Trials columns: program, course, start (index), x, y, heading, score, steps,
    cause.
    """
    progs = programs_by_name(programs)
    courses = suite_courses() if courses is None else list(courses)
    cases = [(c, i, tuple(map(float, s))) for c in courses for i, s in enumerate(c.starts)]
    res = simulate_batch(list(progs.values()), [(c, s) for c, _, s in cases],
                         step_limit=step_limit)
    score, nsteps, cause = res.score, res.steps, res.cause
    rows = []
    for p, name in enumerate(progs):
        for k, (c, i, (x, y, h)) in enumerate(cases):
            rows.append((name, c.name, i, x, y, h, float(score[p, k]), int(nsteps[p, k]),
                         CAUSES[int(cause[p, k])]))
    trials = pd.DataFrame(rows, columns=["program", "course", "start", "x", "y", "heading",
                                         "score", "steps", "cause"])
    return Evaluation(trials, summarize(trials, aggregates))


def evaluate_layouts(layouts: Mapping[str, Layout | Course] | Sequence[Course],
                     critters: Mapping[str, Program | str] | None = None, *,
                     config: LayoutConfig | None = None,
                     aggregates: Iterable[str] = ("mean", "min"),
                     step_limit: int = STEP_LIMIT) -> Evaluation:
    """The other way round: layouts scored by the reference critters (default).

    A :class:`Layout` is run in ``config``'s arena from its starts (required for layouts);
    a Course as it is. Trials columns: layout, critter, start, x, y, heading, score (the
    critter's), layout_score (``1 - score``, zero-sum as in the encounters), steps, cause.
    The summary aggregates ``layout_score`` per layout and critter, and per layout over
    all critters (``critter == "(suite)"``).
    """
    if isinstance(layouts, Mapping):
        items = list(layouts.items())
    else:
        items = [(c.name, c) for c in layouts]
    courses = []
    for name, lay in items:
        if isinstance(lay, Layout):
            if config is None:
                raise ValueError("evaluate_layouts: a Layout needs a LayoutConfig (arena, starts)")
            lay = lay.to_course(config, str(name))
        elif not isinstance(lay, Course):
            raise TypeError(f"layout {name!r}: expected a Layout or a Course, got "
                            f"{type(lay).__name__}")
        elif lay.name != str(name):
            lay = Course(str(name), lay.segments, lay.starts, arena=lay.arena, meta=lay.meta)
        courses.append(lay)
    ev = evaluate(reference_critters() if critters is None else critters, courses, (),
                  step_limit)
    t = ev.trials.rename(columns={"program": "critter", "course": "layout"})
    t.insert(t.columns.get_loc("score") + 1, "layout_score", 1.0 - t["score"])
    t = t[["layout", "critter", *[c for c in t.columns if c not in ("layout", "critter")]]]
    s = summarize(t.drop(columns="score").rename(columns={"layout_score": "score"}),
                  aggregates, by="layout", over="critter")
    return Evaluation(t, s)
