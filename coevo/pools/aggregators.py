"""Aggregators of fitness over cases (or encounters): ``mean`` against ``min`` is one word."""

from __future__ import annotations

import numpy as np

from coevo.registry import Registry

#: name -> function of an array ``(..., n_cases)`` giving ``(...)``.
AGGREGATORS: Registry = Registry("aggregator")


@AGGREGATORS.register("mean")
def agg_mean(scores: np.ndarray) -> np.ndarray:
    """The paper's: the average over the fitness cases."""
    return np.mean(scores, axis=-1)


@AGGREGATORS.register("min")
def agg_min(scores: np.ndarray) -> np.ndarray:
    """The worst case (Harvey et al. 1993's alternative the paper's Future Work asks for)."""
    return np.min(scores, axis=-1)


@AGGREGATORS.register("median")
def agg_median(scores: np.ndarray) -> np.ndarray:
    return np.median(scores, axis=-1)


@AGGREGATORS.register("max")
def agg_max(scores: np.ndarray) -> np.ndarray:
    return np.max(scores, axis=-1)


@AGGREGATORS.register("regret")
def agg_regret(scores: np.ndarray) -> np.ndarray:
    """Mean minus min of the scores. Over a layout's zero-sum scores ``1 - s`` this is the
    best critter's score against it minus the critters' mean: Dennis et al.'s (PAIRED)
    regret, which a layout gains by being hard yet solvable."""
    return np.mean(scores, axis=-1) - np.min(scores, axis=-1)


def aggregate(name: str, scores) -> np.ndarray:
    return AGGREGATORS[name](np.asarray(scores, dtype=np.float64))
