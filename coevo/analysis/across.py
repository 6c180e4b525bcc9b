"""Any per-epoch measure across runs: ``coevo plot RUN... --measure M [--by KEY]``.

A measure is a column of a run's progress table: in a coevolution's ``epochs`` table,
``POOL.COLUMN`` (``critter.best``, ``layout.mean``, ``critter.diversity``, ...) at each
epoch, or the epoch's median of an encounter column (``encounters.steps``,
``encounters.cells``) or its share survived (``encounters.survived``); in a single pool's
``summary`` table, a column (``best_fitness``, ``mean_size``, ...) at each summary's
individual count. Runs are grouped into conditions as ``coevo compare`` groups them (the
configuration keys that differ, the seed excepted), or by one configuration key
(``--by aggregate``); each condition is drawn as its median and interquartile band.

From Python: :func:`measure_frame` gives the tidy ``condition, seed, run, x, y`` table
and :func:`plot_measure` draws it on any ``ax``.
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib as mpl
import pandas as pd

from coevo.analysis.compare import condition_labels, conditions, find_runs, plot_bands
from coevo.analysis.plots import COLUMN_WIDTH, STYLE, new_figure
from coevo.runs.config import ConfigError, to_dict
from coevo.runs.configview import flatten
from coevo.runs.folder import RunFolder
from coevo.runs.tables import read_table

#: Encounter columns a coevolution's measure can summarise per epoch.
ENCOUNTER_MEASURES = ("encounters.steps", "encounters.cells", "encounters.survived")


def _kind(folder: RunFolder) -> str:
    from coevo.runs.kinds import folder_run

    return folder_run(folder)[0].name


def available(folder: RunFolder, kind: str) -> list[str]:
    """The measures a run of ``kind`` has."""
    if kind == "coevolve":
        ep = read_table(folder.path, "epochs")
        cols = [c for c in ep.columns if c not in ("pool", "epoch")
                and pd.api.types.is_numeric_dtype(ep[c])]
        pools = list(dict.fromkeys(ep["pool"]))
        return [f"{p}.{c}" for p in pools for c in cols] + list(ENCOUNTER_MEASURES)
    s = read_table(folder.path, "summary")
    return [c for c in s.columns if c != "individuals" and pd.api.types.is_numeric_dtype(s[c])]


def series(folder: RunFolder, kind: str, measure: str) -> pd.DataFrame:
    """``x, y`` of one run's measure (``x``: epoch or individuals)."""
    known = available(folder, kind)
    if measure not in known:
        raise ConfigError(f"--measure {measure!r}: not a measure of {folder} ({kind}); "
                          f"known: {', '.join(known)}")
    if kind == "coevolve":
        if measure.startswith("encounters."):
            col = measure.split(".", 1)[1]
            enc = read_table(folder.path, "encounters")
            if col == "survived":
                y = (enc["cause"] == "survived").groupby(enc["epoch"]).mean()
            else:
                y = enc.groupby("epoch")[col].median()
            return pd.DataFrame({"x": y.index.to_numpy(), "y": y.to_numpy(dtype=float)})
        pool, col = measure.split(".", 1)
        ep = read_table(folder.path, "epochs")
        ep = ep[ep["pool"] == pool].sort_values("epoch")
        return pd.DataFrame({"x": ep["epoch"].to_numpy(), "y": ep[col].to_numpy(dtype=float)})
    s = read_table(folder.path, "summary").sort_values("individuals")
    return pd.DataFrame({"x": s["individuals"].to_numpy(), "y": s[measure].to_numpy(float)})


def measure_frame(paths: list[str | Path], measure: str, by: str | None = None
                  ) -> tuple[pd.DataFrame, str, dict[str, str], str]:
    """The runs at or under ``paths`` as one tidy frame ``condition, seed, run, x, y`` of
    ``measure``; also their kind, the conditions' short labels and the labels' title
    (:func:`coevo.analysis.compare.condition_labels`, or ``by`` itself)."""
    from coevo.runs.kinds import folder_run

    runs = find_runs(paths)
    kinds = {_kind(r) for r in runs}
    if len(kinds) > 1:
        raise ConfigError(f"cannot draw runs of different kinds together "
                          f"({', '.join(sorted(kinds))})")
    kind = kinds.pop()
    if by is None:
        cond = conditions(runs)
        title, labels = condition_labels(cond)
        names = cond["condition"].tolist()
        seeds = cond["seed"].tolist()
    else:
        names, seeds, labels = [], [], {}
        for r in runs:
            _, cfg = folder_run(r)
            flat = flatten(to_dict(cfg))
            if by not in flat:
                keys = ", ".join(k for k in sorted(flat) if "." not in k)
                raise ConfigError(f"--by {by!r}: not a configuration key of {r} (its keys: "
                                  f"{keys}, and dotted keys of its tables)")
            names.append(f"{by}={flat[by]}")
            labels[names[-1]] = str(flat[by])
            seeds.append(cfg.seed)
        title = by
    parts = []
    for r, name, seed in zip(runs, names, seeds, strict=True):
        s = series(r, kind, measure)
        parts.append(s.assign(condition=name, seed=seed, run=str(r)))
    df = pd.concat(parts, ignore_index=True)[["condition", "seed", "run", "x", "y"]]
    dup = df.groupby(["condition", "seed"])["run"].nunique()
    if (dup > 1).any():
        key = dup[dup > 1].index[0]
        raise ConfigError(f"condition {key[0]} has two runs of seed {key[1]}; a band is "
                          "over seeds (group them with --by, or give fewer runs)")
    return df, kind, labels, title


def ylabel(measure: str) -> str:
    """The axis label of a measure: its name, and what an encounter measure is."""
    if measure in ("encounters.steps", "encounters.cells"):
        return f"{measure} (median of the epoch)"
    if measure == "encounters.survived":
        return f"{measure} (share of the epoch)"
    return measure


def plot_measure(ax, df: pd.DataFrame, measure: str, xlabel: str = "epoch",
                 labels: dict[str, str] | None = None, title: str = "", legend: str = "auto"):
    """Median and IQR band per condition of a :func:`measure_frame` table on ``ax``."""
    return plot_bands(ax, df, xlabel, ylabel(measure), labels, title, legend)


def measure_figure(df: pd.DataFrame, measure: str, kind: str,
                   labels: dict[str, str] | None = None, title: str = ""):
    """One column wide: the measure's bands."""
    fig, axes = new_figure(COLUMN_WIDTH, 2.6)
    with mpl.rc_context(STYLE):
        plot_measure(axes[0, 0], df, measure, "individuals" if kind == "evolve" else "epoch",
                     labels, title)
    return fig


def file_stem(measure: str) -> str:
    """``measure-critter.best``: the figure's file name, without its suffix."""
    return "measure-" + re.sub(r"[^A-Za-z0-9._-]", "_", measure)
