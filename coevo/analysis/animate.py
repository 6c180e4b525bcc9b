"""A trial as an animation (``coevo animate``): the course, and the critter moving along its
trail, written as a GIF (Pillow) or an MP4 (ffmpeg, where installed) through
``matplotlib.animation``."""

from __future__ import annotations

from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
from matplotlib.collections import LineCollection, PolyCollection

from coevo.analysis.plots import CASE_COLORS, COLUMN_WIDTH, STYLE, critter_triangles, draw_course
from coevo.analysis.plots import new_figure as _new_figure
from coevo.runs.config import ConfigError
from coevo.world.course import segments_at


def trial_animation(trial, course, title: str = "", every: int = 1, fps: int = 20):
    """``(Figure, FuncAnimation)`` of ``trial`` on ``course``: the trail so far as a line,
    the critter as a triangle, the step count in the title. On a moving course (``motion``)
    frame ``k`` shows the segments where they are at time ``k`` (the pose after step ``k``
    is tested against them), a blinking segment only while it exists."""
    fig, axes = _new_figure(COLUMN_WIDTH, COLUMN_WIDTH)
    ax = axes[0, 0]
    trail = np.asarray(trial.trail)
    frames = list(range(0, len(trail), max(1, every)))
    if frames[-1] != len(trail) - 1:
        frames.append(len(trail) - 1)
    with mpl.rc_context(STYLE):
        motion = getattr(course, "motion", None)
        if motion is None:
            draw_course(ax, course.segments, course.arena)
            moving = None
        else:
            draw_course(ax, np.zeros((0, 4)), course.arena)
            moving = LineCollection([], colors="black", linewidths=1.0, capstyle="round",
                                    zorder=1)
            ax.add_collection(moving)
        (line,) = ax.plot([], [], color=CASE_COLORS[0], linewidth=0.8)
        body = PolyCollection([], facecolors=CASE_COLORS[0], edgecolors="none", zorder=3)
        ax.add_collection(body)
        head = ax.set_title("", fontsize=STYLE["axes.labelsize"])

    def draw(k: int):
        if moving is not None:
            segs, on = segments_at(course.segments, motion, float(k))
            moving.set_segments(segs[on].reshape(-1, 2, 2))
        line.set_data(trail[: k + 1, 0], trail[: k + 1, 1])
        body.set_verts(critter_triangles(trail[k: k + 1]))
        end = f", {trial.cause}" if k == len(trail) - 1 and trial.cause != "survived" else ""
        head.set_text(f"{title}\nstep {k} of {trial.step_limit}{end}".strip())
        return line, body, head

    anim = FuncAnimation(fig, draw, frames=frames, interval=1000 / fps, blit=False)
    return fig, anim


def run_course(folder: str | Path):
    """The course a run folder's champion is animated on by default: a coevolution run's
    last champion layout (which ``coevo.course`` reads), else the course of a single-pool
    run's first fitness case (its own course, not a fixed one)."""
    from coevo.runs.folder import RunFolder
    from coevo.world.course import course

    folder = RunFolder(folder)
    layouts = list(folder.champion_files("layout").values())  # in epoch order
    if layouts:
        return course(layouts[-1])
    cases = folder.read_config().get("cases") or [{}]
    name = cases[0].get("course", "bilateral") if isinstance(cases[0], dict) else "bilateral"
    return course(name)


def check_output(path: str | Path) -> None:
    """Refuse an output that cannot be written (before any animation is built: one that is
    built and never saved makes matplotlib warn)."""
    path = Path(path)
    if path.suffix == ".mp4":
        if not FFMpegWriter.isAvailable():
            raise ConfigError(f"{path}: writing MP4 needs ffmpeg, which is not installed; "
                              "write a .gif instead")
    elif path.suffix != ".gif":
        raise ConfigError(f"{path}: an animation is written as .gif or .mp4")
    if path.is_dir():
        raise ConfigError(f"{path}: is a folder; give --out a file name ending .gif or .mp4")
    above = next((q for q in path.parents if q.exists()), None)
    if above is not None and not above.is_dir():
        raise ConfigError(f"{path}: {above} is a file, not a folder; give --out a path in a "
                          "folder")


def save_animation(anim, path: str | Path, fps: int = 20) -> Path:
    """Write ``anim`` to ``path``: ``.gif`` with Pillow, ``.mp4`` with ffmpeg."""
    path = Path(path)
    check_output(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = PillowWriter(fps=fps) if path.suffix == ".gif" else FFMpegWriter(fps=fps)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    anim.save(tmp, writer=writer)
    tmp.replace(path)
    return path
