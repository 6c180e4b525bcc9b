"""What every steady-state pool is configured with, whatever its genome."""

from __future__ import annotations

from dataclasses import dataclass

from coevo import limits
from coevo.pools.selection import REPLACEMENT, SELECTION


@dataclass(frozen=True)
class PoolConfig:
    """Size, batch and the named selection and replacement rules of one pool.

    ``batch_size`` offspring are bred and evaluated together (1 is the paper's steady-state
    algorithm exactly); parents come by ``selection`` (tournaments of ``tournament_size``),
    and each newborn takes the slot chosen by ``replacement``.
    """

    pool_size: int = 1000
    batch_size: int = 1
    selection: str = "tournament"
    tournament_size: int = 7
    replacement: str = "inverse_tournament"
    replacement_size: int = 7

    def __post_init__(self) -> None:
        if self.pool_size < 2:
            raise ValueError("pool_size must be at least 2")
        if self.batch_size < 1:
            raise ValueError("batch_size must be at least 1")
        for name, reg in (("selection", SELECTION), ("replacement", REPLACEMENT)):
            if getattr(self, name) not in reg:
                raise ValueError(f"{name}: unknown {name} {getattr(self, name)!r}; known: "
                                 f"{', '.join(reg.names())}")
        if self.tournament_size < 1 or self.replacement_size < 1:
            raise ValueError("tournament sizes must be at least 1")
        limits.check_max("pool_size", self.pool_size, limits.MAX_POOL_SIZE)
        limits.check_max("batch_size", self.batch_size, limits.MAX_BATCH_SIZE)
        limits.check_max("tournament_size", self.tournament_size, limits.MAX_TOURNAMENT)
        limits.check_max("replacement_size", self.replacement_size, limits.MAX_TOURNAMENT)
