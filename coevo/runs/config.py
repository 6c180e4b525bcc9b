"""Configuration: TOML read with ``tomllib`` into frozen dataclasses, ``--set`` overrides.

Errors stop before any work and name the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

#: The kind of an experiment file without a ``kind`` key (the paper's runs).
DEFAULT_KIND = "evolve"


class ConfigError(ValueError):
    """A configuration that cannot be used; names the file and the key."""


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _convert(tp, value, where: str):
    """Check/convert one TOML value to the annotated type ``tp``."""
    origin = typing.get_origin(tp)
    select = getattr(tp, "config_select", None)
    if select is not None:  # a table whose class one of its keys chooses
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a table, got {type(value).__name__}")
        try:
            cls, rest, key = select(value)
        except ValueError as e:
            raise ConfigError(f"{where}: {e}") from None
        return tp(value[key], from_dict(cls, rest, where))
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a table, got {type(value).__name__}")
        return from_dict(tp, value, where)
    if origin in (types.UnionType, typing.Union):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        errors = []
        for a in args:
            if a is type(None):
                continue
            try:
                return _convert(a, value, where)
            except ConfigError as e:
                errors.append(str(e))
        raise ConfigError(errors[0] if errors else f"{where}: bad value {value!r}")
    if origin is dict:
        _, vt = typing.get_args(tp)
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a table, got {type(value).__name__}")
        return {k: _convert(vt, v, _join(where, k)) for k, v in value.items()}
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: expected a list, got {type(value).__name__} "
                              f"{value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{where}: expected {len(args)} values, got {len(value)}")
        return tuple(_convert(a, v, f"{where}[{i}]") for i, (a, v) in
                     enumerate(zip(args, value, strict=True)))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{where}: expected a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
        return value
    if tp is Any:
        return value
    raise ConfigError(f"{where}: unsupported type {_type_name(tp)}")


def _join(where: str, key: str) -> str:
    """Key path in messages: ``f.toml`` + ``c`` -> ``f.toml: c``; ``f.toml: a`` + ``c`` ->
    ``f.toml: a.c``."""
    return f"{where}.{key}" if ": " in where else f"{where}: {key}"


def from_dict(cls, data: dict, where: str):
    """Build the frozen dataclass ``cls`` from ``data``, refusing unknown keys and bad types.

    ``where`` prefixes every message (``file: key``); a dataclass's own ``__post_init__``
    checks are re-raised as ConfigError naming the table.
    """
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    kwargs = {}
    for key, value in data.items():
        if key not in names:
            raise ConfigError(f"{_join(where, key)}: unknown key; known keys here: "
                              f"{', '.join(sorted(names))}")
        kwargs[key] = _convert(hints[key], value, _join(where, key))
    try:
        return cls(**kwargs)
    except (ValueError, TypeError) as e:
        if isinstance(e, ConfigError):
            raise
        raise ConfigError(f"{where}: {e}") from None


def to_dict(obj) -> dict:
    """A dataclass as TOML-ready nested dicts (tuples become lists)."""
    def conv(v):
        table = getattr(v, "config_table", None)
        if table is not None:  # see config_select in _convert
            head, body = table()
            return {**head, **conv(body)}
        if dataclasses.is_dataclass(v):
            return {f.name: conv(getattr(v, f.name)) for f in dataclasses.fields(v)}
        if isinstance(v, dict):
            return {k: conv(x) for k, x in v.items()}
        if isinstance(v, tuple | list):
            return [conv(x) for x in v]
        return v
    return conv(obj)


def parse_override(text: str) -> tuple[list[str], Any]:
    """``key.sub=value`` -> (["key", "sub"], value); the value is read as TOML, else a string."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected key=value")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise ConfigError(f"--set {text!r}: empty key")
    try:
        doc = tomllib.loads(f"v = {raw}")
    except (tomllib.TOMLDecodeError, RecursionError):
        doc = None
    # not exactly one TOML value (``1\nx = 2`` is two): take the text as a string
    value = raw.strip() if doc is None or set(doc) != {"v"} else doc["v"]
    return key.split("."), value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    out = dict(data)
    for text in overrides:
        path, value = parse_override(text)
        node = out
        for part in path[:-1]:
            child = node.get(part)
            if child is None:
                child = {}
            elif not isinstance(child, dict):
                raise ConfigError(f"--set {text!r}: {part!r} is not a table")
            node[part] = child = dict(child)
            node = child
        node[path[-1]] = value
    return out


def parse_toml(data: bytes, where: str) -> dict:
    """TOML bytes as a dict; errors name ``where``."""
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise ConfigError(f"{where}: not UTF-8 text (byte {e.start}); save the configuration "
                          "as UTF-8") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{where}: not valid TOML ({e})") from None
    except RecursionError:
        raise ConfigError(f"{where}: not valid TOML (nested too deeply)") from None


def read_toml(path: str | Path) -> dict:
    path = Path(path)
    try:
        return parse_toml(path.read_bytes(), str(path))
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such configuration file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a directory, not a configuration file") from None


def dump_toml(data: dict) -> str:
    """Minimal TOML writer for the resolved configuration (tables, arrays of tables)."""
    lines: list[str] = []

    def scalar(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int | float):
            return repr(v)
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        if isinstance(v, list):
            return "[" + ", ".join(scalar(x) for x in v) + "]"
        if v is None:
            raise ConfigError("None cannot be written to TOML")
        raise ConfigError(f"cannot write {type(v).__name__} to TOML")

    def emit(table: dict, prefix: str) -> None:
        subs, arrays = [], []
        for k, v in table.items():
            if v is None or (isinstance(v, dict) and not v):  # an empty table: no key
                continue
            if isinstance(v, dict):
                subs.append((k, v))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                arrays.append((k, v))
            else:
                lines.append(f"{k} = {scalar(v)}")
        for k, v in subs:
            lines.append(f"\n[{prefix}{k}]")
            emit(v, f"{prefix}{k}.")
        for k, v in arrays:
            for item in v:
                lines.append(f"\n[[{prefix}{k}]]")
                emit(item, f"{prefix}{k}.")

    emit(data, "")
    return "\n".join(lines).lstrip("\n") + "\n"
