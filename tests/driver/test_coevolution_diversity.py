"""Novelty search and MAP-Elites as the critter pool of a coevolution (docs/diversity.md):
``critters.pool`` selects the kind; a critter's encounters are described by the described
task runners with the plain engine's scores, bit for bit; its descriptor is the mean over
its encounters at birth; the run folder gets the archive tables (what pyribs holds), one seed
gives them bit for bit, and a killed run resumes to the same tables."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import checkpoint_value, run_and_kill

from coevo.analysis.archive import archive_figures
from coevo.cli import main
from coevo.coevolution.encounters import Encounters
from coevo.critters.diversity import novelty
from coevo.driver.compose import Coevolution
from coevo.driver.diverse import MapElitesPool, NoveltyPool
from coevo.engine.described import DESCRIPTORS
from coevo.engine.trial import STEP_LENGTH
from coevo.runs.checkpoint import pack_driver, unpack_driver
from coevo.runs.coevolve import load_coevolve_config
from coevo.runs.config import read_toml, to_dict
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXPERIMENTS = ROOT / "coevo" / "experiments"
KINDS = {"novelty": "hosts-parasites-novelty", "map_elites": "hosts-parasites-map-elites"}
TINY = ["--set", "critters.pool_size=24", "--set", "layouts.pool_size=8", "--set", "epochs=2",
        "--set", "critters.batch_size=8", "--set", "layouts.batch_size=4",
        "--set", "step_limit=150"]
TABLES = ("births", "encounters", "epochs", "rejections", "archive_history")


def tiny(kind: str, epochs: int = 2, **novelty_keys):
    data = read_toml(EXPERIMENTS / f"{KINDS[kind]}.toml")
    data["critters"].update(pool_size=24, batch_size=8)
    data["layouts"].update(pool_size=8, batch_size=4)
    data.update(epochs=epochs, step_limit=150)
    data["critters"].setdefault("novelty", {}).update(novelty_keys)
    return load_coevolve_config(data, "tiny")


def run(cfg) -> tuple[Coevolution, list]:
    eng = Coevolution(cfg)
    logs = [eng.step()]
    while not eng.done:
        logs.append(eng.step())
    return eng, logs


def cli_run(out: Path, kind: str, *extra: str) -> Path:
    assert main(["run", str(EXPERIMENTS / f"{KINDS[kind]}.toml"), "--out", str(out), *TINY,
                 *extra]) == 0
    return out


def test_shipped_experiments_are_hosts_parasites_mean_with_the_pool_swapped():
    mean = load_coevolve_config(read_toml(EXPERIMENTS / "hosts-parasites-mean.toml"), "m")
    assert mean.critters.pool == "steady_state" and not mean.critters.describes
    for kind, name in KINDS.items():
        cfg = load_coevolve_config(read_toml(EXPERIMENTS / f"{name}.toml"), name)
        assert cfg.critters.pool == kind and cfg.experiment == name
        # everything else is hosts-parasites-mean's
        assert cfg.layouts == mean.layouts
        for key in ("epochs", "encounters", "aggregate", "virulence", "score", "step_limit"):
            assert getattr(cfg, key) == getattr(mean, key)
        for key in ("pool_size", "batch_size", "tournament_size", "variation", "generator"):
            assert getattr(cfg.critters, key) == getattr(mean.critters, key)


def test_described_encounters_score_as_the_plain_engine():
    """The same pairs played plain and described: every score, survival and table row bit
    for bit; the descriptors' first entries are the trial's survival and coverage."""
    eng, _ = run(tiny("novelty", epochs=0))
    crit, lay = eng.pool("critter"), eng.pool("layout")
    members = [list(zip(crit.pool.ids, crit.pool.genomes, strict=True)),
               list(zip(lay.pool.ids, lay.pool.genomes, strict=True))]
    rng = np.random.default_rng(5)
    pairs = np.column_stack([rng.integers(len(members[0]), size=60),
                             rng.integers(len(members[1]), size=60)])
    out = []
    for describe in (False, True):
        cfg = eng.cfg
        g = cfg.layouts.genome
        play = Encounters(g.starts, g.arena, cfg.step_limit, cfg.virulence,
                          np.random.default_rng(9), g.random_starts, cfg.score, cfg.cell,
                          noise=cfg.noise, seed=cfg.seed)
        out.append((*play.play(members, pairs, 1, "critter", describe=describe),
                    play.descriptors))
    (s0, l0, rows0, w0, d0), (s1, l1, rows1, w1, d1) = out
    assert d0 is None and d1.shape == (60, len(DESCRIPTORS))
    assert np.array_equal(s0, s1) and np.array_equal(l0, l1) and w0 == w1
    for k in rows0:
        assert np.array_equal(rows0[k], rows1[k]), k
    steps, cells = rows1["steps"], rows1["cells"]
    assert np.array_equal(d1[:, 0], steps / cfg.step_limit)
    reach = cfg.step_limit * STEP_LENGTH
    assert np.allclose(d1[:, 1], np.minimum(1.0, (cells - 1.0) / (reach / cfg.cell)))
    assert len(set(map(tuple, d1.round(6)))) > 3  # the behaviours differ


def test_a_critters_descriptor_is_the_mean_over_its_encounters_at_birth():
    """Survival and coverage of every member's descriptor, from the encounters table: the
    initial members' over all their initial encounters, a newborn's over its own."""
    eng, logs = run(tiny("novelty", epochs=1))
    pool = eng.pool("critter")
    assert isinstance(pool, NoveltyPool) and pool.desc.shape == (24, len(DESCRIPTORS))
    enc = pd.DataFrame([r for log in logs for r in log.encounters])
    reach = eng.cfg.step_limit * STEP_LENGTH
    enc["survival"] = enc["steps"] / eng.cfg.step_limit
    enc["coverage"] = np.minimum(1.0, (enc["cells"] - 1.0) / (reach / eng.cfg.cell))
    newborn = enc["initiator"] == "critter"
    for slot, ident in enumerate(pool.pool.ids):
        mine = enc[(enc["critter_id"] == ident)
                   & (newborn if ident >= 24 else enc["initiator"] == "initial")]
        assert len(mine) == (eng.cfg.encounters if ident >= 24 else len(mine)) > 0
        assert pool.desc[slot, 0] == pytest.approx(mine["survival"].mean(), abs=1e-12)
        assert pool.desc[slot, 1] == pytest.approx(mine["coverage"].mean(), abs=1e-12)


def test_novelty_of_weight_zero_is_the_steady_state_pool_bit_for_bit():
    """With novelty_weight 0 the novelty pool selects and replaces on the fitness alone:
    its run is the steady-state pool's, every birth and encounter (the described trials
    score as the plain ones; the archive's stream moves no other draw)."""
    cfg = tiny("novelty", epochs=2, novelty_weight=0.0, archive_rate=0.5)
    plain = load_coevolve_config({**to_dict(cfg), "critters": {
        **to_dict(cfg)["critters"], "pool": "steady_state"}}, "plain")
    (a, la), (b, lb) = run(cfg), run(plain)
    assert isinstance(a.pool("critter"), NoveltyPool) and len(a.pool("critter").archive_ids)
    for t in ("births", "encounters", "stats"):
        pd.testing.assert_frame_equal(pd.DataFrame([r for log in la for r in getattr(log, t)]),
                                      pd.DataFrame([r for log in lb for r in getattr(log, t)]))
    assert a.pool("critter").pool.ids == b.pool("critter").pool.ids


