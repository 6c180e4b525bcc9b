"""Statistics for comparing conditions over replicate runs (docs/coevolution.md, "Analysis of
the arms race").

A study is a tidy DataFrame: one row per run, one or more grouping columns (``condition``, or
e.g. ``aggregate`` and ``virulence``) and a value column (e.g. the best critter's held-out
score at the end). Medians and IQRs describe each condition, because run outcomes of GP are
skewed and often bounded (a score in [0, 1] piles up at 0.25 for circlers); the comparisons
are rank-based for the same reason:

* :func:`describe`: per condition n, median, q1, q3, IQR and a bootstrap interval of the
  median (``scipy.stats.bootstrap``, **percentile** method by default: BCa's jackknife
  acceleration is undefined when the median does not move under leave-one-out, which is
  common for tied scores, and scipy then returns NaN);
* :func:`compare`: two-sided Mann-Whitney U (``scipy.stats.mannwhitneyu``) for every pair
  of conditions or chosen pairs, Holm's step-down correction across that family
  (:func:`holm`), and the Vargha-Delaney A12 effect size (:func:`a12`, :func:`magnitude`);
* :func:`to_markdown`, :func:`to_latex` (booktabs, written by hand: pandas' ``to_latex``
  needs jinja2, which the project does not install), :func:`to_csv` return the text;
  :func:`write_table` writes one atomically.

Randomness comes only from the caller's ``SeedSequence``: the same seed gives the same
intervals, whatever else has been drawn in the process.
"""

from __future__ import annotations

import inspect
import itertools
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as st

#: Vargha and Delaney (2000): |A12 - 0.5| mapped to a label by A = max(A12, 1 - A12).
A12_THRESHOLDS: tuple[tuple[float, str], ...] = ((0.71, "large"), (0.64, "medium"),
                                                  (0.56, "small"))

_BOOTSTRAP_RNG = "rng" if "rng" in inspect.signature(st.bootstrap).parameters \
    else "random_state"


def _as_seed(seed: np.random.SeedSequence | int) -> np.random.SeedSequence:
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if isinstance(seed, int | np.integer) and not isinstance(seed, bool):
        return np.random.SeedSequence(int(seed))
    raise TypeError(f"seed must be a numpy SeedSequence or an int, got {type(seed).__name__}")


def _child(seed: np.random.SeedSequence, i: int) -> np.random.SeedSequence:
    """The i-th child of ``seed`` without mutating it (``spawn`` would: calling twice with one
    SeedSequence object would then give different intervals)."""
    return np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, i),
                                  pool_size=seed.pool_size)


def _by(by: str | Sequence[str]) -> list[str]:
    return [by] if isinstance(by, str) else list(by)


def _label(key, cols: list[str]) -> str:
    """One condition's name: its value, or the values of several grouping columns joined."""
    key = key if isinstance(key, tuple) else (key,)
    return " / ".join(str(k) for k in key) if len(cols) > 1 else str(key[0])


def _groups(df: pd.DataFrame, value: str, by: str | Sequence[str]):
    cols = _by(by)
    missing = [c for c in (*cols, value) if c not in df.columns]
    if missing:
        raise KeyError(f"column(s) {missing} not in the table (has {list(df.columns)})")
    out = []
    for key, g in df.groupby(cols, sort=True, dropna=False):
        vals = pd.to_numeric(g[value], errors="raise").to_numpy(dtype=np.float64)
        out.append((key if isinstance(key, tuple) else (key,), vals[~np.isnan(vals)]))
    return cols, out


def median_ci(values, seed: np.random.SeedSequence | int, *, confidence: float = 0.95,
              n_resamples: int = 9999, method: str = "percentile") -> tuple[float, float]:
    """Bootstrap interval of the median of ``values`` (``scipy.stats.bootstrap``).

    NaN bounds when fewer than 2 values; a degenerate interval ``(v, v)`` when all are equal.
    """
    x = np.asarray(values, dtype=np.float64)
    if len(x) < 2:
        return math.nan, math.nan
    if np.all(x == x[0]):
        return float(x[0]), float(x[0])
    rng = np.random.Generator(np.random.PCG64(_as_seed(seed)))
    res = st.bootstrap((x,), np.median, n_resamples=n_resamples, confidence_level=confidence,
                       method=method, vectorized=True, axis=-1, **{_BOOTSTRAP_RNG: rng})
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def describe(df: pd.DataFrame, value: str, by: str | Sequence[str] = "condition", *,
             seed: np.random.SeedSequence | int, confidence: float = 0.95,
             n_resamples: int = 9999, method: str = "percentile") -> pd.DataFrame:
    """Per condition: n, median, q1, q3, iqr, ci_low, ci_high (bootstrap of the median).

    Conditions are sorted; the k-th gets the k-th child of ``seed`` (children derived
    without mutating ``seed``), so a condition's interval does not depend on the order in
    which others were drawn. NaN values are dropped (and not counted in n).
    """
    seed = _as_seed(seed)
    cols, groups = _groups(df, value, by)
    rows = []
    for i, (key, x) in enumerate(groups):
        lo, hi = median_ci(x, _child(seed, i), confidence=confidence,
                           n_resamples=n_resamples, method=method)
        q1, med, q3 = (np.quantile(x, [0.25, 0.5, 0.75]) if len(x)
                       else (math.nan, math.nan, math.nan))
        rows.append({**dict(zip(cols, key, strict=True)), "n": len(x), "median": float(med),
                     "q1": float(q1), "q3": float(q3), "iqr": float(q3 - q1),
                     "ci_low": lo, "ci_high": hi})
    out = pd.DataFrame(rows, columns=[*cols, "n", "median", "q1", "q3", "iqr", "ci_low",
                                      "ci_high"])
    out.attrs["ci"] = f"{confidence:.0%} bootstrap ({method}, {n_resamples} resamples)"
    return out


