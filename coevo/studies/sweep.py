"""Run a study on dask.distributed: the study folder, the per-run task, and the driver.

Each run is an ordinary run folder ``<study folder>/<condition>/seed-<n>/`` written by the
same library calls as ``coevo run`` (:func:`_execute`), so a sweep's runs are bit-identical to runs
started by hand, whichever worker ran them. Fault tolerance rests on the run folders, not on
the scheduler: a task first looks at its folder (complete: nothing to do; a config but no
complete ``run.json``: resume from the checkpoint; else: start), under a per-run file lock so
that two attempts of one run (a killed driver's task still running on an external cluster,
or a task dask rescheduled) never write one folder at the same time.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import os
import queue
import signal
import threading
import time
import traceback
import uuid
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd
from filelock import FileLock, Timeout

from coevo.runs.config import ConfigError
from coevo.runs.folder import RunFolder
from coevo.studies.manifest import Manifest, atomic_write
from coevo.studies.study import RunSpec, Study, check_runs, experiment_bytes

log = logging.getLogger("coevo.studies")

DEFINITION = "study"  # folder of the saved definition inside the study folder
RESOLVED = "resolved.json"
LOCKS = ".locks"


def default_out(study: Study) -> Path:
    return Path("results") / "studies" / study.name


def run_state(run_dir: str | Path) -> str:
    """``complete`` (``run.json`` says so), ``interrupted`` (a ``config.toml`` without a
    complete ``run.json``: resume it) or ``new`` (start it; a folder a kill left without a
    config holds nothing to keep)."""
    folder = RunFolder(run_dir)
    try:
        if folder.is_complete():
            return "complete"
    except (FileNotFoundError, ValueError, AttributeError):
        pass
    return "interrupted" if folder.config.exists() else "new"


# -- the study folder ------------------------------------------------------------------------

def definition(study: Study, folder: Path) -> dict:
    exp_dir = folder / DEFINITION / "experiments"
    return {
        "study": study.name, "description": study.description, "source": study.path,
        "experiments": [{**asdict(e), "copy": str(exp_dir / f"{e.stem}.toml")}
                        for e in study.experiments],
        "seeds": list(study.seeds), "set": [list(kv) for kv in study.set],
        "grid": [[k, list(v)] for k, v in study.grid], "retries": study.retries,
        "conditions": [[n, [list(kv) for kv in ov]] for n, ov in study.named],
        "runs": [{"run": s.run_id, "condition": s.condition.name,
                  "experiment": s.condition.experiment.path,
                  "experiment_sha256": s.condition.experiment.sha256, "seed": s.seed,
                  "sets": list(s.sets), "overrides": dict(s.condition.overrides)}
                 for s in study.runs()],
    }


def prepare_folder(study: Study, folder: Path) -> dict:
    """Save the study's resolved definition (and copies of its base experiments, which the
    runs are started from) in ``folder/study/``; refuse a folder made by another study, or
    by this one with any existing run defined differently. Adding seeds or grid values is
    accepted: every earlier run stays what it was."""
    folder = Path(folder)
    new = definition(study, folder)
    old_path = folder / DEFINITION / RESOLVED
    if old_path.exists():
        old = json.loads(old_path.read_text())
        if old["study"] != study.name:
            raise ConfigError(f"{folder}: holds study {old['study']!r}, not {study.name!r}; "
                              "give another --out")
        runs = {r["run"]: r for r in new["runs"]}
        for r in old["runs"]:
            now = runs.get(r["run"])
            what = None
            if now is None:
                what = "is no longer in the study"
            elif now["sets"] != r["sets"]:
                what = f"had overrides {r['sets']}, now {now['sets']}"
            elif now["experiment_sha256"] != r["experiment_sha256"]:
                what = f"experiment file {now['experiment']} has changed since it was run"
            if what:
                raise ConfigError(f"{study.path}: differs from the study in {folder}: run "
                                  f"{r['run']} {what}; restore the study file or give "
                                  "another --out")
    elif folder.exists() and any(p.name not in (DEFINITION, LOCKS) for p in folder.iterdir()):
        raise ConfigError(f"{folder}: exists and is not a study folder; give another --out")
    text = json.dumps(new, indent=1) + "\n"
    atomic_write(old_path, lambda f: f.write(text.encode()))
    for e in study.experiments:
        copy = folder / DEFINITION / "experiments" / f"{e.stem}.toml"
        data = experiment_bytes(e)
        if not copy.exists() or copy.read_bytes() != data:
            atomic_write(copy, lambda f, d=data: f.write(d))
    src = Path(study.path).read_bytes()
    atomic_write(folder / DEFINITION / "study.toml", lambda f: f.write(src))
    return new


# -- one run, on a worker ---------------------------------------------------------------------

@dataclass(frozen=True)
class Job:
    """What a worker needs for one attempt of one run (absolute paths: the worker's working
    folder is not the driver's)."""

    run_id: str
    run_dir: str
    experiment: str
    seed: int
    sets: tuple[str, ...]
    lock: str
    topic: str
    token: str


def _execute(job: Job, state: str) -> str | None:
    """Start (``new``) or resume (``interrupted``) one run in this process, exactly as
    ``coevo run`` / ``coevo resume`` do; the error text, or None on success."""
    from coevo.lang.program import ProgramError
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import close_run, load_experiment, new_run, resume_run
    from coevo.world.course import CourseError

    folder = RunFolder(job.run_dir)
    try:
        if state == "interrupted":
            run = resume_run(folder)
        else:
            kind, cfg = load_experiment(job.experiment, job.seed, list(job.sets))
            run = new_run(kind, cfg, folder)
        try:
            run.run()
        finally:
            close_run(run)
    except (ConfigError, CourseError, ProgramError) as e:
        return str(e)
    except Exception as e:  # a run that fails is data for the manifest, not a crash
        where = traceback.extract_tb(e.__traceback__)[-1]
        return f"{type(e).__name__}: {e} (at {Path(where.filename).name}:{where.lineno})"
    return None


@contextlib.contextmanager
def _locked(path: str) -> Iterator[None]:
    """An exclusive lock on the run's lock file, waited for (:mod:`filelock`, ``flock`` on
    POSIX, as :mod:`coevo.runs.lock`: released by the kernel if the process dies, so a
    killed worker never leaves a run locked)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with FileLock(path, timeout=-1):
        yield


def _drop_stale_temps(run_dir: str) -> None:
    """Delete the temporary files of atomic writes a killed attempt left behind (resume
    only cleans those in table folders, not ``.config.toml.*.tmp`` or the checkpoint's);
    safe under the run's lock, since no one else writes the folder."""
    d = Path(run_dir)
    if d.is_dir():
        for p in d.rglob(".*.tmp"):
            if p.is_file():
                p.unlink()


def _worker_address() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


def _announce(job: Job, worker: str) -> None:
    """Tell the driver the run has started (dask events; the driver alone writes files)."""
    try:
        from distributed import get_worker

        get_worker().log_event(job.topic, {"token": job.token, "worker": worker,
                                           "started": _now()})
    except (ImportError, ValueError):
        pass


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def run_task(job: Job) -> dict:
    """One attempt at one run, on a worker: skip, resume or start it. Never raises for a
    failing run: the error comes back as data, so the driver records and retries it."""
    import numba

    # numba re-reads its environment when it compiles; keep it saying what the worker's
    # thread pool was started with, or a compile in mid-run fails ("cannot set
    # NUMBA_NUM_THREADS to a different value once the threads have been launched")
    os.environ["NUMBA_NUM_THREADS"] = str(numba.config.NUMBA_NUM_THREADS)
    numba.set_num_threads(1)  # one core per worker, also on clusters started by hand
    worker = _worker_address()
    with _locked(job.lock):  # an earlier attempt still running (a killed driver's) ends first
        _announce(job, worker)
        state = run_state(job.run_dir)
        result = {"token": job.token, "worker": worker, "resumed": state == "interrupted",
                  "skipped": state == "complete", "error": "", "wall_seconds": 0.0}
        if state == "complete":
            return {**result, "status": "done"}
        _drop_stale_temps(job.run_dir)
        t0 = time.perf_counter()
        error = _execute(job, state)
        result["wall_seconds"] = round(time.perf_counter() - t0, 3)
        if error is None and run_state(job.run_dir) != "complete":
            error = "the run ended without a complete run.json"
    return {**result, "status": "failed" if error else "done", "error": error or ""}


# -- the driver ------------------------------------------------------------------------------

#: dask settings for the local cluster: its background chores off or slowed. A run is one
#: long task on one core, so the worker's statistical profiler (a stack sample every 10 ms),
#: the event loop's 20 ms health tick and the dashboard's system monitor (every 500 ms) only
#: take CPU from the runs: about 0.07 of a core per worker when idle on this 2-core machine
#: (benchmarks/README.md, "The first minute, sixth round"). The workers inherit them.
QUIET_DASK = {"distributed.worker.profile.enabled": False,
              "distributed.admin.tick.interval": "500ms",
              "distributed.admin.system-monitor.interval": "2s"}


def quiet_dask_env() -> dict[str, str]:
    """:data:`QUIET_DASK` as environment variables, for ``dask scheduler`` and ``dask
    worker`` processes started by hand."""
    return {"DASK_" + k.upper().replace(".", "__").replace("-", "_"): str(v)
            for k, v in QUIET_DASK.items()}


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int | None) -> Iterator:
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise ConfigError(f"--scheduler {scheduler}: cannot connect ({e})") from None
        try:
            yield client
        finally:
            client.close()
        return
    from dask.system import CPU_COUNT  # the cores this process may use (affinity, cgroups)

    n = workers or CPU_COUNT
    # the dashboard on a free port: the default 8787 is often taken (another sweep, a
    # notebook), which dask reports as a warning the user did not cause
    with dask.config.set(QUIET_DASK):
        with _sigint_ignored():  # the workers inherit it: Ctrl-C is the driver's to handle
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR,
                                   env={"NUMBA_NUM_THREADS": "1"})
        with cluster, Client(cluster) as client:
            yield client


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored while the local workers are spawned. Ctrl-C signals the terminal's
    whole process group: workers that took it died printing KeyboardInterrupt tracebacks
    of dask's internals. A process started with SIGINT ignored keeps it ignored (Python
    installs no handler then), so only the driver stops, and it closes the cluster."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _order(specs: list[RunSpec]) -> list[RunSpec]:
    """Seed-major: the first results cover every condition."""
    return sorted(specs, key=lambda s: s.seed)