def test_novelty_selection_reads_fitness_and_novelty():
    eng, _ = run(tiny("novelty", epochs=1, novelty_weight=0.5, refresh=8, archive_rate=0.3))
    pool = eng.pool("critter")
    assert len(pool.archive_ids) > 0 and pool.archive.shape[0] == len(pool.archive_ids)
    pool.refresh()
    ref = np.concatenate([pool.archive, pool.desc])
    assert np.array_equal(pool.novelty, novelty(pool.desc, ref, 15, exclude_self=True))
    assert np.array_equal(pool.selection_fitness(),
                          0.5 * np.asarray(pool.pool.fitness) + 0.5 * pool.novelty)


def test_map_elites_pool_is_what_pyribs_holds():
    eng, logs = run(tiny("map_elites", epochs=2))
    pool = eng.pool("critter")
    assert isinstance(pool, MapElitesPool)
    el = pool.elites()
    held = pool.archive.data()
    order = np.argsort(held["index"])
    mine = np.argsort(el["cell"])
    assert np.array_equal(np.asarray(held["index"])[order], el["cell"][mine])
    assert np.array_equal(np.asarray(held["solution"])[order, 0].astype(np.int64),
                          el["id"][mine])
    assert np.array_equal(np.asarray(held["objective"])[order], el["fitness"][mine])
    assert np.array_equal(np.asarray(held["measures"])[order],
                          np.column_stack([el["measure_0"], el["measure_1"]])[mine])
    # the pool is the elites, one per cell, with their programs; refused newborns counted
    assert len(pool.pool) == len(set(el["cell"])) == len(held["index"]) < 24 + 48
    assert el["program"] == [g.text for g in pool.pool.genomes]
    refused = sum(log.rejections["critter"].get("archive", 0) for log in logs)
    assert refused > 0 and pool.births == 24 + 2 * 24


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_a_tiny_run_writes_the_archive_and_one_seed_gives_it_bit_for_bit(tmp_path, kind):
    a = cli_run(tmp_path / "a", kind)
    b = cli_run(tmp_path / "b", kind)
    names = TABLES + (("archive",) if kind == "map_elites" else ())
    for t in names:
        pd.testing.assert_frame_equal(read_table(a, t), read_table(b, t))
    if kind == "novelty":  # another seed, another run
        c = cli_run(tmp_path / "c", kind, "--seed", "7")
        assert not read_table(a, "births")["genome"].equals(read_table(c, "births")["genome"])
    hist = read_table(a, "archive_history")
    assert list(hist["epoch"]) == [0, 1, 2] and set(hist["pool"]) == {"critter"}
    assert list(hist["individuals"]) == [24, 48, 72]
    if kind == "map_elites":
        arch = read_table(a, "archive")
        assert (arch["epoch"] == 2).all() and hist["members"].iloc[-1] == len(arch)
        assert hist["coverage"].iloc[-1] == len(arch) / 400
        assert hist["qd_score"].iloc[-1] == pytest.approx(arch["fitness"].sum())
    else:
        assert not (a / "archive.parquet").exists()
        assert (hist["members"].diff().dropna() >= 0).all() and hist["mean_novelty"].gt(0).all()
    made = archive_figures(a)
    want = {"archive_history.png", "archive_history.pdf"}
    if kind == "map_elites":
        want |= {"archive.png", "archive.pdf"}
    assert {p.name for p in made} == want and all(p.stat().st_size > 0 for p in made)


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_state_round_trip_continues_exactly(kind):
    cfg = tiny(kind, epochs=3, archive_rate=0.3)
    whole, _ = run(cfg)
    first = Coevolution(cfg)
    first.step()
    first.step()
    state = json.loads(json.dumps(pack_driver(first.snapshot())))
    assert "extra" in state["sides"]["critter"] and "extra" not in state["sides"]["layout"]
    again = Coevolution(cfg)
    again.load(unpack_driver(state))
    while not again.done:
        again.step()
    for a, b in zip(whole.pools, again.pools, strict=True):
        assert a.pool.ids == b.pool.ids and a.records == b.records
        assert np.array_equal(a.pool.fitness, b.pool.fitness)
    a, b = whole.pool("critter"), again.pool("critter")
    assert pd.Series(a.history_row()).equals(pd.Series(b.history_row()))
    for k, v in a.state().extra.items():
        assert np.array_equal(np.asarray(v), np.asarray(b.state().extra[k])), k
    if kind == "map_elites":
        assert pd.DataFrame(a.elites()).equals(pd.DataFrame(b.elites()))


