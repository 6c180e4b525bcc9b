"""The survivors of issue 28's mutation audit: for each single-site change that every test
passed, the test that fails under it, and the tests of the same kind around it (the exact
limit, both sides of a boundary, a second start). The broad-phase survivor is in
``tests/engine/test_broadphase.py``, the command-line ones in ``tests/test_hardening.py``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

import coevo
from coevo.cli import main
from coevo.critters.species import breed_unique
from coevo.lang.generate import GeneratorConfig
from coevo.lang.program import parse
from coevo.lang.variation import VariationConfig
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.operators import random_layout
from coevo.layouts.validity import check_layout
from coevo.limits import MAX_SEED, TriesExhaustedError, check_max
from coevo.pools import selection
from coevo.pools.pool import Pool
from coevo.runs.checkpoint import pack_array, pack_records, unpack_records
from coevo.world.course import Course, box_walls

# -- critters/species.py: the size limit of the Python breeding path ------------------------


def _pool_of_size(size_of_each: int) -> Pool:
    """Programs of exactly ``size_of_each`` nodes (a chain of ``turn``s around a constant)."""
    pool: Pool = Pool(key=lambda p: p.text)
    for k in range(12):
        text = "(turn " * (size_of_each - 1) + f"{0.01 * (k + 1):.2f}" + ")" * (size_of_each - 1)
        prog = parse(text)
        assert len(prog) == size_of_each
        pool.add(prog, k, float(k))
    return pool


@pytest.mark.parametrize("size", [2, 5])
def test_a_child_of_exactly_max_size_nodes_is_kept_on_the_python_path(size):
    """Mutant species.py:144 (``> max_size`` to ``>=``): with mutation on, breeding runs in
    Python; a copy of the mother with one constant changed has her size, here exactly
    ``max_size``, and must be accepted; with ``max_size`` one less, none can be."""
    pool = _pool_of_size(size)
    gen = GeneratorConfig(max_size=20)
    var = VariationConfig(crossover_rate=0.0, mutation_rate=1.0, mutations=("constant",),
                          max_size=size)
    kids, parents = breed_unique(np.random.default_rng(1), pool, 4, selection.SELECTION[
        "tournament"], 3, var, gen, 50)
    assert [len(k) for k in kids] == [size] * 4 and parents.shape == (4, 2)
    assert all(k.text not in pool for k in kids)
    with pytest.raises(TriesExhaustedError):
        breed_unique(np.random.default_rng(1), pool, 1, selection.SELECTION["tournament"], 3,
                     dataclasses.replace(var, max_size=size - 1), gen, 50)


# -- runs/checkpoint.py: a damaged checkpoint's record lengths ------------------------------

RECORDS = [[(3, 0.5), (4, 0.25)], [], [(7, 1.0), (8, 0.0), (9, 0.125)]]


def test_records_round_trip_with_an_empty_record():
    records, values = unpack_records(pack_records(RECORDS))
    assert records == RECORDS and values == [[0.5, 0.25], [], [1.0, 0.0, 0.125]]


@pytest.mark.parametrize("lengths", [[3, -1, 3], [-2, 4, 3], [2, 0, 2], [2, 0, 4]])
def test_record_lengths_that_do_not_describe_the_records_are_refused(lengths):
    """Mutant loop.py:611 (negative lengths no longer refused): ``[3, -1, 3]`` sums to the 5
    scores, as the real ``[2, 0, 3]`` does, yet holds a negative; a sum that is off (``[2, 0,
    2]``) is refused as before."""
    packed = dict(pack_records(RECORDS))
    packed["lengths"] = pack_array(np.array(lengths), "<i8")
    with pytest.raises(ValueError, match="records: "):
        unpack_records(packed)


# -- layouts/validity.py: start clearance of a moving layout, every start ------------------

TWO_STARTS = LayoutConfig(starts=((20.0, 4.0, 0.25), (20.0, 30.0, 0.75)))
#: a segment 3 above the second start, swinging 2 up and down: within 1 of it at one end
SWING = np.array([[0.0, 1.0, 2.0, 50.0, 0.0, 0.0, 0.0, 0.0]])


@pytest.mark.parametrize("which", [0, 1])
def test_a_moving_segment_swept_over_either_of_two_starts_is_refused(which):
    """Mutant validity.py:407 (the least clearance over the starts to the greatest): a
    layout clear of one start and swept over the other is refused, whichever is swept."""
    y = (4.0, 30.0)[which] + 3.0
    seg = np.array([[15.0, y, 25.0, y]])
    assert check_layout(Layout(seg), TWO_STARTS) is None  # at rest: 3 from it
    assert check_layout(Layout(seg, motion=SWING), TWO_STARTS) == "start_clearance"
    calm = SWING.copy()
    calm[0, 2] = 0.5  # sweeps 2.5 .. 3.5 from it: clear of both
    assert check_layout(Layout(seg, motion=calm), TWO_STARTS) is None


def test_a_static_segment_near_the_second_start_is_refused():
    seg = np.array([[15.0, 31.5, 25.0, 31.5]])  # 1.5 from the second start
    assert check_layout(Layout(seg), TWO_STARTS) == "start_clearance"
    first_only = dataclasses.replace(TWO_STARTS, starts=TWO_STARTS.starts[:1])
    assert check_layout(Layout(seg), first_only) is None


# -- analysis/suite.py: a start near the line through a segment ----------------------------

def _course_with_start(offset: float) -> Course:
    """A walled 40 x 40 course, one segment on the line y = 10 far from the starts, and a
    start ``offset`` above that line (the other starts well clear of every line)."""
    segs = np.vstack([box_walls(0, 0, 40, 40), [[30.0, 10.0, 36.0, 10.0]]])
    starts = np.array([[10.0, 10.0 + offset, 0.25], [10.0, 25.3, 0.5], [25.7, 30.2, 0.0]])
    return Course("probe", segs, starts, arena=(0.0, 0.0, 40.0, 40.0))


@pytest.mark.parametrize(("offset", "expected"), [
    (0.0, "start_on_line"), (0.03, "start_on_line"), (-0.03, "start_on_line"),
    (0.049, "start_on_line"), (0.051, None), (0.3, None)])
def test_start_on_line_tolerance(offset, expected):
    """Mutant suite.py:144 (0.05 to 0.005): a start 0.03 from a segment's line is on it."""
    from coevo.analysis.suite import check_starts

    assert check_starts(_course_with_start(offset)) == expected


