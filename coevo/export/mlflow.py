"""``coevo export mlflow RUN... [--tracking-uri URI]``: runs into an MLflow tracking store.

MLflow is an optional extra (``pip install 'coevo[mlflow]'``, the light ``mlflow-skinny``
client). Each complete run folder becomes one MLflow run:

* parameters: the resolved configuration, one per key (``critters.pool_size``; an array of
  tables by index, ``cases.0.course``), values as TOML writes them;
* metrics: every numeric column of the per-epoch table (a coevolution's ``epochs``, as
  ``critter.best``, ``layout.mean``, ... at step = epoch) or of a single pool's ``summary``
  (at step = individuals), identifiers (``*_id``) left out, and the end measures of
  ``coevo compare`` (``end.critter_best``);
* tags: the provenance of ``run.json`` (``coevo.version``, ``coevo.commit``, ``python``,
  ``package.numpy``, ``host``, ``command``, ...), the run's kind, seed and folder;
* artifacts: ``config.toml``, ``run.json``, the champions (``best.txt`` or ``champions/``)
  and the figures (drawn first if the folder has none);
* start and end times: the run's own (``provenance.started``/``finished``).

A study folder becomes one MLflow experiment named after the study, with one run per
condition and seed (named ``CONDITION/seed-N``, tagged with the condition and its grid
values). A run already exported to that experiment (the same folder, finished at the
same time) is not exported again.

MLflow 3 keeps its local file store (``file:...``: no server, no database) only on request;
a ``file:`` tracking URI sets ``MLFLOW_ALLOW_FILE_STORE=true`` for this process if it is
not set.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

from coevo.runs.config import ConfigError, dump_toml
from coevo.runs.folder import RunFolder

#: MLflow's longest parameter value; a longer one is cut, with a mark.
MAX_PARAM = 6000
_KEY_OK = re.compile(r"[^A-Za-z0-9_\-. /]")


@dataclass(frozen=True)
class Exported:
    """One run exported: its folder, MLflow experiment and run id, and whether it was
    already there (then nothing was written)."""

    folder: str
    experiment: str
    run_id: str
    existed: bool


def _mlflow():
    try:
        import mlflow  # noqa: F401
        from mlflow.tracking import MlflowClient
    except ImportError:
        raise ConfigError("coevo export mlflow needs MLflow: pip install 'coevo[mlflow]' "
                          "(or mlflow-skinny)") from None
    return MlflowClient


def default_tracking_uri() -> str:
    """``$MLFLOW_TRACKING_URI``, else the file store ``./mlruns``."""
    return os.environ.get("MLFLOW_TRACKING_URI") or Path("mlruns").absolute().as_uri()


def client(tracking_uri: str | None = None):
    """An ``MlflowClient`` on ``tracking_uri`` (a plain path is a file store)."""
    MlflowClient = _mlflow()  # noqa: N806 - a class
    uri = tracking_uri or default_tracking_uri()
    if "://" not in uri and not uri.startswith("file:"):
        uri = Path(uri).absolute().as_uri()
    if uri.startswith("file:"):
        os.environ.setdefault("MLFLOW_ALLOW_FILE_STORE", "true")
    return MlflowClient(tracking_uri=uri)


def _key(k: str) -> str:
    return _KEY_OK.sub("_", re.sub(r"\[(\d+)\]", r".\1", k))


def params(config: dict) -> dict[str, str]:
    """The resolved configuration as MLflow parameters."""
    from coevo.runs.configview import flatten

    out = {}
    for k, v in flatten(config).items():
        text = dump_toml({"v": v}).removeprefix("v = ").rstrip("\n")
        if text.startswith('"') and text.endswith('"'):
            text = text[1:-1]
        out[_key(k)] = text if len(text) <= MAX_PARAM else text[:MAX_PARAM - 3] + "..."
    return out


def metrics(folder: RunFolder, kind: str) -> list[tuple[str, float, int]]:
    """``(key, value, step)``: the per-epoch (per-summary) table's numeric columns."""
    from coevo.runs.tables import read_table

    out: list[tuple[str, float, int]] = []
    if kind == "coevolve":
        df = read_table(folder.path, "epochs")
        for rec in df.to_dict("records"):
            for c, v in rec.items():
                if c not in ("pool", "epoch") and not c.endswith("_id") and _number(v):
                    out.append((f"{rec['pool']}.{c}", float(v), int(rec["epoch"])))
    else:
        df = read_table(folder.path, "summary")
        for rec in df.to_dict("records"):
            for c, v in rec.items():
                if c != "individuals" and not c.endswith("_id") and _number(v):
                    out.append((c, float(v), int(rec["individuals"])))
    return out


def _number(v: Any) -> bool:
    import math

    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def tags(prov: dict | None) -> dict[str, str]:
    """The provenance as MLflow tags."""
    if not prov:
        return {"coevo.provenance": "none recorded"}
    out = {}
    names = {"coevo": "coevo.version", "commit": "coevo.commit", "dirty": "coevo.dirty"}
    for k, v in prov.items():
        if k == "packages" and isinstance(v, dict):
            out.update({f"package.{n}": str(ver) for n, ver in v.items()})
        elif k == "command" and isinstance(v, list):
            out["command"] = " ".join(v)
        else:
            out[names.get(k, k)] = "" if v is None else str(v)
    return out


