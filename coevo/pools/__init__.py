"""Steady-state pools generic over their genome (a species): the pool itself, the settings
every pool shares, and the registries of selection, replacement and aggregation rules."""

from coevo.pools.aggregators import AGGREGATORS, aggregate
from coevo.pools.config import PoolConfig
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT, SELECTION
from coevo.pools.species import SPECIES, Species
from coevo.registry import Registry

__all__ = ["AGGREGATORS", "REPLACEMENT", "SELECTION", "SPECIES", "Pool", "PoolConfig",
           "Registry", "Species", "aggregate"]
