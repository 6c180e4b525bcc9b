"""The benchmark (docs/benchmark.md): every course of both published splits valid, with
starts clear and a witness per start that both engines replay for 300 steps; the splits
frozen; seeds of the splits and of training disjoint; discrimination on the test split
(constant turners and the straight runner fail, the wall follower passes); the command."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from coevo.analysis.suite import reference_critters
from coevo.arrays import readonly
from coevo.bench import families, splits
from coevo.bench.critters import bench_critters
from coevo.bench.evaluate import evaluate_bench
from coevo.cli import main
from coevo.engine.numba_engine import replay_turns
from coevo.engine.reference import replay_reference
from coevo.engine.trial import CAUSES, STEP_LIMIT
from coevo.world.course import box_walls

SPLITS = ("bench-v1/test", "bench-v1/validation")
CORRIDORS = ("ring", "network")


@pytest.fixture(scope="module")
def test_split():
    return splits.load_split("bench-v1/test")


@pytest.mark.parametrize("name", SPLITS)
def test_every_course_valid_with_witnesses_in_both_engines(name):
    courses = splits.load_split(name)
    assert len(courses) >= 60
    assert sum(len(bc.course.starts) for bc in courses) == 3 * len(courses)
    for bc in courses:
        assert splits.check_bench_course(bc, ("numba", "reference")) is None, bc.name
        for i, w in enumerate(bc.witnesses):
            assert len(w) == STEP_LIMIT and max(abs(t) for t in w) <= 0.075
            assert splits.replay(bc, i, "numba") == (STEP_LIMIT, "survived")
            assert splits.replay(bc, i, "reference") == (STEP_LIMIT, "survived")


@pytest.mark.parametrize("name", SPLITS)
def test_composition(name):
    courses = splits.load_split(name)
    fams = {bc.family for bc in courses}
    assert set(families.FAMILIES) == fams
    sides = np.array([bc.course.arena[2] - bc.course.arena[0] for bc in courses])
    assert sides.min() >= 16 and sides.max() <= 60
    assert (sides <= 24).sum() * 3 >= len(courses)
    opens = sides[[bc.family == "open" for bc in courses]]
    assert opens.min() >= 20
    for bc in courses:
        assert bc.name == f"{bc.family}-{bc.seed}"
        assert 1 <= bc.coverage_max <= splits.COVERAGE_CAP
        # starts clear of every segment, walls included
        d = np.hypot(*(bc.course.starts[:, None, :2] - bc.course.segments[None, :, :2]).T)
        assert d.min() > 0


def test_seed_ranges_disjoint_and_train_draws():
    seeds = {s for split in splits.SPLIT_SEEDS for _, s in splits.split_plan(split)}
    test = {s for _, s in splits.split_plan("test")}
    val = {s for _, s in splits.split_plan("validation")}
    assert not test & val and max(seeds) < splits.TRAIN_BASE
    bc = splits.train_course("open", 3)
    assert bc.seed == splits.TRAIN_BASE + 3 and bc.family == "open"
    assert splits.check_bench_course(bc) is None
    rng = np.random.Generator(np.random.PCG64(7))
    a = splits.sample_train(rng, 2, families=["open", "rooms"])
    b = splits.sample_train(np.random.Generator(np.random.PCG64(7)), 2, families=["open", "rooms"])
    assert [c.to_json() for c in a] == [c.to_json() for c in b]
    assert all(c.seed >= splits.TRAIN_BASE for c in a)
    with pytest.raises(splits.BenchError, match="index"):
        splits.train_course("open", -1)


def test_a_split_course_is_its_family_and_seed_drawn_again():
    for path in ("test/open-100000.json", "validation/rooms-200001.json"):
        bc = splits.read_course(splits.ROOT / "bench-v1" / path)
        again = splits.make_course(bc.family, bc.seed)
        assert again.to_json() == (splits.ROOT / "bench-v1" / path).read_text()


def test_splits_frozen(tmp_path, monkeypatch):
    assert splits.check_frozen("bench-v1") is None
    assert splits.CURRENT in splits.VERSIONS
    # a changed course file without a new version is caught
    shutil.copytree(splits.ROOT / "bench-v1", tmp_path / "bench-v1")
    monkeypatch.setattr(splits, "ROOT", tmp_path)
    p = tmp_path / "bench-v1" / "test" / "ring-100000.json"
    data = json.loads(p.read_text())
    data["starts"][0][0] += 0.001
    p.write_text(json.dumps(data))
    assert splits.check_frozen("bench-v1") == "bench-v1/test/ring-100000.json: changed"
    with pytest.raises(splits.BenchError, match="frozen"):
        splits.write_split("bench-v1", "test")


def test_replays_agree_on_deaths():
    segs = readonly(box_walls(0, 0, 10, 10))  # read-only, as a course's (the runs' signature)
    for turns, want in [([0.0] * 40, (16, "collision")),          # 1.5 + 0.5 k <= 9.5
                        ([0.0, 0.0751], (1, "whiplash")),
                        ([0.0, float("nan")], (1, "error")),
                        ([0.075] * 300, (300, "survived"))]:
        start = (5.0, 5.0, 0.0) if want[1] == "survived" else (1.5, 5.0, 0.0)
        n, c = replay_turns(segs, *start, np.asarray(turns))
        assert (int(n), CAUSES[int(c)]) == want
        assert replay_reference(turns, segs, start) == want


# ----------------------------------------------------------------- discrimination

def _constant_turners() -> dict[str, str]:
    """Net turns from -0.075 to 0.075 by 0.0025 (and a few off that grid): by one call
    where it can (|r| <= 0.05), else 0.05 plus the rest; every 0.01 also split in two equal
    calls. (Two calls whose sum rounds above 0.075, as 0.05 + 0.025 does, die of whiplash
    at the first step: still constant turners, and still held to the bounds.)"""
    rates = sorted({*np.round(np.arange(-0.075, 0.07501, 0.0025), 4), 0.0013, -0.0037,
                    0.0111, -0.0333, 0.0666})
    out = {}
    for r in rates:
        r = float(r)
        if abs(r) <= 0.05:
            out[f"one {r}"] = f"(turn {r})"
        else:
            a = 0.05 if r > 0 else -0.05
            out[f"two {r}"] = f"(+ (turn {a}) (turn {round(r - a, 4)}))"
    for r in np.round(np.arange(-0.07, 0.07001, 0.01), 4):
        out[f"halves {r}"] = f"(+ (turn {r / 2}) (turn {r / 2}))"
    return out


def test_discrimination_on_the_test_split(test_split):
    progs = {"straight": "(turn 0)", **_constant_turners(),
             "wall-follower": reference_critters()["wall-follower"]}
    ev = evaluate_bench(progs, test_split)
    t = ev.trials
    corr = t[t.family.isin(CORRIDORS)].groupby("program").survived.mean()
    for name, h in ev.headlines.items():
        if name == "wall-follower":
            continue
        assert h["generalisation"] <= 0.1, name
        assert corr[name] <= 0.3, name
    assert ev.headlines["wall-follower"]["generalisation"] >= 0.4


def test_headline_is_the_mean_of_paper_times_coverage(test_split):
    ev = evaluate_bench({"c": "(turn 2)"}, test_split[:8])
    t = ev.trials
    cmax = {bc.name: bc.coverage_max for bc in test_split[:8]}
    cov = np.minimum(1, t.cells / t.course.map(cmax))
    np.testing.assert_allclose(t.coverage, cov)
    h = ev.headlines["c"]
    assert h["generalisation"] == pytest.approx((t.score * cov).mean())
    assert h["survival"] == pytest.approx(t.survived.mean())
    worst = min(h["families"], key=lambda f: h["families"][f]["generalisation"])
    assert h["worst_family"] == worst and h["trials"] == len(t) == 24


def test_bench_critters_named():
    crit = bench_critters(random=2)
    assert {"wall-follower", "wall-follower-v0", "straight", "circler-0.05",
            "two-call-0.07", "random-1", "random-2"} <= set(crit)


def test_evaluate_command(capsys):
    assert main(["evaluate", "(turn 0)", "--suite", "bench-v1/validation", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"generalisation", "survival", "trials", "families"}
    assert out["trials"] == 192 and set(out["families"]) == set(families.FAMILIES)
    assert all(set(v) == {"generalisation", "survival"} for v in out["families"].values())
    assert main(["evaluate", "(turn 0)", "--suite", "bench-v1/test"]) == 0
    assert "| generalisation |" in capsys.readouterr().out
    assert main(["evaluate", "(turn 0)", "--suite", "bench-v7/test"]) == 2
    assert "unknown benchmark 'bench-v7'" in capsys.readouterr().err
    assert main(["evaluate", "(turn 0)", "--suite", "bench-v1/test", "--aggregate", "min"]) == 2
    assert "--aggregate: not with a benchmark split" in capsys.readouterr().err
