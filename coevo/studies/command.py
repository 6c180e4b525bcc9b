"""``coevo sweep STUDY.toml [--out DIR] [--scheduler ADDRESS] [--workers N]``.

:func:`add_parser` registers the sub-command on ``coevo``'s sub-parsers; :func:`main` runs it
alone (``python -m coevo.studies sweep ...``) until it is wired into ``coevo.cli``.
"""

from __future__ import annotations

import argparse
import logging
import re
import sys

log = logging.getLogger("coevo")

#: Local worker processes allowed: each runs one run on one core, and a LocalCluster of
#: thousands of processes would only exhaust the machine before any run started.
MAX_WORKERS = 256
#: ``[protocol://]host:port`` (checked before the study folder is written)
_ADDRESS = re.compile(r"^([a-z][a-z0-9+.-]*://)?(\[[0-9a-fA-F:]+\]|[^\s:/\[\]]+):"
                      r"([1-9][0-9]{0,4})$")


def cmd_sweep(args) -> int:
    """Run the study; 0 when every run is done, 1 when some failed (see the manifest)."""
    from coevo.runs.config import ConfigError
    from coevo.studies.manifest import MANIFEST
    from coevo.studies.study import load_study
    from coevo.studies.sweep import default_out, run_sweep

    if args.workers is not None and args.scheduler:
        raise ConfigError("--workers: only without --scheduler (an existing cluster has the "
                          "workers it was started with)")
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers: expected at least 1, got {args.workers}")
    if args.workers is not None and args.workers > MAX_WORKERS:
        raise ConfigError(f"--workers: at most {MAX_WORKERS} local worker processes, got "
                          f"{args.workers}; for more, start a cluster and give --scheduler")
    if args.scheduler and not _ADDRESS.match(args.scheduler):
        raise ConfigError(f"--scheduler {args.scheduler!r}: expected a dask scheduler's "
                          "address, [PROTOCOL://]HOST:PORT, e.g. tcp://10.0.0.5:8786")
    from coevo.runs.dryrun import check_calibration

    calibration = check_calibration(args.calibrate, args.check, "--check")
    study = load_study(args.study)
    if args.check:
        from coevo.studies.check import plan_study

        plan = plan_study(study, args.out, workers=args.workers, calibration=calibration)
        print("\n".join(plan.lines()))
        return 0
    if not logging.getLogger().isEnabledFor(logging.DEBUG):  # dask's INFO chatter
        import distributed  # noqa: F401 - its import sets its loggers' levels; then ours

        for name in list(logging.root.manager.loggerDict):
            if name == "distributed" or name.startswith("distributed."):
                # a stopped worker, a closing cluster: dask's notes of its own shutdown
                logging.getLogger(name).setLevel(logging.ERROR)
    out = args.out or str(default_out(study))
    bar = None

    def progress(counts: dict[str, int]) -> None:
        nonlocal bar
        finished = counts["done"] + counts["failed"]
        if bar is None:
            from tqdm import tqdm

            bar = tqdm(total=sum(counts.values()), initial=finished, desc=study.name,
                       unit="run", dynamic_ncols=True, file=sys.stderr)
        bar.n = finished
        bar.set_postfix(done=counts["done"], failed=counts["failed"],
                        running=counts["running"], refresh=False)
        bar.refresh()

    try:
        manifest = run_sweep(study, out, scheduler=args.scheduler, workers=args.workers,
                             progress=progress)
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        print(f"coevo: {interrupted(study, out, args)}", file=sys.stderr)
        return 130
    finally:
        if bar is not None:
            bar.close()
    n_done = int((manifest["status"] == "done").sum())
    failed = manifest[manifest["status"] == "failed"]
    print(f"{study.name}: {n_done} of {len(manifest)} runs done, {len(failed)} failed; "
          f"manifest: {out}/{MANIFEST}")
    for rec in failed.itertuples():
        print(f"  failed {rec.run} after {rec.attempts} attempt(s): {rec.error}")
    return 1 if len(failed) else 0


def interrupted(study, out: str, args) -> str:
    """The one line after Ctrl-C: which runs are complete (their folders say so, whatever
    the manifest had time to record) and the command that continues the study."""
    from pathlib import Path

    from coevo.studies.sweep import run_state

    runs = [s.run_id for s in study.runs()]
    states = {r: run_state(Path(out) / r) for r in runs}
    done = [r for r in runs if states[r] == "complete"]
    started = [r for r in runs if states[r] == "interrupted"]
    listed = ", ".join(done[:6]) + (f" and {len(done) - 6} more" if len(done) > 6 else "")
    again = f"coevo sweep {args.study}" + (f" --out {args.out}" if args.out else "")
    if args.scheduler:
        again += f" --scheduler {args.scheduler}"
    return (f"interrupted; {len(done)} of {len(runs)} runs complete"
            + (f" ({listed})" if done else "")
            + (f", {len(started)} stopped part-way (kept at their last checkpoint)"
               if started else "")
            + f"; `{again}` continues: it skips the complete runs"
            + (", resumes the stopped ones" if started else "") + " and runs the rest")


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``sweep`` on ``coevo``'s sub-parsers (``build_parser``'s ``sub``)."""
    p = subparsers.add_parser(
        "sweep", help="run a study (conditions x seeds) on dask.distributed",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run every run of a study file not yet complete: skip finished runs, "
                    "resume interrupted\nones, retry failed ones. Reads the study file "
                    "and its base experiments (every condition\nis checked before any "
                    "worker starts); writes the study folder: one run folder per\n"
                    "condition and seed, and manifest.parquet/.csv (one row per run: status, "
                    "attempts,\nworker, error).",
        epilog="examples:\n  coevo sweep experiments/studies/aggregates.toml --workers 2\n"
               "  coevo sweep experiments/studies/aggregates.toml --scheduler "
               "tcp://HOST:8786 --out /shared/aggregates")
    p.add_argument("study", help="study TOML, e.g. experiments/studies/aggregates.toml")
    p.add_argument("--out", help="study folder (default results/studies/<study>/)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing dask scheduler, e.g. tcp://HOST:8786 (default: start a "
                        "local cluster)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local cluster: worker processes (default: the core count)")
    p.add_argument("--check", action="store_true",
                   help="check every condition and the study folder, print the plan (run "
                   "folders, conditions x seeds, the budget in critter trials, a time "
                   "estimate from a short calibration) and start nothing")
    p.add_argument("--calibrate", type=float, metavar="SECONDS",
                   help="with --check: about how long to calibrate each coevolution "
                   "condition's time estimate (default 2; 0: no estimate)")
    p.set_defaults(fn=cmd_sweep)
    return p


def main(argv: list[str] | None = None) -> int:
    """``coevo sweep`` on its own, with ``coevo.cli.main``'s error handling."""
    from coevo.runs.config import ConfigError

    parser = argparse.ArgumentParser(prog="coevo")
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="%(levelname)s %(message)s")
    log.setLevel(logging.DEBUG if args.verbose else logging.INFO)
    try:
        return args.fn(args)
    except ConfigError as e:
        print(f"coevo: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("coevo: interrupted; run `coevo sweep` again to continue", file=sys.stderr)
        return 130