def run_sweep(study: Study, out: str | Path | None = None, *, scheduler: str | None = None,
              workers: int | None = None,
              progress: Callable[[dict[str, int]], None] | None = None) -> pd.DataFrame:
    """Run every run of ``study`` not yet complete in ``out`` (default
    ``results/studies/<study>/``); return the manifest.

    Complete runs are skipped, interrupted ones resumed, failed ones retried (up to
    ``study.retries`` more times in this call). ``progress`` gets the status counts after
    every change. With ``scheduler`` None a LocalCluster of ``workers`` processes (default:
    the core count) is started and stopped here.
    """
    folder = Path(out if out is not None else default_out(study)).resolve()
    check_runs(study)  # a bad key or value: refused before the folder or any worker
    prepare_folder(study, folder)
    with _driver_lock(folder):
        started = _now()
        try:
            return _sweep(study, folder, scheduler, workers, progress)
        finally:  # also after Ctrl-C: what drove the runs there are
            write_provenance(study, folder, started, scheduler, workers)


PROVENANCE = "provenance.json"  # in the study's definition folder


def write_provenance(study: Study, folder: Path, started: str, scheduler: str | None,
                     workers: int | None) -> Path:
    """``study/provenance.json``: what drove this sweep (:func:`coevo.runs.provenance.
    provenance`, its configuration hash that of the resolved definition
    ``study/resolved.json``), the study file's SHA-256 and the cluster; each run's own
    provenance is in its ``run.json`` and, in brief, in the manifest's columns."""
    import hashlib

    from coevo.runs.provenance import provenance

    prov = provenance(folder / DEFINITION / RESOLVED, started)
    prov["study_sha256"] = hashlib.sha256(Path(study.path).read_bytes()).hexdigest()
    if scheduler:
        prov["cluster"] = scheduler
    else:
        from dask.system import CPU_COUNT

        prov["cluster"] = f"local, {workers or CPU_COUNT} worker(s)"
    path = folder / DEFINITION / PROVENANCE
    text = json.dumps(prov, indent=1) + "\n"
    atomic_write(path, lambda f: f.write(text.encode()))
    return path


