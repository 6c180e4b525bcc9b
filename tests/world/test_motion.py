"""Course files with moving and blinking segments (docs/dynamics.md): format, errors, round trip."""

from __future__ import annotations

import json

import numpy as np
import pytest

from coevo.world.course import Course, CourseError, course, segments_at


def _write(tmp_path, motion, segments=None, **extra):
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"arena": [0, 0, 20, 20], "segments": segments or [[5, 5, 10, 5],
                                                                               [5, 12, 10, 12]],
                             "starts": [[2, 2, 0.25]], "motion": motion, **extra}))
    return p


def test_motion_entries_load_walls_static(tmp_path):
    p = _write(tmp_path, [{"oscillate": {"direction": [0, 2], "amplitude": 1.5, "period": 40,
                                         "phase": 0.25}},
                          {"blink": {"period": 10, "duty": 0.3}}])
    c = course(p)
    assert c.motion.shape == (6, 8)
    assert (c.motion[:4] == 0).all()  # the walls added by the loader never move
    assert c.motion[4].tolist() == [0.0, 1.0, 1.5, 40.0, 0.25, 0.0, 0.0, 0.0]
    assert c.motion[5].tolist() == [0.0, 0.0, 0.0, 0.0, 0.0, 10.0, 0.3, 0.0]
    back = tmp_path / "back.json"
    back.write_text(c.to_json())
    c2 = course(back)
    assert np.array_equal(c2.segments, c.segments) and np.array_equal(c2.motion, c.motion)


def test_all_static_motion_is_none(tmp_path):
    assert course(_write(tmp_path, [None, None])).motion is None
    assert Course("x", np.zeros((1, 4)), np.zeros((0, 3)), motion=np.zeros((1, 8))).motion is None


@pytest.mark.parametrize("motion, words", [
    ([None], "one per segment"),
    ([None, {"spin": 1}], "segment 1 motion"),
    ([None, {"blink": {"period": 10, "duty": 0}}], "segment 1 motion: blink needs"),
    ([None, {"blink": {"period": -1}}], "segment 1 motion"),
    ([{"oscillate": {"direction": [0, 0], "amplitude": 1, "period": 5}}, None],
     "segment 0 motion: oscillate needs a non-zero direction"),
    ([{"oscillate": {"direction": [0, 1], "amplitude": 1, "period": 5, "phase": 1.0}}, None],
     "segment 0 motion"),
    ([{"oscillate": {"direction": [0, 1], "amplitude": 6, "period": 5}}, None],
     "segment 0 motion: the segment leaves the arena"),
    ([{"oscillate": {"direction": [0, 1], "amplitude": "big", "period": 5}}, None],
     "segment 0 motion"),
])
def test_bad_motion_is_one_line_naming_file_and_segment(tmp_path, motion, words):
    p = _write(tmp_path, motion)
    with pytest.raises(CourseError) as e:
        course(p)
    msg = str(e.value)
    assert "\n" not in msg and str(p) in msg and words in msg


def test_segments_at_follows_the_formula():
    segs = np.array([[0.0, 0.0, 1.0, 0.0]])
    mot = np.array([[0.0, 1.0, 2.0, 40.0, 0.0, 10.0, 0.5, 0.0]])
    at0, on0 = segments_at(segs, mot, 0.0)
    at10, _ = segments_at(segs, mot, 10.0)  # a quarter period: sin = 1 exactly
    _, on6 = segments_at(segs, mot, 6.0)
    assert at0.tolist() == segs.tolist() and on0[0]
    assert at10.tolist() == [[0.0, 2.0, 1.0, 2.0]]
    assert not on6[0]
