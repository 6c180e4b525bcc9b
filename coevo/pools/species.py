"""The species contract: what a genome must offer to live in a steady-state pool.

A species knows its genomes (how to make, breed, key, describe and serialise them) and the
role it plays in an encounter (``role``: ``host`` or ``parasite``); the driver that runs it
(:mod:`coevo.driver`: the single-pool GP, the coevolution of any number of pools) knows
nothing of the genome. A third pool of a known species is configuration only (a
``[pools.NAME]`` table); another genome is a new species, registered in :data:`SPECIES`
(built by its ``of_pool(cfg, name)``), with its pool configuration registered in
``coevo.coevolution.config.POOL_CONFIGS``: not an edit of a loop (``docs/driver.md``).
"""

from __future__ import annotations

from collections import Counter
from typing import Any, Protocol, TypeVar, runtime_checkable

import numpy as np

from coevo.pools.pool import Pool
from coevo.registry import Registry

G = TypeVar("G")


@runtime_checkable
class Species(Protocol[G]):
    """One kind of individual. ``name`` is the pool's name in every table (``pool``);
    ``role`` the side it plays in an encounter."""

    name: str
    role: str

    def key(self, genome: G) -> str:
        """Canonical text: two genomes with one key are the same individual."""

    def initial(self, rng: np.random.Generator, n: int) -> tuple[list[G], Counter]:
        """``n`` distinct genomes of a new pool, and the rejections met on the way."""

    def breed(self, rng: np.random.Generator, pool: Pool[G], n: int,
              fitness: np.ndarray | None = None) -> tuple[list[G], np.ndarray, Counter]:
        """``n`` offspring new to the pool and to each other, their parents' ids ``(n, 2)``,
        and the rejections by reason; parents are selected on ``fitness`` (default: the
        pool's own)."""

    def describe(self, genome: G) -> dict[str, Any]:
        """The genome's columns of a births row: ``genome`` (text), ``size``, ``material``."""

    def stats(self, genomes: list[G]) -> dict[str, float]:
        """The pool's columns of an ``epochs`` row: ``mean_size``, ``mean_material``."""

    def encode(self, genome: G) -> Any:
        """JSON-ready form, for checkpoints; :meth:`decode` gives the genome back exactly."""

    def decode(self, data: Any) -> G: ...

    def champion_file(self, genome: G, ident: int, epoch: int, run_name: str
                      ) -> tuple[str, str]:
        """``(file suffix, text)`` of a champion file that the project reads back."""


#: name -> species class, built from its pool configuration by ``of_pool(cfg, name)``.
SPECIES: Registry = Registry("species")
