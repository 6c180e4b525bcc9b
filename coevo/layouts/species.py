"""Obstacle layouts as a species: segment lists, valid under the Shapely rules, unique by
their canonical key."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np

from coevo.arrays import readonly
from coevo.fastrng import pointers
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.operators import breed_layout, random_layout, random_starts
from coevo.pools import kernels
from coevo.pools.config import PoolConfig
from coevo.pools.pool import Pool
from coevo.pools.selection import SELECTION
from coevo.pools.species import SPECIES


def _json_rows(rows: list[list[float]]) -> str:
    """``json.dumps(rows)`` for rows of finite floats."""
    return "[" + ", ".join("[" + ", ".join(map(float.__repr__, r)) + "]" for r in rows) + "]"


@SPECIES.register("layout")
class LayoutSpecies:
    """Layouts of the arena of ``genome`` (a :class:`LayoutConfig`), bred by the selection
    rule of ``pool``; every offspring is valid (rejections counted by reason)."""

    name = "layout"
    #: the side it plays in an encounter: it is run on (coevo.coevolution.encounters.ROLES)
    role = "parasite"

    def __init__(self, pool: PoolConfig, genome: LayoutConfig, name: str = "layout"):
        self.pool_cfg, self.genome, self.name = pool, genome, name
        self._select = SELECTION[pool.selection]

    @classmethod
    def of_pool(cls, cfg, name: str) -> LayoutSpecies:
        """The species of the pool ``name`` configured by ``cfg`` (a pool configuration
        with a ``genome``: what the driver calls)."""
        return cls(cfg, cfg.genome, name)

    def key(self, genome: Layout) -> str:
        return genome.key

    def initial(self, rng: np.random.Generator, n: int) -> tuple[list[Layout], Counter]:
        rejections: Counter = Counter()
        lays: list[Layout] = []
        keys: set[str] = set()
        while len(lays) < n:
            lay, rej = random_layout(rng, self.genome)
            rejections.update(rej)
            if lay.key not in keys:
                keys.add(lay.key)
                lays.append(self._own_starts(rng, lay))
        return lays, rejections

    def _own_starts(self, rng: np.random.Generator, lay: Layout) -> Layout:
        return random_starts(rng, lay, self.genome) if self.genome.random_starts else lay

    def breed(self, rng: np.random.Generator, pool: Pool[Layout], n: int,
              fitness: np.ndarray | None = None) -> tuple[list[Layout], np.ndarray, Counter]:
        pf = pool.fitness if fitness is None else fitness
        tsize = self.pool_cfg.tournament_size
        kids: list[Layout] = []
        parents = np.empty((n, 2), dtype=np.int64)
        rejections: Counter = Counter()
        forbidden = set(pool.keys)
        code = self._select.code  # None: the rule has no compiled twin
        if code is not None:
            # read-only, as the pool's own view: the kernel's one signature
            pf = readonly(np.ascontiguousarray(pf, dtype=np.float64))
            ptrs = pointers(rng)
        for i in range(n):
            if code is None:
                a = self._select(rng, pf, tsize)
                b = self._select(rng, pf, tsize)
            else:  # the same draws, one compiled call
                a, b = kernels.select_pair_at(ptrs, pf, tsize, code)
            kid, rej = breed_layout(rng, pool.genomes[a], pool.genomes[b], self.genome,
                                    forbidden)
            rejections.update(rej)
            forbidden.add(kid.key)
            kids.append(self._own_starts(rng, kid))
            parents[i] = (pool.ids[a], pool.ids[b])
        return kids, parents, rejections

    def describe(self, genome: Layout) -> dict:
        # a moving layout's genome is {"segments": ..., "motion": ...} (a static one's: the list)
        text = json.dumps(genome.segments.tolist() if genome.motion is None else
                          {"segments": genome.segments.tolist(),
                           "motion": genome.motion.tolist()})
        return {"genome": text, "size": genome.count, "material": genome.material}

    def describe_many(self, genomes: list[Layout]) -> tuple[list, list, list]:
        """:meth:`describe` of each, as columns (genome, size, material): a static
        layout's text written as ``json.dumps`` writes a list of lists of finite floats
        (``repr`` of each, ``", "`` between; tested equal)."""
        text = [_json_rows(g.segments.tolist()) if g.motion is None
                else self.describe(g)["genome"] for g in genomes]
        return text, [g.count for g in genomes], [g.material for g in genomes]

    def stats(self, genomes: list[Layout]) -> dict[str, float]:
        return {"mean_size": float(np.mean([g.count for g in genomes])),
                "mean_material": float(np.mean([g.material for g in genomes]))}

    def encode(self, genome: Layout) -> list | dict:
        if genome.starts is None and genome.motion is None:
            return genome.segments.tolist()
        out: dict = {"segments": genome.segments.tolist()}
        if genome.starts is not None:
            out["starts"] = genome.starts.tolist()
        if genome.motion is not None:
            out["motion"] = genome.motion.tolist()
        return out

    def decode(self, data: list | dict) -> Layout:
        if isinstance(data, dict):
            st, mot = data.get("starts"), data.get("motion")
            return Layout(np.asarray(data["segments"], dtype=np.float64).reshape(-1, 4),
                          starts=None if st is None else np.asarray(st, dtype=np.float64),
                          motion=None if mot is None else
                          np.asarray(mot, dtype=np.float64).reshape(-1, 8))
        return Layout(np.asarray(data, dtype=np.float64).reshape(-1, 4))

    def champion_file(self, genome: Layout, ident: int, epoch: int, run_name: str
                      ) -> tuple[str, str]:
        return "json", genome.to_json(self.genome, f"{run_name} layout {ident} epoch {epoch}")
