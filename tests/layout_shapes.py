"""Test layouts shared by the layout tests."""

from __future__ import annotations

import math


def box_around(cx, cy, a, b, gap=None):
    """A closed rectangle of half-sides ``a`` x ``b`` about (cx, cy) as 4 segments; ``gap``
    (side index, width) cuts an opening in the middle of one side."""
    x0, x1, y0, y1 = cx - a, cx + a, cy - b, cy + b
    sides = [[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]]
    if gap is None:
        return sides
    i, w = gap
    sx, sy, ex, ey = sides.pop(i)
    L = math.hypot(ex - sx, ey - sy)
    f = 0.5 - 0.5 * w / L
    ux, uy = (ex - sx), (ey - sy)
    sides.append([sx, sy, sx + f * ux, sy + f * uy])
    sides.append([ex - f * ux, ey - f * uy, ex, ey])
    return sides
