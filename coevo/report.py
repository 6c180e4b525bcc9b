"""``coevo report RUN_OR_STUDY``: one page that puts a run (or a study) together.

A run's page: its headline numbers (what ``run.json`` says and what ``coevo compare``
measures at its end), its champions as text, its figures (drawn first if the folder has
none), its held-out tables when ``coevo analyze`` has written them, its provenance and its
resolved configuration. A study's page (a folder ``coevo sweep`` wrote): the study file, the
sweep's provenance, the manifest, every run's end measures, and the comparison of its
conditions (``coevo compare``'s tables, tests and figures, written under the report's
folder in ``compare/``), with any warning about runs made by different code.

Both are written as ``report.md`` (figures linked) and ``report.html``, self-contained
(figures embedded as base64 PNG), from one list of sections, so the two say the same.
Every table of the page has an ``id``, for a reader (or a test) to find it.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from coevo.runs.config import ConfigError
from coevo.runs.folder import RunFolder

REPORT_MD = "report.md"
REPORT_HTML = "report.html"


@dataclass
class Table:
    id: str
    frame: pd.DataFrame
    caption: str = ""


@dataclass
class Figure:
    path: Path
    caption: str = ""


@dataclass
class Section:
    title: str
    blocks: list[Any] = field(default_factory=list)  # str (a paragraph), Pre, Table, Figure


@dataclass
class Pre:
    text: str


@dataclass
class Page:
    title: str
    sections: list[Section]


def cell(v: Any) -> str:
    """A table cell's text: floats to 6 significant digits, missing values empty."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


# -- what a run's page holds ------------------------------------------------------------------

def _headline(folder: RunFolder, kind: str, info: dict) -> pd.DataFrame:
    from coevo.analysis.compare import end_measures

    rows = [(k, info[k]) for k in ("experiment", "seed", "kind", "individuals", "epochs",
                                   "encounters", "critter_steps", "compute_seconds",
                                   "compile_seconds", "status") if k in info]
    if isinstance(info.get("births"), dict):
        rows += [(f"births ({pool})", n) for pool, n in info["births"].items()]
    try:
        rows += list(end_measures(folder, kind).items())
    except FileNotFoundError as e:  # a folder kept without its large tables
        rows.append(("end measures", f"not all available ({e})"))
        rows += _last_progress(folder, kind)
    return pd.DataFrame(rows, columns=["measure", "value"])


def _last_progress(folder: RunFolder, kind: str) -> list[tuple[str, Any]]:
    """The last row of the progress table (a coevolution's last epoch per pool, a single
    pool's last summary), when the end measures cannot all be had."""
    from coevo.runs.tables import read_table

    try:
        if kind == "coevolve":
            ep = read_table(folder.path, "epochs")
            last = ep[ep["epoch"] == ep["epoch"].max()]
            return [(f"{r['pool']}_{c}", float(r[c])) for r in last.to_dict("records")
                    for c in ("best", "median", "mean")]
        s = read_table(folder.path, "summary").sort_values("individuals").iloc[-1]
        return [(c, float(s[c])) for c in ("best_fitness", "mean_fitness")]
    except (FileNotFoundError, KeyError):
        return []


def _compact_json(text: str) -> str:
    """A course file's JSON with each segment and start on one line."""
    try:
        data = json.loads(text)
    except ValueError:
        return text
    lines = ["{"]
    items = list(data.items())
    for i, (k, v) in enumerate(items):
        comma = "," if i < len(items) - 1 else ""
        if isinstance(v, list) and v and all(isinstance(x, list) for x in v):
            rows = [f"  {json.dumps(x)}" for x in v]
            lines += [f" {json.dumps(k)}: ["] + [r + "," for r in rows[:-1]] + [rows[-1],
                                                                                f" ]{comma}"]
        else:
            lines.append(f" {json.dumps(k)}: {json.dumps(v)}{comma}")
    return "\n".join([*lines, "}"])


def _provenance_table(prov: dict | None) -> pd.DataFrame:
    if not prov:
        return pd.DataFrame({"key": ["(none)"], "value": ["no provenance recorded"]})
    rows = []
    for k, v in prov.items():
        if k == "packages" and isinstance(v, dict):
            rows += [(f"package {name}", ver) for name, ver in v.items()]
        elif k == "command" and isinstance(v, list):
            rows.append((k, " ".join(v)))
        else:
            rows.append((k, v))
    return pd.DataFrame(rows, columns=["key", "value"])


def _champions(folder: RunFolder, kind: str) -> list[Any]:
    from coevo.analysis.analyze import final_champion

    blocks: list[Any] = []
    name, prog = final_champion(folder)
    blocks += [f"Final champion critter ({name}), {len(prog)} nodes:", Pre(prog.text)]
    if kind == "coevolve":
        layouts = list(folder.champion_files("layout").values())
        if layouts:
            last = layouts[-1]
            blocks += [f"Final champion layout ({last.stem}, a course file):",
                       Pre(_compact_json(last.read_text(encoding="utf-8")))]
    return blocks


