"""The command line: ``coevo run | resume | plot | replay``. Only this module prints."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

log = logging.getLogger("coevo")


def _progress_bar(total: int, initial: int, desc: str):
    from tqdm import tqdm

    bar = tqdm(total=total, initial=initial, desc=desc, unit="ind", dynamic_ncols=True,
               mininterval=0.5, file=sys.stderr)

    def update(info: dict) -> None:
        bar.n = info["done"]
        bar.set_postfix(best=f"{info['best']:.4f}", mean=f"{info['mean']:.3f}",
                        steps_s=f"{info['steps_per_s']:.3g}", refresh=False)
        bar.refresh() if info["done"] >= total else bar.update(0)

    return bar, update


def _load_config(path: str, seed: int | None, sets: list[str]):
    from coevo.runs.config import ConfigError, apply_overrides, read_toml
    from coevo.runs.evolve import load_evolve_config

    data = read_toml(path)
    data = apply_overrides(data, sets)
    if seed is not None:
        data["seed"] = seed
    kind = data.get("kind", "evolve")
    if kind == "evolve":
        return load_evolve_config(data, path)
    raise ConfigError(f"{path}: kind: unknown experiment kind {kind!r}; known: evolve")


def cmd_run(args) -> int:
    from coevo.runs.evolve import EvolveRun, run_dir_for

    cfg, cases = _load_config(args.config, args.seed, args.set or [])
    out = Path(args.out) if args.out else run_dir_for(cfg)
    if out.exists() and any(out.iterdir()) and not args.force:
        log.error("%s already holds a run; use `coevo resume %s`, another --out, or --force",
                  out, out)
        return 2
    run = EvolveRun(cfg, cases, out)
    run.start()
    log.info("run %s (seed %d) -> %s", cfg.experiment, cfg.seed, out)
    bar, update = _progress_bar(cfg.individuals, 0, cfg.experiment)
    try:
        run.run(progress=update)
    finally:
        bar.close()
    _report(run, out)
    return 0


def cmd_resume(args) -> int:
    from coevo.runs.evolve import EvolveRun
    from coevo.runs.replay import load_run

    out = Path(args.run_dir)
    cfg, cases = load_run(out)
    run = EvolveRun.resume(out, cfg, cases)
    if run.gp.done:
        log.info("%s is already complete", out)
        return 0
    log.info("resuming %s at %d of %d individuals", out, run.gp.born, cfg.individuals)
    bar, update = _progress_bar(cfg.individuals, run.gp.born, cfg.experiment)
    try:
        run.run(progress=update)
    finally:
        bar.close()
    _report(run, out)
    return 0


def _report(run, out: Path) -> None:
    last = run.summary[-1]
    print(f"{run.cfg.experiment}: {last['individuals']} individuals, best fitness "
          f"{last['best_fitness']:.4f} (id {last['best_id']}, size {last['best_size']}), "
          f"pool mean {last['mean_fitness']:.4f}; "
          f"{run.critter_steps / max(run.elapsed, 1e-9):.3g} critter-steps/s")
    print(f"run folder: {out}")


def cmd_replay(args) -> int:
    from coevo.runs.evolve import resolve_cases
    from coevo.runs.replay import format_replay, load_run, read_program, replay

    target = Path(args.target)
    if target.is_dir():
        cfg, cases = load_run(target)
        prog = read_program(target / "best.txt") if args.program is None else \
            read_program(args.program)
        steps, agg = cfg.steps, cfg.aggregate
    else:
        from coevo.runs.evolve import EvolveConfig
        prog = read_program(target)
        cfg = EvolveConfig()
        if args.config:
            cfg, cases = _load_config(args.config, None, [])
        else:
            cases = resolve_cases(cfg, "defaults")
        steps, agg = cfg.steps, cfg.aggregate
    trials, value = replay(prog, cases, steps=steps, aggregate=agg)
    print(format_replay(prog, cases, trials, agg, value))
    return 0


def cmd_plot(args) -> int:
    from coevo.runs.plots import plot_run

    paths = plot_run(Path(args.run_dir))
    for p in paths:
        print(p)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="coevo", description=__doc__)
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
    rp.add_argument("target", help="a run folder (its best.txt) or a program file")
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
    except KeyboardInterrupt:
        print("coevo: interrupted; `coevo resume RUN_DIR` continues from the last checkpoint",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
