"""Kernel source rules that keep a cold start short (coevo/lang/kernels.py's note).

Numba compiles a slice assignment (``a[i:j] = b``) with a shape-mismatch error path whose
message formatting costs most of a second of compiling per statement; the package's 33 of
them were a fifth of a cold start. The kernels copy with element loops instead. Allocations
pass their dtype by position (one spelling, one build: see keyword_dtypes)."""

from __future__ import annotations

import ast
from pathlib import Path

import coevo

ROOT = Path(coevo.__file__).resolve().parent


def _jitted(fn: ast.FunctionDef) -> bool:
    return any("jit" in ast.unparse(d) for d in fn.decorator_list)


def _kernel_nodes(source: str):
    """``(function, node)`` for every node inside each jitted function of ``source``."""
    for fn in ast.walk(ast.parse(source)):
        if isinstance(fn, ast.FunctionDef) and _jitted(fn):
            for node in ast.walk(fn):
                yield fn, node


def _in_package(rule) -> list[str]:
    """``file:line (function)`` of every finding of ``rule`` in the package, sorted."""
    return sorted({f"{p.relative_to(ROOT.parent)}:{line} ({fn})"
                   for p in sorted(ROOT.rglob("*.py")) for line, fn in rule(p.read_text())})


def slice_assignments(source: str) -> list[tuple[int, str]]:
    """``(line, function)`` of each assignment to a sliced subscript in a jitted function."""
    found = []
    for fn, node in _kernel_nodes(source):
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AugAssign):
            targets = [node.target]
        else:
            continue
        for t in targets:
            for tt in t.elts if isinstance(t, ast.Tuple) else [t]:
                if isinstance(tt, ast.Subscript):
                    idx = tt.slice
                    parts = idx.elts if isinstance(idx, ast.Tuple) else [idx]
                    if any(isinstance(q, ast.Slice) for q in parts):
                        found.append((node.lineno, fn.name))
    return found


def test_the_rule_finds_a_slice_assignment():
    src = "import numba as nb\n@nb.njit(cache=True)\ndef f(a, b):\n    a[1:3] = b\n" \
          "    a[0] = 1.0\n\ndef g(a, b):\n    a[:] = b\n"
    assert slice_assignments(src) == [(4, "f")]


def test_no_kernel_assigns_to_a_slice():
    found = _in_package(slice_assignments)
    assert not found, found


ALLOCATORS = ("empty", "zeros", "ones", "full")


def keyword_dtypes(source: str) -> list[tuple[int, str]]:
    """``(line, function)`` of each ``np.empty/zeros/ones/full(..., dtype=...)`` in a jitted
    function. Numba builds an allocator for each spelling of its arguments: ``np.empty(n,
    dtype=np.int64)`` and ``np.empty(n, np.int64)`` are two builds (most of a tenth of a
    second each, in every process), so the kernels pass the dtype by position."""
    return [(node.lineno, fn.name) for fn, node in _kernel_nodes(source)
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr in ALLOCATORS and ast.unparse(node.func.value) == "np"
            and any(k.arg == "dtype" for k in node.keywords)]


def test_the_rule_finds_a_keyword_dtype():
    src = "import numba as nb\n@nb.njit(cache=True)\ndef f(n):\n" \
          "    return np.empty(n, dtype=np.int64), np.zeros(n, np.int64)\n\n" \
          "def g(n):\n    return np.empty(n, dtype=np.int64)\n"
    assert keyword_dtypes(src) == [(4, "f")]


def test_no_kernel_allocates_with_a_keyword_dtype():
    found = _in_package(keyword_dtypes)
    assert not found, found
