"""``coevo sweep``: a study's runs on a LocalCluster and on a real ``dask scheduler`` with two
``dask worker`` processes equal ``coevo run`` of the same configuration and seed; a failing
run is recorded and retried while the others finish; a SIGKILLed driver, or killed workers,
lose and duplicate nothing; study-file errors are one line naming the file and the key."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time
import tomllib
import warnings
from pathlib import Path

import pandas as pd
import psutil
import pytest

from coevo.cli import main as coevo_main
from coevo.runs.config import ConfigError
from coevo.runs.tables import read_table
from coevo.studies import load_study, read_manifest, read_study, toml_value
from coevo.studies.command import main as sweep_main
from coevo.studies.sweep import prepare_folder, quiet_dask_env, run_state

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments" / "hosts-parasites-mean.toml"
TABLES = ("births", "encounters", "epochs", "rejections")
TINY = {"critters.pool_size": 20, "layouts.pool_size": 4, "epochs": 1,
        "critters.batch_size": 5, "layouts.batch_size": 2}
AGGREGATES = ("mean", "min")
SEEDS = (1, 2)
DASK = Path(sys.executable).parent / "dask"


def study_text(name: str, grid: dict, seeds=SEEDS, extra_set: dict | None = None,
               head: str = "") -> str:
    lines = [f'study = "{name}"', f"experiments = [{toml_value(str(EXP))}]",
             f"seeds = {toml_value(list(seeds))}", head, "[set]"]
    lines += [f'"{k}" = {toml_value(v)}' for k, v in {**TINY, **(extra_set or {})}.items()]
    lines += ["[grid]", *(f'"{k}" = {toml_value(v)}' for k, v in grid.items())]
    return "\n".join(lines) + "\n"


def write_study(tmp: Path, name: str, grid: dict, **kw) -> Path:
    path = tmp / f"{name}.toml"
    path.write_text(study_text(name, grid, **kw))
    return path


def tiny_argv(out: Path, seed: int, **sets) -> list[str]:
    argv = ["run", str(EXP), "--out", str(out), "--seed", str(seed)]
    for k, v in {**TINY, **sets}.items():
        argv += ["--set", f"{k}={toml_value(v)}"]
    return argv


@pytest.fixture(scope="module")
def references(tmp_path_factory) -> dict[tuple[str, int], Path]:
    """The four runs of the aggregates study, each by ``coevo run`` directly."""
    base = tmp_path_factory.mktemp("reference")
    refs = {}
    for agg in AGGREGATES:
        for seed in SEEDS:
            out = base / f"{agg}-{seed}"
            assert coevo_main(tiny_argv(out, seed, aggregate=agg)) == 0
            refs[agg, seed] = out
    return refs


def assert_same_run(reference: Path, run: Path, config: bool = True,
                    tables: tuple[str, ...] = TABLES) -> None:
    assert run_state(run) == "complete"

    def files(d: Path) -> list[str]:
        return sorted(str(p.relative_to(d)) for p in d.rglob("*"))

    assert files(run) == files(reference)  # nothing of the sweep's own in a run folder
    for t in tables:
        pd.testing.assert_frame_equal(read_table(reference, t), read_table(run, t))
    if config:
        assert (reference / "config.toml").read_text() == (run / "config.toml").read_text()
    if not (reference / "champions").is_dir():
        return
    names = sorted(p.name for p in (reference / "champions").iterdir())
    assert sorted(p.name for p in (run / "champions").iterdir()) == names
    for n in names:
        assert (reference / "champions" / n).read_bytes() == (run / "champions" / n).read_bytes()


def assert_aggregates_study(out: Path, references) -> pd.DataFrame:
    """Every run of the aggregates study done once, equal to its reference."""
    m = read_manifest(out)
    assert sorted(m["run"]) == sorted(f"aggregate={a}/seed-{s}" for a in AGGREGATES
                                      for s in SEEDS)
    assert list(m["status"]) == ["done"] * 4, m[["run", "status", "error"]]
    for rec in m.itertuples():
        assert_same_run(references[rec.aggregate, rec.seed], out / rec.run)
    return m


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop(procs: list[subprocess.Popen]) -> None:
    """Stop processes this test started, and their children (worker processes)."""
    for p in procs:
        with_children = []
        with contextlib.suppress(psutil.NoSuchProcess):
            with_children = [*psutil.Process(p.pid).children(recursive=True)]
        if p.poll() is None:
            p.terminate()
        for c in with_children:
            with contextlib.suppress(psutil.NoSuchProcess):
                c.terminate()
    for p in procs:
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """A real cluster on 127.0.0.1: ``dask scheduler`` and two ``dask worker`` (one
    process, one thread each), started from the venv's ``dask`` command."""
    from distributed import Client

    logs = tmp_path_factory.mktemp("dask-logs")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", **quiet_dask_env()}
    procs: list[subprocess.Popen] = []
    try:
        procs.append(subprocess.Popen(
            [str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port),
             "--no-dashboard"], stdout=subprocess.DEVNULL,
            stderr=(logs / "scheduler.log").open("w"), cwd=logs, env=env))
        workers = []
        for i in range(2):
            workers.append(subprocess.Popen(
                [str(DASK), "worker", address, "--host", "127.0.0.1", "--nworkers", "1",
                 "--nthreads", "1", "--no-dashboard", "--name", f"w{i}"],
                stdout=subprocess.DEVNULL, stderr=(logs / f"worker{i}.log").open("w"),
                cwd=logs, env=env))
            procs.append(workers[-1])
        deadline = time.time() + 60
        while True:
            try:
                with Client(address, timeout="5s") as c:
                    c.wait_for_workers(2, timeout=60)
                break
            except OSError:
                if time.time() > deadline:
                    raise
                time.sleep(0.3)
        yield address, workers
    finally:
        stop(procs)


