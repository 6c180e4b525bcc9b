"""The named experiments that ship with the package (``coevo/experiments/*.toml``).

They are package data, read through :mod:`importlib.resources`, so ``coevo run NAME`` works
from any install (editable or not, from any folder). A path to an existing file always wins
over a shipped name.
"""

from __future__ import annotations

from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

from coevo.runs.config import ConfigError, parse_toml, read_toml


def _folder() -> Traversable:
    return resources.files("coevo") / "experiments"


def shipped() -> dict[str, Traversable]:
    """Shipped experiment files by name (file stem), sorted."""
    found = {p.name[: -len(".toml")]: p for p in _folder().iterdir()
             if p.name.endswith(".toml")}
    return dict(sorted(found.items()))


def shipped_experiments() -> list[tuple[str, str]]:
    """``(name, description)`` of every shipped experiment."""
    out = []
    for name, p in shipped().items():
        data = parse_toml(p.read_bytes(), f"{name} (shipped)")
        out.append((name, str(data.get("description", ""))))
    return out


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except ValueError:  # an embedded NUL byte: no such file
        return False


def read_experiment(name_or_path: str | Path) -> tuple[dict, str]:
    """The configuration dict of an experiment file, or of a shipped experiment named
    ``name_or_path`` when no such file exists, and the name errors should give it."""
    s = str(name_or_path)
    path = Path(s)
    if _exists(path):
        return read_toml(path), s
    files = shipped()
    name = s[: -len(".toml")] if s.endswith(".toml") else s
    if "/" not in s and name in files:
        return parse_toml(files[name].read_bytes(), name), name
    hint = ""
    if path.stem in files:
        hint = f"; the shipped experiment of that name runs with `coevo run {path.stem}`"
    raise ConfigError(f"{s}: no such configuration file, nor a shipped experiment{hint} "
                      f"(shipped: {', '.join(files)}; `coevo experiments` describes them)")
