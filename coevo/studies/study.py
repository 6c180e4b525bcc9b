"""The study file: base experiments, overrides for every run, a grid of conditions, seeds.

Read with ``tomllib`` into frozen dataclasses. Every error is one line naming the file and
the key (``studies/x.toml: grid.aggregate: ...``), as the experiment files' errors do, so a
typo stops the sweep before any run starts.
"""

from __future__ import annotations

import hashlib
import itertools
import math
import re
import tomllib
import urllib.parse
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from coevo.runs.config import ConfigError

#: The keys a study file may hold.
STUDY_KEYS = ("study", "description", "experiments", "seeds", "retries", "set", "grid",
              "conditions", "confirms")
#: Keys the study sets itself (``seed`` comes from ``seeds``), refused in ``[set]``/``[grid]``.
RESERVED_KEYS = ("seed",)
#: Longest condition name accepted: it is a folder name, with room for the study path.
MAX_CONDITION_NAME = 200

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_KEY_PART = re.compile(r"^[A-Za-z0-9_-]+$")


@dataclass(frozen=True)
class Experiment:
    """A base experiment file: the path as written (relative to the working folder), its
    stem (the condition axis value when there are several) and its content's SHA-256."""

    path: str
    stem: str
    sha256: str


@dataclass(frozen=True)
class Condition:
    """One point of the grid (times the experiment when there are several)."""

    name: str
    experiment: Experiment
    overrides: tuple[tuple[str, Any], ...]  # the grid point, in grid order


@dataclass(frozen=True)
class RunSpec:
    """One run: a condition and a seed, and the exact ``--set`` strings it is run with."""

    condition: Condition
    seed: int
    sets: tuple[str, ...]

    @property
    def run_id(self) -> str:
        """``<condition>/seed-<n>``: the run folder relative to the study folder."""
        return f"{self.condition.name}/seed-{self.seed}"


@dataclass(frozen=True)
class Study:
    """A parsed study file."""

    path: str
    name: str
    description: str
    experiments: tuple[Experiment, ...]
    seeds: tuple[int, ...]
    set: tuple[tuple[str, Any], ...]
    grid: tuple[tuple[str, tuple[Any, ...]], ...]
    retries: int = 1
    named: tuple[tuple[str, tuple[tuple[str, Any], ...]], ...] = ()
    #: The screening study file this one confirms (as written), or "" (docs/benchmark.md:
    #: a confirmation runs on seeds its screening did not use).
    confirms: str = ""
    #: ``(condition, experiment stem)`` of the named conditions bound to one experiment
    #: (``base = "..."`` in ``[conditions.NAME]``): arms of a study that differ in kind.
    bases: tuple[tuple[str, str], ...] = ()

    @property
    def grid_keys(self) -> tuple[str, ...]:
        return tuple(k for k, _ in self.grid)

    def conditions(self) -> list[Condition]:
        """The product of the experiments, the named conditions (``[conditions.NAME]``, if
        any) and the grid axes, in file order."""
        keys = self.grid_keys
        bound = dict(self.bases)
        free = tuple((n, ov) for n, ov in self.named if n not in bound)
        named = free or (("", ()),)
        out = []
        for exp in self.experiments:
            mine = tuple((n, ov) for n, ov in self.named if bound.get(n) == exp.stem)
            if mine:  # conditions bound to this experiment (``base``), named alone
                for cname, fixed in mine:
                    for point in itertools.product(*(values for _, values in self.grid)):
                        overrides = tuple(fixed) + tuple(zip(keys, point, strict=True))
                        parts = [cname] + [f"{k}={_name_value(v)}" for k, v in
                                           zip(keys, point, strict=True)]
                        out.append(Condition(",".join(parts), exp, overrides))
                continue
            if bound and not free:  # every condition is another experiment's
                continue
            for cname, fixed in named:
                for point in itertools.product(*(values for _, values in self.grid)):
                    overrides = tuple(fixed) + tuple(zip(keys, point, strict=True))
                    parts = [f"experiment={exp.stem}"] if len(self.experiments) > 1 else []
                    parts += [cname] if cname else []
                    parts += [f"{k}={_name_value(v)}" for k, v in zip(keys, point,
                                                                       strict=True)]
                    out.append(Condition(",".join(parts) or "base", exp, overrides))
        return out

    def runs(self) -> list[RunSpec]:
        """Every run, condition-major (the manifest's order)."""
        common = tuple(f"{k}={toml_value(v)}" for k, v in self.set)
        return [RunSpec(c, seed, common + tuple(f"{k}={toml_value(v)}" for k, v in c.overrides))
                for c in self.conditions() for seed in self.seeds]


