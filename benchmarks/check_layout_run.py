"""check_layout on a run's layouts, against the frozen reference (tests/validity_ref.py).

    python benchmarks/check_layout_run.py /work/runs/hp [--reps 7] [--experiment NAME]

Loads the run's births of pool "layout" (genome JSON -> Layout) and the experiment's layout
configuration, asserts the verdicts agree, then times ``[check_layout(l, lc) for l in lays]``
serially, the reference and this tree's alternating, ``--reps`` rounds each; prints the best
and median of each and their ratio.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import validity_ref as ref  # noqa: E402

from coevo.layouts.genome import Layout  # noqa: E402
from coevo.layouts.validity import check_layout  # noqa: E402
from coevo.runs.kinds import load_experiment  # noqa: E402
from coevo.runs.tables import read_table  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--experiment", default="hosts-parasites-mean")
    a = ap.parse_args()
    b = read_table(a.run, "births")
    lays = [Layout(np.asarray(json.loads(g), dtype=np.float64).reshape(-1, 4))
            for g in b[b.pool == "layout"].genome]
    _, cfg = load_experiment(a.experiment, 1, [])
    lc = cfg.layouts.genome
    impls = {"reference": ref.check_layout, "check_layout": check_layout}
    verdicts = {k: [f(lay, lc) for lay in lays] for k, f in impls.items()}
    assert verdicts["reference"] == verdicts["check_layout"]
    times: dict[str, list[float]] = {k: [] for k in impls}
    for _ in range(a.reps):
        for k, f in impls.items():
            t0 = time.perf_counter()
            [f(lay, lc) for lay in lays]
            times[k].append(time.perf_counter() - t0)
    for k, v in times.items():
        print(f"{k:13s} best {min(v):.3f} s  median {statistics.median(v):.3f} s  "
              f"({len(lays)} layouts, {a.reps} rounds)")
    new, old = times["check_layout"], times["reference"]
    print(f"ratio best {min(new) / min(old):.3f}  "
          f"median {statistics.median(new) / statistics.median(old):.3f}")


if __name__ == "__main__":
    main()