# -- limits.py: the seed's lower bound -----------------------------------------------------

def test_seed_bounds_are_inclusive():
    """Mutant limits.py:52 (``value < low`` to ``<=``): 0 is a seed, as the README says;
    so is the largest; one past either end is refused."""
    check_max("seed", 0, MAX_SEED, low=0)
    check_max("seed", MAX_SEED, MAX_SEED, low=0)
    with pytest.raises(ValueError, match="at least 0"):
        check_max("seed", -1, MAX_SEED, low=0)
    with pytest.raises(ValueError, match="above its maximum"):
        check_max("seed", MAX_SEED + 1, MAX_SEED, low=0)


def test_a_run_with_seed_0(tmp_path, capsys):
    out = tmp_path / "s0"
    assert main(["run", "bilat-pool-1", "--seed", "0", "--out", str(out), "--set",
                 "pool_size=20", "--set", "individuals=30", "--set", "summary_every=10"]) == 0
    assert "seed = 0" in (out / "config.toml").read_text()
    from coevo.runs.kinds import load_experiment

    assert load_experiment("bilat-pool-1", MAX_SEED)[1].seed == MAX_SEED


# -- driver: the births table's parents are mother, then father --------------------

def _nodes(p) -> list[tuple]:
    return list(zip(p.op.tolist(), p.arity.tolist(), p.value.tolist(), strict=True))


