"""Plain-Python geometry shared by every engine: the heading vector.

Directions are computed quadrant-exactly (a "sinpi/cospi" reduction), so that a heading of
0.25 revolutions is exactly +y, 0.5 exactly -x, and so on. With a naive ``cos(2*pi*h)``, a
critter facing "straight up" at x = 20 would look past the Bilateral axis segment at x = 20
by 6e-17 and never see it; the reduction makes the model mean what the spec says.
"""

from __future__ import annotations

import math


def heading_vector(theta: float) -> tuple[float, float]:
    """Unit vector of the direction ``theta`` (revolutions, counter-clockwise from +x)."""
    r = theta - math.floor(theta)          # [0, 1)
    k = math.floor(r * 4.0 + 0.5)          # nearest quarter, 0..4
    f = r - k * 0.25                       # [-0.125, 0.125]
    a = 2.0 * math.pi * f
    c, s = math.cos(a), math.sin(a)
    q = k % 4
    if q == 0:
        return c, s
    if q == 1:
        return -s, c
    if q == 2:
        return -c, -s
    return s, -c
