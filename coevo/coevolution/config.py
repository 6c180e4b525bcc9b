"""Configuration of a host-parasite run: its pools (two, or more: ``docs/driver.md``),
encounters, aggregate, virulence."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coevo import limits
from coevo.coevolution.sampling import parse_sampling
from coevo.critters.config import CritterConfig
from coevo.critters.diversity import POOLS, MapElitesConfig, NoveltyConfig
from coevo.engine.noise import NoiseConfig
from coevo.engine.scores import check_score
from coevo.engine.trial import CELL, STEP_LIMIT
from coevo.layouts.genome import LayoutConfig
from coevo.pools.aggregators import AGGREGATORS
from coevo.pools.config import PoolConfig
from coevo.registry import Registry


def _check_meeting(cfg) -> None:
    if cfg.births_per_epoch < 0:
        raise ValueError("births_per_epoch must be >= 0 (0 means pool_size)")
    if cfg.sampling_size < 1:
        raise ValueError("sampling_size must be at least 1")
    parse_sampling(cfg.sampling)
    if cfg.aggregate and cfg.aggregate not in AGGREGATORS:
        raise ValueError(f"aggregate: unknown aggregate {cfg.aggregate!r}; known: "
                         f"{', '.join(AGGREGATORS.names())}")

    limits.check_max("births_per_epoch", cfg.births_per_epoch, limits.MAX_POOL_SIZE)
    limits.check_max("sampling_size", cfg.sampling_size, limits.MAX_TOURNAMENT)


@dataclass(frozen=True)
class MeetingConfig:
    """How a pool of a coevolution meets the others. ``births_per_epoch`` 0 means
    ``pool_size``; the pools' births per epoch set the ratio at which their batches
    alternate. ``sampling`` names how this pool's newborns draw opponents from each pool of
    the other role (``sampling_size``: the tournament of the fitness-biased rule).

    Remedies for a disengaged race (docs/coevolution.md, "Keeping the race engaged"), all off by
    default: ``aggregate`` overrides the run's aggregate for this pool (e.g. ``"regret"``
    for layouts); ``fitness_sharing`` selects parents and the slot to replace by Rosin and
    Belew's competitive fitness sharing of the recorded scores (the logged fitness stays the
    aggregate); ``batch_opponents`` gives every newborn of a batch the same opponents, so
    that their fitness values are comparable; ``sampling = "shared"`` picks that set by
    Rosin and Belew's shared sampling.
    """

    births_per_epoch: int = 0
    sampling: str = "uniform"
    sampling_size: int = 7
    aggregate: str = ""
    fitness_sharing: bool = False
    batch_opponents: bool = False

    @property
    def epoch_births(self) -> int:
        return self.births_per_epoch or self.pool_size


@dataclass(frozen=True)
class CritterPoolConfig(CritterConfig, MeetingConfig):
    """The critter pool of a coevolution: a GP pool (:class:`CritterConfig`) that meets the
    layouts (:class:`MeetingConfig`). ``pool`` names its kind, as a single-pool run's
    ``pool`` does: the steady-state GP, novelty search (``novelty``) or a MAP-Elites archive
    (``map_elites``), each configured by its table (docs/diversity.md)."""

    batch_size: int = 50
    pool: str = "steady_state"
    novelty: NoveltyConfig = field(default_factory=NoveltyConfig)
    map_elites: MapElitesConfig = field(default_factory=MapElitesConfig)

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_meeting(self)
        if self.pool not in POOLS:
            raise ValueError(f"pool must be one of {', '.join(POOLS)}, not {self.pool!r}")
        if self.pool != "steady_state" and self.fitness_sharing:
            raise ValueError(f"fitness_sharing: not with pool = {self.pool!r} (its "
                             "selection is its own)")

    @property
    def describes(self) -> bool:
        """Whether its newborns' encounters must give behaviour descriptors."""
        return self.pool != "steady_state"


@dataclass(frozen=True)
class LayoutPoolConfig(PoolConfig, MeetingConfig):
    """The layout pool of a coevolution (meeting the critters as :class:`MeetingConfig`
    says); ``genome`` holds the arena, the starts, the validity rules and the variation
    rates (see :class:`LayoutConfig`). With ``minimal_criterion`` (Brant and Stanley's MCC)
    a newborn layout is inserted only if some of the critters it met survived it and not
    all did. ``band = [lo, hi]`` (POET's admission band; empty: off) inserts a newborn
    only if the share of the critters it met (its probe sample, ``encounters`` of them)
    that survived it lies in ``[lo, hi]``; the layouts the critters outgrow are retired by
    the replacement rule (``worst``: the one they beat most)."""

    pool_size: int = 100
    batch_size: int = 5
    minimal_criterion: bool = False
    band: tuple[float, ...] = ()
    genome: LayoutConfig = field(default_factory=LayoutConfig)

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_meeting(self)
        if self.band:
            if len(self.band) != 2 or not 0.0 <= self.band[0] <= self.band[1] <= 1.0:
                raise ValueError(f"band must be [lo, hi] with 0 <= lo <= hi <= 1, got "
                                 f"{list(self.band)}")
            if self.minimal_criterion:
                raise ValueError("band and minimal_criterion are two admission rules: "
                                 "set one")

    def admit(self, lived: np.ndarray) -> np.ndarray:
        """Which newborns enter the pool, from ``lived`` ``(n, k)``: whether each critter
        each newborn met survived it (all of them without an admission rule)."""
        if self.band:
            share = lived.mean(axis=1) if lived.shape[1] else np.zeros(len(lived))
            return (share >= self.band[0]) & (share <= self.band[1])
        if self.minimal_criterion:
            return lived.any(axis=1) & ~lived.all(axis=1)
        return np.ones(len(lived), dtype=np.bool_)

    @property
    def admits_all(self) -> bool:
        return not (self.band or self.minimal_criterion)