# -- the study runs -------------------------------------------------------------------------

@pytest.mark.slow
def test_local_cluster_runs_equal_coevo_run(tmp_path, references, capfd):
    study = write_study(tmp_path, "aggregates", {"aggregate": list(AGGREGATES)})
    out = tmp_path / "study"
    capfd.readouterr()
    with contextlib.ExitStack() as stack:  # dask's default dashboard port, taken
        busy = stack.enter_context(socket.socket())
        with contextlib.suppress(OSError):
            busy.bind(("127.0.0.1", 8787))
            busy.listen()
        seen = stack.enter_context(warnings.catch_warnings(record=True))
        warnings.simplefilter("always")
        warnings.simplefilter("ignore", DeprecationWarning)
        warnings.simplefilter("ignore", ResourceWarning)  # sockets closed late, inside dask
        assert coevo_main(["sweep", str(study), "--out", str(out), "--workers", "2"]) == 0
    assert not [str(w.message) for w in seen], [str(w.message) for w in seen]
    # issue 28 row 4: nothing from dask (a port in use, workers stopping), in any process
    err = capfd.readouterr().err
    said = [x for x in err.replace("\r", "\n").splitlines()
            if x.strip() and not x.startswith("aggregates:")]
    assert not [x for x in said if not x.startswith("INFO ")], said
    assert "8787" not in err and "distributed" not in err, err
    m = assert_aggregates_study(out, references)
    assert (m["attempts"] == 1).all() and not m["resumed"].any()
    assert (m["worker"].str.startswith("tcp://127.0.0.1:")).all()
    assert (m["wall_seconds"] > 0).all() and (m["error"] == "").all()
    assert pd.read_csv(out / "manifest.csv")["run"].tolist() == m["run"].tolist()
    # issue 27: each run's provenance in brief, and what drove the sweep
    for row in m.itertuples():
        prov = json.loads((out / row.run / "run.json").read_text())["provenance"]
        assert (row.coevo, row.config_sha256) == (prov["coevo"], prov["config_sha256"])
    drove = json.loads((out / "study" / "provenance.json").read_text())
    assert drove["cluster"] == "local, 2 worker(s)" and drove["started"] <= drove["finished"]
    assert [json.loads(o) for o in m["overrides"]] == [{"aggregate": a} for a in m["aggregate"]]
    # read back as one table, tagged with condition, override and seed
    ep = read_study(out, "epochs")
    assert list(ep.columns[:4]) == ["condition", "experiment", "seed", "aggregate"]
    parts = []
    for agg in AGGREGATES:
        for seed in SEEDS:
            df = read_table(references[agg, seed], "epochs")
            df.insert(0, "aggregate", agg)
            df.insert(0, "seed", seed)
            df.insert(0, "experiment", str(EXP))
            df.insert(0, "condition", f"aggregate={agg}")
            parts.append(df)
    pd.testing.assert_frame_equal(ep, pd.concat(parts, ignore_index=True))
    # a second sweep of the finished study runs nothing and changes nothing
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*.parquet") if "manifest" not in
              p.name}
    assert sweep_main(["sweep", str(study), "--out", str(out), "--workers", "2"]) == 0
    assert {p: p.stat().st_mtime_ns for p in before} == before
    pd.testing.assert_frame_equal(read_manifest(out), m)