@pytest.mark.slow
def test_sigkill_then_resume_gives_the_same_tables(tmp_path):
    """A real kill of a MAP-Elites coevolution after its first checkpoint, then resume."""
    ref = cli_run(tmp_path / "ref", "map_elites", "--set", "epochs=3")
    out = tmp_path / "killed"
    run_and_kill(["run", str(EXPERIMENTS / "hosts-parasites-map-elites.toml"), "--out",
                  str(out), *TINY, "--set", "epochs=3"], out,
                 lambda: checkpoint_value(out, "loop", "epochs_done") >= 1, 0.0)
    assert 1 <= checkpoint_value(out, "loop", "epochs_done") < 3
    assert main(["resume", str(out)]) == 0
    for t in (*TABLES, "archive"):
        pd.testing.assert_frame_equal(read_table(ref, t), read_table(out, t))


def test_the_default_pool_plays_no_described_encounters():
    """hosts-parasites-mean's critter pool is the steady-state one: its pools and streams
    are those of before (no archive stream), its encounters the plain engine's."""
    cfg = load_coevolve_config(read_toml(EXPERIMENTS / "hosts-parasites-mean.toml"), "m")
    eng = Coevolution(cfg)
    assert type(eng.pool("critter")).__name__ == "EncounterPool"
    assert not any(p.describes for p in eng.pools)
    assert not any(k.endswith("_archive") for k in eng.rng)
    nov = Coevolution(tiny("novelty"))
    assert "critter_archive" in nov.rng and "layout_archive" not in nov.rng


def test_a_second_critter_pool_of_its_own_kind_has_its_own_archive(tmp_path):
    """``[pools.NAME]`` with ``species = "critter"`` takes ``pool`` too: its rows in the
    archive tables and its figures carry its name."""
    exp = tmp_path / "two.toml"
    exp.write_text((EXPERIMENTS / "hosts-parasites-novelty.toml").read_text() + """
[pools.elites]
species = "critter"
pool_size = 16
batch_size = 8
pool = "map_elites"

[pools.elites.map_elites]
cells = [8, 8]
""")
    out = tmp_path / "run"
    assert main(["run", str(exp), "--out", str(out), *TINY]) == 0
    hist = read_table(out, "archive_history")
    assert list(hist["pool"]) == ["critter", "elites"] * 3
    assert hist[hist["pool"] == "critter"]["coverage"].isna().all()
    elites = hist[hist["pool"] == "elites"]
    arch = read_table(out, "archive")
    assert set(arch["pool"]) == {"elites"} and len(arch) == elites["members"].iloc[-1]
    assert elites["coverage"].iloc[-1] == len(arch) / 64
    names = {p.name for p in archive_figures(out)}
    assert names == {f"{f}{s}.{e}" for f, s in (("archive_history", ""),
                                                ("archive_history", "-elites"),
                                                ("archive", "-elites"))
                     for e in ("pdf", "png")}
