"""Stress check of the layout rules' sure acceptance (``validity._surely_valid``).

Draws random layouts built to sit near the bounds (segments parallel at ``2 r`` plus a hair,
endpoints ``2 r`` from another's, ends ``r`` from the free box's sides, anything), on four
configurations, for ``--seconds``; for every layout that passed the cheap rules and that the
bounds accept, asks the frozen reference (``tests/validity_ref.py``, Shapely alone) and counts
disagreements. Prints ``layouts N sure S disagree D`` and each disagreement (there should be
none).

    python benchmarks/sure_acceptance.py --seed 1 --seconds 240
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import validity_ref as ref  # noqa: E402

from coevo.layouts import validity  # noqa: E402
from coevo.layouts.genome import Layout, LayoutConfig  # noqa: E402

CONFIGS = [
    LayoutConfig(),
    LayoutConfig(min_free_area=1200.0),
    LayoutConfig(arena=(0.0, 0.0, 12.0, 10.0), starts=((6.0, 2.0, 0.25),), min_free_area=20.0,
                 start_clearance=0.6, max_material=40, escape_circle=False),
    LayoutConfig(starts=((20.0, 20.0, 0.0), (5.0, 5.0, 0.1)), start_clearance=0.6,
                 min_free_area=900.0),
]
HAIRS = [0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, 1e-4, 1e-2]


def near_bounds(rng: np.random.Generator, cfg: LayoutConfig) -> np.ndarray:
    """1 to 9 segments, each placed against one of the bounds of the sure acceptance."""
    r = validity._geometry(cfg).r_free
    x0, y0, x1, y1 = cfg.arena
    rows: list[list[float]] = []
    for _ in range(int(rng.integers(1, 10))):
        kind = int(rng.integers(4))
        length, a = rng.uniform(0.5, 8), rng.uniform(0, math.pi)
        dx, dy = length * math.cos(a), length * math.sin(a)
        e = float(rng.choice(HAIRS))
        if kind == 0 and rows:  # parallel to another, 2 r + e away
            bx1, by1, bx2, by2 = rows[int(rng.integers(len(rows)))]
            ux, uy = bx2 - bx1, by2 - by1
            nn = math.hypot(ux, uy) or 1.0
            off, t = 2 * r + e, rng.uniform(-1, 1)
            rows.append([bx1 - uy / nn * off + t * ux, by1 + ux / nn * off + t * uy,
                         bx2 - uy / nn * off + t * ux * rng.uniform(0, 1),
                         by2 + ux / nn * off + t * uy])
        elif kind == 1 and rows:  # an endpoint 2 r + e from another's
            _, _, bx2, by2 = rows[int(rng.integers(len(rows)))]
            b, d = rng.uniform(0, 2 * math.pi), 2 * r + e
            px, py = bx2 + d * math.cos(b), by2 + d * math.sin(b)
            rows.append([px, py, px + dx, py + dy])
        elif kind == 2:  # an end r + e from a side of the free box
            side, g = int(rng.integers(4)), r + e
            px, py = [(x0 + 0.5 + g, rng.uniform(y0, y1)), (x1 - 0.5 - g, rng.uniform(y0, y1)),
                      (rng.uniform(x0, x1), y0 + 0.5 + g), (rng.uniform(x0, x1), y1 - 0.5 - g)
                      ][side]
            rows.append([px, py, px + dx * rng.choice([-1, 1]), py + dy * rng.choice([-1, 1])])
        else:
            px, py = rng.uniform(x0, x1), rng.uniform(y0, y1)
            rows.append([px, py, px + dx, py + dy])
    return np.clip(np.array(rows), [x0, y0, x0, y0], [x1, y1, x1, y1])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=60.0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    n = sure = bad = 0
    t0 = time.time()
    while time.time() - t0 < args.seconds:
        cfg = CONFIGS[int(rng.integers(len(CONFIGS)))]
        g = validity._geometry(cfg)
        lay = Layout(near_bounds(rng, cfg))
        s = lay.segments
        code, cand, _ = validity._static_rules(s, g.pts, g.prm, validity._material(s))
        n += 1
        if code < 0 and len(cand) and validity._surely_valid(s, g.starts, g.acc,
                                                             validity.SURE_MARGIN):
            sure += 1
            verdict = ref.check_layout(lay, cfg)
            if verdict is not None:
                bad += 1
                print("disagree", cfg.arena, s.tolist(), verdict)
    print(f"layouts {n} sure {sure} disagree {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