@pytest.mark.slow
def test_external_scheduler_runs_equal_coevo_run(tmp_path, references, scheduler):
    address, _ = scheduler
    study = write_study(tmp_path, "aggregates", {"aggregate": list(AGGREGATES)})
    out = tmp_path / "study"
    assert sweep_main(["sweep", str(study), "--out", str(out), "--scheduler", address]) == 0
    m = assert_aggregates_study(out, references)
    assert (m["attempts"] == 1).all() and m["worker"].str.startswith("tcp://127.0.0.1:").all()


@pytest.mark.slow
def test_failing_run_is_recorded_and_retried_the_others_done(tmp_path, references,
                                                              scheduler, capsys):
    address, _ = scheduler
    # min_free_area 1e9 passes the configuration checks but no layout can meet it: the run
    # raises (RuntimeError after max_tries draws) once it starts drawing layouts
    study = write_study(tmp_path, "failing", {"layouts.genome.min_free_area": [200.0, 1e9]},
                        seeds=[1], extra_set={"layouts.genome.max_tries": 200},
                        head="retries = 1")
    out = tmp_path / "study"
    assert sweep_main(["sweep", str(study), "--out", str(out), "--scheduler", address]) == 1
    printed = capsys.readouterr().out
    m = read_manifest(out).set_index("layouts.genome.min_free_area")
    assert m.loc[200.0, "status"] == "done" and m.loc[200.0, "attempts"] == 1
    assert_same_run(references["mean", 1], out / m.loc[200.0, "run"], config=False)
    bad = m.loc[1e9]
    assert bad["status"] == "failed" and bad["attempts"] == 2  # the first try and 1 retry
    assert bad["error"].startswith("TriesExhaustedError: no valid random layout in 200 draws"), bad
    assert bad["run"] == "layouts.genome.min_free_area=1000000000.0/seed-1"
    assert "failed layouts.genome.min_free_area=1000000000.0/seed-1 after 2" in printed
    # a rerun retries the failed run (and only it)
    done_mtime = (out / m.loc[200.0, "run"] / "run.json").stat().st_mtime_ns
    assert sweep_main(["sweep", str(study), "--out", str(out), "--scheduler", address]) == 1
    again = read_manifest(out).set_index("layouts.genome.min_free_area")
    assert again.loc[1e9, "attempts"] == 4 and again.loc[200.0, "attempts"] == 1
    assert (out / m.loc[200.0, "run"] / "run.json").stat().st_mtime_ns == done_mtime


