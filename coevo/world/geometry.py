"""The heading vector, pinned to one sequence of IEEE operations for every engine.

Directions are computed quadrant-exactly (a "sinpi/cospi" reduction), so that a heading of
0.25 revolutions is exactly +y, 0.5 exactly -x, and so on. With a naive ``cos(2*pi*h)``, a
critter facing "straight up" at x = 20 would look past the Bilateral axis segment at x = 20
by 6e-17 and never see it; the reduction makes the model mean what docs/model.md says.

After the reduction the angle is at most pi/4, where Taylor polynomials to x**17 (sine) and
x**18 (cosine), evaluated by Horner's rule, are accurate to about an ulp. They replace the
platform's ``sin``/``cos`` because the trajectories are chaotic: a libm that rounds one
last bit differently would give another path. This one function is compiled by Numba for
the fast engine (same source, same operations, no ``fastmath``: no fused multiply-adds) and
run as plain Python by the reference engine, so both get the same bits on every machine.
"""

from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi
# 1/n! as doubles, for the odd (sine) and even (cosine) Taylor terms
_S3, _S5, _S7, _S9, _S11, _S13, _S15, _S17 = (
    (-1.0 if k % 2 else 1.0) / math.factorial(2 * k + 1) for k in range(1, 9))
_C2, _C4, _C6, _C8, _C10, _C12, _C14, _C16, _C18 = (
    (-1.0 if k % 2 else 1.0) / math.factorial(2 * k) for k in range(1, 10))


def heading_vector(theta: float) -> tuple[float, float]:
    """Unit vector of the direction ``theta`` (revolutions, counter-clockwise from +x)."""
    r = theta - np.floor(theta)            # [0, 1); np.floor copes with huge theta
    k = np.floor(r * 4.0 + 0.5)            # nearest quarter, 0..4
    a = TWO_PI * (r - k * 0.25)            # |a| <= pi/4
    z = a * a
    s = a + a * z * (_S3 + z * (_S5 + z * (_S7 + z * (_S9 + z * (_S11 + z * (
        _S13 + z * (_S15 + z * _S17)))))))
    c = 1.0 + z * (_C2 + z * (_C4 + z * (_C6 + z * (_C8 + z * (_C10 + z * (
        _C12 + z * (_C14 + z * (_C16 + z * _C18))))))))
    q = int(k) % 4
    if q == 0:
        return float(c), float(s)
    if q == 1:
        return float(-s), float(c)
    if q == 2:
        return float(-c), float(-s)
    return float(s), float(-c)
