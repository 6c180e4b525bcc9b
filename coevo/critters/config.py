"""How a pool of critters is made and bred: the pool's rules plus the GP's own settings."""

from __future__ import annotations

from dataclasses import dataclass, field

from coevo import limits
from coevo.lang.generate import GeneratorConfig
from coevo.lang.variation import VariationConfig
from coevo.pools.config import PoolConfig


@dataclass(frozen=True)
class CritterConfig(PoolConfig):
    """A critter pool: the random generator of the initial programs, the variation of
    their offspring, and how many draws breeding may take before the pool counts as
    converged (``max_breed_tries``)."""

    max_breed_tries: int = 10_000
    generator: GeneratorConfig = field(default_factory=GeneratorConfig)
    variation: VariationConfig = field(default_factory=VariationConfig)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.max_breed_tries < 1:
            raise ValueError("max_breed_tries must be at least 1")
        limits.check_max("max_breed_tries", self.max_breed_tries, limits.MAX_TRIES)
