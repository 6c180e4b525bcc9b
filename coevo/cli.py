"""The command line: ``coevo run | resume | plot | replay``. Only this module prints."""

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


def _load_config(path: str, seed: int | None, sets: list[str]):
    """``(kind, config, cases)`` of an experiment TOML with its overrides applied."""
    from coevo.runs.config import ConfigError, apply_overrides, read_toml

    data = read_toml(path)
    data = apply_overrides(data, sets)
    if seed is not None:
        data["seed"] = seed
    kind = data.get("kind", "evolve")
    if kind == "evolve":
        from coevo.runs.evolve import load_evolve_config
        cfg, cases = load_evolve_config(data, path)
        return kind, cfg, cases
    if kind == "coevolve":
        from coevo.runs.coevolve import load_coevolve_config
        return kind, load_coevolve_config(data, path), None
    raise ConfigError(f"{path}: kind: unknown experiment kind {kind!r}; known: evolve, "
                      "coevolve")


def _make_run(kind: str, cfg, cases, out: Path, resume: bool):
    if kind == "evolve":
        from coevo.runs.evolve import EvolveRun
        return EvolveRun.resume(out, cfg, cases) if resume else EvolveRun(cfg, cases, out)
    from coevo.runs.coevolve import CoevolveRun
    return CoevolveRun.resume(out, cfg) if resume else CoevolveRun(cfg, out)


def _drive(kind: str, run, cfg, initial: int) -> None:
    total = cfg.individuals if kind == "evolve" else cfg.epochs
    bar, update = _progress_bar(total, initial, cfg.experiment,
                                "ind" if kind == "evolve" else "epoch")
    try:
        run.run(progress=update)
    finally:
        bar.close()


def cmd_run(args) -> int:
    kind, cfg, cases = _load_config(args.config, args.seed, args.set or [])
    out = Path(args.out) if args.out else Path("results") / f"{cfg.experiment}-seed{cfg.seed}"
    if out.exists() and (out / "config.toml").exists():
        if not args.force:
            log.error("%s already holds a run; use `coevo resume %s`, another --out, or "
                      "--force", out, out)
            return 2
        from coevo.runs.coevolve import reset
        reset(out)
        for name in ("births.parquet", "summary.parquet", "best.txt", "run.json"):
            (out / name).unlink(missing_ok=True)
    run = _make_run(kind, cfg, cases, out, resume=False)
    run.start()
    log.info("run %s (seed %d) -> %s", cfg.experiment, cfg.seed, out)
    _drive(kind, run, cfg, 0)
    _report(kind, run, out)
    return 0


def cmd_resume(args) -> int:
    out = Path(args.run_dir)
    if not (out / "config.toml").exists():
        from coevo.runs.config import ConfigError
        raise ConfigError(f"{out}: not a run folder (no config.toml)")
    kind, cfg, cases = _load_config(str(out / "config.toml"), None, [])
    run = _make_run(kind, cfg, cases, out, resume=True)
    done = run.gp.born if kind == "evolve" else max(run.engine.epochs_done, 0)
    if (run.gp.done if kind == "evolve" else run.engine.done):
        log.info("%s is already complete", out)
        return 0
    log.info("resuming %s at %d of %d", out, done,
             cfg.individuals if kind == "evolve" else cfg.epochs)
    _drive(kind, run, cfg, done)
    _report(kind, run, out)
    return 0


def _report(kind: str, run, out: Path) -> None:
    rate = run.critter_steps / max(run.elapsed, 1e-9)
    if kind == "evolve":
        last = run.summary[-1]
        print(f"{run.cfg.experiment}: {last['individuals']} individuals, best fitness "
              f"{last['best_fitness']:.4f} (id {last['best_id']}, size {last['best_size']}), "
              f"pool mean {last['mean_fitness']:.4f}; {rate:.3g} critter-steps/s")
    else:
        from coevo.runs.tables import read_table
        ep = read_table(out, "epochs")
        last = ep[ep["epoch"] == ep["epoch"].max()].set_index("pool")
        print(f"{run.cfg.experiment}: {int(ep['epoch'].max())} epochs, "
              f"{run.engine.encounter_count} encounters; critters best "
              f"{last.loc['critter', 'best']:.4f} mean {last.loc['critter', 'mean']:.4f}; "
              f"layouts best {last.loc['layout', 'best']:.4f} mean "
              f"{last.loc['layout', 'mean']:.4f}; {rate:.3g} critter-steps/s")
    print(f"run folder: {out}")


def cmd_replay(args) -> int:
    from coevo.runs.evolve import resolve_cases
    from coevo.runs.replay import format_replay, load_run, read_program, replay

    target = Path(args.target)
    if target.is_dir() and (target / "config.toml").exists():
        kind, cfg, _ = _load_config(str(target / "config.toml"), None, [])
        if kind == "coevolve":
            return _replay_champions(target, cfg, args.program)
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
            _, cfg, cases = _load_config(args.config, None, [])
        else:
            cases = resolve_cases(cfg, "defaults")
        steps, agg = cfg.steps, cfg.aggregate
    trials, value = replay(prog, cases, steps=steps, aggregate=agg)
    print(format_replay(prog, cases, trials, agg, value))
    return 0


def _replay_champions(run_dir: Path, cfg, program: str | None) -> int:
    """A coevolution run: the last epoch's champion critter (or ``program``) on the last
    champion layout, from each start."""
    from coevo.runs.config import ConfigError
    from coevo.runs.replay import format_replay, read_program, replay
    from coevo.world.course import course

    layouts = sorted((run_dir / "champions").glob("layout-epoch*.json"))
    critters = sorted((run_dir / "champions").glob("critter-epoch*.lisp"))
    if not layouts or not critters:
        raise ConfigError(f"{run_dir}: no champions to replay")
    prog = read_program(program or critters[-1])
    lay = course(layouts[-1])
    trials, value = replay(prog, lay.cases, steps=cfg.steps, aggregate=cfg.aggregate)
    print(f"champion layout: {layouts[-1]}")
    print(format_replay(prog, lay.cases, trials, cfg.aggregate, value))
    return 0


def cmd_plot(args) -> int:
    from coevo.runs.coplots import is_coevolution_run, plot_coevolution
    from coevo.runs.plots import plot_run

    d = Path(args.run_dir)
    paths = plot_coevolution(d) if is_coevolution_run(d) else plot_run(d)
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
    except BrokenPipeError:  # `coevo ... | head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("coevo: interrupted; `coevo resume RUN_DIR` continues from the last checkpoint",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
