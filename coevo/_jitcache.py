"""Numba's disk cache, keyed on what each kernel is built from.

Numba's own rule keys a cached function on its file's folder and its file's content. Both are
wrong for this package: a copy of the same source in another folder (a clone, a sweep
worker's install, a CI checkout) compiles everything again, and an edit to a function that a
kernel calls *in another file* (``critters/compiled.py`` inlines the engine of
``engine/numba_engine.py``) leaves the old machine code in use, bit for bit, with nothing
failing. The first version of this module named one folder by a digest of every ``.py`` file
of the package: correct, but any edit anywhere (``cli.py`` included) recompiled every kernel.

So each kernel is cached under the digest of its *closure*: its module's source and the
source of every module of the package that it imports, transitively (import statements
anywhere in a module, relative ones included). An edit to a kernel's file, or to a
module it imports, changes the digest; an edit elsewhere does not; the folder's location
plays no part. The cache lives in ``$XDG_CACHE_HOME/coevo/numba`` (``~/.cache`` without
``XDG_CACHE_HOME``), or in ``NUMBA_CACHE_DIR`` when you set one, as
``<module>/<digest>/``. Several versions of a module keep their own folders, so two trees
compared in one benchmark do not evict each other.

The rule is installed into Numba (a locator class ahead of Numba's own) when ``coevo`` is
imported; nothing in ``os.environ`` changes. Files outside the package keep Numba's rules.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import logging
import os
import re
from pathlib import Path

from numba.core import caching

ROOT = Path(__file__).resolve().parent


def cache_base() -> Path:
    """The folder that holds every coevo kernel cache on this machine."""
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        return Path(user)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "coevo" / "numba"


def _module_name(root: Path, path: Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = [root.name, *rel.parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


_IMPORT = re.compile(rb"^[ \t]*import[ \t]+([^\n#;]+)", re.M)
_FROM = re.compile(rb"^[ \t]*from[ \t]+(\.*[\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n#;]+)", re.M)


def _imports(source: bytes, name: str, is_package: bool, modules) -> set[str]:
    """Every module name that ``source`` imports, relative imports resolved against ``name``.

    Read by pattern, not parsed (an ``ast`` walk of the package costs about a second at each
    start): a line in a docstring that looks like an import only adds a dependency, which
    costs a recompilation at worst, never a stale kernel."""
    out: set[str] = set()
    package = name if is_package else name.rpartition(".")[0]
    for m in _IMPORT.finditer(source):
        for part in m.group(1).decode().split(","):
            if part.split():
                out.add(part.split()[0])
    for m in _FROM.finditer(source):
        mod = m.group(1).decode()
        dots = len(mod) - len(mod.lstrip("."))
        if dots:
            base = package.split(".")
            base = base[:len(base) - (dots - 1)]
            mod = ".".join(base + ([mod[dots:]] if mod[dots:] else []))
        for part in m.group(2).decode().strip("()").replace("\\", " ").split(","):
            if part.split():
                # a name that is a module is that module; any other comes from ``mod``
                out.add(f"{mod}.{part.split()[0]}" if f"{mod}.{part.split()[0]}" in modules
                        else mod)
    return out


@functools.lru_cache(maxsize=8)
def _graph(root: Path) -> tuple[dict[str, Path], dict[str, frozenset[str]], dict[str, bytes]]:
    """The package's modules: their files, the package modules each imports, their bytes."""
    files: dict[str, Path] = {}
    for p in sorted(root.rglob("*.py")):
        files[_module_name(root, p)] = p
    deps: dict[str, frozenset[str]] = {}
    data: dict[str, bytes] = {}
    for name, p in files.items():
        data[name] = p.read_bytes()
        found = _imports(data[name], name, p.name == "__init__.py", files)
        # a package's __init__ runs first but gives a module only the names it imports from
        # it: ``from coevo.engine import CAUSES`` depends on coevo/engine/__init__.py, ``from
        # coevo import limits`` only on coevo/limits.py
        deps[name] = frozenset(m for m in found if m in files and m != name)
    return files, deps, data


def closure(root: Path, module: str) -> list[str]:
    """``module`` and every package module it imports, directly or not (sorted)."""
    _, deps, _ = _graph(root)
    seen = {module}
    todo = [module]
    while todo:
        for m in deps.get(todo.pop(), ()):
            if m not in seen:
                seen.add(m)
                todo.append(m)
    return sorted(seen)


