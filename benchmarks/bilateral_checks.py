"""The cheap checks of a Bilateral candidate (targets 1-3 of ``docs/bilateral.md``) and a
witness planner, shared by the search (``benchmarks/bilateral_search.py``) and the tests'
data (``tests/world/data/bilateral_witnesses.json``).

- target 1: every constant turner (net turn a constant ``c`` per step, ``0 < |c| <= 0.075``,
  made of one turn call or of several) collides within 40 steps from each start;
- solvability: a witness, a per-step net-turn sequence that survives 300 steps from each
  start (found here by a depth-first search over 11 turns per step, the turns that keep the
  longest free view ahead tried first);
- target 2: no program of 5 random initial pools of 1000 (the pools ``bilat-pool-1`` draws
  with seeds 1-5) reaches 0.64 from the single start;
- target 3: no start lies on a segment's line (no ray from it runs along the segment).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import coevo  # noqa: E402
from coevo.engine.batch import replay_turns  # noqa: E402
from coevo.lang.generate import ramped_programs  # noqa: E402
from coevo.runs.config import read_toml  # noqa: E402
from coevo.runs.single import load_evolve_config  # noqa: E402
from coevo.world.course import Course, starts_on_segment_lines  # noqa: E402, F401

EXP = ROOT / "coevo" / "experiments"
TURN_LIMIT, WHIPLASH = 0.05, 0.075
#: the constant net turns checked: every 0.0025 from -0.075 to 0.075, and small ones
CONSTANTS = sorted({*(round(k * 0.0025, 6) for k in range(-30, 31) if k),
                    0.0005, -0.0005, 0.001, -0.001, 0.074, -0.074, 0.075, -0.075})


def turner_programs(c: float) -> list[str]:
    """Programs whose net turn is ``c`` every step: one call where ``|c| <= 0.05`` (bare
    and beside a look whose value is dropped), halves, thirds, and the limit plus the rest
    with the first call clamped; a split whose parts sum to a double above 0.075 (a
    whiplash, not a turner) is left out."""
    def num(v: float) -> str:
        return repr(float(v))

    splits: list[list[float]] = []
    if abs(c) <= TURN_LIMIT:
        splits.append([c])
    splits.append([c / 2, c - c / 2])
    splits.append([c / 3, c / 3, c - 2 * (c / 3)])
    if abs(c) > TURN_LIMIT:
        splits.append([math.copysign(TURN_LIMIT, c), c - math.copysign(TURN_LIMIT, c)])
    out = []
    for parts in splits:
        parts = [float(num(v)) for v in parts]
        net = 0.0
        for v in parts:
            net += max(-TURN_LIMIT, min(TURN_LIMIT, v))
        if abs(net) > WHIPLASH or any(abs(v) > TURN_LIMIT for v in parts):
            continue
        calls = [f"(turn {num(v * 40 if abs(v) == TURN_LIMIT else v)})" for v in parts]
        out.append(calls[0] if len(calls) == 1 else f"(+ {' '.join(calls)})")
    if abs(c) <= TURN_LIMIT:
        out.append(f"(+ (look-for-obstacle 0.1) (turn {num(c)}))")
    return out


def constant_turners() -> list[tuple[float, str]]:
    return [(c, p) for c in CONSTANTS for p in turner_programs(c)]


def turner_survivors(c: Course, within: int = 40) -> list[tuple[float, str, int, int, str]]:
    """(constant, program, start index, steps, cause) of every constant turner that does not
    collide within ``within`` steps (the batch engine)."""
    progs = constant_turners()
    res = coevo.simulate_batch([p for _, p in progs], c, step_limit=within + 1)
    bad = []
    for i, (k, p) in enumerate(progs):
        for j in range(len(c.starts)):
            if res.cause_names[i, j] != "collision" or res.steps[i, j] >= within:
                bad.append((k, p, j, int(res.steps[i, j]), str(res.cause_names[i, j])))
    return bad


def initial_pool(seed: int) -> list:
    cfg, _ = load_evolve_config(read_toml(EXP / "bilat-pool-1.toml"), "bilat-pool-1")
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0])
    return ramped_programs(rng, cfg.pool_size, cfg.generator)


def pool_bests(c: Course, seeds=(1, 2, 3, 4, 5)) -> list[float]:
    """The best fitness from the single start of each seed's initial pool."""
    single = [(c, tuple(map(float, c.starts[0])))]
    return [float(coevo.simulate_batch(initial_pool(s), single).score[:, 0].max())
            for s in seeds]