def a12(a, b) -> float:
    """Vargha-Delaney A12: the probability that a value drawn from ``a`` exceeds one drawn
    from ``b``, ties counting half. 0.5 is no effect; ``a12(a, b) + a12(b, a) == 1``."""
    x = np.asarray(a, dtype=np.float64).ravel()
    y = np.asarray(b, dtype=np.float64).ravel()
    if len(x) == 0 or len(y) == 0:
        raise ValueError("a12 needs at least one value on each side")
    gt = (x[:, None] > y[None, :]).sum()
    eq = (x[:, None] == y[None, :]).sum()
    return float((gt + 0.5 * eq) / (len(x) * len(y)))


def magnitude(a: float) -> str:
    """Vargha and Delaney's label for an A12: negligible, small (>= 0.56), medium (>= 0.64),
    large (>= 0.71), symmetric about 0.5 (0.2 is as large as 0.8)."""
    if not math.isfinite(a):
        return "n/a"
    m = max(a, 1.0 - a)
    for threshold, name in A12_THRESHOLDS:
        if m >= threshold:
            return name
    return "negligible"


def holm(pvalues) -> np.ndarray:
    """Holm's step-down adjusted p-values, in the input's order.

    Sorted ascending, the i-th (0-based) of m is multiplied by ``m - i``; a running maximum
    makes them monotone (no adjusted p below an earlier one), and they are capped at 1.
    Rejecting where ``adjusted <= alpha`` controls the family-wise error rate at alpha.
    """
    p = np.asarray(pvalues, dtype=np.float64).ravel()
    if np.isnan(p).any() or ((p < 0) | (p > 1)).any():
        raise ValueError(f"p-values must lie in [0, 1], got {p.tolist()}")
    m = len(p)
    order = np.argsort(p, kind="stable")
    adj = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out = np.empty(m)
    out[order] = adj
    return out


def compare(df: pd.DataFrame, value: str, by: str | Sequence[str] = "condition", *,
            pairs: Iterable[tuple[str, str]] | None = None, alpha: float = 0.05
            ) -> pd.DataFrame:
    """Pairwise two-sided Mann-Whitney U, Holm-corrected across the pairs compared.

    ``pairs`` names conditions by their label (the value, or with several grouping columns
    the values joined by ``" / "``); default every pair, in sorted order. One row per pair:
    a, b, n_a, n_b, median_a, median_b, U (``a``'s statistic), p, p_holm, reject
    (``p_holm <= alpha``), A12 (``a`` over ``b``) and its magnitude. The family is the pairs
    of this call: the correction is only as honest as the family is complete. The test is
    exact (no resampling), so unlike :func:`describe` it takes no seed.
    """
    cols, groups = _groups(df, value, by)
    data = {_label(k, cols): x for k, x in groups}
    if pairs is None:
        pairs = list(itertools.combinations(sorted(data), 2))
    else:
        pairs = [(str(a), str(b)) for a, b in pairs]
        unknown = sorted({c for p in pairs for c in p} - set(data))
        if unknown:
            raise KeyError(f"unknown condition(s) {unknown}; conditions: {sorted(data)}")
    rows = []
    for a, b in pairs:
        x, y = data[a], data[b]
        if len(x) == 0 or len(y) == 0:
            raise ValueError(f"condition {a if len(x) == 0 else b!r} has no values")
        res = st.mannwhitneyu(x, y, alternative="two-sided")
        e = a12(x, y)
        rows.append({"a": a, "b": b, "n_a": len(x), "n_b": len(y),
                     "median_a": float(np.median(x)), "median_b": float(np.median(y)),
                     "U": float(res.statistic), "p": float(res.pvalue), "A12": e,
                     "magnitude": magnitude(e)})
    out = pd.DataFrame(rows, columns=["a", "b", "n_a", "n_b", "median_a", "median_b", "U", "p",
                                      "A12", "magnitude"])
    out.insert(8, "p_holm", holm(out["p"].to_numpy()) if len(out) else np.zeros(0))
    out.insert(9, "reject", out["p_holm"] <= alpha)
    return out


