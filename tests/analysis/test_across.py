"""``coevo plot RUN... --measure M [--by KEY]``: any per-epoch measure of several runs as
median and IQR bands per condition; the same from Python on an ``ax``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coevo.analysis.across import measure_frame, plot_measure
from coevo.analysis.plots import new_figure
from coevo.cli import main
from coevo.runs.tables import read_table

TINY = ["critters.pool_size=12", "layouts.pool_size=4", "epochs=3", "critters.batch_size=6",
        "layouts.batch_size=2"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("across")
    for agg in ("mean", "min"):
        for seed in (1, 2):
            argv = ["run", f"hosts-parasites-{agg}", "--seed", str(seed), "--out",
                    str(root / "runs" / f"{agg}-{seed}")]
            assert main([*argv, *(x for kv in TINY for x in ("--set", kv))]) == 0
    return root


def test_the_tidy_frame_is_the_runs_tables(runs):
    df, kind, labels, title = measure_frame([runs / "runs"], "critter.best")
    assert kind == "coevolve" and title == "aggregate"
    assert sorted(set(labels.values())) == ["mean", "min"]
    assert len(df) == 4 * 4  # four runs, epochs 0..3
    for (cond, seed), g in df.groupby(["condition", "seed"]):
        agg = cond.split(",")[0].split("=")[1]
        ep = read_table(runs / "runs" / f"{agg}-{seed}", "epochs")
        ep = ep[ep["pool"] == "critter"].sort_values("epoch")
        assert g["x"].tolist() == ep["epoch"].tolist()
        assert g["y"].tolist() == ep["best"].tolist()
    df, *_ = measure_frame([runs / "runs"], "encounters.survived")
    enc = read_table(runs / "runs" / "min-2", "encounters")
    want = (enc["cause"] == "survived").groupby(enc["epoch"]).mean()
    got = df[df["run"].str.endswith("min-2")].set_index("x")["y"]
    assert np.allclose(got.to_numpy(), want.to_numpy())


def test_plot_measure_draws_median_and_band_on_an_ax(runs):
    df, kind, labels, title = measure_frame([runs / "runs"], "layout.mean", by="aggregate")
    assert title == "aggregate" and set(df["condition"]) == {"aggregate=mean",
                                                              "aggregate=min"}
    fig, axes = new_figure()
    ax = plot_measure(axes[0, 0], df, "layout.mean", labels=labels, title=title)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert set(lines) == {"mean (n=2)", "min (n=2)"}
    g = df[df["condition"] == "aggregate=min"]
    med = g.groupby("x")["y"].median()
    assert np.allclose(lines["min (n=2)"].get_ydata(), med.to_numpy())
    assert len(ax.collections) == 2  # one IQR band each


def test_the_command_writes_the_figure_beside_the_runs(runs, capsys, monkeypatch):
    monkeypatch.chdir(runs)
    assert main(["plot", "runs", "--measure", "encounters.steps"]) == 0
    out = capsys.readouterr().out.split()
    assert out == ["runs/compare/measure-encounters.steps.pdf",
                   "runs/compare/measure-encounters.steps.png"]
    assert main(["plot", "runs/mean-1", "--measure", "critter.median", "--out", "figs"]) == 0
    assert (runs / "figs" / "measure-critter.median.png").is_file()


@pytest.mark.parametrize("argv,needle", [
    (["--measure", "nope"], "known: critter.best"),
    (["--measure", "critter.best", "--by", "nope"], "--by 'nope'"),
    (["--by", "aggregate"], "only with --measure"),
])
def test_bad_measures_and_keys_are_one_line(runs, capsys, argv, needle):
    assert main(["plot", str(runs / "runs"), *argv]) == 2
    out, err = capsys.readouterr()
    assert not out and err.count("\n") == 1 and needle in err, err


def test_several_runs_without_a_measure_are_refused(runs, capsys):
    assert main(["plot", str(runs / "runs" / "mean-1"), str(runs / "runs" / "min-1")]) == 2
    assert "--measure" in capsys.readouterr().err