def _figures(paths: list[Path], where: str) -> list[Figure]:
    return [Figure(p, f"{where}/{p.name}") for p in sorted(paths) if p.suffix == ".png"]


def run_page(run_dir: str | Path) -> Page:
    """The sections of a run's report (its figures drawn first if it has none)."""
    from coevo.analysis import plot_run
    from coevo.runs.consistency import check_analysis, read_provenance
    from coevo.runs.kinds import folder_run

    folder = RunFolder(run_dir)
    kind, cfg = folder_run(folder)
    if not folder.is_complete():
        raise ConfigError(f"{folder}: not a complete run (no complete run.json); report on "
                          f"it when it is done, or `coevo resume {folder}`")
    info = json.loads(folder.run_json.read_text())
    if not folder.figures.is_dir() or not list(folder.figures.glob("*.png")):
        plot_run(folder.path)
    sections = [Section("Headline", [
        f"{kind.name} run of {cfg.experiment}, seed {cfg.seed}"
        + (f": {cfg.description}" if getattr(cfg, "description", "") else ""),
        Table("headline", _headline(folder, kind.name, info))])]
    warnings = check_analysis(folder.path)
    if warnings:
        sections.append(Section("Warnings", list(warnings)))
    sections.append(Section("Champions", _champions(folder, kind.name)))
    sections.append(Section("Figures", _figures(list(folder.figures.glob("*.png")),
                                                "figures")))
    heldout = folder.analysis / "heldout.csv"
    if heldout.is_file():
        sections.append(Section("Held-out suite", [
            "The final champion on the held-out suite (`coevo analyze`):",
            Table("heldout", pd.read_csv(heldout)),
            *_figures(list(folder.analysis.glob("*.png")), "analysis")]))
    sections.append(Section("Provenance", [Table("provenance", _provenance_table(
        read_provenance(folder.path)))]))
    sections.append(Section("Configuration", ["The resolved configuration (config.toml):",
                                              Pre(folder.config.read_text().strip())]))
    return Page(f"Run {folder.path.name}: {cfg.experiment}, seed {cfg.seed}", sections)


# -- what a study's page holds ----------------------------------------------------------------

def is_study(path: str | Path) -> bool:
    from coevo.studies.sweep import DEFINITION, RESOLVED

    return (Path(path) / DEFINITION / RESOLVED).is_file()


def study_page(folder: str | Path, out: Path, seed: int = 0) -> Page:
    """The sections of a study's report; ``coevo compare``'s outputs go to ``out/compare``."""
    from coevo.analysis.compare import compare_runs, conditions, end_measures
    from coevo.runs.consistency import check_combined
    from coevo.studies.manifest import read_manifest
    from coevo.studies.sweep import DEFINITION, PROVENANCE, run_state

    folder = Path(folder)
    definition = json.loads((folder / DEFINITION / "resolved.json").read_text())
    complete = [folder / r["run"] for r in definition["runs"]
                if run_state(folder / r["run"]) == "complete"]
    if not complete:
        raise ConfigError(f"{folder}: no run of the study is complete yet; `coevo sweep` it")
    sections = [Section("Study", [
        f"Study {definition['study']}: {len(definition['runs'])} runs, "
        f"{len(complete)} complete." + (f" {definition['description']}"
                                        if definition.get("description") else "")])]
    try:
        manifest = read_manifest(folder)
        keep = [c for c in ("run", "condition", "seed", "status", "attempts", "wall_seconds",
                            "coevo", "commit", "error") if c in manifest.columns]
        sections[0].blocks.append(Table("manifest", manifest[keep], "the sweep's manifest"))
    except (OSError, ValueError):
        pass
    warnings = check_combined(complete)
    if warnings:
        sections.append(Section("Warnings", list(warnings)))
    runs = [RunFolder(p) for p in complete]
    cond = conditions(runs)
    rows = [{"condition": c["condition"], "seed": c["seed"], **end_measures(r, c["kind"])}
            for r, (_, c) in zip(runs, cond.iterrows(), strict=True)]
    ends = pd.DataFrame(rows)
    sections.append(Section("Runs", ["Each complete run's end measures:",
                                     Table("runs", ends)]))
    kinds = sorted(set(cond["kind"]))  # a study's arms may be of different kinds
    tables: list[Any] = []
    figures: list[Figure] = []
    for kind in kinds:
        sub = "compare" if len(kinds) == 1 else f"compare/{kind}"
        compare_out = out / sub
        members = [str(p) for p, k in zip(complete, cond["kind"], strict=True) if k == kind]
        compare_runs(members, compare_out, seed=seed)
        suffix = "" if len(kinds) == 1 else f"-{kind}"
        for m in [c for c in ends.columns if c not in ("condition", "seed")]:
            s = compare_out / f"{m}_summary.csv"
            if s.is_file():
                tables.append(Table(f"summary-{m}{suffix}", pd.read_csv(s), f"{m}: "
                                    "medians, IQR, bootstrap 95 % intervals"))
            t = compare_out / f"{m}_tests.csv"
            if t.is_file():
                tables.append(Table(f"tests-{m}{suffix}", pd.read_csv(t), f"{m}: "
                                    "Mann-Whitney U, Holm-corrected, A12"))
        figures += _figures(list(compare_out.glob("*.png")), sub)
    if not any(isinstance(tb, Table) and tb.id.startswith("tests-") for tb in tables):
        tables.append("No tests: they need two conditions with at least two runs each.")
    sections.append(Section("Conditions compared", tables))
    sections.append(Section("Figures", figures))
    prov = folder / DEFINITION / PROVENANCE
    sections.append(Section("Provenance", [
        "What drove the sweep (each run's own is in its run.json):",
        Table("provenance", _provenance_table(json.loads(prov.read_text())
                                              if prov.is_file() else None))]))
    study_toml = folder / DEFINITION / "study.toml"
    if study_toml.is_file():
        sections.append(Section("Study file", [Pre(study_toml.read_text().strip())]))
    return Page(f"Study {definition['study']}", sections)


