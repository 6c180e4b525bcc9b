"""Trials: the Numba engine, its batch entry point, the reference engine, the score."""

import os

# The parallel task runner's OpenMP workers sleep between calls instead of spinning (GNU
# OpenMP spins for a while by default). A run makes hundreds of short parallel calls with
# Python work between them; on a busy 2-core machine a spinning worker takes the core the
# run's own thread needs (measured: a 20-epoch host-parasite run 11.6 s spinning, 8.3 s
# passive). Results do not depend on it; an OMP_WAIT_POLICY already set is kept. Set here,
# before the OpenMP runtime is loaded (at the first parallel call).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from coevo.engine.batch import BatchResult, simulate, simulate_batch
from coevo.engine.trial import CAUSES, Trial

__all__ = ["CAUSES", "BatchResult", "Trial", "simulate", "simulate_batch"]
