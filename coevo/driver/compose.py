"""A coevolution as a configuration of the driver: its named pools built through the
species registry, the encounters evaluator, and the run's random streams."""

from __future__ import annotations

import numpy as np

import coevo.critters.species  # noqa: F401  (registers the species "critter")
import coevo.layouts.species  # noqa: F401  (registers the species "layout")
from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.encounters import ROLES, Encounters
from coevo.coevolution.sampling import Sampler
from coevo.driver.diverse import ENCOUNTER_POOLS
from coevo.driver.driver import Driver, stream_names
from coevo.driver.encounters import EncounterEvaluator
from coevo.driver.pool import EncounterPool
from coevo.pools.aggregators import AGGREGATORS
from coevo.pools.pool import Pool
from coevo.pools.species import SPECIES, Species


def species_of(cfg: CoevolveConfig) -> list[Species]:
    """Every pool's species, in the run's pool order (:meth:`CoevolveConfig.named_pools`),
    each built from its pool configuration by its class in :data:`SPECIES`."""
    return [SPECIES[species].of_pool(pcfg, name) for name, species, pcfg in cfg.named_pools()]


def build_pools(cfg: CoevolveConfig, species: list[Species],
                rng: dict[str, np.random.Generator]) -> list[EncounterPool]:
    """The run's pools, each with its species, its rules and its breeding stream (the
    replacement stream is the run's, shared), and its record key among the pools of its
    role; a critter pool of kind ``novelty`` or ``map_elites`` (``pool``) is that kind's
    pool (:data:`~coevo.driver.diverse.ENCOUNTER_POOLS`), with its own archive stream."""
    pools = []
    for sp, (_, _, pc) in zip(species, cfg.named_pools(), strict=True):
        if sp.role not in ROLES:
            raise ValueError(f"pool {sp.name}: role {sp.role!r} is not one of {ROLES}")
        kind = getattr(pc, "pool", "steady_state")  # a critter pool's kind
        extra = {} if kind == "steady_state" else {"archive_rng": rng[f"{sp.name}_archive"]}
        pools.append(ENCOUNTER_POOLS[kind](
            sp, pc, Pool(key=sp.key), Sampler(pc.sampling, pc.sampling_size),
            AGGREGATORS[pc.aggregate or cfg.aggregate], rng[f"{sp.name}_breed"],
            rng["replace"], **extra))
    for role in ROLES:  # record keys: id * m + j among the m pools of one role
        same = [p for p in pools if p.role == role]
        for j, p in enumerate(same):
            p.key_of = (len(same), j)
    return pools


class Coevolution(Driver):
    """Host-parasite coevolution as a configuration of the :class:`Driver`: the pools of
    ``cfg`` (``species``: their species, by default :func:`species_of` the configuration)
    scored by encounters (:class:`EncounterEvaluator`)."""

    def __init__(self, cfg: CoevolveConfig, species: list[Species] | None = None):
        self.cfg = cfg
        species = species_of(cfg) if species is None else list(species)
        seq = np.random.SeedSequence(cfg.seed)
        # a novelty or MAP-Elites pool's own stream (its archive's) after the others, so
        # that adding one changes no other stream
        streams = stream_names([sp.name for sp in species]) + [
            f"{name}_archive" for name, _, pc in cfg.named_pools()
            if getattr(pc, "pool", "steady_state") != "steady_state"]
        rng = {name: np.random.default_rng(s)
               for name, s in zip(streams, seq.spawn(len(streams)), strict=True)}
        genome = cfg.layouts.genome
        play = Encounters(genome.starts, genome.arena, cfg.step_limit, cfg.virulence,
                          rng["starts"], genome.random_starts, cfg.score, cfg.cell,
                          noise=cfg.noise, seed=cfg.seed)
        pools = build_pools(cfg, species, rng)
        play.pool_columns = any(p.key_of[0] > 1 for p in pools)
        super().__init__(pools, EncounterEvaluator(play, rng["opponents"], cfg.encounters),
                         cfg.epochs, rng)

    @property
    def encounters(self) -> Encounters:
        """The run's encounters (their count, the score, the step limit)."""
        return self.evaluator.play
