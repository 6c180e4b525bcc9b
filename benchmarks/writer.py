"""The host-parasite run's writer thread, per epoch, in isolation; and whole-run wall time.

    python benchmarks/writer.py                 # one epoch's files, timed (this tree)
    python benchmarks/writer.py --wall 3        # also 3 whole 20-epoch runs (after a warm-up)

Runs ``hosts-parasites-mean`` (seed 21) for ``--epochs`` epochs with ``write_part`` and
``write_checkpoint`` of :mod:`coevo.runs.coevolve` wrapped to keep their arguments, then
times (best of ``--repeat``: wall, and the thread's CPU) what the writer does with the last
epoch's arguments: the four table parts, the packing of the checkpoint's snapshot (trees with
``Coevolution.snapshot``) and the checkpoint, into a temporary folder; and the main
thread's part of the checkpoint (``snapshot()``, or ``state()`` in a tree without it).
Run it with ``PYTHONPATH`` set to another tree (and from that tree) to time that tree: each
tree's own ``state()`` and writers. The ``--wall`` runs start after the timed run, which
warms Numba's cache.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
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
        wall: dict[str, float] = {}
        cpu: dict[str, float] = {}

        def best(name, f) -> None:  # best of a.repeat: wall seconds, this thread's CPU
            w, c = [], []
            for _ in range(a.repeat):
                t0, c0 = time.perf_counter(), time.thread_time()
                f()
                w.append(time.perf_counter() - t0)
                c.append(time.thread_time() - c0)
            wall[name], cpu[name] = min(w), min(c)

        for tab, e, rows in last:
            best(tab.name, lambda t=tab, e=e, r=rows: real_part(out, t, e, r))
        path = out / "checkpoint" / "state.json"
        loop = run.loop
        if hasattr(loop, "snapshot"):  # the main thread snapshots, the writer packs
            snap = loop.snapshot()
            try:  # the codec in runs/ (trees with the driver); the loop's own before
                from coevo.runs.checkpoint import pack_driver as pack
            except ImportError:
                pack = loop.pack
            best("pack", lambda: pack(snap))
            main_part = loop.snapshot
        else:  # the main thread calls state(), the writer encodes it
            wall["pack"] = cpu["pack"] = 0.0
            main_part = loop.state
        best("checkpoint", lambda: real_ck(path, state))
        for d in (wall, cpu):
            d["parts"] = sum(d[t.name] for t, _, _ in last)
            d["writer"] = d["parts"] + d["pack"] + d["checkpoint"]
        best("main_thread_state", main_part)
        cv.write_part, cv.write_checkpoint = real_part, real_ck
        for label, d in (("wall", wall), ("cpu", cpu)):
            print(label, " ".join(f"{k}={v * 1e3:.2f}ms" for k, v in d.items()))
        print(f"checkpoint_bytes={path.stat().st_size}")
        for i in range(a.wall):
            kind, cfg = load_experiment("hosts-parasites-mean", 21, ["epochs=20"])
            t0 = time.perf_counter()
            new_run(kind, cfg, RunFolder(Path(tmp) / f"wall{i}"), force=True).run()
            print(f"wall_20_epochs={time.perf_counter() - t0:.3f}s")


if __name__ == "__main__":
    main()
