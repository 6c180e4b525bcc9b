"""Counter-based random draws for noisy trials (docs/dynamics.md, "Noise"), pinned for every engine.

A draw is a pure function of its key, ``(seed, k1, k2, k3, t, which)``: the run's seed; the
trial's identity (``k1`` the individual, ``k2`` the opponent layout or the fitness case,
``k3`` the start); the step ``t``; and ``which`` draw of the step (``j`` for the step's
``j``-th ``look-for-obstacle`` call, :data:`MOTOR` for the motor draw). Nothing is carried
from one draw to the next, so a trial gives the same draws alone or in any batch, on any
number of threads, in either engine.

The key words are absorbed one by one by SplitMix64's finaliser (Steele, Lea and Flood
2014), and the standard normal is Marsaglia's polar method on two 53-bit uniforms, with a
pinned logarithm (a frexp reduction and an atanh series, ``+ - * /`` only) instead of the
platform's, so that a libm that rounds differently cannot change a trail. This one function
is compiled by Numba for the fast engine (integer words as ``uint64``; the same source, no
``fastmath``) and run as plain Python (integers masked to 64 bits) by the reference engine:
both get the same bits (tested), as with :func:`coevo.world.geometry.heading_vector`.
"""

from __future__ import annotations

import math

M64 = 0xFFFFFFFFFFFFFFFF
_GAMMA = 0x9E3779B97F4A7C15
_C1 = 0xBF58476D1CE4E5B9
_C2 = 0x94D049BB133111EB
#: ``which`` of the motor draw of a step (the look draws are 0, 1, 2, ...).
MOTOR = 0xFFFFFFFF
_U53 = 1.0 / 9007199254740992.0  # 2**-53
_SQRT_HALF = math.sqrt(0.5)
_LN2 = math.log(2.0)
# 1 / (2k + 1), k = 1 .. 12: log(m) = 2 f (1 + f2/3 + f2**2/5 + ...), f = (m - 1)/(m + 1)
_L3, _L5, _L7, _L9, _L11, _L13, _L15, _L17, _L19, _L21, _L23, _L25 = (
    1.0 / (2 * k + 1) for k in range(1, 13))


def gauss(seed, k1, k2, k3, t, which) -> float:
    """A standard normal draw for the key ``(seed, k1, k2, k3, t, which)`` (non-negative
    integers below 2**64; ``uint64`` when compiled)."""
    x = seed ^ seed  # 0, of the words' type
    for w in (seed, k1, k2, k3, t, which):
        z = ((x ^ w) + _GAMMA) & M64
        z = ((z ^ (z >> 30)) * _C1) & M64
        z = ((z ^ (z >> 27)) * _C2) & M64
        x = z ^ (z >> 31)
    c = x
    while True:  # polar method: accepted with probability pi/4
        c = (c + _GAMMA) & M64
        z = ((c ^ (c >> 30)) * _C1) & M64
        z = ((z ^ (z >> 27)) * _C2) & M64
        z = z ^ (z >> 31)
        u = 2.0 * (float(z >> 11) * _U53) - 1.0
        z = ((z + _GAMMA) & M64)
        z = ((z ^ (z >> 30)) * _C1) & M64
        z = ((z ^ (z >> 27)) * _C2) & M64
        z = z ^ (z >> 31)
        v = 2.0 * (float(z >> 11) * _U53) - 1.0
        s = u * u + v * v
        if 0.0 < s < 1.0:
            break
    # the pinned log of s in (0, 1)
    m, e = math.frexp(s)
    if m < _SQRT_HALF:
        m = m * 2.0
        e = e - 1
    f = (m - 1.0) / (m + 1.0)
    f2 = f * f
    lm = 2.0 * f * (1.0 + f2 * (_L3 + f2 * (_L5 + f2 * (_L7 + f2 * (_L9 + f2 * (
        _L11 + f2 * (_L13 + f2 * (_L15 + f2 * (_L17 + f2 * (_L19 + f2 * (
            _L21 + f2 * (_L23 + f2 * _L25))))))))))))
    ln_s = e * _LN2 + lm
    return u * math.sqrt(-2.0 * ln_s / s)


def trial_key(k1: int, k2: int, k3: int) -> tuple[int, int, int]:
    """The identity words of a trial as non-negative 64-bit integers (negative ids wrap)."""
    return int(k1) & M64, int(k2) & M64, int(k3) & M64
