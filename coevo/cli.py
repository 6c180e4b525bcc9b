"""The command line: ``coevo run | resume | plot | replay | analyze | evaluate | compare |
animate | sweep | warmup | experiments``. Only this module prints.

Every command goes through the run-kind registry (:mod:`coevo.runs.kinds`): nothing here
knows which kinds exist or what files a run folder holds. Every failure a user or the
machine can cause ends in one line ``coevo: error: ...`` and exit status 2; anything else
is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import functools
import logging
import sys
from pathlib import Path

log = logging.getLogger("coevo")

DESCRIPTION = """\
Evolve obstacle avoidance as in Reynolds (1994): critters steered by small Lisp programs
that look for obstacles and turn, bred by steady-state genetic programming; and, beyond
the paper, obstacle layouts that coevolve against them."""

EPILOG = """\
examples:
  coevo experiments                        list the shipped experiments
  coevo run bilat-pool-1                   the paper's first run, into results/bilat-pool-1-seed1/
  coevo run hosts-parasites-mean --set critters.pool_size=100 --set layouts.pool_size=20 \\
      --set epochs=4                       a quick coevolution run
  coevo plot results/bilat-pool-1-seed1    draw its figures
  coevo resume results/bilat-pool-1-seed1  continue a run that was stopped

Errors are one line, `coevo: error: ...`, with exit status 2."""


def _progress_bar(total: int, initial: int, desc: str, unit: str):
    from tqdm import tqdm

    from coevo.compile_clock import compile_seconds

    # smoothing 0: the rate is done / elapsed, and the elapsed time leaves the compile out
    bar = tqdm(total=total, initial=initial, desc=desc, unit=unit, dynamic_ncols=True,
               mininterval=0.5, file=sys.stderr, smoothing=0)
    seen = [compile_seconds()]

    def update(info: dict) -> None:
        compiling = compile_seconds() - seen[0]
        seen[0] += compiling
        bar.start_t += compiling  # the ETA is the run's, not the compiler's
        bar.n = info["done"]
        extra = {"layout_best": f"{info['layout_best']:.3f}"} if "layout_best" in info else {}
        bar.set_postfix(best=f"{info['best']:.4f}", mean=f"{info['mean']:.3f}", **extra,
                        steps_s=f"{info['steps_per_s']:.3g}", refresh=False)
        bar.refresh() if info["done"] >= total else bar.update(0)

    return bar, update


def _drive(run) -> None:
    from coevo.runs.kinds import close_run

    try:
        bar, update = _progress_bar(run.total, run.position, run.cfg.experiment, run.unit)
        try:
            run.run(progress=update)
        finally:
            bar.close()
    finally:
        close_run(run)
    print(run.report())
    print(f"run folder: {run.folder}")
    print(f"plot it: coevo plot {run.folder}")


def _say_if_cold() -> None:
    """One line when the first kernel compilation of this process starts (this version's
    kernels are not in the cache yet)."""
    from coevo.compile_clock import CLOCK
    from coevo.warmup import COLD_SECONDS

    CLOCK.announce(lambda: log.info(
        "compiling kernels, once per version of their source: about %d s on 2 cores "
        "(`coevo warmup` does it ahead; the run's clock leaves it out)", COLD_SECONDS))


def _compile_ahead(kind: str) -> None:
    """At a cold start, the kernels this kind of run needs last compile in a second
    process (coevo.ahead) while this one compiles those it needs first."""
    from coevo.ahead import AHEAD, start

    start(AHEAD.get(kind, ()))


def cmd_run(args) -> int:
    from coevo.runs.dryrun import check_calibration
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import load_experiment, new_run

    calibration = check_calibration(args.calibrate, args.dry_run, "--dry-run")
    if args.dry_run:
        from coevo.runs.dryrun import plan_run

        _say_if_cold()
        plan = plan_run(args.config, args.seed, args.set or [], args.out, force=args.force,
                        calibration=calibration)
        print("\n".join(plan.lines()))
        return 0
    kind, cfg = load_experiment(args.config, args.seed, args.set or [])
    _say_if_cold()
    _compile_ahead(kind.name)
    args.folder = RunFolder(args.out or Path("results") / f"{cfg.experiment}-seed{cfg.seed}")
    run = new_run(kind, cfg, args.folder, force=args.force)
    log.info("run %s (seed %d) -> %s", cfg.experiment, cfg.seed, args.folder)
    _drive(run)
    return 0


def cmd_resume(args) -> int:
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import close_run, resume_run

    args.folder = folder = RunFolder(args.run_dir)
    _say_if_cold()
    from coevo.runs.kinds import folder_run

    with contextlib.suppress(Exception):  # resume_run says what is wrong with the folder
        _compile_ahead(folder_run(folder)[0].name)
    run = resume_run(folder)
    if run.done:
        close_run(run)
        log.info("%s is already complete", folder)
        print(f"plot it: coevo plot {folder}")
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


def cmd_warmup(args) -> int:
    from coevo.runs.kinds import load_experiment
    from coevo.warmup import warmup

    for name in args.experiments:  # every name checked before anything is compiled
        load_experiment(name)
    w = warmup(args.experiments or None, progress=lambda name: log.info("warming up %s", name))
    if w.compiled:
        slowest = sorted(w.compiled, key=lambda c: -c[2])[:5]
        print(f"compiled {len(w.compiled)} kernels in {w.compile_seconds:.1f} s "
              f"({w.seconds:.1f} s in all); the slowest:")
        for name, _, sec in slowest:
            print(f"  {sec:7.1f} s  {name}")
    else:
        print(f"every kernel was already compiled ({w.seconds:.1f} s to run "
              f"{len(w.experiments)} tiny experiments)")
    return 0


def _out_dir(value: str | None) -> Path | None:
    """``--out DIR`` checked before any work: not a file, nor under one."""
    from coevo.runs.config import ConfigError

    if value is None:
        return None
    p = Path(value)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"--out {p}: is a file, not a folder; give a folder path")
    for parent in p.absolute().parents:
        if parent.exists():
            if not parent.is_dir():
                raise ConfigError(f"--out {p}: {parent} is a file, not a folder")
            break
    return p


def cmd_plot(args) -> int:
    from coevo.runs.config import ConfigError

    out = _out_dir(args.out)
    if args.measure is None:
        if args.by is not None:
            raise ConfigError("--by: only with --measure (it groups the runs drawn)")
        if len(args.run_dir) > 1:
            raise ConfigError(f"{len(args.run_dir)} folders: several runs are drawn "
                              "together with --measure M (`coevo plot RUN... --measure "
                              "critter.best`)")
        from coevo.analysis import plot_run

        paths = plot_run(args.run_dir[0], out)
    else:
        from coevo.analysis.across import file_stem, measure_figure, measure_frame
        from coevo.analysis.compare import default_out
        from coevo.analysis.plots import save_figure
        from coevo.runs.folder import RunFolder

        df, kind, labels, title = measure_frame(args.run_dir, args.measure, args.by)
        if out is None:
            one = len(args.run_dir) == 1 and RunFolder(args.run_dir[0]).is_run()
            out = RunFolder(args.run_dir[0]).figures if one else default_out(args.run_dir)
        paths = save_figure(measure_figure(df, args.measure, kind, labels, title),
                            out / file_stem(args.measure))
    for p in paths:
        print(p)
    return 0


def cmd_analyze(args) -> int:
    from coevo.analysis.analyze import analyze_run

    out = _out_dir(args.out)
    for p in analyze_run(args.run_dir, args.suite, out):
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

    if "/" in args.suite:  # a benchmark split, e.g. bench-v1/test (docs/benchmark.md)
        return _evaluate_bench(args)
    if args.json:
        raise ConfigError("--json: only for a benchmark split (--suite bench-v1/test)")
    if args.suite not in suite.SUITES:
        raise ConfigError(f"--suite: unknown suite {args.suite!r}; known: "
                          f"{', '.join(sorted(suite.SUITES))}, or a benchmark split "
                          "such as bench-v1/test")
    from coevo.pools.aggregators import AGGREGATORS

    for a in args.aggregate or ():
        if a not in AGGREGATORS:
            raise ConfigError(f"--aggregate: unknown aggregator {a!r}; known: "
                              f"{', '.join(AGGREGATORS.names())}")
    out = _out_dir(args.out)
    ev = suite.evaluate(_critters_of(args.target), suite.suite_courses(args.suite),
                        aggregates=tuple(args.aggregate or ("mean", "min")))
    print(to_markdown(ev.summary))
    if out is None and Path(args.target).is_dir():
        from coevo.runs.folder import RunFolder

        out = RunFolder(args.target).analysis
    if out is not None:
        for p in write_tables(ev.summary, out / f"evaluate-{args.suite}"):
            print(p)
    return 0


def _evaluate_bench(args) -> int:
    """``evaluate --suite VERSION/SPLIT``: the benchmark's headline, survival and families
    as a table (``--json``: one object per program, or the object alone for one). A run
    folder is represented by its champion chosen on the validation split."""
    import json

    from coevo.analysis.stats import to_markdown
    from coevo.bench.evaluate import evaluate_bench, summary_table
    from coevo.bench.splits import BenchError, load_split
    from coevo.runs.config import ConfigError

    if args.aggregate:
        raise ConfigError("--aggregate: not with a benchmark split (its measures are fixed: "
                          "docs/benchmark.md)")
    if args.out:
        raise ConfigError("--out: not with a benchmark split (its table is printed; "
                          "--json prints it as JSON)")
    try:
        courses = load_split(args.suite)
    except BenchError as e:
        raise ConfigError(f"--suite: {e}") from None
    if Path(args.target).is_dir():  # a run: its champion chosen on the validation split
        from coevo.bench.champions import validation_champion
        from coevo.runs.folder import RunFolder

        RunFolder(args.target).read_config()  # refuses a folder that is not a run
        choice = validation_champion(args.target)
        log.info(
            "champion %s: best of %d candidates on the validation split (%.3f)", choice.name,
            len(choice.candidates), choice.generalisation)
        critters = {choice.name: choice.program}
    else:
        critters = _critters_of(args.target)
    ev = evaluate_bench(critters, courses)
    if args.json:
        heads = ev.headlines
        print(json.dumps(next(iter(heads.values())) if len(heads) == 1 else heads, indent=1))
    else:
        print(to_markdown(summary_table(ev)))
    return 0


def _check_seed(option: str, seed: int) -> None:
    from coevo.limits import MAX_SEED
    from coevo.runs.config import ConfigError

    if not 0 <= seed <= MAX_SEED:
        raise ConfigError(f"{option} {seed}: a seed is 0 to {MAX_SEED} (64-bit)")


def cmd_compare(args) -> int:
    from coevo.analysis.compare import compare_runs, default_out

    _check_seed("--seed", args.seed)
    out = _out_dir(args.out) or default_out(args.dirs)
    for p in compare_runs(args.dirs, out, seed=args.seed):
        print(p)
    return 0


def cmd_animate(args) -> int:
    import math

    from coevo.analysis.animate import check_output, run_course, save_animation, trial_animation
    from coevo.engine.batch import simulate
    from coevo.runs.config import ConfigError
    from coevo.world.course import course

    # every option checked before any work: an animation built and then not saved makes
    # matplotlib warn
    if args.every < 1:
        raise ConfigError(f"--every {args.every}: draw every n-th step, n at least 1")
    for option, sigma in (("--sensor-noise", args.sensor_noise),
                          ("--motor-noise", args.motor_noise)):
        if not (math.isfinite(sigma) and sigma >= 0):
            raise ConfigError(f"{option} {sigma}: a standard deviation, finite and >= 0")
    _check_seed("--seed", args.seed)
    (name, prog), = _critters_of(args.target).items()
    if args.course is not None:
        c = course(args.course)
    elif Path(args.target).is_dir():
        c = run_course(Path(args.target))
    else:
        c = course("bilateral")
    k = args.start
    if not 0 <= k < len(c.starts):
        raise ConfigError(f"--start {k}: course {c.name} has starts 0..{len(c.starts) - 1}")
    from coevo.runs.folder import RunFolder

    slug = "-".join(c.name.split())
    out = Path(args.out or (RunFolder(args.target).analysis / f"{slug}-start{k}.gif"
                            if Path(args.target).is_dir() else f"{name}-{slug}-start{k}.gif"))
    check_output(out)
    out.parent.mkdir(parents=True, exist_ok=True)  # fails here, before the animation
    trial = simulate(prog, c, start=tuple(c.starts[k]), sensor_noise=args.sensor_noise,
                     motor_noise=args.motor_noise, seed=args.seed, key=(0, 0, k))
    noisy = args.sensor_noise or args.motor_noise
    title = f"{name} on {c.name}" + (" (noisy)" if noisy else "")
    _, anim = trial_animation(trial, c, title, every=args.every)
    print(save_animation(anim, out))
    return 0


def cmd_report(args) -> int:
    from coevo.report import write_report

    out = _out_dir(args.out)
    for p in write_report(args.target, out):
        print(p)
    return 0


def cmd_export(args) -> int:
    from coevo.export.mlflow import export

    for r in export(args.targets, args.tracking_uri, args.experiment):
        state = "already there" if r.existed else "exported"
        print(f"{r.folder}: {state}, experiment {r.experiment!r}, run {r.run_id}")
    return 0


def cmd_config(args) -> int:
    from coevo.runs import configview

    if args.what == "show":
        print(configview.show(args.target, args.set or []), end="")
        return 0
    print("\n".join(configview.format_diff(args.a, args.b, configview.diff(args.a, args.b))))
    return 0


def cmd_experiments(args) -> int:
    from coevo.runs.experiments import shipped_experiments

    rows = shipped_experiments()
    width = max(len(name) for name, _ in rows)
    for name, description in rows:
        print(f"{name:<{width}}  {description}")
    return 0


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("coevo")
    except PackageNotFoundError:  # not installed (run from a source tree)
        import coevo

        return coevo.__version__


class _Parser(argparse.ArgumentParser):
    """Usage errors in the one-line form of every other error (exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"coevo: error: {message}; see `{self.prog} --help`\n")