def _crossed_from(child, mother, father) -> bool:
    """Whether ``child`` is ``mother`` with one subtree replaced by a subtree of
    ``father`` (what crossover makes: the root's side is the mother's)."""
    c, m, f = _nodes(child), _nodes(mother), _nodes(father)
    msize, fsize = mother.size.tolist(), father.size.tolist()
    subtrees = {tuple(f[j:j + fsize[j]]) for j in range(len(f))}
    for i in range(len(m)):
        head, tail = m[:i], m[i + msize[i]:]
        if c[:i] == head and (not tail or c[-len(tail):] == tail) \
                and len(c) >= len(head) + len(tail) \
                and tuple(c[i:len(c) - len(tail)]) in subtrees:
            return True
    return False


def test_births_parents_are_mother_then_father(tmp_path):
    """Mutant loop.py:474 (``parent_a`` and ``parent_b`` swapped): a critter child (crossover,
    no mutation) is its ``parent_a`` with a subtree of its ``parent_b`` put in."""
    out = tmp_path / "co"
    assert main(["run", "hosts-parasites-mean", "--out", str(out), "--set",
                 "critters.pool_size=30", "--set", "layouts.pool_size=6", "--set", "epochs=2",
                 "--set", "critters.batch_size=10", "--set", "layouts.batch_size=3"]) == 0
    births = coevo.read_table(out, "births")
    crit = births[births["pool"] == "critter"].set_index("id")
    bred = crit[crit["parent_a"] >= 0]
    assert len(bred) >= 40
    told = 0
    for row in bred.itertuples():
        child = parse(row.genome)
        mother, father = (parse(crit.loc[row.parent_a, "genome"]),
                          parse(crit.loc[row.parent_b, "genome"]))
        assert _crossed_from(child, mother, father), row
        told += not _crossed_from(child, father, mother)
    assert told >= 10  # births the order is visible in (not symmetric)


# -- layouts/operators.py: blinking without oscillation ------------------------------------

def test_blinking_without_oscillation_makes_moving_layouts():
    """Mutant operators.py:92 (blink-only layouts made static)."""
    cfg = LayoutConfig(p_oscillate=0.0, p_blink=1.0)
    for seed in range(3):
        lay, _ = random_layout(np.random.default_rng(seed), cfg)
        assert lay.motion is not None
        assert (lay.motion[:, 5] > 0).all() and (lay.motion[:, 2:4] == 0).all()
    still, _ = random_layout(np.random.default_rng(0), LayoutConfig())
    assert still.motion is None
    swing, _ = random_layout(np.random.default_rng(0), LayoutConfig(p_oscillate=1.0))
    assert swing.motion is not None and (swing.motion[:, 3] > 0).all()
    assert (swing.motion[:, 5] == 0).all()


# -- studies/sweep.py: the order a sweep submits its runs ----------------------------------

def test_a_sweep_submits_seed_major(tmp_path, monkeypatch):
    """Mutant sweep.py:264 (seed-major order to file order): the first runs cover every
    condition; within a seed, the study's order."""
    from coevo.studies import load_study
    from coevo.studies.sweep import _order

    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text('study = "s"\nexperiments = ["bilat-pool-1"]\n'
                                     'seeds = [3, 1, 2]\n[grid]\naggregate = ["mean", "min"]\n'
                                     'step_limit = [100, 200]\n')
    study = load_study("s.toml")
    runs = study.runs()
    assert [r.run_id for r in runs][:3] == [
        "aggregate=mean,step_limit=100/seed-3", "aggregate=mean,step_limit=100/seed-1",
        "aggregate=mean,step_limit=100/seed-2"]  # the manifest's order: condition-major
    order = [(r.seed, r.condition.name) for r in _order(runs)]
    conds = [c.name for c in study.conditions()]
    assert order == [(s, c) for s in (1, 2, 3) for c in conds]
    assert pd.Series([s for s, _ in order]).is_monotonic_increasing
