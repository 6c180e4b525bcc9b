"""Coevolution with moving parasites and with noise: reproducible, and moving layouts are
played as moving courses."""

from __future__ import annotations

import numba as nb
import pandas as pd
from coevolution.test_remedies import EXP, config, run

import coevo
from coevo.runs.coevolve import load_coevolve_config
from coevo.runs.config import read_toml


def test_moving_parasites_with_noise_are_reproducible_and_move():
    cfg = config(**{"layouts.genome.p_oscillate": 0.8, "layouts.genome.p_blink": 0.4,
                    "noise.sensor": 0.05, "noise.motor": 0.005})
    loop, _, enc, births = run(cfg)
    _, _, enc2, births2 = run(cfg)
    pd.testing.assert_frame_equal(enc, enc2)
    pd.testing.assert_frame_equal(births, births2)
    lays = [g for g in loop.sides[1].pool.genomes]
    assert any(g.motion is not None for g in lays)
    # each encounter replays alone, with its key (seed, critter id, layout id, start index)
    crit = {i: g for i, g in zip(loop.sides[0].pool.ids, loop.sides[0].pool.genomes,
                                 strict=True)}
    lay = {i: g for i, g in zip(loop.sides[1].pool.ids, lays, strict=True)}
    starts = cfg.layouts.genome.starts
    done = 0
    for r in enc.itertuples():
        if r.critter_id in crit and r.layout_id in lay and r.epoch == 2:
            course = lay[r.layout_id].to_course(cfg.layouts.genome, "x")
            k = [tuple(s) for s in starts].index((r.start_x, r.start_y, r.start_heading))
            t = coevo.simulate(crit[r.critter_id], course, start=starts[k], sensor_noise=0.05,
                               motor_noise=0.005, seed=cfg.seed,
                               key=(r.critter_id, r.layout_id, k))
            assert (t.steps, t.cause) == (r.steps, r.cause)
            done += 1
    assert done > 0


def test_thread_count_does_not_change_a_moving_noisy_run():
    cfg = config(**{"layouts.genome.p_oscillate": 0.8, "noise.sensor": 0.05,
                    "noise.motor": 0.005})
    prev = nb.get_num_threads()
    try:
        nb.set_num_threads(1)
        _, _, one, _ = run(cfg)
        nb.set_num_threads(min(2, nb.config.NUMBA_NUM_THREADS))
        _, _, two, _ = run(cfg)
    finally:
        nb.set_num_threads(prev)
    pd.testing.assert_frame_equal(one, two)


def test_shipped_moving_experiment_loads():
    cfg = load_coevolve_config(read_toml(EXP / "hosts-parasites-moving.toml"), "x")
    assert cfg.layouts.genome.moving and not cfg.noise.on
    base = load_coevolve_config(read_toml(EXP / "hosts-parasites-mean.toml"), "x")
    assert not base.layouts.genome.moving