def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    p = _Parser(prog="coevo", description=DESCRIPTION, epilog=EPILOG,
                                formatter_class=fmt)
    p.add_argument("--version", action="version", version=f"coevo {_version()}")
    p.add_argument("-v", "--verbose", action="store_true", help="print debug messages")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    r = sub.add_parser(
        "run", help="run an experiment", formatter_class=fmt,
        description="Run an experiment into a run folder, with a progress bar. CONFIG is a "
        "TOML file, or the name\nof a shipped experiment (`coevo experiments` lists them); a "
        "file of that name wins.\nA run that is stopped (Ctrl-C, a kill, a full disk) "
        "continues with `coevo resume DIR`.")
    r.add_argument("config", metavar="CONFIG",
                   help="experiment TOML file, or a shipped experiment's name (bilat-pool-1)")
    r.add_argument("--out", metavar="DIR",
                   help="run folder (default: results/EXPERIMENT-seedN/)")
    r.add_argument("--seed", type=int, metavar="N",
                   help="random seed, 0 or more (default: the configuration's)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="change one configuration key, e.g. --set pool_size=100 or --set "
                   "critters.pool_size=60 (dotted keys reach tables); repeatable")
    r.add_argument("--force", action="store_true",
                   help="replace the run already in DIR (its tables and outputs are "
                   "deleted)")
    r.add_argument("--dry-run", action="store_true",
                   help="check everything (the configuration, every --set, the folder, "
                   "the memory) and print the plan: the folder, the budget in critter "
                   "trials and a time estimate from a short calibration; start nothing")
    r.add_argument("--calibrate", type=float, metavar="SECONDS",
                   help="with --dry-run: about how long to calibrate a coevolution's time "
                   "estimate (default 2; 0: no estimate)")
    r.set_defaults(fn=cmd_run)

    s = sub.add_parser(
        "resume", help="continue a stopped run", formatter_class=fmt,
        description="Continue a stopped run from its last checkpoint, to exactly the tables "
        "an uninterrupted\nrun writes. A complete run is left as it is.")
    s.add_argument("run_dir", metavar="DIR", help="the run folder")
    s.set_defaults(fn=cmd_resume)

    pl = sub.add_parser(
        "plot", help="draw a run's figures, or a measure across runs", formatter_class=fmt,
        description="Draw a run folder's figures into DIR/figures/, as PDF and PNG, and "
        "print their paths.\nWith --measure M: the measure at every epoch of every run "
        "at or under the DIRs, as\nthe median and interquartile band of each condition "
        "(the configuration keys that\ndiffer, or --by KEY), into measure-M.pdf/.png (a "
        "run's figures/, else a folder of\nits own beside the runs, as compare's).",
        epilog="examples:\n  coevo plot results/bilat-pool-1-seed1\n"
        "  coevo plot results/studies/aggregates --measure critter.best\n"
        "  coevo plot results/a-seed1 results/b-seed1 --measure encounters.steps --by "
        "aggregate")
    pl.add_argument("run_dir", nargs="+", metavar="DIR",
                    help="the run folder (with --measure: run folders, or folders of them)")
    pl.add_argument("--out", metavar="OUT", help="output folder (default DIR/figures/)")
    pl.add_argument("--measure", metavar="M",
                    help="a per-epoch measure: POOL.COLUMN of a coevolution's epochs table "
                    "(critter.best, layout.mean), encounters.steps|cells|survived, or a "
                    "column of a single pool's summary (best_fitness)")
    pl.add_argument("--by", metavar="KEY",
                    help="with --measure: group the runs by this configuration key "
                    "(default: by every key that differs)")
    pl.set_defaults(fn=cmd_plot)

    rp = sub.add_parser(
        "replay", help="print the trials behind a fitness", formatter_class=fmt,
        description="Run a program again on each fitness case and print each trial: steps, "
        "cause of death,\nscore and penalties. TARGET is a run folder (its best program, or "
        "its last champions)\nor a program file (Lisp text; `;` starts a comment).")
    rp.add_argument("target", metavar="TARGET", help="a run folder or a program file")
    rp.add_argument("--program", metavar="FILE",
                    help="with a run folder: replay this program file instead of its best")
    rp.add_argument("--config", metavar="CONFIG",
                    help="with a program file: the experiment (file or shipped name) whose "
                    "fitness cases to run")
    rp.set_defaults(fn=cmd_replay)

    an = sub.add_parser(
        "analyze", help="CIAO, master and dominance tournaments, coverage maps and held-out "
        "scores of a run, into DIR/analysis/", formatter_class=fmt,
        description="Measure one run folder: its final champion's scores on a held-out "
        "suite of courses and its\ncoverage maps; for a coevolution run also the champions' "
        "encounters, CIAO tables and\nfigures, and the master and dominance tournaments. "
        "Reads DIR (config.toml, best.txt or\nchampions/, the tables); writes "
        "DIR/analysis/ (CSV, Markdown and LaTeX tables, PDF and\nPNG figures) and prints "
        "the paths written.",
        epilog="example:\n  coevo analyze results/hosts-parasites-mean-seed1")
    an.add_argument("run_dir", metavar="DIR", help="the run folder")
    an.add_argument("--suite", default="heldout", metavar="NAME",
                    help="held-out suite (default heldout)")
    an.add_argument("--out", metavar="OUT", help="output folder (default DIR/analysis/)")
    an.set_defaults(fn=cmd_analyze)

    ev = sub.add_parser(
        "evaluate", help="score a run's champion or a program on the held-out suite, as a "
        "table", formatter_class=fmt,
        description="Score one critter on every start of every course of a suite and print "
        "a Markdown table: one\nrow per course (and one over the whole suite), one column "
        "per aggregate of the trial\nscores. TARGET is a run folder (its final champion; the "
        "table is also written to\nDIR/analysis/evaluate-SUITE/ as CSV, Markdown and LaTeX), "
        "a program file, or program text.\nNothing is written for a program.",
        epilog="examples:\n  coevo evaluate results/bilat-pool-1-seed1\n"
        "  coevo evaluate \"(turn (look-for-obstacle 0.1))\" --aggregate mean "
        "--aggregate median")
    ev.add_argument("target", metavar="TARGET",
                    help="a run folder, a program file, or program text")
    ev.add_argument("--suite", default="heldout", metavar="NAME",
                    help="suite name (default heldout), or a benchmark split such as "
                    "bench-v1/test (docs/benchmark.md): headline, survival, families; a "
                    "run folder is then its champion chosen on the validation split")
    ev.add_argument("--aggregate", action="append", metavar="NAME",
                    help="aggregate over trials, repeatable (default mean and min; known: "
                    "mean, min, median, max, regret)")
    ev.add_argument("--out", metavar="DIR",
                    help="write the table (CSV, Markdown, LaTeX) to DIR/evaluate-SUITE.* "
                    "(default: a run folder's analysis/; nothing for a program)")
    ev.add_argument("--json", action="store_true",
                    help="with a benchmark split: the headline object as JSON")
    ev.set_defaults(fn=cmd_evaluate)

    cp = sub.add_parser(
        "compare", help="compare conditions over replicate runs: medians, IQR, bootstrap "
        "intervals, Mann-Whitney U with Holm, A12", formatter_class=fmt,
        description="Compare conditions over replicate runs. Reads the run folders given "
        "(or found under the\nfolders given; a run's condition is its configuration less "
        "its seed) and writes to\n--out: per measure, medians, IQR and bootstrap "
        "intervals; with replicates of two or more\nconditions, Mann-Whitney U tests with "
        "Holm's correction and A12 effect sizes; the\nfitness curves and end measures as "
        "figures. The tests need at least two runs per\ncondition: with fewer only the "
        "values are written.",
        epilog="example:\n  coevo compare results/studies/aggregates --out "
        "results/studies/aggregates/compare")
    cp.add_argument("dirs", nargs="+", metavar="DIR",
                    help="run folders, or folders holding them")
    cp.add_argument("--out", metavar="DIR",
                    help="output folder (default: a folder of its own beside the runs, "
                    "compare-RUN+RUN..., or STUDY/compare for one folder of runs)")
    cp.add_argument("--seed", type=int, default=0, metavar="N",
                    help="seed of the bootstrap (default 0)")
    cp.set_defaults(fn=cmd_compare)

    am = sub.add_parser(
        "animate", help="a trial as a GIF or MP4", formatter_class=fmt,
        description="Animate one trial: the course, and the critter moving along its trail. "
        "TARGET is a run\nfolder (its final champion, on the run's own course: a coevolution "
        "run's last champion\nlayout, a single-pool run's course), a program file or "
        "program text (on Bilateral);\n--course names another. Writes one .gif (Pillow) or "
        ".mp4 (needs ffmpeg), by default\nDIR/analysis/COURSE-startK.gif for a run folder, "
        "else PROGRAM-COURSE-startK.gif here,\nand prints its path.",
        epilog="examples:\n  coevo animate results/bilat-pool-1-seed1\n"
        "  coevo animate \"(turn 0.05)\" --course open-40 --every 5 --out circle.gif")
    am.add_argument("target", metavar="TARGET",
                    help="a run folder (its champion), a program file, or text")
    am.add_argument("--course", metavar="COURSE",
                    help="course name or JSON file (default: the run's own, else bilateral)")
    am.add_argument("--start", type=int, default=0, metavar="K",
                    help="index of the course's start (default 0)")
    am.add_argument("--every", type=int, default=2, metavar="N",
                    help="draw every N-th step, N >= 1 (default 2)")
    am.add_argument("--sensor-noise", type=float, default=0.0, metavar="SIGMA",
                    help="sigma of the noise added to each look (default 0)")
    am.add_argument("--motor-noise", type=float, default=0.0, metavar="SIGMA",
                    help="sigma of the noise added to each step's turn, revolutions")
    am.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the noise "
                    "draws (keyed (seed, 0, 0, start index))")
    am.add_argument("--out", metavar="FILE", help="output file, .gif or .mp4")
    am.set_defaults(fn=cmd_animate)

    from coevo.studies.command import add_parser as add_sweep

    add_sweep(sub)

    wu = sub.add_parser(
        "warmup", help="compile every kernel ahead (once per version of the source)",
        formatter_class=fmt,
        description="Compile the compiled kernels now, by running each shipped experiment "
        "(or those named)\nfor a few births in a temporary folder, and say how long it "
        "took. Later runs of this\nversion load them from the disk cache; CI and a sweep's "
        "workers call it first.\n\nexample:\n  coevo warmup                 all of them\n"
        "  coevo warmup bilat-pool-1    only what that experiment needs")
    wu.add_argument("experiments", nargs="*", metavar="EXPERIMENT",
                    help="shipped experiments (default: all)")
    wu.set_defaults(fn=cmd_warmup)

    rpt = sub.add_parser(
        "report", help="one page (report.md and a self-contained report.html) of a run or "
        "a study", formatter_class=fmt,
        description="Write one page of a run folder (headline numbers, champions, figures, "
        "held-out tables if\n`coevo analyze` wrote them, provenance, configuration) or of a "
        "study folder (the study,\nits manifest, every run's end measures, the conditions' "
        "statistics and tests, figures,\nprovenance): report.md and report.html (figures "
        "embedded), into the folder unless --out.",
        epilog="examples:\n  coevo report results/bilat-pool-1-seed1\n"
        "  coevo report results/studies/aggregates --out /tmp/aggregates-report")
    rpt.add_argument("target", metavar="RUN_OR_STUDY", help="a run folder or a study folder")
    rpt.add_argument("--out", metavar="DIR", help="output folder (default: the folder itself)")
    rpt.set_defaults(fn=cmd_report)

    xp = sub.add_parser(
        "export", help="runs and studies into an experiment tracker (MLflow)",
        formatter_class=fmt,
        description="Export complete run folders, or every complete run of study folders, "
        "to a tracker.")
    xps = xp.add_subparsers(dest="tracker", required=True, metavar="mlflow")
    ml = xps.add_parser(
        "mlflow", help="into an MLflow tracking store", formatter_class=fmt,
        description="Each run becomes an MLflow run: the configuration as parameters, the "
        "per-epoch table as\nmetrics, the provenance as tags, config.toml, run.json, the "
        "champions and figures as\nartifacts. A study becomes one experiment with a run "
        "per condition and seed. Needs\nthe [mlflow] extra.",
        epilog="example:\n  coevo export mlflow results/studies/aggregates "
        "--tracking-uri file:/tmp/mlruns\n  then: mlflow ui --backend-store-uri "
        "file:/tmp/mlruns")
    ml.add_argument("targets", nargs="+", metavar="RUN_OR_STUDY",
                    help="run folders or study folders")
    ml.add_argument("--tracking-uri", metavar="URI",
                    help="tracking store (default $MLFLOW_TRACKING_URI, else file:./mlruns)")
    ml.add_argument("--experiment", metavar="NAME",
                    help="MLflow experiment (default: each run's experiment, a study's name)")
    xp.set_defaults(fn=cmd_export)

    cf = sub.add_parser(
        "config", help="print a resolved configuration, or the differences of two",
        formatter_class=fmt,
        description="An experiment file holds only what it changes from the defaults; "
        "these print what a run\nwould use, every key resolved, as a run writes its "
        "config.toml.",
        epilog="examples:\n  coevo config show hosts-parasites-mean --set epochs=4\n"
        "  coevo config diff hosts-parasites-mean hosts-parasites-min\n"
        "  coevo config diff results/bilat-pool-1-seed1 bilat-repeat-1")
    cfs = cf.add_subparsers(dest="what", required=True, metavar="show|diff")
    show = cfs.add_parser("show", help="the resolved TOML of an experiment or a run folder",
                          description="Print the resolved TOML of an experiment (a file or "
                          "a shipped name, with --set overrides) or of a run folder.")
    show.add_argument("target", metavar="EXPERIMENT",
                      help="experiment TOML file, shipped experiment's name, or run folder")
    show.add_argument("--set", action="append", metavar="KEY=VALUE",
                      help="change one configuration key, as for `coevo run`; repeatable")
    dif = cfs.add_parser("diff", help="the keys whose resolved values differ",
                         description="Print each resolved key whose value differs between "
                         "A and B (experiments or run\nfolders), as `key: A -> B`.")
    dif.add_argument("a", metavar="A", help="experiment or run folder")
    dif.add_argument("b", metavar="B", help="experiment or run folder")
    cf.set_defaults(fn=cmd_config)

    ex = sub.add_parser(
        "experiments", help="list the shipped experiments", formatter_class=fmt,
        description="List the experiments that ship with coevo, with their descriptions; "
        "run one with\n`coevo run NAME`.")
    ex.set_defaults(fn=cmd_experiments)
    return p


