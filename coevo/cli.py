"""The command line: ``coevo run | resume | plot | replay | analyze | evaluate | compare |
animate``. Only this module prints.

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


def cmd_analyze(args) -> int:
    from coevo.analysis.analyze import analyze_run

    for p in analyze_run(args.run_dir, args.suite):
        print(p)
    return 0


def _critters_of(target: str) -> dict:
    """``{name: Program}``: a run folder's final champion, or a program file or text."""
    from coevo.analysis.analyze import final_champion
    from coevo.lang.program import parse
    from coevo.runs.folder import RunFolder
    from coevo.runs.replay import read_program

    folder = RunFolder(target)
    if folder.path.is_dir():
        folder.read_config()  # refuses a folder that is not a run
        name, prog = final_champion(folder)
        return {name: prog}
    if folder.path.is_file():
        return {folder.path.stem: read_program(folder.path)}
    if target.lstrip().startswith("("):
        return {"program": parse(target)}
    from coevo.runs.config import ConfigError
    raise ConfigError(f"{target}: no such run folder or program file")


def cmd_evaluate(args) -> int:
    from coevo.analysis import suite
    from coevo.analysis.stats import to_markdown, write_tables
    from coevo.runs.config import ConfigError

    if args.suite not in suite.SUITES:
        raise ConfigError(f"--suite: unknown suite {args.suite!r}; known: "
                          f"{', '.join(sorted(suite.SUITES))}")
    ev = suite.evaluate(_critters_of(args.target), suite.suite_courses(args.suite),
                        aggregates=tuple(args.aggregate or ("mean", "min")))
    print(to_markdown(ev.summary))
    if Path(args.target).is_dir():
        for p in write_tables(ev.summary, Path(args.target) / "analysis" /
                              f"evaluate-{args.suite}"):
            print(p)
    return 0


def cmd_compare(args) -> int:
    from coevo.analysis.compare import compare_runs

    out = Path(args.out) if args.out else Path(args.dirs[0]) / "compare"
    for p in compare_runs(args.dirs, out, seed=args.seed):
        print(p)
    return 0


def cmd_animate(args) -> int:
    from coevo.analysis.animate import save_animation, trial_animation
    from coevo.engine.batch import simulate
    from coevo.world.course import course

    (name, prog), = _critters_of(args.target).items()
    c = course(args.course)
    k = args.start
    if not 0 <= k < len(c.starts):
        from coevo.runs.config import ConfigError
        raise ConfigError(f"--start {k}: course {c.name} has starts 0..{len(c.starts) - 1}")
    out = Path(args.out or (Path(args.target) / "analysis" / f"{c.name}-start{k}.gif"
                            if Path(args.target).is_dir() else f"{name}-{c.name}-start{k}.gif"))
    if out.suffix not in (".gif", ".mp4"):
        from coevo.runs.config import ConfigError
        raise ConfigError(f"{out}: an animation is written as .gif or .mp4")
    trial = simulate(prog, c, start=tuple(c.starts[k]))
    _, anim = trial_animation(trial, c, f"{name} on {c.name}", every=args.every)
    print(save_animation(anim, out))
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

    an = sub.add_parser("analyze", help="CIAO, master and dominance tournaments, coverage "
                        "maps and held-out scores of a run, into RUN_DIR/analysis/")
    an.add_argument("run_dir")
    an.add_argument("--suite", default="heldout", help="held-out suite (default heldout)")
    an.set_defaults(fn=cmd_analyze)

    ev = sub.add_parser("evaluate", help="score a run's champion or a program on the "
                        "held-out suite, as a table")
    ev.add_argument("target", help="a run folder, a program file, or program text")
    ev.add_argument("--suite", default="heldout", help="suite name (default heldout)")
    ev.add_argument("--aggregate", action="append", help="aggregate over trials, repeatable "
                    "(default mean and min)")
    ev.set_defaults(fn=cmd_evaluate)

    cp = sub.add_parser("compare", help="compare conditions over replicate runs: medians, "
                        "IQR, bootstrap intervals, Mann-Whitney U with Holm, A12")
    cp.add_argument("dirs", nargs="+", help="run folders, or folders holding them")
    cp.add_argument("--out", help="output folder (default FIRST_DIR/compare)")
    cp.add_argument("--seed", type=int, default=0, help="seed of the bootstrap")
    cp.set_defaults(fn=cmd_compare)

    am = sub.add_parser("animate", help="a trial as a GIF or MP4")
    am.add_argument("target", help="a run folder (its champion), a program file, or text")
    am.add_argument("--course", default="bilateral", help="course name or JSON file")
    am.add_argument("--start", type=int, default=0, help="index of the course's start")
    am.add_argument("--every", type=int, default=2, help="draw every n-th step")
    am.add_argument("--out", help="output file, .gif or .mp4")
    am.set_defaults(fn=cmd_animate)

    from coevo.studies.command import add_parser as add_sweep

    add_sweep(sub)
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
