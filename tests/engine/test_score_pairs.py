"""The compiled scores of a batch's encounters are the numpy formulas' bits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from coevo.coevolution.encounters import layout_score
from coevo.engine.batch import BatchResult
from coevo.engine.scores import SCORES, score_of, score_pairs

ODD = [0.0, -0.0, 1e-300, 0.015, 0.05, 1.0, 7.5, 15.0, 1e300, np.inf, -np.inf, np.nan]


STEP_LIMITS = st.sampled_from((0, 1, 7, 300))
TURN = st.one_of(st.sampled_from(ODD), st.floats(-20, 20))  # built once, drawn thousands of times


@st.composite
def results(draw):
    step_limit = draw(STEP_LIMITS)
    n = draw(st.integers(1, 40))
    steps = np.array(draw(st.lists(st.integers(0, step_limit), min_size=n, max_size=n)),
                     dtype=np.int64)
    sabs = np.array(draw(st.lists(TURN, min_size=n, max_size=n)), dtype=np.float64)
    stur = np.array(draw(st.lists(TURN, min_size=n, max_size=n)), dtype=np.float64)
    cells = np.array(draw(st.lists(st.integers(0, 1000), min_size=n, max_size=n)),
                     dtype=np.int64)
    zeros = np.zeros(n, np.int64)
    return BatchResult(steps, np.zeros(n, np.int8), sabs, stur, zeros, zeros,
                       step_limit=step_limit, cells=cells)


def bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.int64)


@settings(max_examples=300, deadline=None)
@given(results(), st.sampled_from([n for n, _ in SCORES.compiled()]),
       st.sampled_from([0.3, 1.0, 2.5]), st.sampled_from([0.25, 0.75, 1.0, 1.5]))
def test_score_pairs_is_score_of_and_layout_score(res, name, cell, virulence):
    with np.errstate(all="ignore"):
        want = np.asarray(score_of(name, res, cell), dtype=np.float64)
        want_layout = layout_score(want, virulence)
    got = score_pairs(name, res, cell, virulence)
    assert np.array_equal(bits(got[:, 0]), bits(want))
    assert np.array_equal(bits(got[:, 1]), bits(want_layout))