@pytest.mark.slow
def test_experiments_are_an_axis_single_pool_runs(tmp_path, scheduler):
    """Two base experiments of the single-pool kind: the experiment is the condition."""
    address, _ = scheduler
    exps = [ROOT / "coevo" / "experiments" / f"{n}.toml"
            for n in ("bilat-pool-1", "bilat-repeat-min")]
    sets = {"pool_size": 20, "individuals": 60, "summary_every": 20}
    study = tmp_path / "single.toml"
    study.write_text(f'study = "single"\nexperiments = {toml_value([str(e) for e in exps])}\n'
                     "seeds = [3]\n[set]\n" + "".join(f"{k} = {v}\n" for k, v in sets.items()))
    out = tmp_path / "study"
    assert sweep_main(["sweep", str(study), "--out", str(out), "--scheduler", address]) == 0
    m = read_manifest(out)
    assert list(m["condition"]) == ["experiment=bilat-pool-1", "experiment=bilat-repeat-min"]
    assert list(m["status"]) == ["done", "done"]
    for exp, rec in zip(exps, m.itertuples(), strict=True):
        ref = tmp_path / f"ref-{exp.stem}"
        argv = ["run", str(exp), "--out", str(ref), "--seed", "3"]
        for k, v in sets.items():
            argv += ["--set", f"{k}={v}"]
        assert coevo_main(argv) == 0
        assert_same_run(ref, out / rec.run, tables=("births", "summary"))
        assert (out / rec.run / "best.txt").read_text() == (ref / "best.txt").read_text()
    summary = read_study(out, "summary")
    assert summary.groupby("condition")["individuals"].max().tolist() == [60, 60]


# -- faults ---------------------------------------------------------------------------------

def _wait_for(cond, proc: subprocess.Popen | None, timeout: float = 90) -> None:
    deadline = time.time() + timeout
    while not cond():
        assert proc is None or proc.poll() is None, "the sweep ended before the kill"
        assert time.time() < deadline, "timed out"
        time.sleep(0.002)


def _each(procs: list[psutil.Process], action: str) -> None:
    """``action`` on each process still there (one may have ended since it was listed)."""
    for p in procs:
        with contextlib.suppress(psutil.NoSuchProcess):
            getattr(p, action)()


def _paused_when(cond, out: Path, driver: subprocess.Popen, pause, resume) -> None:
    """Return paused (``pause()``) at a moment when ``cond`` holds for the runs' states read
    while paused (else ``resume()`` and wait again): a tiny run under way can end between a
    read and a kill on a loaded machine, and then no run would be left to resume."""
    while True:
        _wait_for(lambda: cond(_states(out)), driver)
        pause()
        if cond(_states(out)):
            return
        resume()


def _states(out: Path) -> list[str]:
    return [run_state(out / f"aggregate={a}" / f"seed-{s}") for a in AGGREGATES
            for s in SEEDS]


