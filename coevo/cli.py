"""The command line: ``coevo run | resume | plot | replay``. Only this module prints.

Every command goes through the run-kind registry (:mod:`coevo.runs.kinds`): nothing here
knows which kinds exist or what files a run folder holds.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

log = logging.getLogger("coevo")


def _progress_bar(total: int, initial: int, desc: str, unit: str):
    from tqdm import tqdm

    bar = tqdm(total=total, initial=initial, desc=desc, unit=unit, dynamic_ncols=True,
               mininterval=0.5, file=sys.stderr)

    def update(info: dict) -> None:
        bar.n = info["done"]
        extra = {"layout_best": f"{info['layout_best']:.3f}"} if "layout_best" in info else {}
        bar.set_postfix(best=f"{info['best']:.4f}", mean=f"{info['mean']:.3f}", **extra,
                        steps_s=f"{info['steps_per_s']:.3g}", refresh=False)
        bar.refresh() if info["done"] >= total else bar.update(0)

    return bar, update


def _drive(run) -> None:
    bar, update = _progress_bar(run.total, run.position, run.cfg.experiment, run.unit)
    try:
        run.run(progress=update)
    finally:
        bar.close()
    print(run.report())
    print(f"run folder: {run.folder}")


def cmd_run(args) -> int:
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import load_experiment, new_run

    kind, cfg = load_experiment(args.config, args.seed, args.set or [])
    out = RunFolder(args.out or Path("results") / f"{cfg.experiment}-seed{cfg.seed}")
    run = new_run(kind, cfg, out, force=args.force)
    log.info("run %s (seed %d) -> %s", cfg.experiment, cfg.seed, out)
    _drive(run)
    return 0


def cmd_resume(args) -> int:
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import resume_run

    folder = RunFolder(args.run_dir)
    run = resume_run(folder)
    if run.done:
        log.info("%s is already complete", folder)
        return 0
    log.info("resuming %s at %d of %d", folder, run.position, run.total)
    _drive(run)
    return 0


def cmd_replay(args) -> int:
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import DEFAULT_KIND, folder_run, load_experiment, run_kind

    folder = RunFolder(args.target)
    if folder.path.is_dir():
        kind, _ = folder_run(folder)
        print(kind.replay(folder, args.program))
    elif args.config:
        kind, cfg = load_experiment(args.config)
        print(kind.replay_program(cfg, args.target))
    else:
        print(run_kind(DEFAULT_KIND).replay_program(None, args.target))
    return 0


def cmd_plot(args) -> int:
    from coevo.analysis import plot_run

    for p in plot_run(args.run_dir):
        print(p)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="coevo", description="Evolve obstacle avoidance (Reynolds 1994), and obstacles "
        "that coevolve with it.")
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run an experiment from its TOML configuration")
    r.add_argument("config", help="experiment TOML, e.g. experiments/bilat-pool-1.toml")
    r.add_argument("--out", help="run folder (default results/<experiment>-seed<N>/)")
    r.add_argument("--seed", type=int, help="seed (overrides the configuration's)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a configuration key (dotted for tables), repeatable")
    r.add_argument("--force", action="store_true", help="overwrite an existing run folder")
    r.set_defaults(fn=cmd_run)

    s = sub.add_parser("resume", help="continue a killed run from its last checkpoint")
    s.add_argument("run_dir")
    s.set_defaults(fn=cmd_resume)

    pl = sub.add_parser("plot", help="draw a run folder's figures (PDF and PNG)")
    pl.add_argument("run_dir")
    pl.set_defaults(fn=cmd_plot)

    rp = sub.add_parser("replay", help="print the trial of each fitness case")
    rp.add_argument("target", help="a run folder (its best program or champions) or a "
                    "program file")
    rp.add_argument("--program", help="with a run folder: replay this program file instead")
    rp.add_argument("--config", help="with a program file: the experiment whose cases to run")
    rp.set_defaults(fn=cmd_replay)
    return p


def main(argv: list[str] | None = None) -> int:
    from coevo.lang.program import ProgramError
    from coevo.runs.config import ConfigError
    from coevo.world.course import CourseError

    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="%(levelname)s %(message)s")
    try:
        return args.fn(args)
    except (ConfigError, CourseError, ProgramError) as e:
        print(f"coevo: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `coevo ... | head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        where = getattr(args, "out", None) or getattr(args, "run_dir", None) or "RUN_DIR"
        print(f"coevo: interrupted; `coevo resume {where}` continues from the last checkpoint",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
