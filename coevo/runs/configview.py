"""``coevo config show`` and ``coevo config diff``: resolved configurations, as TOML and
key by key.

An experiment's file holds only what it changes from the defaults; what a run would use is
the resolved configuration, every key with its value, as a run writes it to its
``config.toml``. A target is an experiment (a TOML file or a shipped experiment's name,
with ``--set`` overrides) or a run folder (its ``config.toml``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from coevo.runs.config import ConfigError, dump_toml, to_dict
from coevo.runs.folder import RunFolder


def resolve(target: str | Path, sets: list[str] | None = None) -> dict:
    """The resolved configuration of ``target`` as a dict (``kind`` included)."""
    from coevo.runs.kinds import folder_run, load_experiment

    folder = RunFolder(target)
    if folder.path.is_dir():
        if sets:
            raise ConfigError(f"{target}: --set changes an experiment, not a run folder "
                              "(a run's configuration is what it ran with)")
        _, cfg = folder_run(folder)
    else:
        _, cfg = load_experiment(target, None, list(sets or []))
    return to_dict(cfg)


def show(target: str | Path, sets: list[str] | None = None) -> str:
    """The resolved configuration as TOML text (what a run writes to its config.toml)."""
    return dump_toml(resolve(target, sets))


def flatten(d: dict, prefix: str = "") -> dict[str, Any]:
    """``{"critters": {"pool_size": 60}}`` as ``{"critters.pool_size": 60}``; an array of
    tables by index (``cases[1].start``)."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, x in enumerate(v):
                out.update(flatten(x, f"{prefix}{k}[{i}]."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def diff(a: str | Path, b: str | Path) -> list[tuple[str, Any, Any]]:
    """``(key, value in a, value in b)`` for every resolved key whose values differ, in key
    order; a key only one side has (runs of different kinds) has ``None`` on the other."""
    fa, fb = flatten(resolve(a)), flatten(resolve(b))
    return [(k, fa.get(k), fb.get(k)) for k in sorted(fa.keys() | fb.keys())
            if k not in fa or k not in fb or fa[k] != fb[k]]


def format_diff(a: str, b: str, rows: list[tuple[str, Any, Any]]) -> list[str]:
    """The differences as lines ``key: A -> B`` (``(absent)`` for a missing key)."""
    if not rows:
        return [f"{a} and {b}: the same resolved configuration"]
    head = [f"--- {a}", f"+++ {b}"]
    return head + [f"{k}: {_text(x)} -> {_text(y)}" for k, x, y in rows]


def _text(v: Any) -> str:
    """A value as TOML writes it; ``(absent)`` for a key the other side lacks."""
    return "(absent)" if v is None else dump_toml({"v": v}).removeprefix("v = ").rstrip("\n")