def toml_value(value: Any) -> str:
    """``value`` as TOML text, for ``--set key=<text>`` (which parses it back as TOML)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_toml_string(k)} = {toml_value(v)}"
                               for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {type(value).__name__} as a --set value")


def _toml_string(s: str) -> str:
    out = []
    for ch in s:
        if ch in ('"', "\\"):
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _name_value(v: Any) -> str:
    """A grid value as it appears in a condition name: plain for strings and numbers,
    percent-encoded where a character is unsafe in a folder name or ambiguous (``,`` ``=``)."""
    text = v if isinstance(v, str) else toml_value(v)
    return urllib.parse.quote(text, safe="._-+")


def _check_value(value: Any, where: str) -> None:
    """Only what a configuration can hold: TOML dates and times are refused."""
    if isinstance(value, dict):
        for k, v in value.items():
            _check_value(v, f"{where}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_value(v, f"{where}[{i}]")
    elif not isinstance(value, bool | int | float | str):
        raise ConfigError(f"{where}: a {type(value).__name__} cannot be a configuration value")


def _flatten(table: dict, where: str, prefix: str = "") -> list[tuple[str, Any]]:
    """``{"critters": {"pool_size": 60}}`` and ``{"critters.pool_size": 60}`` both give
    ``[("critters.pool_size", 60)]``: a study may write keys either way."""
    out: list[tuple[str, Any]] = []
    for k, v in table.items():
        key = f"{prefix}{k}"
        if not all(_KEY_PART.match(part) for part in key.split(".")):
            raise ConfigError(f"{where}.{key}: not a configuration key (letters, digits, _ "
                              "and - between dots)")
        if isinstance(v, dict):
            out += _flatten(v, where, f"{key}.")
        else:
            out.append((key, v))
    return out


def _keyed(table: Any, name: str, where: str) -> list[tuple[str, Any]]:
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: {name}: expected a table, got {type(table).__name__}")
    items = _flatten(table, f"{where}: {name}")
    seen: set[str] = set()
    for key, _ in items:
        if key in seen:
            raise ConfigError(f"{where}: {name}.{key}: given twice")
        if key in RESERVED_KEYS:
            raise ConfigError(f"{where}: {name}.{key}: the seed comes from `seeds`, not "
                              f"[{name}]")
        seen.add(key)
    return items


def _experiment(path: Any, i: int, where: str) -> Experiment:
    key = f"{where}: experiments[{i}]"
    if not isinstance(path, str) or not path:
        raise ConfigError(f"{key}: expected a path to an experiment TOML or a shipped "
                          f"experiment's name, got {path!r}")
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        from coevo.runs.experiments import shipped

        files = shipped()
        if "/" in path or path.removesuffix(".toml") not in files:
            raise ConfigError(f"{key}: no such experiment file {path!r}, nor a shipped "
                              f"experiment (shipped: {', '.join(files)})") from None
        data = files[path.removesuffix(".toml")].read_bytes()
        p = Path(f"{path.removesuffix('.toml')}.toml")
    except IsADirectoryError:
        raise ConfigError(f"{key}: {path!r} is a directory, not an experiment file") from None
    try:
        tomllib.loads(data.decode())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ConfigError(f"{key}: {path} is not valid TOML ({e})") from None
    if not _NAME.match(p.stem):
        raise ConfigError(f"{key}: file name {p.name!r} cannot name a condition")
    return Experiment(path, p.stem, hashlib.sha256(data).hexdigest())


def experiment_bytes(e: Experiment) -> bytes:
    """The base experiment's file content: the file at its path, else the shipped one."""
    p = Path(e.path)
    if p.is_file():
        return p.read_bytes()
    from coevo.runs.experiments import shipped

    return shipped()[e.stem].read_bytes()


