"""The GP species (programs as genomes) and the single-pool steady-state GP of the paper."""

from coevo.critters.config import CritterConfig
from coevo.critters.gp import Births, GPConfig, SteadyStateGP
from coevo.critters.species import CritterSpecies, breed_unique

__all__ = ["Births", "CritterConfig", "CritterSpecies", "GPConfig", "SteadyStateGP",
           "breed_unique"]
