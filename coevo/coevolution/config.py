"""Configuration of a host-parasite run: two pools, encounters, aggregate, virulence."""

from __future__ import annotations

from dataclasses import dataclass, field

from coevo.coevolution.sampling import parse_sampling
from coevo.lang.generate import GeneratorConfig
from coevo.lang.variation import VariationConfig
from coevo.layouts.genome import LayoutConfig
from coevo.pools.aggregators import AGGREGATORS
from coevo.pools.selection import REPLACEMENT, SELECTION


@dataclass(frozen=True)
class PoolSettings:
    """What both steady-state pools share. ``births_per_epoch`` 0 means ``pool_size``; the
    two pools' births per epoch set the ratio at which their batches alternate."""

    pool_size: int = 100
    batch_size: int = 10
    births_per_epoch: int = 0
    selection: str = "tournament"
    tournament_size: int = 7
    replacement: str = "inverse_tournament"
    replacement_size: int = 7
    sampling: str = "uniform"  # how this pool's newborns draw opponents from the other pool
    sampling_size: int = 7  # tournament size of the fitness-biased "tournament" sampling

    def __post_init__(self) -> None:
        if self.pool_size < 2:
            raise ValueError("pool_size must be at least 2")
        if self.batch_size < 1 or self.births_per_epoch < 0:
            raise ValueError("batch_size must be >= 1 and births_per_epoch >= 0")
        for name, reg in (("selection", SELECTION), ("replacement", REPLACEMENT)):
            if getattr(self, name) not in reg:
                raise ValueError(f"{name}: unknown {name} {getattr(self, name)!r}; known: "
                                 f"{', '.join(reg.names())}")
        parse_sampling(self.sampling)

    @property
    def epoch_births(self) -> int:
        return self.births_per_epoch or self.pool_size


@dataclass(frozen=True)
class CritterPoolConfig(PoolSettings):
    pool_size: int = 1000
    batch_size: int = 50
    max_breed_tries: int = 10_000
    generator: GeneratorConfig = field(default_factory=GeneratorConfig)
    variation: VariationConfig = field(default_factory=VariationConfig)


@dataclass(frozen=True)
class LayoutPoolConfig(PoolSettings):
    pool_size: int = 100
    batch_size: int = 5
    genome: LayoutConfig = field(default_factory=LayoutConfig)


@dataclass(frozen=True)
class CoevolveConfig:
    """A named host-parasite experiment."""

    experiment: str = "unnamed"
    kind: str = "coevolve"
    description: str = ""
    seed: int = 1
    epochs: int = 20
    encounters: int = 5  # opponents each newborn meets
    aggregate: str = "mean"
    virulence: float = 1.0  # Cartlidge and Bullock's lambda; 1 is zero-sum
    steps: int = 300
    critters: CritterPoolConfig = field(default_factory=CritterPoolConfig)
    layouts: LayoutPoolConfig = field(default_factory=LayoutPoolConfig)

    def __post_init__(self) -> None:
        if self.kind != "coevolve":
            raise ValueError(f"kind must be 'coevolve' here, got {self.kind!r}")
        if self.epochs < 0 or self.encounters < 1 or self.steps < 1:
            raise ValueError("need epochs >= 0, encounters >= 1 and steps >= 1")
        if self.aggregate not in AGGREGATORS:
            raise ValueError(f"aggregate: unknown aggregate {self.aggregate!r}; known: "
                             f"{', '.join(AGGREGATORS.names())}")
        if not 0.5 <= self.virulence <= 1.0:
            raise ValueError(f"virulence must be in [0.5, 1], got {self.virulence}")


def layout_score(critter_score, virulence: float):
    """What a layout gains from an encounter: ``1 - s``, or with reduced virulence
    ``lambda < 1`` Cartlidge and Bullock's ``2x/lambda - x**2/lambda**2`` of ``x = 1 - s``,
    which peaks at ``x = lambda`` so that a total rout of the critter pays less."""
    x = 1.0 - critter_score
    if virulence >= 1.0:
        return x
    return 2.0 * x / virulence - (x * x) / (virulence * virulence)
