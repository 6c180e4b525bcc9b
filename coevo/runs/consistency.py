"""Do runs that are combined agree on what produced them?

``coevo analyze`` re-simulates a run's champions with the code installed now, and
``coevo compare`` sets runs side by side as replicates of conditions: both are only sound
when the code that made the runs is the same (and, for ``analyze``, the code doing the
analysis), and when each run's ``config.toml`` is still the one it ran with. These checks
read the ``provenance`` object of ``run.json`` (:mod:`coevo.runs.provenance`) and return
warnings as text; the callers log them (a warning, not an error: old runs, written before
provenance was recorded, have none, and a researcher may mean to combine versions).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from coevo.runs.folder import RunFolder
from coevo.runs.provenance import checkout, config_digest

#: The provenance keys that say which code made a run.
CODE_KEYS = ("coevo", "commit", "dirty")


def read_provenance(run_dir: str | Path) -> dict | None:
    """The ``provenance`` object of a run's ``run.json`` (None: no run.json, a run not
    complete, or one written before provenance was recorded)."""
    try:
        data = json.loads(RunFolder(run_dir).run_json.read_text())
    except (OSError, ValueError):
        return None
    prov = data.get("provenance") if isinstance(data, dict) else None
    return prov if isinstance(prov, dict) else None


def code_label(prov: dict | None) -> str:
    """``coevo 0.1.0 at 1a2b3c4d (dirty)``, or ``unknown code`` without provenance."""
    if not prov:
        return "unknown code (no provenance in run.json)"
    label = f"coevo {prov.get('coevo')}"
    if prov.get("commit"):
        label += f" at {str(prov['commit'])[:10]}" + (" (dirty)" if prov.get("dirty") else "")
    return label


def current_code() -> dict:
    """The code running now, as the ``CODE_KEYS`` of a provenance object."""
    from coevo import __version__

    commit, dirty = checkout()
    return {"coevo": __version__, "commit": commit, "dirty": dirty}


def _code(prov: dict | None) -> tuple | None:
    return None if not prov else tuple(prov.get(k) for k in CODE_KEYS)


def stale_config(run_dir: str | Path, prov: dict | None = None) -> str | None:
    """A warning if the run's ``config.toml`` is no longer the file it ran with (its
    SHA-256 differs from the one ``run.json`` recorded), else None."""
    prov = read_provenance(run_dir) if prov is None else prov
    if not prov or not prov.get("config_sha256"):
        return None
    now = config_digest(RunFolder(run_dir).config)
    if now is not None and now != prov["config_sha256"]:
        return (f"{run_dir}: config.toml has changed since the run (its SHA-256 is not the "
                "one run.json recorded): the tables were made with another configuration")
    return None


def check_analysis(run_dir: str | Path) -> list[str]:
    """Warnings for ``coevo analyze``: the run's configuration changed since it ran, or
    the code analysing it (which re-simulates its champions) is not the code that made it."""
    prov = read_provenance(run_dir)
    out = [w for w in (stale_config(run_dir, prov),) if w]
    if prov is not None:
        now = current_code()
        made, here = _code(prov), _code(now)
        # a commit is compared only when both sides know theirs (an installed copy has none)
        if made[0] != here[0] or (made[1] and here[1] and made[1:] != here[1:]):
            out.append(f"{run_dir}: made by {code_label(prov)}, analysed by "
                       f"{code_label(now)}: re-simulated trials may differ from the run's")
    return out


def check_combined(runs: Iterable[str | Path]) -> list[str]:
    """Warnings for ``coevo compare``: runs made by different code (each version with its
    runs, the fewest first), and runs whose configuration changed since they ran."""
    runs = [Path(r) for r in runs]
    provs = {r: read_provenance(r) for r in runs}
    out = [w for r in runs if (w := stale_config(r, provs[r]))]
    groups: dict[tuple | None, list[Path]] = {}
    for r in runs:
        groups.setdefault(_code(provs[r]), []).append(r)
    if len(groups) > 1:
        parts = []
        for code, members in sorted(groups.items(), key=lambda kv: len(kv[1])):
            label = code_label(provs[members[0]]) if code else code_label(None)
            names = ", ".join(str(m) for m in members[:3])
            more = f" and {len(members) - 3} more" if len(members) > 3 else ""
            parts.append(f"{label}: {len(members)} run(s) ({names}{more})")
        out.append("the runs compared were made by different code; differences between "
                   "conditions may be the code's: " + "; ".join(parts))
    return out


def provenance_columns(run_dir: str | Path) -> dict:
    """What a table of runs (a sweep's manifest, ``compare``'s ``runs``) records of each
    run's provenance: code version, commit, dirty flag and configuration hash (empty
    values for a run without provenance)."""
    prov = read_provenance(run_dir) or {}
    dirty = prov.get("dirty")
    return {"coevo": str(prov.get("coevo") or ""), "commit": str(prov.get("commit") or ""),
            "dirty": "" if dirty is None else str(bool(dirty)).lower(),
            "config_sha256": str(prov.get("config_sha256") or "")}