#: errno -> what it means for the user
_OS_REASONS = {
    errno.ENOSPC: "disk full",
    errno.EDQUOT: "disk quota exceeded",
    errno.EROFS: "read-only file system",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.ENOENT: "no such file or folder",
    errno.EEXIST: "already exists",
    errno.ENOTDIR: "a file stands where a folder is needed",
    errno.EISDIR: "is a folder, not a file",
    errno.ENAMETOOLONG: "name too long",
}


def _os_error_line(e: OSError, args) -> str:
    """One line for an OSError: the path, what went wrong, and what to do."""
    folder = getattr(args, "folder", None)
    try:
        resumable = folder is not None and folder.is_run()
    except OSError:
        resumable = False
    where = e.filename if e.filename is not None else (folder if folder else None)
    reason = _OS_REASONS.get(e.errno, e.strerror or str(e))
    if e.filename is None and e.errno is None:
        return str(e)
    if e.errno in (errno.ENOSPC, errno.EDQUOT):
        todo = (f"free some space, then `coevo resume {folder}` continues from the last "
                "checkpoint" if resumable else "free some space and try again")
    elif e.errno in (errno.EROFS, errno.EACCES, errno.EPERM):
        config = getattr(args, "config", None)
        todo = ("choose a writable place with --out" if args.command == "run"
                and (config is None or str(e.filename) != str(config))
                else "make it readable and writable, or copy it somewhere that is")
    elif e.errno in (errno.ENOENT, errno.ENOTDIR, errno.EEXIST, errno.EISDIR):
        todo = "check the path" + (" given to --out" if args.command == "run" else "")
    else:
        todo = "check the path and the disk"
    head = f"{where}: " if where is not None else ""
    return f"{head}{reason}; {todo}"


