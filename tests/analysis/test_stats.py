"""Statistics for comparisons: against scipy, against hand-computed A12 and Holm, tables."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs
from scipy import stats as st

from coevo.analysis import stats as cs


def _study(seed: int = 3) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    return pd.DataFrame({
        "condition": ["mean"] * 30 + ["min"] * 30 + ["mix"] * 20,
        "value": np.r_[rng.normal(0.6, 0.1, 30), rng.normal(0.4, 0.1, 30),
                       rng.normal(0.58, 0.1, 20)],
    })


# ----------------------------------------------------------------- A12 and Holm by hand

def test_a12_hand_computed():
    # 1 beats none of 2,3,4; 2 ties 2; 3 beats 2 and ties 3: (0 + 0.5 + 1.5) / 9
    assert cs.a12([1, 2, 3], [2, 3, 4]) == pytest.approx(2 / 9)
    assert cs.a12([2, 3, 4], [1, 2, 3]) == pytest.approx(7 / 9)
    assert cs.a12([5, 6], [1, 2]) == 1.0
    assert cs.a12([1, 1], [1, 1, 1]) == 0.5


def test_a12_magnitude_labels():
    assert cs.magnitude(0.5) == "negligible"
    assert cs.magnitude(0.559) == "negligible"
    assert cs.magnitude(0.56) == "small"
    assert cs.magnitude(0.64) == "medium"
    assert cs.magnitude(0.71) == "large"
    assert cs.magnitude(0.2) == "large"      # symmetric: 1 - 0.2 = 0.8
    assert cs.magnitude(0.40) == "small"     # 0.60


@given(hs.lists(hs.integers(-5, 5), min_size=1, max_size=15),
       hs.lists(hs.integers(-5, 5), min_size=1, max_size=15))
@settings(max_examples=200, deadline=None)
def test_a12_complement_and_u(a, b):
    assert cs.a12(a, b) + cs.a12(b, a) == pytest.approx(1.0)
    # A12 is U / (m n), with scipy's U of the first sample (ties half)
    u = st.mannwhitneyu(a, b, alternative="two-sided").statistic
    assert cs.a12(a, b) == pytest.approx(u / (len(a) * len(b)))


def test_holm_hand_computed_family():
    # sorted 0.01, 0.03, 0.04 -> x3, x2, x1 = 0.03, 0.06, 0.04 -> monotone 0.03, 0.06, 0.06
    adj = cs.holm([0.01, 0.04, 0.03])
    np.testing.assert_allclose(adj, [0.03, 0.06, 0.06])
    # 0.03 and 0.04 are below 0.05 unadjusted, but not rejected after adjustment
    assert list(adj <= 0.05) == [True, False, False]
    np.testing.assert_allclose(cs.holm([0.5, 0.6]), [1.0, 1.0])   # capped at 1
    np.testing.assert_allclose(cs.holm([0.02]), [0.02])


@given(hs.lists(hs.floats(0, 1), min_size=1, max_size=12))
@settings(max_examples=200, deadline=None)
def test_holm_properties(p):
    p = np.asarray(p)
    adj = cs.holm(p)
    assert (adj >= p - 1e-15).all() and (adj <= 1).all()
    order = np.argsort(p, kind="stable")
    assert (np.diff(adj[order]) >= 0).all()        # monotone in the raw p order
    # Holm rejects a superset of Bonferroni's
    assert ((np.minimum(1, p * len(p)) <= 0.05) <= (adj <= 0.05)).all()


# ----------------------------------------------------------------- against scipy

def test_compare_matches_scipy_for_every_pair():
    df = _study()
    out = cs.compare(df, "value")
    assert list(zip(out["a"], out["b"], strict=True)) == list(
        itertools.combinations(["mean", "min", "mix"], 2))
    raw = []
    for row in out.itertuples():
        x = df.loc[df.condition == row.a, "value"].to_numpy()
        y = df.loc[df.condition == row.b, "value"].to_numpy()
        ref = st.mannwhitneyu(x, y, alternative="two-sided")
        u, p, e = row.U, row.p, row.A12
        assert u == ref.statistic and p == ref.pvalue
        assert e == pytest.approx(cs.a12(x, y))
        assert (row.n_a, row.n_b) == (len(x), len(y))
        raw.append(ref.pvalue)
    np.testing.assert_allclose(out["p_holm"], cs.holm(raw))
    assert list(out["reject"]) == list(out["p_holm"] <= 0.05)
    big = out.set_index(["a", "b"]).loc[("mean", "min")]
    assert big["reject"] and big["magnitude"] == "large" and big["A12"] > 0.71


def test_compare_chosen_pairs_is_its_own_family():
    df = _study()
    one = cs.compare(df, "value", pairs=[("min", "mean")])
    assert len(one) == 1 and one["p_holm"].iloc[0] == one["p"].iloc[0]
    assert one["A12"].iloc[0] < 0.29
    with pytest.raises(KeyError, match="unknown condition"):
        cs.compare(df, "value", pairs=[("mean", "nope")])


def test_several_grouping_columns():
    df = _study()
    df["virulence"] = np.where(np.arange(len(df)) % 2 == 0, 1.0, 0.75)
    d = cs.describe(df, "value", by=["condition", "virulence"], seed=1, n_resamples=500)
    assert len(d) == 6 and list(d.columns[:2]) == ["condition", "virulence"]
    c = cs.compare(df, "value", by=["condition", "virulence"])
    assert len(c) == 15 and "mean / 0.75" in set(c["a"]) | set(c["b"])


# ----------------------------------------------------------------- describe and bootstrap

def test_describe_values_and_bootstrap():
    df = _study()
    d = cs.describe(df, "value", seed=np.random.SeedSequence(2024), n_resamples=2000)
    for row in d.itertuples():
        x = df.loc[df.condition == row.condition, "value"].to_numpy()
        assert row.n == len(x)
        assert row.median == pytest.approx(np.median(x))
        assert (row.q1, row.q3) == pytest.approx(tuple(np.quantile(x, [0.25, 0.75])))
        assert row.iqr == pytest.approx(row.q3 - row.q1)
        assert row.ci_low <= row.median <= row.ci_high
        assert row.ci_low >= x.min() and row.ci_high <= x.max()
    again = cs.describe(df, "value", seed=np.random.SeedSequence(2024), n_resamples=2000)
    pd.testing.assert_frame_equal(d, again)
    other = cs.describe(df, "value", seed=np.random.SeedSequence(7), n_resamples=2000)
    assert not np.allclose(d["ci_low"], other["ci_low"])


def test_same_seedsequence_object_reused_gives_same_interval():
    seed = np.random.SeedSequence(11)
    x = np.random.default_rng(0).normal(size=25)
    assert cs.median_ci(x, seed, n_resamples=999) == cs.median_ci(x, seed, n_resamples=999)
    rng = np.random.Generator(np.random.PCG64(seed))
    ref = st.bootstrap((x,), np.median, n_resamples=999, method="percentile",
                       **{cs._BOOTSTRAP_RNG: rng}).confidence_interval
    assert cs.median_ci(x, seed, n_resamples=999) == (ref.low, ref.high)


def test_median_ci_degenerate_cases():
    assert cs.median_ci([0.25] * 10, 1) == (0.25, 0.25)
    lo, hi = cs.median_ci([0.3], 1)
    assert np.isnan(lo) and np.isnan(hi)


# ----------------------------------------------------------------- tables

def test_tables_have_rows_and_booktabs(tmp_path):
    df = _study()
    d = cs.describe(df, "value", seed=5, n_resamples=500)
    c = cs.compare(df, "value")
    md = cs.to_markdown(d)
    lines = md.strip().splitlines()
    assert lines[0].startswith("| condition | n | median")
    assert len(lines) == 2 + 3 and any(line.startswith("| min | 30 |") for line in lines)
    tex = cs.to_latex(c, caption="mean vs min", label="tab:cmp")
    for rule in (r"\toprule", r"\midrule", r"\bottomrule"):
        assert tex.count(rule) == 1
    assert tex.index(r"\toprule") < tex.index(r"\midrule") < tex.index(r"\bottomrule")
    assert r"p\_holm" in tex and r"\label{tab:cmp}" in tex
    assert sum(line.endswith(r"\\") for line in tex.splitlines()) == 1 + 3
    assert "mean & min & 30 & 30" in tex
    back = pd.read_csv(__import__("io").StringIO(cs.to_csv(c)))
    np.testing.assert_allclose(back["p"], c["p"])           # CSV keeps full precision
    paths = cs.write_tables(c, tmp_path / "sub" / "compare", caption="c")
    assert sorted(p.name for p in paths) == ["compare.csv", "compare.md", "compare.tex"]
    assert (tmp_path / "sub" / "compare.tex").read_text() == cs.to_latex(c, caption="c")
    assert not list((tmp_path / "sub").glob(".*.tmp"))      # no temporary left behind


def test_rounding_and_pvalues():
    t = pd.DataFrame({"name": ["a_b"], "p": [3.2e-7], "p_holm": [0.01234], "x": [0.123456]})
    md = cs.to_markdown(t, digits=2)
    assert "| a_b | 3.2e-07 | 0.012 | 0.12 |" in md
    assert r"a\_b" in cs.to_latex(t)


def test_write_table_atomic_keeps_old_file_on_error(tmp_path):
    p = tmp_path / "t.md"
    p.write_text("old\n")

    with pytest.raises(ValueError, match=r"\.md, \.tex or \.csv"):
        cs.write_table(pd.DataFrame({"a": [1]}), tmp_path / "t.xlsx")
    with pytest.raises(TypeError):
        cs.write_text(p, None)   # fails while writing: the old file stays, no temp left
    assert p.read_text() == "old\n" and not list(tmp_path.glob(".*.tmp"))
