"""``coevo report``: the page of a run and of a study, as report.md and a self-contained
report.html, checked by parsing the HTML: every figure is embedded, byte for byte the PNG
it shows, and the numbers in its tables are the run's and the study's own."""

from __future__ import annotations

import base64
import json
import os
from html.parser import HTMLParser
from pathlib import Path

import pandas as pd
import pytest

from coevo.analysis.compare import end_measures
from coevo.cli import main
from coevo.runs.folder import RunFolder
from coevo.runs.tables import read_table

EXP = Path(__file__).resolve().parents[1] / "coevo" / "experiments"
TINY_CO = {"critters.pool_size": 12, "layouts.pool_size": 4, "epochs": 2,
           "critters.batch_size": 6, "layouts.batch_size": 2}


class Page(HTMLParser):
    """The tables (by id: header and rows of cell text) and images of an HTML page."""

    def __init__(self, text: str):
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.images: list[tuple[str, str]] = []  # (alt, src)
        self.links: list[str] = []
        self._table = self._row = self._cell = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self._table = a["id"]
            self.tables[self._table] = []
        elif tag == "tr" and self._table:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = ""
        elif tag == "img":
            self.images.append((a.get("alt", ""), a["src"]))
        elif tag in ("link", "script") or (tag == "a" and "href" in a):
            self.links.append(a.get("href") or a.get("src") or "")

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._table].append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None

    def frame(self, table_id: str) -> pd.DataFrame:
        head, *rows = self.tables[table_id]
        return pd.DataFrame(rows, columns=head)


def _png_of(src: str) -> bytes:
    assert src.startswith("data:image/png;base64,"), src[:40]
    data = base64.b64decode(src.split(",", 1)[1], validate=True)
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    return data


def _sets(sets: dict) -> list[str]:
    return [x for k, v in sets.items() for x in ("--set", f"{k}={v}")]


def _close(text: str, value: float) -> bool:
    return abs(float(text) - value) <= 1e-5 * max(1.0, abs(value))


@pytest.fixture(scope="module")
def co_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("report") / "co"
    assert main(["run", "hosts-parasites-mean", "--out", str(out), *_sets(TINY_CO)]) == 0
    return out


def test_a_runs_page_embeds_its_figures_and_its_numbers(co_run, tmp_path, capsys):
    out = tmp_path / "page"
    assert main(["report", str(co_run), "--out", str(out)]) == 0
    assert capsys.readouterr().out.split() == [str(out / "report.md"), str(out / "report.html")]
    page = Page((out / "report.html").read_text())
    assert page.links == []  # self-contained: nothing fetched from elsewhere
    figs = sorted((co_run / "figures").glob("*.png"))
    assert [p.name for p in figs] == ["champions.png", "fitness.png"]
    assert sorted(alt for alt, _ in page.images) == [f"figures/{p.name}" for p in figs]
    for alt, src in page.images:
        assert _png_of(src) == (co_run / alt).read_bytes()
    head = dict(page.frame("headline").values.tolist())
    info = json.loads((co_run / "run.json").read_text())
    assert int(head["epochs"]) == info["epochs"] == 2
    assert int(head["critter_steps"]) == info["critter_steps"]
    assert int(head["births (critter)"]) == info["births"]["critter"]
    ends = end_measures(RunFolder(co_run), "coevolve")
    ep = read_table(co_run, "epochs")
    last = ep[(ep["epoch"] == 2) & (ep["pool"] == "critter")].iloc[0]
    assert ends["critter_best"] == last["best"]
    for k, v in ends.items():
        assert _close(head[k], v), k
    prov = dict(page.frame("provenance").values.tolist())
    assert prov["config_sha256"] == info["provenance"]["config_sha256"]
    assert prov["package numpy"] == info["provenance"]["packages"]["numpy"]
    champion = sorted((co_run / "champions").glob("critter-*.lisp"))[-1]
    html = (out / "report.html").read_text()
    program = [ln for ln in champion.read_text().splitlines() if not ln.startswith(";")]
    assert "\n".join(program).strip() in html.replace("&quot;", '"')
    md = (out / "report.md").read_text()
    rel = os.path.relpath(co_run / "figures" / "fitness.png", out)
    assert "## Headline" in md and f"]({rel})" in md


@pytest.mark.slow
def test_a_studys_page_has_its_tables_tests_and_figures(tmp_path, capsys):
    from coevo.studies.manifest import Manifest
    from coevo.studies.study import load_study
    from coevo.studies.sweep import prepare_folder, write_provenance

    f = tmp_path / "s.toml"
    sets = "\n".join(f'"{k}" = {v}' for k, v in TINY_CO.items())
    f.write_text(f'study = "s"\nexperiments = ["{EXP / "hosts-parasites-mean.toml"}"]\n'
                 f'seeds = [1, 2]\n[set]\n{sets}\n[grid]\naggregate = ["mean", "min"]\n')
    study = load_study(f)
    folder = tmp_path / "study"
    prepare_folder(study, folder)
    for spec in study.runs():  # as a sweep's workers run them
        argv = ["run", spec.condition.experiment.path, "--out", str(folder / spec.run_id),
                "--seed", str(spec.seed)]
        assert main([*argv, *(x for s in spec.sets for x in ("--set", s))]) == 0
    m = Manifest(study, folder)
    for row in m.rows.values():
        row["status"] = "done"
    m.write()
    write_provenance(study, folder, "2026-01-01T00:00:00+00:00", None, 2)
    capsys.readouterr()
    assert main(["report", str(folder)]) == 0
    page = Page((folder / "report.html").read_text())
    runs = page.frame("runs")
    assert sorted(runs["condition"]) == ["aggregate=mean"] * 2 + ["aggregate=min"] * 2
    for rec in runs.to_dict("records"):
        run = folder / rec["condition"] / f"seed-{rec['seed']}"
        for k, v in end_measures(RunFolder(run), "coevolve").items():
            assert _close(rec[k], v), (run, k)
    summary = pd.read_csv(folder / "compare" / "critter_best_summary.csv")
    shown = page.frame("summary-critter_best")
    assert list(shown["condition"]) == list(summary["condition"])
    for col in ("median", "q1", "q3"):
        for a, b in zip(shown[col], summary[col], strict=True):
            assert _close(a, b)
    tests = pd.read_csv(folder / "compare" / "critter_best_tests.csv")
    shown = page.frame("tests-critter_best")
    assert len(shown) == len(tests) == 1
    assert _close(shown["p_holm"].iloc[0], tests["p_holm"].iloc[0])
    assert sorted(alt for alt, _ in page.images) == sorted(
        f"compare/{p.name}" for p in (folder / "compare").glob("*.png"))
    for alt, src in page.images:
        assert _png_of(src) == (folder / alt).read_bytes()
    assert {"curves.png", "end_measures.png"} <= {a.split("/")[1] for a, _ in page.images}
    manifest = page.frame("manifest")
    assert sorted(manifest["status"]) == ["done"] * 4
    assert dict(page.frame("provenance").values.tolist())["cluster"] == "local, 2 worker(s)"


def test_report_refuses_what_is_not_a_complete_run_or_a_study(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    for target in (tmp_path / "empty", tmp_path / "missing"):
        assert main(["report", str(target)]) == 2
        out, err = capsys.readouterr()
        assert not out and err.count("\n") == 1 and str(target) in err