@contextlib.contextmanager
def _driver_lock(folder: Path) -> Iterator[None]:
    """One driver per study folder: the manifest has a single writer."""
    path = folder / LOCKS / "driver.lock"
    path.parent.mkdir(parents=True, exist_ok=True)
    lock = FileLock(path, timeout=0)
    try:
        lock.acquire()
    except Timeout:
        raise ConfigError(f"{folder}: another `coevo sweep` is running on this study "
                          "folder") from None
    try:
        yield
    finally:
        lock.release()


def _sweep(study: Study, folder: Path, scheduler: str | None, workers: int | None,
           progress: Callable[[dict[str, int]], None] | None) -> pd.DataFrame:
    manifest = Manifest(study, folder)
    manifest.load_previous()
    for rid, row in manifest.rows.items():
        if run_state(folder / rid) == "complete":
            if row["status"] != "done":
                row.update(status="done", error="")
        else:  # to run (again); a failed run keeps its error text until its next attempt
            row["status"] = "pending"
    todo = _order([s for rid, s in manifest.specs.items()
                   if manifest.rows[rid]["status"] != "done"])
    manifest.write()
    counts = manifest.counts()
    log.info("study %s: %d runs, %d done, %d to run -> %s", study.name, len(manifest.rows),
             counts["done"], len(todo), folder)
    if progress:
        progress(counts)
    if not todo:
        return manifest.frame()

    from distributed import as_completed

    exp_copies = {e.path: str(folder / DEFINITION / "experiments" / f"{e.stem}.toml")
                  for e in study.experiments}
    topic = f"coevo-sweep-{uuid.uuid4().hex[:12]}"
    live: dict[str, str] = {}  # token -> run id, of submitted attempts
    tries: dict[str, int] = {}  # attempts submitted in this call

    from coevo.warmup import cold, warmup

    if scheduler is None and cold():  # compile once here, not once in each local worker
        log.info("compiling kernels for the local workers (once per version of the source)")
        warmup(sorted(set(exp_copies.values())))
    try:
        with _client(scheduler, workers) as client:
            link = _dashboard(client)
            if link:
                log.info("dask dashboard: %s", link)
            events: queue.SimpleQueue = queue.SimpleQueue()
            client.subscribe_topic(topic, lambda ev: events.put(ev[1]))
            pending = as_completed()

            def submit(spec: RunSpec) -> None:
                token = uuid.uuid4().hex
                job = Job(spec.run_id, str(folder / spec.run_id),
                          exp_copies[spec.condition.experiment.path], spec.seed, spec.sets,
                          str(folder / LOCKS / f"{spec.run_id}.lock"), topic, token)
                live[token] = spec.run_id
                tries[spec.run_id] = tries.get(spec.run_id, 0) + 1
                manifest.rows[spec.run_id]["status"] = "pending"
                pending.add(client.submit(run_task, job, key=f"coevo-run-{token}", pure=False))

            try:
                for spec in todo:
                    submit(spec)
                manifest.write()
                while not pending.is_empty():
                    changed = False
                    while not events.empty():
                        msg = events.get()
                        rid = live.get(msg.get("token"))
                        if rid and manifest.rows[rid]["status"] in ("pending", "running"):
                            manifest.rows[rid].update(status="running", worker=msg["worker"],
                                                      started=msg["started"])
                            changed = True
                    for fut in pending.next_batch(block=False):
                        token = fut.key.removeprefix("coevo-run-")
                        rid = live.pop(token)
                        _record(manifest.rows[rid], fut)
                        changed = True
                        row = manifest.rows[rid]
                        if row["status"] == "failed":
                            log.warning("run %s failed (attempt %d): %s", rid, row["attempts"],
                                        row["error"])
                            if tries[rid] <= study.retries:
                                submit(manifest.specs[rid])
                    if changed:
                        manifest.write()
                        if progress:
                            progress(manifest.counts())
                    else:
                        time.sleep(0.1)
            finally:
                for row in manifest.rows.values():
                    if row["status"] == "running":  # stopped with the driver; a rerun resumes it
                        row["attempts"] += 1  # its result never comes back to be counted
                        row["status"] = "pending"
                manifest.write()
                with contextlib.suppress(Exception):
                    client.unsubscribe_topic(topic)
    finally:  # runs that ended while the cluster closed (after Ctrl-C, say)
        _settle(manifest, folder)
    return manifest.frame()


