"""Host-parasite coevolution: encounters on both sides, sampling, virulence, the run folder,
and resume after a real SIGKILL."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import checkpoint_value, run_and_kill

import coevo
from coevo.cli import main
from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.encounters import layout_score
from coevo.coevolution.sampling import Sampler, parse_sampling
from coevo.driver.compose import Coevolution
from coevo.driver.driver import fitness_entropy
from coevo.pools.aggregators import AGGREGATORS
from coevo.runs.checkpoint import pack_driver, unpack_driver
from coevo.runs.coevolve import load_coevolve_config
from coevo.runs.config import read_toml
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments" / "hosts-parasites-mean.toml"
TINY = ["--set", "critters.pool_size=30", "--set", "layouts.pool_size=10", "--set", "epochs=3",
        "--set", "critters.batch_size=8", "--set", "layouts.batch_size=3"]
TABLES = ("births", "encounters", "epochs", "rejections")


def tiny_config(**kw) -> CoevolveConfig:
    data = read_toml(EXP)
    data["critters"].update(pool_size=30, batch_size=8)
    data["layouts"].update(pool_size=10, batch_size=3)
    data["epochs"] = 3
    for k, v in kw.items():
        node = data
        *path, last = k.split(".")
        for p in path:
            node = node[p]
        node[last] = v
    return load_coevolve_config(data, "tiny")


def run_engine(cfg: CoevolveConfig):
    eng = Coevolution(cfg)
    logs = [eng.step()]
    while not eng.done:
        logs.append(eng.step())
    return eng, logs


def frames(logs, table):
    rows = [r for log in logs for r in getattr(log, table)]
    return pd.DataFrame(rows)


def test_shipped_configs_load():
    for name, agg in (("hosts-parasites-mean", "mean"), ("hosts-parasites-min", "min")):
        cfg = load_coevolve_config(
            read_toml(ROOT / "coevo" / "experiments" / f"{name}.toml"), name)
        assert cfg.aggregate == agg and cfg.critters.pool_size == 1000
        assert cfg.layouts.pool_size == 100 and cfg.encounters == 5
        # the engaged default (engagement-screening study)
        assert cfg.virulence == 0.75 and cfg.score == "paper_x_coverage"


@pytest.mark.parametrize("agg", ["mean", "min"])
def test_every_encounter_is_recorded_on_both_sides(agg):
    eng, logs = run_engine(tiny_config(aggregate=agg, virulence=1.0))
    enc = frames(logs, "encounters")
    assert (enc["layout_score"] == 1 - enc["score"]).all()  # zero-sum at virulence 1
    f = AGGREGATORS[agg]
    for side, col, other, score in ((eng.sides[0], "critter_id", "layout_id", "score"),
                                    (eng.sides[1], "layout_id", "critter_id", "layout_score")):
        for slot, ident in enumerate(side.pool.ids):
            mine = enc.loc[enc[col] == ident, [other, score]]
            # every score is kept with its opponent's id
            assert sorted(map(tuple, mine.to_numpy().tolist())) == sorted(side.records[slot])
            assert side.pool.fitness[slot] == pytest.approx(float(f(np.asarray(
                [v for _, v in side.records[slot]]))), abs=0)


def test_births_per_epoch_and_newborn_encounters():
    eng, logs = run_engine(tiny_config(**{"critters.births_per_epoch": 20}))
    births = frames(logs, "births")
    per = births[births["epoch"] > 0].groupby(["epoch", "pool"]).size().unstack()
    assert (per["critter"] == 20).all() and (per["layout"] == 10).all()
    enc = frames(logs, "encounters")
    newborn = enc[enc["initiator"] == "critter"].groupby("critter_id").size()
    assert (newborn == 5).all()
    assert set(newborn.index) == set(births.query("pool == 'critter' and epoch > 0")["id"])
    # ids are unique per pool, and every pool stays unique by genome
    assert not births.duplicated(["pool", "id"]).any()
    assert len(set(eng.sides[1].pool.keys)) == len(eng.sides[1].pool)
    assert len(set(eng.sides[0].pool.keys)) == len(eng.sides[0].pool)


def test_hall_of_fame_holds_one_champion_per_epoch():
    eng, logs = run_engine(tiny_config())
    assert [h["epoch"] for h in eng.sides[0].hof] == [0, 1, 2, 3]
    assert [h["epoch"] for h in eng.sides[1].hof] == [0, 1, 2, 3]
    for log, h in zip(logs, eng.sides[0].hof, strict=True):
        stats = {r["pool"]: r for r in log.stats}
        assert stats["critter"]["best"] == h["fitness"]
        assert stats["critter"]["champion_id"] == h["id"]


def test_hall_of_fame_sampling_meets_champions():
    eng, logs = run_engine(tiny_config(**{"critters.sampling": "hall_of_fame"}))
    enc = frames(logs, "encounters")
    champs = {h["id"] for h in eng.sides[1].hof}
    later = enc[(enc["initiator"] == "critter") & (enc["epoch"] >= 1)]
    assert set(later["layout_id"]) <= champs


def test_sampling_rules_parse_and_mix():
    names, w = parse_sampling("uniform:3,hall_of_fame:1")
    assert names == ("uniform", "hall_of_fame") and w.tolist() == [0.75, 0.25]
    for bad, match in (("crowd", "unknown sampling rule 'crowd'"), ("uniform:x", "not a number"),
                       ("uniform:-1", "positive"), ("", "empty")):
        with pytest.raises(ValueError, match=match):
            parse_sampling(bad)
    s = Sampler("tournament", 5)
    fit = np.arange(50, dtype=float)
    picks = s.draw(np.random.default_rng(0), fit, 0, 5)
    assert len({p for p in picks}) == 5 and np.mean([i for _, i in picks]) > 30
    mix = Sampler("uniform:0.5,hall_of_fame:0.5", 5)
    kinds = [w for w, _ in mix.draw(np.random.default_rng(1), fit, 3, 200)]
    assert 60 < kinds.count("hof") < 140


def test_reduced_virulence():
    s = np.array([1.0, 0.75, 0.5, 0.25, 0.0])
    assert layout_score(s, 1.0).tolist() == (1 - s).tolist()
    v = layout_score(s, 0.75)
    assert v[1] == pytest.approx(2 * 0.25 / 0.75 - 0.25**2 / 0.75**2)
    assert v.argmax() == 3  # peaks at x = 1 - s = 0.75, a total rout (s = 0) pays less
    assert v[4] < v[3]
    with pytest.raises(ValueError, match="virulence"):
        CoevolveConfig(virulence=0.3)


def test_epoch_champion_and_hall_of_fame_are_the_best():
    eng = Coevolution(tiny_config(epochs=2))
    while not eng.done:
        log = eng.step()
        stats = {r["pool"]: r for r in log.stats}
        for side in eng.sides:
            f, ids = side.pool.fitness, np.asarray(side.pool.ids)
            best = f.max()
            earliest = int(ids[f == best].min())
            assert len(set(f.tolist())) > 1  # so the best is not any member
            assert stats[side.name]["best"] == best > np.median(f)
            assert stats[side.name]["champion_id"] == earliest
            assert side.hof[-1] == {"epoch": log.epoch, "id": earliest, "fitness": best}
            ident, genome = log.champions[side.name]
            assert ident == earliest
            assert side.species.key(genome) == side.pool.keys[side.slot_of[earliest]]


def _logs_equal(a, b) -> None:
    for t in ("births", "encounters", "stats"):
        pd.testing.assert_frame_equal(frames(a, t), frames(b, t))


def test_state_round_trip_continues_exactly():
    cfg = tiny_config(epochs=4)
    _, whole = run_engine(cfg)
    first = Coevolution(cfg)
    logs = [first.step(), first.step()]
    # through JSON, as a checkpoint is
    state = json.loads(json.dumps(pack_driver(first.snapshot())))
    again = Coevolution(cfg)
    again.load(unpack_driver(state))
    while not again.done:
        logs.append(again.step())
    _logs_equal(whole, logs)


def test_state_round_trip_needs_the_rng_restored():
    cfg = tiny_config(epochs=3)
    _, whole = run_engine(cfg)
    first = Coevolution(cfg)
    logs = [first.step(), first.step()]
    state = json.loads(json.dumps(pack_driver(first.snapshot())))
    state["rng"] = Coevolution(cfg).snapshot()["rng"]  # as if the RNG were not restored
    again = Coevolution(cfg)
    again.load(unpack_driver(state))
    while not again.done:
        logs.append(again.step())
    with pytest.raises(AssertionError):
        _logs_equal(whole, logs)


def test_fitness_entropy():
    assert fitness_entropy(np.zeros(10)) == 0.0
    assert fitness_entropy(np.linspace(0, 0.999, 100)) == pytest.approx(np.log2(100))


def test_same_seed_same_tables_other_seed_differs(tmp_path):
    outs = []
    for name, extra in (("a", []), ("b", []), ("c", ["--seed", "7"])):
        out = tmp_path / name
        assert main(["run", str(EXP), "--out", str(out), *TINY, *extra]) == 0
        outs.append(out)
    for t in TABLES:
        pd.testing.assert_frame_equal(read_table(outs[0], t), read_table(outs[1], t))
    other = read_table(outs[2], "births")["genome"]
    assert not read_table(outs[0], "births")["genome"].equals(other)


def test_run_folder_contents(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(EXP), "--out", str(out), *TINY]) == 0
    for t in TABLES:
        assert (out / f"{t}.parquet").is_dir()
    births = read_table(out, "births")
    assert set(births["pool"]) == {"critter", "layout"}
    crit = births[births["pool"] == "critter"]
    # every genome is a program in its printed form, of the size recorded
    for g, size in zip(crit["genome"], crit["size"], strict=True):
        p = coevo.parse(g)
        assert str(p) == g and len(p) == size
    lay = births[births["pool"] == "layout"]
    for g, size in zip(lay["genome"], lay["size"], strict=True):
        assert len(json.loads(g)) == size
    ep = read_table(out, "epochs")
    assert sorted(ep["epoch"].unique()) == [0, 1, 2, 3]
    lay = ep[ep["pool"] == "layout"]
    assert (lay["mean_size"] >= 1).all() and (lay["mean_material"] > 0).all()
    for e in range(4):
        c = coevo.course(out / "champions" / f"layout-epoch{e:04d}.json")
        assert c.segments.shape[1] == 4 and len(c.starts) == 1
        text = (out / "champions" / f"critter-epoch{e:04d}.lisp").read_text()
        # the champion file holds the champion named by the epochs table
        champ = int(ep[(ep["pool"] == "critter") & (ep["epoch"] == e)]["champion_id"].iloc[0])
        genome = crit[crit["id"] == champ]["genome"].iloc[0]
        assert str(coevo.parse(text)) == genome
    assert (out / "checkpoint" / "state.json").exists()
    capsys.readouterr()
    assert main(["replay", str(out)]) == 0
    assert "champion layout" in capsys.readouterr().out


def _kill_and_resume(tmp_path: Path, name: str, after_epoch: int, delay: float,
                     reference: Path) -> int:
    """Start a real run, SIGKILL it ``delay`` s after its checkpoint reaches ``after_epoch``
    (-2: as soon as its folder exists), resume it, and compare every table."""
    out = tmp_path / name
    run_and_kill(["run", str(EXP), "--out", str(out), *TINY, "--set", "epochs=8"], out,
                 lambda: checkpoint_value(out, "loop", "epochs_done") >= after_epoch, delay)
    at = checkpoint_value(out, "loop", "epochs_done")
    assert main(["resume", str(out)]) == 0
    for t in TABLES:
        pd.testing.assert_frame_equal(read_table(reference, t), read_table(out, t))
    ref = sorted(p.name for p in (reference / "champions").iterdir())
    assert sorted(p.name for p in (out / "champions").iterdir()) == ref
    for n in ref:
        assert (reference / "champions" / n).read_text() == (out / "champions" / n).read_text()
    return at


@pytest.mark.slow
def test_sigkill_at_any_moment_then_resume_gives_the_same_tables(tmp_path):
    reference = tmp_path / "reference"
    assert main(["run", str(EXP), "--out", str(reference), *TINY, "--set", "epochs=8"]) == 0
    # killed before any checkpoint, and at odd moments after checkpoints 0, 2 and 5
    # (mid-epoch, or mid-write of a table part or of the checkpoint itself)
    seen = [_kill_and_resume(tmp_path, f"killed{i}", after, delay, reference)
            for i, (after, delay) in enumerate(((-2, 0.0), (0, 0.013), (2, 0.031), (5, 0.0)))]
    assert seen[0] == -1 and max(seen) >= 2, seen


def test_resume_of_a_complete_run_changes_nothing(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(EXP), "--out", str(out), *TINY]) == 0
    before = {t: read_table(out, t) for t in TABLES}
    assert main(["resume", str(out)]) == 0
    for t in TABLES:
        pd.testing.assert_frame_equal(before[t], read_table(out, t))


@pytest.mark.parametrize(("sets", "match"), [
    (["critters.pool_sise=3"], r"critters.pool_sise: unknown key"),
    (["layouts.genome.max_segments=x"], r"layouts.genome.max_segments: expected an integer"),
    (["critters.sampling=crowd"], r"unknown sampling rule 'crowd'"),
    (["epochs=-1"], r"epochs"),
    (["layouts.genome.min_segments=20"], r"layouts.genome"),
])
def test_coevolution_config_errors(tmp_path, capsys, sets, match):
    argv = ["run", str(EXP), "--out", str(tmp_path / "o")]
    for s in sets:
        argv += ["--set", s]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "hosts-parasites-mean.toml" in err and pytest.importorskip("re").search(match, err), err
    assert not (tmp_path / "o").exists()


def test_force_replaces_a_longer_run_without_leftovers(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(EXP), "--out", str(out), *TINY]) == 0
    assert main(["run", str(EXP), "--out", str(out), *TINY]) == 2  # refuses to overwrite
    assert main(["run", str(EXP), "--out", str(out), *TINY, "--set", "epochs=1", "--force"]) == 0
    assert sorted(read_table(out, "epochs")["epoch"].unique()) == [0, 1]
    assert len(list((out / "champions").glob("layout-*.json"))) == 2
    fresh = tmp_path / "fresh"
    assert main(["run", str(EXP), "--out", str(fresh), *TINY, "--set", "epochs=1"]) == 0
    for t in TABLES:
        pd.testing.assert_frame_equal(read_table(out, t), read_table(fresh, t))


def test_read_table_reads_parts_or_one_consolidated_file(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(EXP), "--out", str(out), *TINY]) == 0
    parts = read_table(out, "epochs")
    assert sorted(parts["epoch"].unique()) == [0, 1, 2, 3]
    flat = tmp_path / "flat"
    flat.mkdir()
    parts.to_parquet(flat / "epochs.parquet", index=False)
    pd.testing.assert_frame_equal(read_table(flat, "epochs"), parts)
    with pytest.raises(FileNotFoundError, match="no table 'nothing'"):
        read_table(out, "nothing")
