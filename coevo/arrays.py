"""Arrays in the one form a kernel is compiled for.

Numba compiles a kernel again for every new tuple of argument types, and a read-only array
is another type than a writable one of the same dtype and shape (docs/workflow.md, "The
first minute": one signature per kernel). A caller whose array may come either way passes
it through :func:`readonly` (a view, no copy) where the runs pass read-only arrays, or as a
writable copy (``np.array``) where they pass writable ones.
"""

from __future__ import annotations

import numpy as np


def readonly(a: np.ndarray) -> np.ndarray:
    """``a`` itself when it is read-only, else a read-only view of it (no copy)."""
    if not a.flags.writeable:
        return a
    v = a.view()
    v.setflags(write=False)
    return v