def _seeds(value: Any, where: str) -> tuple[int, ...]:
    key = f"{where}: seeds"
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise ConfigError(f"{key}: a count must be at least 1, got {value}")
        return tuple(range(1, value + 1))
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{key}: expected a count (seeds 1..N) or a non-empty list of "
                          f"integers, got {value!r}")
    for i, s in enumerate(value):
        if isinstance(s, bool) or not isinstance(s, int) or s < 0:
            raise ConfigError(f"{key}[{i}]: expected a non-negative integer, got {s!r}")
    if len(set(value)) != len(value):
        dup = next(s for s in value if value.count(s) > 1)
        raise ConfigError(f"{key}: seed {dup} is listed twice")
    return tuple(value)


def _screening(value: Any, path: Path, where: str, seen: frozenset[str]) -> Study:
    """The screening study a confirmation names (``confirms``: a study file, relative to
    the working folder or else to the confirming file's folder)."""
    key = f"{where}: confirms"
    if not isinstance(value, str) or not value:
        raise ConfigError(f"{key}: expected the path of the screening study file, got "
                          f"{value!r}")
    p = Path(value)
    if not p.is_file() and (path.parent / p).is_file():
        p = path.parent / p
    if not p.is_file():
        raise ConfigError(f"{key}: no such study file {value!r}")
    if str(p.resolve()) in seen:
        raise ConfigError(f"{key}: {value!r} confirms, in the end, this very study")
    return load_study(p, _seen=seen)


def load_study(path: str | Path, *, _seen: frozenset[str] = frozenset()) -> Study:
    """Read and check a study file; raise :class:`ConfigError` naming the file and key.
    A study that ``confirms`` a screening study may not reuse any of its seeds."""
    where = str(path)
    try:
        with Path(path).open("rb") as f:
            data = tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{where}: no such study file") from None
    except IsADirectoryError:
        raise ConfigError(f"{where}: is a directory, not a study file") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{where}: not valid TOML ({e})") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{where}: not UTF-8 text (byte {e.start}); save the study file "
                          "as UTF-8") from None

    for key in data:
        if key not in STUDY_KEYS:
            raise ConfigError(f"{where}: {key}: unknown key; known keys here: "
                              f"{', '.join(sorted(STUDY_KEYS))}")
    for key in ("study", "experiments", "seeds"):
        if key not in data:
            raise ConfigError(f"{where}: {key}: missing (a study needs study, experiments "
                              "and seeds)")
    name = data["study"]
    if not isinstance(name, str) or not _NAME.match(name):
        raise ConfigError(f"{where}: study: expected a name of letters, digits, . _ and - "
                          f"(it names the study folder), got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"{where}: description: expected a string, got {description!r}")
    exps = data["experiments"]
    if isinstance(exps, str):
        exps = [exps]
    if not isinstance(exps, list) or not exps:
        raise ConfigError(f"{where}: experiments: expected a non-empty list of experiment "
                          f"paths, got {exps!r}")
    experiments = tuple(_experiment(p, i, where) for i, p in enumerate(exps))
    stems = [e.stem for e in experiments]
    for i, s in enumerate(stems):
        if stems.index(s) != i:
            raise ConfigError(f"{where}: experiments[{i}]: another experiment is also named "
                              f"{s!r} (file names name the conditions)")
    retries = data.get("retries", 1)
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ConfigError(f"{where}: retries: expected a non-negative integer, got "
                          f"{retries!r}")

    sets = _keyed(data.get("set", {}), "set", where)
    for key, value in sets:
        _check_value(value, f"{where}: set.{key}")
    axes = _keyed(data.get("grid", {}), "grid", where)
    grid = []
    set_keys = {k for k, _ in sets}
    for key, values in axes:
        k = f"{where}: grid.{key}"
        if not isinstance(values, list):
            raise ConfigError(f"{k}: an axis is a list of values, got {values!r}")
        if not values:
            raise ConfigError(f"{k}: empty axis (give at least one value)")
        if key in set_keys:
            raise ConfigError(f"{k}: also in [set]; give a key in one of them")
        texts: list[str] = []
        for i, v in enumerate(values):
            _check_value(v, f"{k}[{i}]")
            texts.append(toml_value(v))
            if texts.index(texts[-1]) != i:
                raise ConfigError(f"{k}[{i}]: value {v!r} is listed twice")
        grid.append((key, tuple(values)))

    named = []
    bases: list[tuple[str, str]] = []
    table = data.get("conditions", {})
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: conditions: expected tables [conditions.NAME] of "
                          f"overrides, got {table!r}")
    grid_keys = {k for k, _ in grid}
    for cname, body in table.items():
        k = f"{where}: conditions.{cname}"
        if not _NAME.match(cname) or "=" in cname:
            raise ConfigError(f"{k}: a condition's name is letters, digits, . _ and -")
        if not isinstance(body, dict):
            raise ConfigError(f"{k}: expected a table of overrides, got {body!r}")
        body = dict(body)
        if "base" in body:
            base = body.pop("base")
            if not isinstance(base, str) or base.removesuffix(".toml") not in stems:
                raise ConfigError(f"{k}.base: expected the name of one of the study's "
                                  f"experiments ({', '.join(stems)}), got {base!r}")
            bases.append((cname, base.removesuffix(".toml")))
        overrides = _keyed(body, f"conditions.{cname}", where)
        for key, value in overrides:
            _check_value(value, f"{k}.{key}")
            if key in set_keys or key in grid_keys:
                raise ConfigError(f"{k}.{key}: also in [set] or [grid]; give a key in one")
        named.append((cname, tuple(overrides)))
    seeds = _seeds(data["seeds"], where)
    confirms = ""
    if "confirms" in data:
        confirms = data["confirms"]
        seen = _seen | {str(Path(path).resolve())}
        screening = _screening(confirms, Path(path), where, seen)
        reused = sorted(set(seeds) & set(screening.seeds))
        if reused:
            raise ConfigError(f"{where}: seeds: seed {reused[0]} is also a seed of the "
                              f"screening study {confirms} that this study confirms (a "
                              f"confirmation runs on new seeds; {len(reused)} reused)")
    study = Study(where, name, description, experiments, seeds,
                  tuple(sets), tuple(grid), retries, tuple(named), confirms, tuple(bases))
    names = [c.name for c in study.conditions()]
    for n in names:
        if len(n) > MAX_CONDITION_NAME:
            raise ConfigError(f"{where}: grid: condition name {n[:60]!r}... is longer than "
                              f"{MAX_CONDITION_NAME} characters (it names a folder)")
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise ConfigError(f"{where}: grid: two conditions share the name {dup!r}")
    return study