#: species name -> the configuration class of a pool of that species in a coevolution
#: (what a ``[pools.NAME]`` table with ``species = "..."`` is read into)
POOL_CONFIGS: Registry = Registry("pool configuration")
POOL_CONFIGS.register("critter")(CritterPoolConfig)
POOL_CONFIGS.register("layout")(LayoutPoolConfig)


@dataclass(frozen=True)
class NamedPool:
    """A ``[pools.NAME]`` table: its ``species`` (a name registered in
    :data:`POOL_CONFIGS` and :data:`~coevo.pools.species.SPECIES`) and that species' pool
    configuration, read from the table's other keys."""

    species: str
    cfg: Any

    @staticmethod
    def config_select(data: dict) -> tuple[type, dict, str]:
        """How the configuration reader builds one: the class its ``species`` key names,
        the other keys, and the key that chose it."""
        species = data.get("species")
        if species not in POOL_CONFIGS:
            raise ValueError(f"species: expected one of {', '.join(POOL_CONFIGS.names())}, "
                             f"got {species!r}")
        return POOL_CONFIGS[species], {k: v for k, v in data.items() if k != "species"}, \
            "species"

    def config_table(self) -> tuple[dict, Any]:
        """The table it is written back as: ``species``, then the configuration's keys."""
        return {"species": self.species}, self.cfg


@dataclass(frozen=True)
class CoevolveConfig:
    """A named host-parasite experiment.

    Its pools are ``critters`` (named ``critter``) and ``layouts`` (named ``layout``), then
    any ``[pools.NAME]`` tables in their order, each with a ``species`` (``critter`` or
    ``layout``) and that species' pool keys: a third pool is configuration only
    (``docs/driver.md``). Every layout pool plays in the arena and from the starts of
    ``layouts.genome`` (one evaluator plays them all).
    """

    experiment: str = "unnamed"
    kind: str = "coevolve"
    description: str = ""
    seed: int = 1
    epochs: int = 20
    encounters: int = 5  # opponents each newborn meets
    aggregate: str = "mean"
    virulence: float = 1.0  # Cartlidge and Bullock's lambda; 1 is zero-sum
    step_limit: int = STEP_LIMIT
    score: str = "paper"  # what a trial is worth to the critter (coevo.engine.scores)
    cell: float = CELL  # side of the coverage grid's cells
    noise: NoiseConfig = field(default_factory=NoiseConfig)  # sensor and motor noise
    critters: CritterPoolConfig = field(default_factory=CritterPoolConfig)
    layouts: LayoutPoolConfig = field(default_factory=LayoutPoolConfig)
    pools: dict[str, NamedPool] = field(default_factory=dict)  # more pools, by name

    def named_pools(self) -> list[tuple[str, str, Any]]:
        """Every pool of the run as ``(name, species, configuration)``, in order (the
        order of tables, draws and schedule ties)."""
        return [("critter", "critter", self.critters), ("layout", "layout", self.layouts),
                *((name, p.species, p.cfg) for name, p in self.pools.items())]

    def __post_init__(self) -> None:
        for name in self.pools:
            if name in ("critter", "layout") or not name.isidentifier():
                raise ValueError(f"pools.{name}: a pool's name is an identifier other than "
                                 "critter and layout (the pools of [critters], [layouts])")
        for name, _, pcfg in self.named_pools()[2:]:
            g, base = getattr(pcfg, "genome", None), self.layouts.genome
            if g is not None and (g.arena, g.starts, g.random_starts) != (
                    base.arena, base.starts, base.random_starts):
                raise ValueError(f"pools.{name}.genome: arena, starts and random_starts "
                                 "must be those of layouts.genome")
        if self.kind != "coevolve":
            raise ValueError(f"kind must be 'coevolve' here, got {self.kind!r}")
        if self.epochs < 0 or self.encounters < 1 or self.step_limit < 1:
            raise ValueError("need epochs >= 0, encounters >= 1 and step_limit >= 1")
        if self.aggregate not in AGGREGATORS:
            raise ValueError(f"aggregate: unknown aggregate {self.aggregate!r}; known: "
                             f"{', '.join(AGGREGATORS.names())}")
        if not 0.5 <= self.virulence <= 1.0:
            raise ValueError(f"virulence must be in [0.5, 1], got {self.virulence}")
        check_score(self.score, self.cell)
        limits.check_max("seed", self.seed, limits.MAX_SEED, low=0)
        limits.check_max("epochs", self.epochs, limits.MAX_EPOCHS)
        limits.check_max("encounters", self.encounters, limits.MAX_ENCOUNTERS)
        limits.check_max("step_limit", self.step_limit, limits.MAX_STEP_LIMIT)