def _settle(manifest: Manifest, folder: Path) -> None:
    """Mark done the runs whose folders are complete though the manifest had no word of it
    (their attempt ended while the driver was stopping), counting that attempt."""
    changed = False
    for rid, row in manifest.rows.items():
        if row["status"] != "done" and run_state(folder / rid) == "complete":
            row.update(status="done", error="", attempts=max(int(row["attempts"]), 1))
            changed = True
    if changed:
        manifest.write()


def _record(row: dict, fut) -> None:
    """Put one finished attempt into its manifest row."""
    try:
        res = fut.result()
    except (Exception, asyncio.CancelledError) as e:  # never returned: KilledWorker, ...
        res = {"status": "failed", "error": f"{type(e).__name__}: {e}", "worker": row["worker"],
               "wall_seconds": float("nan"), "resumed": False, "skipped": False}
    if not res.get("skipped"):
        row["attempts"] += 1
        row["wall_seconds"] = res["wall_seconds"]
        row["resumed"] = bool(res["resumed"])
    row.update(status=res["status"], error=res["error"], worker=res["worker"],
               finished=_now())


def _dashboard(client) -> str | None:
    try:
        if "dashboard" in client.scheduler_info().get("services", {}):
            return client.dashboard_link
    except Exception:  # noqa: BLE001 - an address to show, not worth failing over
        return None
    return None