@functools.cache
def _parser() -> argparse.ArgumentParser:
    """The parser, built once per process: argparse looks up its message catalogues for
    every parser it makes (about 10 ms for coevo's), which every in-process call paid."""
    return build_parser()


def main(argv: list[str] | None = None) -> int:
    from coevo.lang.program import ProgramError
    from coevo.limits import TriesExhaustedError
    from coevo.runs.config import ConfigError
    from coevo.world.course import CourseError

    args = _parser().parse_args(argv)
    # coevo's own messages at INFO; other libraries' (matplotlib's "Animation.save using
    # ...", dask's) only when they are warnings, or with -v
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="%(levelname)s %(message)s")
    log.setLevel(logging.DEBUG if args.verbose else logging.INFO)
    try:
        return args.fn(args)
    except (ConfigError, CourseError, ProgramError) as e:
        print(f"coevo: error: {e}", file=sys.stderr)
        return 2
    except TriesExhaustedError as e:
        where = getattr(args, "folder", None)
        todo = "; change the configuration and run again with --force" if where else ""
        print(f"coevo: error: {f'{where}: ' if where else ''}{e}{todo}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `coevo ... | head`
        sys.stderr.close()
        return 0
    except OSError as e:
        log.debug("the error in full", exc_info=True)
        print(f"coevo: error: {_os_error_line(e, args)}", file=sys.stderr)
        return 2
    except MemoryError:
        where = getattr(args, "folder", None)
        print(f"coevo: error: out of memory{f' running {where}' if where else ''}; lower the "
              "pool sizes or the number of individuals", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        folder = getattr(args, "folder", None)
        try:
            resumable = folder is not None and folder.is_run()
        except OSError:
            resumable = False
        if resumable:
            print(f"coevo: interrupted; `coevo resume {folder}` continues from the last "
                  "checkpoint", file=sys.stderr)
        else:
            print("coevo: interrupted before anything was saved", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
