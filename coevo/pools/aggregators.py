"""Aggregators of fitness over cases (or encounters): ``mean`` against ``min`` is one word."""

from __future__ import annotations

import numpy as np

from coevo.registry import RuleRegistry

#: name -> rule of an array ``(..., n_cases)`` giving ``(...)``.
AGGREGATORS = RuleRegistry("aggregator")

#: the aggregates :func:`coevo.coevolution.records.Records.credit` computes in its compiled
#: call, as the ``code`` of the rules registered with them (any other: recomputed in Python)
CODE_MEAN, CODE_MIN = 0, 1


def _mean_1d(scores: np.ndarray) -> float:
    # ``np.mean`` of a 1-d float64 array *is* ``np.add.reduce`` (the same pairwise sum)
    # divided by its length (tested against the definition on random records)
    return float(np.add.reduce(scores)) / scores.shape[0]


def _min_1d(scores: np.ndarray) -> float:
    return float(np.minimum.reduce(scores))


def _max_1d(scores: np.ndarray) -> float:
    return float(np.maximum.reduce(scores))


@AGGREGATORS.register("mean", code=CODE_MEAN, fast=_mean_1d, one_case_is_identity=True)
def agg_mean(scores: np.ndarray) -> np.ndarray:
    """The paper's: the average over the fitness cases."""
    return np.mean(scores, axis=-1)


@AGGREGATORS.register("min", code=CODE_MIN, fast=_min_1d, one_case_is_identity=True)
def agg_min(scores: np.ndarray) -> np.ndarray:
    """The worst case (Harvey et al. 1993's alternative the paper's Future Work asks for)."""
    return np.min(scores, axis=-1)


@AGGREGATORS.register("median", one_case_is_identity=True)
def agg_median(scores: np.ndarray) -> np.ndarray:
    return np.median(scores, axis=-1)


@AGGREGATORS.register("max", fast=_max_1d, one_case_is_identity=True)
def agg_max(scores: np.ndarray) -> np.ndarray:
    return np.max(scores, axis=-1)


@AGGREGATORS.register("regret")
def agg_regret(scores: np.ndarray) -> np.ndarray:
    """Mean minus min of the scores. Over a layout's zero-sum scores ``1 - s`` this is the
    best critter's score against it minus the critters' mean: Dennis et al.'s (PAIRED)
    regret, which a layout gains by being hard yet solvable."""
    return np.mean(scores, axis=-1) - np.min(scores, axis=-1)


def aggregate_1d(agg, scores: np.ndarray) -> float:
    """``float(agg(scores))`` for one 1-d float64 record, bit for bit, by the rule's fast
    path where it has one (NumPy's per-call overhead cut; tested against the definition)."""
    if agg.fast is not None and scores.shape[0]:
        return agg.fast(scores)
    return float(agg(scores))


def aggregate_rows(agg, scores: np.ndarray) -> np.ndarray:
    """``agg(scores)`` over the last axis of a ``(n, n_cases)`` float64 array; with one
    case the built-in aggregates are that case's score (a mean, min, max or median of one
    number is the number: the same bits, tested), without a reduction per call."""
    if scores.ndim == 2 and scores.shape[1] == 1 and agg.one_case_is_identity:
        return scores[:, 0].copy()
    return agg(scores)


def aggregate(name: str, scores) -> np.ndarray:
    return AGGREGATORS[name](np.asarray(scores, dtype=np.float64))
