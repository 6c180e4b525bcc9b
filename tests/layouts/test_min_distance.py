"""The compiled clearance against its numpy definition, bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from coevo.layouts.validity import min_distance, point_segment_distance


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_min_distance_is_the_numpy_definition(seed):
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(1, 40)), int(rng.integers(1, 15))
    pts = rng.uniform(-5, 45, (n, 2))
    segs = rng.uniform(0, 40, (k, 4))
    if rng.random() < 0.3:  # degenerate segments, points on segments and on their ends
        segs[0, 2:4] = segs[0, 0:2]
        pts[0] = segs[-1, 0:2]
        pts[-1] = 0.5 * (segs[-1, 0:2] + segs[-1, 2:4])
    if rng.random() < 0.3:  # on the grid of the project's layouts
        pts, segs = np.round(pts * 4) / 4, np.round(segs * 2) / 2
    want = point_segment_distance(pts, segs).min(axis=1)
    got = min_distance(pts, segs)
    assert np.array_equal(got.view(np.int64), want.view(np.int64))