def check_runs(study: Study) -> None:
    """Load every condition's configuration as its runs will be loaded (base experiment,
    ``[set]``, the condition's overrides, a seed), so that a bad value or an unknown key is
    refused before any worker starts, naming the study file, the key and the condition
    (the experiment's own error would name a copy inside the study folder)."""
    from coevo.runs.kinds import load_experiment

    origin = {k: f"set.{k}" for k, _ in study.set}
    origin.update({k: f"grid.{k}" for k, _ in study.grid})
    seen: set[str] = set()
    for spec in study.runs():
        cond = spec.condition
        if cond.name in seen:
            continue
        seen.add(cond.name)
        try:
            load_experiment(cond.experiment.path, spec.seed, list(spec.sets))
        except ConfigError as e:
            text = str(e).removeprefix(f"{cond.experiment.path}: ")
            keys = dict(origin)
            for n, ov in study.named:
                if n in cond.name.split(",") and all(kv in cond.overrides for kv in ov):
                    keys.update({k: f"conditions.{n}.{k}" for k, _ in ov})
            key = next((src for k, src in sorted(keys.items(), key=lambda kv: -len(kv[0]))
                        if _names_key(text, k)), None)
            head = f"{key}: " if key else ""
            raise ConfigError(f"{study.path}: {head}condition {cond.name} (experiment "
                              f"{cond.experiment.path}): {text}") from None


def _names_key(text: str, key: str) -> bool:
    """Whether an experiment's error ``text`` is about ``key`` (``a.b.c``), which it may
    write ``a.b.c:``, ``a: b.c ...`` or ``a.b: c ...``, or quote."""
    parts = key.split(".")
    forms = [".".join(parts[:i]) + ": " + ".".join(parts[i:]) for i in range(1, len(parts))]
    return (re.search(rf"(^|[\s'\"]){re.escape(key)}(:|'|\"|\s|=)", text) is not None
            or any(re.search(rf"(^|\s){re.escape(f)}(\W|$)", text) for f in forms))
