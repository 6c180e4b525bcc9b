"""The generalists study's measures (docs/generalists.md): for every run of any arm, its
checkpoints (the best critter at each of its epochs), their cost in critter trials, the
champion chosen on the validation split and its scores on the test split.

Every arm is measured the same way, whatever its kind: a coevolution's checkpoints are its
epochs' critter champions; a single-pool run's are the best programs its summary table
keeps every ``summary_every`` individuals (the shipped arms keep 41, as a 40-epoch race
does). The candidates for a run's champion are its last fifth of checkpoints (at least
one); the one with the best validation headline (ties: the later) is the champion, and only
it is scored on the test split.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from coevo.bench.evaluate import evaluate_bench
from coevo.bench.splits import CURRENT, BenchCourse, load_split
from coevo.lang.program import parse
from coevo.runs.folder import RunFolder
from coevo.runs.io import read_json
from coevo.runs.replay import read_program
from coevo.runs.tables import read_table

#: Share of a run's last checkpoints whose critters are candidates for its champion.
LAST_SHARE = 0.2


def checkpoints(folder: str | Path) -> pd.DataFrame:
    """One row per checkpoint: ``epoch`` (0, 1, ...), ``critter_trials`` spent by then,
    ``program`` (text) of its best critter. Columns in that order."""
    run = RunFolder(folder)
    info = read_json(run.run_json)
    if info["kind"] == "coevolve":
        files = run.champion_files("critter")
        ep = read_table(run.path, "epochs")
        births = ep.pivot_table(index="epoch", columns="pool", values="births",
                                aggfunc="first")
        k = int(run.read_config()["encounters"])
        rows = [{"epoch": int(e),
                 "critter_trials": int(births.loc[e].sum()) * k,
                 "program": str(read_program(files[e]))} for e in sorted(files)]
    else:
        cfg = run.read_config()
        train = cfg.get("train", {})
        per = int(train.get("k", 5)) if train.get("draw", "off") != "off" \
            else len(cfg.get("cases", [None]))
        summ = read_table(run.path, "summary")
        rows = [{"epoch": i, "critter_trials": int(r.individuals) * per,
                 "program": r.best_program} for i, r in enumerate(summ.itertuples())]
    return pd.DataFrame(rows, columns=["epoch", "critter_trials", "program"])


def cost(folder: str | Path) -> dict:
    """``critter_trials``, ``critter_steps`` and ``seconds`` (compute, compile left out) of
    a complete run."""
    run = RunFolder(folder)
    info = read_json(run.run_json)
    last = checkpoints(folder)["critter_trials"].iloc[-1]
    steps = info.get("critter_steps", info.get("steps"))
    return {"critter_trials": int(last), "critter_steps": int(steps),
            "seconds": float(info.get("compute_seconds", info.get("seconds", math.nan)))}


def scores_on(programs: list[str], courses: list[BenchCourse]) -> pd.DataFrame:
    """Headline and survival of each distinct program on ``courses``."""
    distinct = list(dict.fromkeys(programs))
    ev = evaluate_bench({f"p{i}": parse(t) for i, t in enumerate(distinct)}, courses)
    rows = {t: ev.headlines[f"p{i}"] for i, t in enumerate(distinct)}
    return pd.DataFrame([{"generalisation": rows[t]["generalisation"],
                          "survival": rows[t]["survival"]} for t in programs])


def validation_curve(folder: str | Path, courses: list[BenchCourse] | None = None
                     ) -> pd.DataFrame:
    """:func:`checkpoints` with each one's ``generalisation`` and ``survival`` on the
    validation split (``courses``: its courses, loaded once by the caller)."""
    cp = checkpoints(folder)
    courses = load_split(f"{CURRENT}/validation") if courses is None else courses
    return pd.concat([cp, scores_on(cp["program"].tolist(), courses)], axis=1)


def champion(curve: pd.DataFrame, last: float = LAST_SHARE) -> pd.Series:
    """The row of ``curve`` (:func:`validation_curve`) that is the run's champion: the best
    validation headline among the last ``last`` share of checkpoints, the later on ties."""
    k = max(1, math.ceil(last * len(curve)))
    tail = curve.iloc[-k:]
    return tail.loc[tail.iloc[::-1]["generalisation"].idxmax()]


def split_scores(programs: dict[str, str], split: str = f"{CURRENT}/test") -> pd.DataFrame:
    """Per program (by key): ``generalisation``, ``survival``, ``worst_family`` and its
    mean, and one ``family:<name>`` column per family, on ``split``."""
    return split_evaluation(programs, split)[0]


def split_evaluation(programs: dict[str, str], split: str = f"{CURRENT}/test"
                     ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`split_scores` and the evaluation's trials table (one row per program, course
    and start: where each one dies)."""
    ev = evaluate_bench({k: parse(t) for k, t in programs.items()}, split)
    rows = []
    for key, h in ev.headlines.items():
        w = h["worst_family"]
        rows.append({"key": key, "generalisation": h["generalisation"],
                     "survival": h["survival"], "worst_family": w,
                     "worst": h["families"][w]["generalisation"],
                     **{f"family:{f}": v["generalisation"] for f, v in
                        h["families"].items()}})
    return pd.DataFrame(rows).set_index("key"), ev.trials


def race(folder: str | Path, last: float = LAST_SHARE) -> dict | None:
    """What a coevolution's race looked like over its last ``last`` share of epochs (None
    for a single-pool run): the critters' survival share and median steps in their
    encounters, the layout pool's mean segments and material at the end, and the share of
    newborn layouts refused admission."""
    run = RunFolder(folder)
    if read_json(run.run_json)["kind"] != "coevolve":
        return None
    ep = read_table(run.path, "epochs")
    n = int(ep["epoch"].max())
    first = n - max(1, math.ceil(last * (n + 1))) + 1
    enc = read_table(run.path, "encounters")
    tail = enc[enc["epoch"] >= first]
    lay = ep[ep["pool"] == "layout"].set_index("epoch")
    births = read_table(run.path, "births")
    newborn = births[(births["pool"] == "layout") & (births["epoch"] >= first)]
    return {"survival": float((tail["cause"] == "survived").mean()),
            "median_steps": float(tail["steps"].median()),
            "layout_segments": float(lay.loc[n, "mean_size"]),
            "layout_material": float(lay.loc[n, "mean_material"]),
            "refused": float((newborn["replaced"] == -1).mean()) if len(newborn) else 0.0}


def final_pool(folder: str | Path, top: int = 20) -> list[str]:
    """The programs of the ``top`` fittest critters of a complete run's final pool (from
    its last checkpoint; ties: the earlier slot): a wider set of candidates than the
    checkpoints' bests, for a run whose best is a lucky draw (cases drawn per newborn)."""
    import numpy as np

    from coevo.runs.checkpoint import unpack_array

    run = RunFolder(folder)
    state = read_json(run.checkpoint)
    if "gp" in state:
        programs, fitness = state["gp"]["programs"], np.asarray(state["gp"]["fitness"])
    else:
        side = state["loop"]["sides"]["critter"]
        programs, fitness = side["genomes"], side["fitness"]
        fitness = (unpack_array(fitness, "<f8") if isinstance(fitness, str)
                   else np.asarray(fitness, dtype=np.float64))
    order = np.argsort(-fitness, kind="stable")[:top]
    return [programs[i] for i in order.tolist()]
