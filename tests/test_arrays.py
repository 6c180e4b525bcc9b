"""coevo.arrays.readonly: the read-only form of an array, without a copy."""

from __future__ import annotations

import numpy as np

from coevo.arrays import readonly


def test_a_writable_array_becomes_a_read_only_view_of_the_same_memory():
    a = np.arange(5.0)
    v = readonly(a)
    assert not v.flags.writeable and a.flags.writeable  # the caller's array is untouched
    assert np.shares_memory(v, a) and v.dtype == a.dtype and v.shape == a.shape
    a[0] = 7.0
    assert v[0] == 7.0


def test_a_read_only_array_is_returned_as_it_is():
    a = np.arange(5.0)
    a.setflags(write=False)
    assert readonly(a) is a