TURNS = np.round(np.linspace(-0.05, 0.05, 11), 12)


def _clearance(segs: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance of each point ``(x[i], y[i])`` to the nearest segment."""
    a, ab = segs[None, :, :2], segs[None, :, 2:] - segs[None, :, :2]
    p = np.stack([x, y], -1)[:, None, :]
    l2 = (ab * ab).sum(-1)
    t = np.clip(((p - a) * ab).sum(-1) / np.where(l2 == 0, 1.0, l2), 0.0, 1.0)
    d = p - (a + t[..., None] * ab)
    return np.sqrt((d * d).sum(-1)).min(axis=1)


def plan_witness(c: Course, start, steps: int = 300, margin: float = 1e-3,
                 beam: int = 400, cell: float = 0.3, seed: int = 0) -> np.ndarray | None:
    """A net-turn sequence that survives ``steps`` from ``start`` with every centre at
    least ``0.5 + margin`` from every segment (so that no rounding decides it), or None.

    A beam search: each step every kept pose tries the 11 turns -0.05, -0.04, ..., 0.05;
    the poses that stay clear are binned by position (``cell``) and heading (1/24 rev), one
    kept per bin (the one with the most clearance), at most ``beam`` of them (a random
    choice among the bins). The headings here are numpy's; the caller replays the sequence
    in the engines."""
    segs = c.segments
    rng = np.random.default_rng(seed)
    x0, y0, h0 = map(float, start)
    xs, ys, hs = np.array([x0]), np.array([y0]), np.array([h0])
    parents: list[np.ndarray] = []
    turns: list[np.ndarray] = []
    for _ in range(steps):
        k = len(xs)
        h = (hs[:, None] + TURNS[None, :]).ravel()
        x = np.repeat(xs, len(TURNS)) + 0.5 * np.cos(2 * np.pi * h)
        y = np.repeat(ys, len(TURNS)) + 0.5 * np.sin(2 * np.pi * h)
        cl = _clearance(segs, x, y)
        ok = np.flatnonzero(cl >= 0.5 + margin)
        if len(ok) == 0:
            return None
        key = (np.floor(x[ok] / cell).astype(np.int64) * 1000
               + np.floor(y[ok] / cell).astype(np.int64)) * 100 \
            + np.floor((h[ok] % 1.0) * 24).astype(np.int64)
        order = np.lexsort((-cl[ok], key))
        first = np.r_[True, key[order][1:] != key[order][:-1]]
        keep = ok[order[first]]
        if len(keep) > beam:
            keep = rng.choice(keep, beam, replace=False)
        parents.append(keep // len(TURNS))
        turns.append(TURNS[keep % len(TURNS)])
        xs, ys, hs = x[keep], y[keep], h[keep]
        del k
    path, i = [], 0
    for t in range(steps - 1, -1, -1):
        path.append(float(turns[t][i]))
        i = int(parents[t][i])
    return np.array(path[::-1])


def witnesses(c: Course, **kw) -> list[np.ndarray | None]:
    """A checked witness per start (None where the planner found none): the batch engine's
    replay survives it."""
    out = []
    for s in c.starts:
        w = plan_witness(c, tuple(s), **kw)
        if w is not None and replay_turns(w, c, tuple(s)) != (len(w), "survived"):
            w = None
        out.append(w)
    return out