@pytest.mark.slow
def test_driver_sigkilled_mid_sweep_then_rerun(tmp_path, references):
    study = write_study(tmp_path, "aggregates", {"aggregate": list(AGGREGATES)})
    out = tmp_path / "study"
    driver = subprocess.Popen(
        [sys.executable, "-m", "coevo.studies", "sweep", str(study), "--out", str(out),
         "--workers", "1"], cwd=tmp_path, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        # kill once one run is complete and another is under way: the session is stopped
        # while the states are read, so the run under way cannot end before the kill
        _paused_when(lambda s: "complete" in s and "interrupted" in s, out, driver,
                     lambda: os.killpg(driver.pid, signal.SIGSTOP),
                     lambda: os.killpg(driver.pid, signal.SIGCONT))
        driver.send_signal(signal.SIGKILL)
        driver.wait()
        os.killpg(driver.pid, signal.SIGCONT)  # the workers, still stopped, see it gone
        # the local cluster's workers go with their driver
        _wait_for(lambda: not [p for p in psutil.process_iter(["pid"])
                               if _in_session(p, driver.pid)], None, timeout=30)
        killed_at = _states(out)
        assert "interrupted" in killed_at and "complete" in killed_at, killed_at
    finally:
        _kill_session(driver.pid)
    # one worker: the resume is what is shown (two are shown by the local cluster's test)
    assert sweep_main(["sweep", str(study), "--out", str(out), "--workers", "1"]) == 0
    m = assert_aggregates_study(out, references)
    by_run = m.set_index("run")
    for (a, s), state in zip(((a, s) for a in AGGREGATES for s in SEEDS), killed_at,
                             strict=True):
        row = by_run.loc[f"aggregate={a}/seed-{s}"]
        assert bool(row["resumed"]) == (state == "interrupted")  # resumed, not restarted


@pytest.mark.slow
def test_driver_sigkilled_on_an_external_cluster_then_rerun(tmp_path, references, scheduler):
    """The killed driver's task runs on (dask cannot stop a running task): the rerun's
    attempt of that run waits for it on the run's lock, then finds the run complete or
    resumes it, so the folder is never written twice at once."""
    address, _ = scheduler
    study = write_study(tmp_path, "aggregates", {"aggregate": list(AGGREGATES)})
    out = tmp_path / "study"
    argv = ["sweep", str(study), "--out", str(out), "--scheduler", address]
    driver = subprocess.Popen([sys.executable, "-m", "coevo.studies", *argv], cwd=tmp_path,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        _wait_for(lambda: "interrupted" in _states(out), driver)
        driver.send_signal(signal.SIGKILL)
    finally:
        driver.wait()
    assert sweep_main(argv) == 0  # at once, while the orphaned attempt may still run
    assert_aggregates_study(out, references)


def _in_session(p: psutil.Process, sid: int) -> bool:
    try:
        return os.getsid(p.pid) == sid
    except (ProcessLookupError, PermissionError):
        return False


def _kill_session(sid: int) -> None:
    """Kill what is left of a process group this test started (its own session)."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(sid, signal.SIGKILL)


@pytest.mark.slow
def test_workers_killed_mid_run_are_survived(tmp_path, references, scheduler):
    address, workers = scheduler
    study = write_study(tmp_path, "aggregates", {"aggregate": list(AGGREGATES)})
    out = tmp_path / "study"
    driver = subprocess.Popen(
        [sys.executable, "-m", "coevo.studies", "sweep", str(study), "--out", str(out),
         "--scheduler", address], cwd=tmp_path, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL)
    try:
        # SIGKILL every worker process (their nannies start new ones; dask reschedules),
        # stopped first while the states are read, so that a run is under way at the kill
        children: list[psutil.Process] = []

        def suspend() -> None:
            children[:] = [c for w in workers
                           for c in psutil.Process(w.pid).children(recursive=True)]
            _each(children, "suspend")

        _paused_when(lambda s: "interrupted" in s, out, driver, suspend,
                     lambda: _each(children, "resume"))
        _each(children, "kill")
        psutil.wait_procs(children, timeout=10)
        killed_at = _states(out)
        assert driver.wait(timeout=120) == 0
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    m = assert_aggregates_study(out, references)
    assert "interrupted" in killed_at
    assert m.set_index("run").loc[
        [f"aggregate={a}/seed-{s}" for (a, s), st in
         zip(((a, s) for a in AGGREGATES for s in SEEDS), killed_at, strict=True)
         if st == "interrupted"], "resumed"].all()


# -- the study file -------------------------------------------------------------------------

BAD = [
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 2\ncolour = 1\n', "colour: unknown key"),
    ('study = "s"\nexperiments = ["e.toml"]\n', "seeds: missing"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 0\n', "seeds: a count must be at least 1"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = [1, "2"]\n', "seeds[1]: expected a"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = [3, 3]\n', "seeds: seed 3 is listed twice"),
    ('study = "s"\nexperiments = ["nope.toml"]\nseeds = 1\n',
     "experiments[0]: no such experiment file 'nope.toml'"),
    ('study = "s"\nexperiments = "e.toml"\nseeds = 1\n[grid]\naggregate = []\n',
     "grid.aggregate: empty axis"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 1\n[grid]\naggregate = "min"\n',
     "grid.aggregate: an axis is a list"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 1\n[set]\nseed = 4\n',
     "set.seed: the seed comes from `seeds`"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 1\n[set]\nepochs = 2\n[grid]\n'
     'epochs = [1, 2]\n', "grid.epochs: also in [set]"),
    ('study = "a b"\nexperiments = ["e.toml"]\nseeds = 1\n', "study: expected a name"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 1\nretries = -1\n', "retries: expected"),
    ('study = "s"\nexperiments = ["e.toml"]\nseeds = 1\n[grid]\n"a/b" = [1]\n',
     "grid.a/b: not a configuration key"),
    ('study = "s"\nexperiments = [\n', "not valid TOML"),
]


@pytest.mark.parametrize(("text", "match"), BAD)
def test_study_file_errors_are_one_line_naming_file_and_key(tmp_path, monkeypatch, capsys,
                                                            text, match):
    monkeypatch.chdir(tmp_path)  # experiment paths are relative to the working folder
    Path("e.toml").write_text(EXP.read_text())
    Path("bad.toml").write_text(text)
    assert sweep_main(["sweep", "bad.toml", "--out", "out"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("coevo: error: bad.toml: "), err
    assert match in err, err
    assert not Path("out").exists()


def test_nested_and_dotted_keys_and_condition_names(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("e.toml").write_text(EXP.read_text())
    Path("other.toml").write_text(EXP.read_text())
    Path("s.toml").write_text(
        'study = "s"\nexperiments = ["e.toml", "other.toml"]\nseeds = [7]\n'
        '[set]\ncritters.pool_size = 20\n"layouts.pool_size" = 4\n'
        '[grid]\naggregate = ["min"]\n"critters.sampling" = ["uniform:0.8,hall_of_fame:0.2"]\n'
        'virulence = [0.75, 1]\n')
    study = load_study("s.toml")
    runs = study.runs()
    assert [r.run_id for r in runs][:2] == [
        "experiment=e,aggregate=min,critters.sampling=uniform%3A0.8%2Chall_of_fame%3A0.2,"
        "virulence=0.75/seed-7",
        "experiment=e,aggregate=min,critters.sampling=uniform%3A0.8%2Chall_of_fame%3A0.2,"
        "virulence=1/seed-7"]
    assert len(runs) == 4 and runs[-1].condition.experiment.stem == "other"
    assert runs[0].sets == ("critters.pool_size=20", "layouts.pool_size=4", 'aggregate="min"',
                            'critters.sampling="uniform:0.8,hall_of_fame:0.2"',
                            "virulence=0.75")


@pytest.mark.parametrize("value", ["min", 'q"uo\\te\n', 0.75, 1e-05, 3, True, [1, 2.5],
                                   [[20.0, 4.0, 0.25]], {"course": "bilateral", "n": [1]}])
def test_overrides_are_valid_toml(value):
    assert tomllib.loads(f"v = {toml_value(value)}")["v"] == value


def test_a_changed_study_is_refused_on_the_same_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("e.toml").write_text(EXP.read_text())
    head = 'study = "s"\nexperiments = ["e.toml"]\n'
    Path("s.toml").write_text(head + 'seeds = 2\n[grid]\naggregate = ["mean", "min"]\n')
    prepare_folder(load_study("s.toml"), tmp_path / "out")
    # more seeds and more values keep every earlier run as it was: accepted
    Path("s.toml").write_text(head + 'seeds = 3\n[grid]\naggregate = ["mean", "min", "max"]\n')
    prepare_folder(load_study("s.toml"), tmp_path / "out")
    for text in (head + 'seeds = 3\n[set]\nepochs = 2\n[grid]\naggregate = ["mean"]\n',
                 head + 'seeds = 1\n[grid]\naggregate = ["mean", "min"]\n'):
        Path("s.toml").write_text(text)
        with pytest.raises(ConfigError, match=r"s.toml: differs from the study in .*out: run "
                                              r"aggregate=\w+/seed-\d"):
            prepare_folder(load_study("s.toml"), tmp_path / "out")
    Path("s.toml").write_text(head + 'seeds = 3\n[grid]\naggregate = ["mean", "min", "max"]\n')
    Path("e.toml").write_text(EXP.read_text().replace("epochs = 100", "epochs = 99"))
    with pytest.raises(ConfigError, match="experiment file e.toml has changed"):
        prepare_folder(load_study("s.toml"), tmp_path / "out")


def test_one_driver_per_study_folder(tmp_path):
    import fcntl

    from coevo.studies import run_sweep

    study = load_study(write_study(tmp_path, "aggregates", {"aggregate": ["mean"]}))
    out = tmp_path / "study"
    (out / ".locks").mkdir(parents=True)
    with open(out / ".locks" / "driver.lock", "a") as f:
        fcntl.flock(f.fileno(), fcntl.LOCK_EX)
        with pytest.raises(ConfigError, match="another `coevo sweep` is running"):
            run_sweep(study, out)
    assert not list(out.glob("aggregate=*"))


def test_named_conditions_are_conditions_of_their_own(tmp_path):
    from coevo.studies.study import load_study

    study = tmp_path / "named.toml"
    study.write_text('study = "named"\nexperiments = ["hosts-parasites-mean"]\nseeds = 2\n'
                     '[set]\n"critters.pool_size" = 20\n'
                     '[conditions.baseline]\n'
                     '[conditions.combo]\nvirulence = 0.75\n"layouts.minimal_criterion" = true\n'
                     '[grid]\naggregate = ["mean", "min"]\n')
    s = load_study(study)
    names = [c.name for c in s.conditions()]
    assert names == ["baseline,aggregate=mean", "baseline,aggregate=min",
                     "combo,aggregate=mean", "combo,aggregate=min"]
    runs = {r.run_id: r.sets for r in s.runs()}
    assert runs["combo,aggregate=min/seed-2"] == (
        "critters.pool_size=20", "virulence=0.75", "layouts.minimal_criterion=true",
        'aggregate="min"')
    study.write_text('study = "bad"\nexperiments = ["hosts-parasites-mean"]\nseeds = 1\n'
                     '[set]\nvirulence = 0.5\n[conditions.x]\nvirulence = 0.75\n')
    with pytest.raises(ConfigError, match=r"conditions\.x\.virulence: also in \[set\]"):
        load_study(study)


# -- issue 28: a study checked before any worker starts; Ctrl-C ---------------------------

BAD_CONDITIONS = [
    ({"aggregate": ["mean", "bogus"]}, {}, "", "grid.aggregate", "aggregate=bogus"),
    ({"critters.colour": [1, 2]}, {}, "", "grid.critters.colour", "critters.colour=1"),
    ({"aggregate": ["mean"]}, {"layouts.pool_size": -3}, "", "set.layouts.pool_size",
     "aggregate=mean"),
    ({"aggregate": ["mean"]}, {"epochz": 3}, "", "set.epochz", "aggregate=mean"),
    ({}, {}, '[conditions.wide]\n"critters.tournament_size" = "seven"\n',
     "conditions.wide.critters.tournament_size", "condition wide"),
]


@pytest.mark.parametrize(("grid", "sets", "tail", "key", "condition"), BAD_CONDITIONS)
def test_a_bad_condition_is_refused_before_any_worker_starts(tmp_path, monkeypatch, capsys,
                                                             grid, sets, tail, key, condition):
    """Issue 28 row 2: the error named the copy inside the study folder after the good
    conditions had run; now it names the user's study file, the key and the condition,
    and no folder is made nor any cluster started."""
    import coevo.studies.sweep as sweep

    def no_cluster(*a, **k):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(sweep, "_client", no_cluster)
    monkeypatch.chdir(tmp_path)
    text = study_text("checked", grid, seeds=[1], extra_set=sets).replace(
        "[grid]\n", "" if not grid else "[grid]\n") + tail
    Path("checked.toml").write_text(text)
    assert sweep_main(["sweep", "checked.toml", "--out", "out"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("coevo: error: checked.toml: "), err
    assert key in err and condition in err, err
    assert "study/experiments" not in err
    assert not Path("out").exists()
    assert coevo_main(["sweep", "checked.toml", "--out", "out"]) == 2  # as `coevo sweep`
    assert capsys.readouterr().err == err


def test_ctrl_c_during_a_sweep_names_the_complete_runs_and_counts_attempts(
        tmp_path, scheduler, monkeypatch, capsys):
    """Issue 28 row 3: Ctrl-C with 2 of 3 runs done said "nothing saved" and the manifest
    had attempts=0; now the line names the complete runs and how to continue, and the
    stopped attempt is counted."""
    import coevo.studies.sweep as sweep

    address, _ = scheduler
    # runs of several epochs: a run of one epoch ended within one of the driver's polls
    # (every 0.1 s), so that it never saw two done and the third running
    study = write_study(tmp_path, "stopped", {"aggregate": ["mean"]}, seeds=[1, 2, 3],
                        extra_set={"epochs": 8})
    out = tmp_path / "study"
    real = sweep.run_sweep

    def interrupted_sweep(study, out, **kw):
        shown = kw["progress"]

        def progress(counts):
            shown(counts)
            if counts["done"] >= 2 and counts["running"] >= 1:
                raise KeyboardInterrupt  # where a SIGINT lands: the driver's loop

        return real(study, out, **{**kw, "progress": progress})

    monkeypatch.setattr(sweep, "run_sweep", interrupted_sweep)
    argv = ["sweep", str(study), "--out", str(out), "--scheduler", address]
    assert coevo_main(argv) == 130
    lines = [x for x in capsys.readouterr().err.splitlines() if x.startswith("coevo")]
    complete = [f"aggregate=mean/seed-{s}" for s in (1, 2, 3)
                if run_state(out / f"aggregate=mean/seed-{s}") == "complete"]
    assert len(lines) == 1 and len(complete) >= 2, lines
    line = lines[0]
    assert line.startswith(f"coevo: interrupted; {len(complete)} of 3 runs complete ("), line
    assert all(r in line for r in complete), line
    assert f"`coevo sweep {study} --out {out} --scheduler {address}` continues" in line, line
    m = read_manifest(out).set_index("run")
    assert (m["attempts"] >= 1).all(), m  # the stopped attempt too
    assert set(m.index[m["status"] == "done"]) <= set(complete)
    assert not (m["status"] == "running").any()
    monkeypatch.setattr(sweep, "run_sweep", real)
    assert coevo_main(argv) == 0
    again = read_manifest(out).set_index("run")
    assert (again["status"] == "done").all() and (again["attempts"] >= 1).all()


def test_local_workers_are_spawned_deaf_to_ctrl_c():
    """Ctrl-C signals the terminal's whole process group: local workers that took it died
    printing dask's KeyboardInterrupt tracebacks. A process spawned while the driver ignores
    SIGINT ignores it too (Python installs no handler then); the driver's own is restored."""
    from coevo.studies.sweep import _sigint_ignored

    # Python's own handler, whatever this suite was started with: a shell without job
    # control starts a background command (`pytest ... &` in a script) ignoring SIGINT
    started = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        probe = [sys.executable, "-c", "import signal; "
                 "print(signal.getsignal(signal.SIGINT) == signal.SIG_IGN)"]
        with _sigint_ignored():
            inside = subprocess.run(probe, capture_output=True, text=True, check=True).stdout
        outside = subprocess.run(probe, capture_output=True, text=True, check=True).stdout
        assert inside.strip() == "True" and outside.strip() == "False"
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, started)
