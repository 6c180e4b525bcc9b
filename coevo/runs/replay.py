"""Recompute the trials behind a logged fitness, from a run folder or a program file."""

from __future__ import annotations

from pathlib import Path

from coevo.engine.batch import simulate
from coevo.engine.trial import Trial
from coevo.lang.program import Program, ProgramSyntaxError, parse
from coevo.pools.aggregators import AGGREGATORS
from coevo.runs.config import ConfigError, read_toml
from coevo.runs.evolve import load_evolve_config


def read_program(path: str | Path) -> Program:
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such program file") from None
    # champion files open with ';;' comment lines
    text = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith(";"))
    try:
        return parse(text)
    except ProgramSyntaxError as e:
        err = ProgramSyntaxError(f"{path}: {e}")
        err.token, err.position = e.token, e.position
        raise err from None


def load_run(run_dir: str | Path):
    """``(config, cases)`` of a run folder, from its resolved ``config.toml``."""
    run_dir = Path(run_dir)
    cfg_path = run_dir / "config.toml"
    if not cfg_path.exists():
        raise ConfigError(f"{run_dir}: not a run folder (no config.toml)")
    return load_evolve_config(read_toml(cfg_path), str(cfg_path))


def replay(program: Program, cases: list, steps: int = 300,
           aggregate: str = "mean") -> tuple[list[Trial], float]:
    """Every case's trial and the aggregate fitness over them."""
    trials = [simulate(program, c.segments, start=s, steps=steps) for c, s in cases]
    return trials, float(AGGREGATORS[aggregate]([t.fitness for t in trials]))


def format_replay(program: Program, cases: list, trials: list[Trial], agg_name: str,
                  agg: float) -> str:
    lines = [f"program: {program}", f"size: {len(program)}", ""]
    width = max(6, *(len(c.name) for c, _ in cases))
    head = (f"{'case':>4} {'course':<{width}} {'start':<22} {'steps':>5} {'cause':<10} {'raw':>8} "
            f"{'excess':>8} {'unbal':>8} {'fitness':>10} {'left':>5} {'right':>5}")
    lines.append(head)
    for k, ((c, s), t) in enumerate(zip(cases, trials, strict=True)):
        start = "(" + ", ".join(f"{v:g}" for v in s) + ")"
        lines.append(f"{k:>4} {c.name:<{width}} {start:<22} {t.steps:>5} {t.cause:<10} "
                     f"{t.raw:>8.4f} {t.excess_penalty:>8.4f} {t.unbalance_penalty:>8.4f} "
                     f"{t.fitness:>10.6f} {t.left:>5} {t.right:>5}")
    lines.append("")
    lines.append(f"{agg_name} fitness over {len(trials)} case(s): {agg:.10g}")
    return "\n".join(lines)