# --------------------------------------------------------------------------- tables

_PVALUE_COLUMNS = {"p", "p_holm"}


def _fmt_p(p: float) -> str:
    """p-values: 3 decimals down to 0.001, then 2 significant digits in e-notation."""
    if not math.isfinite(p):
        return ""
    return f"{p:.3f}" if p >= 0.001 else f"{p:.1e}"


def _fmt(v, column: str, digits: int) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, bool | np.bool_):
        return "yes" if v else "no"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        if column in _PVALUE_COLUMNS:
            return _fmt_p(float(v))
        if float(v).is_integer() and column == "U":
            return str(int(v))
        return f"{float(v):.{digits}f}"
    return str(v)


def _cells(table: pd.DataFrame, digits: int) -> list[list[str]]:
    return [[_fmt(v, c, digits) for c, v in zip(table.columns, row, strict=True)]
            for row in table.itertuples(index=False, name=None)]


def _numeric(table: pd.DataFrame) -> list[bool]:
    return [pd.api.types.is_numeric_dtype(t) and not pd.api.types.is_bool_dtype(t)
            for t in table.dtypes]


def to_markdown(table: pd.DataFrame, digits: int = 3) -> str:
    """A GitHub-flavoured Markdown table (numbers right-aligned, ``digits`` decimals,
    p-values as :func:`_fmt_p`)."""
    head = [str(c) for c in table.columns]
    align = ["---:" if n else "---" for n in _numeric(table)]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |"
              for row in _cells(table, digits)]
    return "\n".join(lines) + "\n"


_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#",
                  "_": r"\_", "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}",
                  "^": r"\textasciicircum{}"}


def latex_escape(text: str) -> str:
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in str(text))


def to_latex(table: pd.DataFrame, digits: int = 3, caption: str | None = None,
             label: str | None = None) -> str:
    """A booktabs ``tabular`` (``\\toprule``, ``\\midrule``, ``\\bottomrule``), in a ``table``
    float when a caption or label is given. Needs ``\\usepackage{booktabs}``."""
    spec = "".join("r" if n else "l" for n in _numeric(table))
    body = [r"\begin{tabular}{" + spec + "}", r"\toprule",
            " & ".join(latex_escape(c) for c in table.columns) + r" \\", r"\midrule"]
    for row in _cells(table, digits):
        body.append(" & ".join(latex_escape(c) for c in row) + r" \\")
    body += [r"\bottomrule", r"\end{tabular}"]
    if caption is None and label is None:
        return "\n".join(body) + "\n"
    head = [r"\begin{table}", r"\centering"]
    if caption is not None:
        head.append(r"\caption{" + latex_escape(caption) + "}")
    if label is not None:
        head.append(r"\label{" + label + "}")
    return "\n".join([*head, *body, r"\end{table}"]) + "\n"


def to_csv(table: pd.DataFrame, digits: int | None = None) -> str:
    """CSV text; full precision unless ``digits`` is given (CSV is for reading back)."""
    t = table.round(digits) if digits is not None else table
    return t.to_csv(index=False, lineterminator="\n")


_WRITERS = {".md": to_markdown, ".tex": to_latex, ".csv": to_csv}


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` atomically (:func:`coevo.runs.io.atomic_write`), so a reader never
    sees half a table and a crash leaves the old file intact."""
    from coevo.runs.io import atomic_write

    path = Path(path)
    atomic_write(path, lambda f: f.write(str.encode(text, "utf-8")))
    return path


def write_table(table: pd.DataFrame, path: str | Path, **kwargs) -> Path:
    """Write ``table`` as Markdown, LaTeX or CSV, chosen by the suffix (.md, .tex, .csv);
    ``kwargs`` go to the formatter (``digits``, and for LaTeX ``caption``, ``label``)."""
    path = Path(path)
    try:
        fmt = _WRITERS[path.suffix.lower()]
    except KeyError:
        raise ValueError(f"{path}: a table is written as .md, .tex or .csv") from None
    return write_text(path, fmt(table, **kwargs))


def write_tables(table: pd.DataFrame, stem: str | Path, **kwargs) -> list[Path]:
    """Write ``stem.md``, ``stem.tex`` and ``stem.csv`` (LaTeX options only to the .tex)."""
    stem = Path(stem)
    digits = kwargs.pop("digits", 3)
    return [write_table(table, stem.with_suffix(".md"), digits=digits),
            write_table(table, stem.with_suffix(".tex"), digits=digits, **kwargs),
            write_table(table, stem.with_suffix(".csv"))]