# -- rendering --------------------------------------------------------------------------------

def to_markdown(page: Page, out: Path) -> str:
    """The page as Markdown, figures linked relative to ``out``."""
    from coevo.analysis.stats import to_markdown as md_table

    lines = [f"# {page.title}", ""]
    for s in page.sections:
        lines += [f"## {s.title}", ""]
        for b in s.blocks:
            if isinstance(b, str):
                lines += [b, ""]
            elif isinstance(b, Pre):
                lines += ["```", b.text, "```", ""]
            elif isinstance(b, Table):
                if b.caption:
                    lines += [f"*{b.caption}*", ""]
                frame = b.frame.astype(object).map(cell)
                lines += [md_table(frame).rstrip(), ""]
            elif isinstance(b, Figure):
                rel = os.path.relpath(b.path, out)
                lines += [f"![{b.caption}]({rel})", ""]
    return "\n".join(lines).rstrip() + "\n"


_CSS = """body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1.5em}td,th{border:1px solid #ccc;padding:2px 6px}
td.n{text-align:right;font-variant-numeric:tabular-nums}caption{text-align:left;font-style:italic}
pre{background:#f6f6f6;padding:.5em;overflow-x:auto;white-space:pre-wrap}
figure{margin:1em 0}img{max-width:100%}figcaption{font-size:.9em;color:#555}"""


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def to_html(page: Page) -> str:
    """The page as one HTML document, figures embedded (``data:image/png;base64``)."""
    e = html.escape
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             f"<title>{e(page.title)}</title><style>{_CSS}</style></head><body>",
             f"<h1>{e(page.title)}</h1>"]
    for s in page.sections:
        parts.append(f"<h2>{e(s.title)}</h2>")
        for b in s.blocks:
            if isinstance(b, str):
                parts.append(f"<p>{e(b)}</p>")
            elif isinstance(b, Pre):
                parts.append(f"<pre>{e(b.text)}</pre>")
            elif isinstance(b, Table):
                rows = [f'<table id="{e(b.id)}">']
                if b.caption:
                    rows.append(f"<caption>{e(b.caption)}</caption>")
                rows.append("<thead><tr>" + "".join(f"<th>{e(str(c))}</th>"
                                                    for c in b.frame.columns)
                            + "</tr></thead><tbody>")
                for rec in b.frame.itertuples(index=False):
                    tds = []
                    for v in rec:
                        t = cell(v)
                        cls = ' class="n"' if _numeric(t) else ""
                        tds.append(f"<td{cls}>{e(t)}</td>")
                    rows.append("<tr>" + "".join(tds) + "</tr>")
                rows.append("</tbody></table>")
                parts.append("".join(rows))
            elif isinstance(b, Figure):
                data = base64.b64encode(b.path.read_bytes()).decode("ascii")
                parts.append(f'<figure><img alt="{e(b.caption)}" '
                             f'src="data:image/png;base64,{data}">'
                             f"<figcaption>{e(b.caption)}</figcaption></figure>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def write_report(target: str | Path, out: str | Path | None = None,
                 seed: int = 0) -> list[Path]:
    """``report.md`` and ``report.html`` of a run folder or a study folder, into ``out``
    (default: that folder); returns the two paths. ``seed``: the comparison's bootstrap."""
    from coevo.runs.io import write_text

    target = Path(target)
    if not target.is_dir():
        raise ConfigError(f"{target}: no such run or study folder")
    out = target if out is None else Path(out)
    if is_study(target):
        page = study_page(target, out, seed)
    else:
        if not RunFolder(target).is_run():
            raise ConfigError(f"{target}: neither a run folder (config.toml) nor a study "
                              "folder (study/resolved.json)")
        page = run_page(target)
    out.mkdir(parents=True, exist_ok=True)
    md, page_html = out / REPORT_MD, out / REPORT_HTML
    write_text(md, to_markdown(page, out))
    write_text(page_html, to_html(page))
    return [md, page_html]