@functools.cache
def kernel_digest(root: Path, module: str) -> str:
    """A digest of the names and bytes of ``module``'s closure: what its kernels are built
    from. Two copies of one source agree, wherever they lie."""
    files, _, data = _graph(root)
    h = hashlib.sha256()
    for m in closure(root, module):
        h.update(files[m].relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(data[m])
        h.update(b"\0")
    return h.hexdigest()[:16]


def locator_for(root: Path) -> type:
    """A Numba cache locator class for the functions defined in the package at ``root``."""
    root = Path(root).resolve()

    class KernelLocator(caching._CacheLocator):
        """Caches a function of the package under its module's closure digest."""

        package_root = root

        def __init__(self, py_func, py_file):
            path = Path(py_file).resolve()
            self._module = _module_name(root, path)
            self._digest = kernel_digest(root, self._module)
            self._lineno = py_func.__code__.co_firstlineno
            self._path = cache_base() / self._module / self._digest
            self._py_file = py_file  # Numba's warning for an uncachable result names it

        def get_cache_path(self) -> str:
            return str(self._path)

        def get_source_stamp(self) -> str:
            return self._digest

        def get_disambiguator(self) -> str:
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func, py_file):
            try:
                path = Path(py_file).resolve()
            except (OSError, TypeError):
                return None
            if not path.is_file() or not path.is_relative_to(root):
                return None
            self = cls(py_func, py_file)
            try:
                self.ensure_cache_path()
            except OSError:
                return None  # an unwritable cache: Numba's own locators try next
            return self

    return KernelLocator


def _impl_class():
    return getattr(caching, "CacheImpl", None) or caching._CacheImpl


def install(root: Path = ROOT) -> type | None:
    """Put the locator for the package at ``root`` ahead of Numba's own (once per root).

    The hooks are Numba's internals (``_CacheLocator``, ``CacheImpl._locator_classes``,
    stable from 0.59 to 0.68): a release without them leaves Numba's own rule in place, with
    a warning, rather than a package that does not import. Returns the locator class, or
    None then."""
    try:
        classes = _impl_class()._locator_classes
        root = Path(root).resolve()
        for cls in classes:
            if getattr(cls, "package_root", None) == root:
                return cls
        cls = locator_for(root)
    except AttributeError as e:
        logging.getLogger("coevo").warning(
            "this Numba has no cache-locator hooks that coevo knows (%s): kernels are cached "
            "by Numba's own rule, which misses edits to a kernel's callees in other files", e)
        return None
    classes.insert(0, cls)
    return cls


def cache_dir(module: str) -> Path:
    """The folder where this source's kernels of ``module`` (``coevo.engine.numba_engine``)
    are cached."""
    return cache_base() / module / kernel_digest(ROOT, module)


#: the modules that hold the heavy kernels (the engine's task runners, the fused births loop,
#: the records, the layouts' breeding, the described trials): a version whose cache lacks
#: any of them is cold
KEY_MODULES = ("coevo.engine.numba_engine", "coevo.critters.compiled",
               "coevo.coevolution.records", "coevo.layouts.compiled",
               "coevo.engine.described")


def uncompiled_modules() -> list[str]:
    """Those of :data:`KEY_MODULES` whose kernels this version has not cached on this machine
    (a fresh machine, an edit, an upgrade)."""
    return [m for m in KEY_MODULES if not any(cache_dir(m).glob("*.nbi"))]


#: kernels (``module:function``) that a background process may compile for this one, and
#: the lock file that whichever process compiles a kernel holds meanwhile (coevo.ahead)
_AHEAD: dict[str, Path] = {}


def expect_ahead(kernel: str, lock: Path) -> None:
    """Say that another process may compile ``kernel``, holding ``lock`` while it does."""
    _AHEAD[kernel] = Path(lock)
    hook_compile()


def ahead(kernel: str) -> bool:
    """Whether another process is said to compile ``kernel`` for this one."""
    return kernel in _AHEAD


@contextlib.contextmanager
def claim(kernel: str):
    """Hold ``kernel``'s lock while this process compiles it (or loads it from the cache).

    When the background process (:mod:`coevo.ahead`) is compiling it, this waits until it
    is in the cache, where this process then finds it; when that process has not reached
    it yet, the lock keeps it from starting it (it goes on to its next kernel); when it has
    died, its locks are free. At once for a kernel not said to be ahead. Each kernel is
    claimed once per process."""
    path = _AHEAD.pop(kernel, None)
    if path is None:
        yield
        return
    from filelock import FileLock

    lock: FileLock | None = FileLock(path)
    try:
        lock.acquire()
    except OSError:  # an unusable lock file: compile without it
        lock = None
    try:
        yield
    finally:
        if lock is not None:
            lock.release()


def wait_ahead(kernel: str) -> None:
    """Wait while the background process compiles ``kernel`` (:func:`claim`, released at
    once)."""
    with claim(kernel):
        pass


def hook_compile() -> None:
    """Make every Numba compilation in this process first :func:`claim` its function (once
    installed; a dictionary lookup while nothing is ahead). ``Dispatcher.compile`` is where
    a first call, or a kernel that calls another, looks in the disk cache before compiling:
    claiming there needs no change at any call site."""
    from numba.core.dispatcher import Dispatcher

    if getattr(Dispatcher.compile, "_coevo_waits", False):
        return
    plain = Dispatcher.compile

    def compile(self, sig):
        if _AHEAD:
            f = self.py_func
            with claim(f"{f.__module__}:{f.__qualname__}"):
                return plain(self, sig)
        return plain(self, sig)

    compile._coevo_waits = True
    Dispatcher.compile = compile