def _ms(iso: str | None) -> int | None:
    try:
        return int(datetime.fromisoformat(iso).timestamp() * 1000) if iso else None
    except ValueError:
        return None


def _artifacts(folder: RunFolder) -> list[tuple[Path, str | None]]:
    from coevo.analysis import plot_run

    if not folder.figures.is_dir() or not any(folder.figures.glob("*.png")):
        plot_run(folder.path)
    items: list[tuple[Path, str | None]] = [(folder.config, None), (folder.run_json, None)]
    if folder.best.is_file():
        items.append((folder.best, "champions"))
    if folder.champions.is_dir():
        items += [(p, "champions") for p in sorted(folder.champions.iterdir()) if p.is_file()]
    items += [(p, "figures") for p in sorted(folder.figures.iterdir()) if p.is_file()]
    return items


def export_run(c, run_dir: str | Path, experiment: str | None = None, name: str | None = None,
               extra_tags: dict[str, str] | None = None) -> Exported:
    """One complete run folder into MLflow (``c``: a client) as one run of ``experiment``
    (default: the configuration's experiment name)."""
    from mlflow.entities import Metric, Param, RunTag

    from coevo.analysis.compare import end_measures
    from coevo.runs.config import to_dict
    from coevo.runs.consistency import read_provenance
    from coevo.runs.kinds import folder_run

    folder = RunFolder(run_dir)
    if not folder.is_run():
        raise ConfigError(f"{folder}: not a run folder (no config.toml) nor a study folder")
    if not folder.is_complete():
        raise ConfigError(f"{folder}: not a complete run; export it when it is done")
    kind, cfg = folder_run(folder)
    prov = read_provenance(folder.path) or {}
    exp_name = experiment or cfg.experiment
    exp = c.get_experiment_by_name(exp_name)
    exp_id = exp.experiment_id if exp is not None else c.create_experiment(exp_name)
    source = f"{folder.path.absolute()}|{prov.get('finished', '')}"
    found = c.search_runs([exp_id], filter_string=f"tags.`coevo.source` = '{_quote(source)}'")
    if found:
        return Exported(str(folder), exp_name, found[0].info.run_id, True)
    all_tags = {**tags(prov), "coevo.kind": kind.name, "coevo.seed": str(cfg.seed),
                "coevo.run_dir": str(folder.path.absolute()), "coevo.source": source,
                **(extra_tags or {})}
    run = c.create_run(exp_id, start_time=_ms(prov.get("started")),
                       run_name=name or f"{cfg.experiment}-seed{cfg.seed}")
    rid = run.info.run_id
    stamp = _ms(prov.get("finished")) or 0
    ps = [Param(k, v) for k, v in params(to_dict(cfg)).items()]
    ms = [Metric(k, v, stamp, s) for k, v, s in metrics(folder, kind.name)]
    ms += [Metric(f"end.{k}", float(v), stamp, 0)
           for k, v in end_measures(folder, kind.name).items() if _number(v)]
    ts = [RunTag(k, v) for k, v in all_tags.items()]
    for i in range(0, len(ps), 100):  # MLflow's limits of one batch
        c.log_batch(rid, params=ps[i:i + 100])
    for i in range(0, len(ts), 100):
        c.log_batch(rid, tags=ts[i:i + 100])
    for i in range(0, len(ms), 1000):
        c.log_batch(rid, metrics=ms[i:i + 1000])
    for path, where in _artifacts(folder):
        c.log_artifact(rid, str(path), where)
    c.set_terminated(rid, end_time=_ms(prov.get("finished")))
    return Exported(str(folder), exp_name, rid, False)


def _quote(s: str) -> str:
    return s.replace("\\", "\\\\").replace("'", "\\'")


def export(targets: list[str | Path], tracking_uri: str | None = None,
           experiment: str | None = None) -> list[Exported]:
    """Run folders and study folders into MLflow; every target checked before any is
    written."""
    from coevo.report import is_study

    plan: list[tuple[Path, str | None, str | None, dict]] = []
    for t in map(Path, targets):
        if not t.is_dir():
            raise ConfigError(f"{t}: no such run or study folder")
        if is_study(t):
            plan += _study_runs(t, experiment)
        else:
            f = RunFolder(t)
            if not f.is_run():
                raise ConfigError(f"{t}: neither a run folder (config.toml) nor a study "
                                  "folder (study/resolved.json)")
            if not f.is_complete():
                raise ConfigError(f"{t}: not a complete run; export it when it is done")
            plan.append((t, experiment, None, {}))
    c = client(tracking_uri)
    return [export_run(c, p, exp, name, extra) for p, exp, name, extra in plan]


def _study_runs(folder: Path, experiment: str | None) -> list:
    from coevo.studies.sweep import DEFINITION, RESOLVED, run_state

    definition = json.loads((folder / DEFINITION / RESOLVED).read_text())
    out = []
    for r in definition["runs"]:
        d = folder / r["run"]
        if run_state(d) != "complete":
            continue
        extra = {"coevo.study": definition["study"], "coevo.condition": r["condition"],
                 **{f"grid.{k}": json.dumps(v) for k, v in r["overrides"].items()}}
        out.append((d, experiment or definition["study"], r["run"], extra))
    if not out:
        raise ConfigError(f"{folder}: no run of the study is complete yet")
    return out
