"""Courses and the shared geometry: shipped names, course files, the heading vector."""

from __future__ import annotations

import json

import numpy as np
import pytest

from coevo.world.course import CourseError, box_walls, course, load_course
from coevo.world.geometry import heading_vector


def test_unknown_course_names_the_shipped_ones():
    with pytest.raises(CourseError, match="unknown course 'nowhere'; shipped courses: .*bilateral"):
        course("nowhere")


def test_interior_only_file_gets_the_arena_walls(tmp_path):
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"arena": [0, 0, 10, 10], "segments": [[2, 2, 8, 2]],
                             "starts": [[5, 5, 0.25]]}))
    c = load_course(p)
    assert len(c.segments) == 5
    assert {tuple(w) for w in box_walls(0, 0, 10, 10).tolist()} <= \
        {tuple(s) for s in c.segments.tolist()}
    p.write_text(json.dumps({"arena": [0, 0, 10, 10], "walls": False,
                             "segments": [[2, 2, 8, 2]], "starts": [[5, 5, 0.25]]}))
    assert len(load_course(p).segments) == 1


@pytest.mark.parametrize("h, v", [(0.0, (1.0, 0.0)), (0.25, (0.0, 1.0)), (0.5, (-1.0, 0.0)),
                                  (0.75, (0.0, -1.0)), (-0.25, (0.0, -1.0)), (3.0, (1.0, 0.0))])
def test_heading_vector_is_quadrant_exact(h, v):
    assert heading_vector(h) == v


def test_heading_vector_is_a_unit_vector():
    for h in np.linspace(-2, 2, 1001):
        x, y = heading_vector(float(h))
        assert abs(np.hypot(x, y) - 1.0) < 1e-15
