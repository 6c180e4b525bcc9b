"""Recompute the trials behind a logged fitness, from a run folder or a program file."""

from __future__ import annotations

from pathlib import Path

from coevo.engine.batch import simulate
from coevo.engine.scores import score_of
from coevo.engine.trial import CELL, STEP_LIMIT, Trial
from coevo.lang.program import Program, ProgramSyntaxError, parse
from coevo.pools.aggregators import AGGREGATORS
from coevo.runs.config import ConfigError


def read_program(path: str | Path) -> Program:
    """A program file (``;`` comments allowed, as in champion files); errors name it."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such program file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a folder, not a program file") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{path}: not UTF-8 text (byte {e.start}); a program file is Lisp "
                          "text") from None
    try:
        return parse(text)
    except ProgramSyntaxError as e:
        err = ProgramSyntaxError(f"{path}: {e}")
        err.token, err.position = e.token, e.position
        raise err from None


def replay(program: Program, cases: list, step_limit: int = STEP_LIMIT,
           aggregate: str = "mean", score: str = "paper",
           cell: float = CELL) -> tuple[list[Trial], float]:
    """Every case's trial and the aggregate fitness over their scores, by the run's score
    rule (``score``, with its coverage ``cell``) as the run computed it."""
    # the Course itself, so that a moving course moves (replays are noiseless)
    trials = [simulate(program, c, start=s, step_limit=step_limit, cell=cell)
              for c, s in cases]
    scores = [float(score_of(score, t, cell)) for t in trials]
    return trials, float(AGGREGATORS[aggregate](scores))


def noise_note(noise) -> str:
    """The line a replay of a noisy run ends with (replays run the noiseless model)."""
    if noise is None or not noise.on:
        return ""
    return (f"\nnoiseless replay: the run's trials had noise (sensor {noise.sensor:g}, motor "
            f"{noise.motor:g}), keyed by each trial's identity")


def format_replay(program: Program, cases: list, trials: list[Trial], agg_name: str,
                  agg: float, score: str = "paper", cell: float = CELL) -> str:
    """The trials as a table: steps, cause, the paper's raw score and penalties, and the
    run's own score of each trial (``score``: the paper's, or another rule, as a column of
    its own), then the aggregate fitness."""
    lines = [f"program: {program}", f"size: {len(program)}", ""]
    width = max(6, *(len(c.name) for c, _ in cases))
    own = score != "paper"
    head = (f"{'case':>4} {'course':<{width}} {'start':<22} {'steps':>5} {'cause':<10} {'raw':>8} "
            f"{'excess':>8} {'unbal':>8} {'paper' if own else 'score':>10} {'left':>5} {'right':>5}"
            + (f" {score:>10}" if own else ""))
    lines.append(head)
    for k, ((c, s), t) in enumerate(zip(cases, trials, strict=True)):
        start = "(" + ", ".join(f"{v:g}" for v in s) + ")"
        lines.append(f"{k:>4} {c.name:<{width}} {start:<22} {t.steps:>5} {t.cause:<10} "
                     f"{t.raw:>8.4f} {t.excess_penalty:>8.4f} {t.unbalance_penalty:>8.4f} "
                     f"{t.score:>10.6f} {t.left:>5} {t.right:>5}"
                     + (f" {float(score_of(score, t, cell)):>10.6f}" if own else ""))
    lines.append("")
    lines.append(f"{agg_name} fitness over {len(trials)} case(s): {agg:.10g}"
                 + (f" (of the {score} score)" if own else ""))
    return "\n".join(lines)
