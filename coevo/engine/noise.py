"""The noise of an experiment's trials (docs/dynamics.md, "Noise"): TOML table ``[noise]``."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class NoiseConfig:
    """Standard deviations of the sensor noise (added to each look's value, then clipped to
    [0, 1]) and of the motor noise (revolutions, added once per step to the net turn and
    the heading, before the whiplash test). 0 turns each off; both 0 (the default) is the
    noiseless model, bit for bit.

    The draws are keyed by the run's ``seed`` and the trial's identity: in a single-pool
    run ``(individual id, fitness case index, 0)``, in a coevolution ``(critter id, layout
    id, start index)`` (:mod:`coevo.world.draws`); a trial is thus the same alone, in any
    batch and on any number of threads.
    """

    sensor: float = 0.0
    motor: float = 0.0

    def __post_init__(self) -> None:
        for name in ("sensor", "motor"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) \
                    or v < 0:
                raise ValueError(f"noise.{name} must be a finite standard deviation >= 0, "
                                 f"got {v!r}")
            object.__setattr__(self, name, float(v))

    @property
    def on(self) -> bool:
        return self.sensor > 0.0 or self.motor > 0.0
