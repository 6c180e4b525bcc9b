"""Figures of moving courses: static figures show the swept band and dashed blinking
segments; each animation frame shows the segments where they are at that time."""

from __future__ import annotations

import gc
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np
from matplotlib.collections import LineCollection, PolyCollection

import coevo
from coevo.analysis.animate import trial_animation
from coevo.analysis.plots import draw_course, new_figure
from coevo.cli import main
from coevo.world.course import Course, segments_at


def _moving() -> Course:
    c = coevo.course("bilateral")
    mot = np.zeros((len(c.segments), 8))
    mot[5] = (0.0, 1.0, 1.5, 37.0, 0.3, 0.0, 0.0, 0.0)
    mot[8] = (0.0, 0.0, 0.0, 0.0, 0.0, 7.0, 0.5, 0.0)
    return Course("moving", c.segments, c.starts, arena=c.arena, motion=mot)


def test_static_figure_shows_bands_and_dashes():
    c = _moving()
    _, axes = new_figure()
    draw_course(axes[0, 0], c.segments, c.arena, motion=c.motion)
    bands = [x for x in axes[0, 0].collections if isinstance(x, PolyCollection)]
    lines = [x for x in axes[0, 0].collections if isinstance(x, LineCollection)]
    assert len(bands) == 1 and len(bands[0].get_paths()) == 1
    styles = lines[0].get_linestyles()
    assert len(lines) == 1 and styles[8] != styles[0]  # the blinking one is dashed


def test_animation_frames_show_the_segments_at_their_time():
    c = _moving()
    trial = coevo.simulate("(turn 0.01)", c)
    fig, anim = trial_animation(trial, c, "t", every=1)
    moving = [x for x in fig.axes[0].collections if isinstance(x, LineCollection)][-1]
    for k in (0, 3, 10):
        anim._func(k)
        want, on = segments_at(c.segments, c.motion, float(k))
        got = np.asarray([p.vertices.ravel() for p in moving.get_paths()])
        assert np.allclose(got, want[on])
        assert len(got) == on.sum()
    # drawn frame by frame above, which matplotlib does not count as rendered: its
    # finaliser's "deleted without rendering" warning is this test's, not a later one's
    plt.close(fig)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "Animation was deleted", UserWarning)
        del anim, fig, moving
        gc.collect()


def test_animate_command_takes_noise(tmp_path, capsys):
    c = _moving()
    path = tmp_path / "m.json"
    path.write_text(c.to_json())
    out = tmp_path / "a.gif"
    assert main(["animate", "(turn 0.01)", "--course", str(path), "--sensor-noise", "0.1",
                 "--motor-noise", "0.01", "--seed", "2", "--every", "50", "--out",
                 str(out)]) == 0
    assert out.stat().st_size > 0
