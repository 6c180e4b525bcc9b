"""The host-parasite run's writer thread, per epoch, in isolation; and whole-run wall time.

    python benchmarks/writer.py                 # one epoch's files, timed (this tree)
    python benchmarks/writer.py --wall 3        # also 3 whole 20-epoch runs (after a warm-up)

Runs ``hosts-parasites-mean`` (seed 21) for ``--epochs`` epochs with ``write_part`` and
``write_checkpoint`` of :mod:`coevo.runs.coevolve` wrapped to keep their arguments, then
times (``timeit``, best of ``--repeat``) what the writer does with the last epoch's
arguments: the four table parts and the checkpoint, into a temporary folder; and, on the
main thread, ``Coevolution.state()``. Run it with ``PYTHONPATH`` set to another tree to
time that tree (each tree's own ``state()`` and writers).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import timeit
from pathlib import Path


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--epochs", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--wall", type=int, default=0, help="whole 20-epoch runs to time")
    a = ap.parse_args(argv)

    import coevo
    import coevo.runs.coevolve as cv
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import load_experiment, new_run

    print("coevo from", Path(coevo.__file__).parent, file=sys.stderr)
    kept: dict = {"parts": [], "checkpoint": None, "run": None}
    real_part, real_ck = cv.write_part, cv.write_checkpoint

    def part(out, tab, e, rows):
        kept["parts"].append((tab, e, rows))
        real_part(out, tab, e, rows)

    def ck(path, state):
        kept["checkpoint"] = state
        real_ck(path, state)

    cv.write_part, cv.write_checkpoint = part, ck
    kind, cfg = load_experiment("hosts-parasites-mean", 21, [f"epochs={a.epochs}"])
    with tempfile.TemporaryDirectory() as tmp:
        run = new_run(kind, cfg, RunFolder(Path(tmp) / "run"))
        run.run()
        last = kept["parts"][-4:]
        state = kept["checkpoint"]
        out = Path(tmp) / "timed"
        res = {}
        for tab, e, rows in last:
            res[tab.name] = min(timeit.repeat(lambda t=tab, e=e, r=rows: real_part(out, t, e, r),
                                              number=1, repeat=a.repeat))
        res["parts"] = sum(res[t.name] for t, _, _ in last)
        path = out / "checkpoint" / "state.json"
        res["checkpoint"] = min(timeit.repeat(lambda: real_ck(path, state), number=1,
                                              repeat=a.repeat))
        res["writer"] = res["parts"] + res["checkpoint"]
        res["state_main"] = min(timeit.repeat(run.loop.state, number=1, repeat=a.repeat))
        res["checkpoint_bytes"] = path.stat().st_size
        cv.write_part, cv.write_checkpoint = real_part, real_ck
        print(" ".join(f"{k}={v * 1e3:.2f}ms" if isinstance(v, float) else f"{k}={v}"
                       for k, v in res.items()))
        for i in range(a.wall):
            kind, cfg = load_experiment("hosts-parasites-mean", 21, ["epochs=20"])
            t0 = time.perf_counter()
            new_run(kind, cfg, RunFolder(Path(tmp) / f"wall{i}"), force=True).run()
            print(f"wall_20_epochs={time.perf_counter() - t0:.3f}s")


if __name__ == "__main__":
    main()
