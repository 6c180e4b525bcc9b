"""Trials: the Numba engine, its batch entry point, the reference engine, the score."""

from coevo.engine.batch import BatchResult, simulate, simulate_batch
from coevo.engine.trial import CAUSES, Trial

__all__ = ["CAUSES", "BatchResult", "Trial", "simulate", "simulate_batch"]
