"""One process per run folder: a second run, resume or --force on a folder in use is
refused with the holder's pid; a lock left by a killed process does not block."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from helpers import ROOT, checkpoint_value

from coevo.cli import main
from coevo.runs.folder import RunFolder
from coevo.runs.lock import RunLock

LONG = ["--set", "pool_size=30", "--set", "individuals=5000", "--set", "summary_every=500",
        "--set", "batch_size=10"]
#: a run held by SIGSTOP while it is refused to others: its length does not matter (it is
#: run twice, the second time alone for its tables)
HELD = ["--set", "pool_size=30", "--set", "individuals=1500", "--set", "summary_every=500",
        "--set", "batch_size=10"]


def coevo(*argv: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "coevo", *argv], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def wait_for_lock(folder: RunFolder, proc: subprocess.Popen) -> None:
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        try:
            if folder.lock_owner.read_text().strip() == str(proc.pid):
                return
        except OSError:
            pass
        time.sleep(0.01)
    raise AssertionError(f"the first run never locked its folder: {proc.communicate()}")


@pytest.mark.slow
def test_second_process_on_a_folder_in_use_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    folder = RunFolder(out)
    first = coevo("run", "bilat-pool-1", "--out", str(out), *HELD)
    want = (f"coevo: error: {out}: in use by another coevo process (pid {first.pid}); wait "
            f"for it to finish, or stop it (kill {first.pid}) and then `coevo resume {out}`")
    try:
        wait_for_lock(folder, first)
        os.kill(first.pid, signal.SIGSTOP)  # hold it mid-run, whatever the machine's load
        # a resume from a fresh process: its exit status and its whole stderr
        second = subprocess.run([sys.executable, "-m", "coevo", "resume", str(out)], cwd=ROOT,
                                capture_output=True, text=True, timeout=120)
        assert second.returncode == 2, second
        assert second.stderr.strip().splitlines() == [want], second.stderr
        # a run and a forced run from this process (another than the holder, too)
        capsys.readouterr()
        for argv in (["run", "bilat-pool-1", "--out", str(out), *HELD, "--force", "--seed",
                      "2"],
                     ["run", "bilat-pool-1", "--out", str(out), *HELD]):
            assert main(argv) == 2
            err = capsys.readouterr().err
            assert err.strip().splitlines() == [want] and "Traceback" not in err, err
        assert first.poll() is None, "the first run ended before the second was refused"
        os.kill(first.pid, signal.SIGCONT)
        stdout, stderr = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    assert first.returncode == 0, stderr
    assert stdout.splitlines()[-1] == f"plot it: coevo plot {out}"
    # the first run's tables are those of a run left alone
    alone = tmp_path / "alone"
    assert main(["run", "bilat-pool-1", "--out", str(alone), *HELD]) == 0
    for t in ("births.parquet", "summary.parquet"):
        pd.testing.assert_frame_equal(pd.read_parquet(alone / t), pd.read_parquet(out / t))
    assert (alone / "config.toml").read_text() == (out / "config.toml").read_text()
    assert not folder.lock_owner.exists()  # released at the end


@pytest.mark.slow
def test_a_lock_left_by_a_killed_process_does_not_block(tmp_path, capsys):
    out = tmp_path / "run"
    folder = RunFolder(out)
    first = coevo("run", "bilat-pool-1", "--out", str(out), *LONG)
    try:
        wait_for_lock(folder, first)
        deadline = time.time() + 120  # killed once there is a run to resume: a checkpoint
        while checkpoint_value(out) == -1 and first.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        assert first.poll() is None, "the run ended before it could be killed"
    finally:
        os.kill(first.pid, signal.SIGKILL)
        first.communicate()
    assert folder.lock.exists() and folder.lock_owner.read_text().strip() == str(first.pid)
    assert main(["resume", str(out)]) == 0
    assert folder.is_complete()


def test_in_use_within_one_process_names_this_pid(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "bilat-pool-1", "--out", str(out), "--set", "pool_size=30", "--set",
                 "individuals=60", "--set", "summary_every=30"]) == 0
    capsys.readouterr()
    held = RunLock(RunFolder(out)).acquire()
    try:
        assert main(["resume", str(out)]) == 2
        err = capsys.readouterr().err
        assert f"in use by another coevo process (pid {os.getpid()})" in err
        assert main(["run", "bilat-pool-1", "--out", str(out), "--force"]) == 2
        assert "in use" in capsys.readouterr().err
    finally:
        held.release()
    assert main(["resume", str(out)]) == 0  # free again


def test_lock_is_released_when_a_run_fails(tmp_path, capsys, monkeypatch):
    from coevo.runs.single import EvolveRun

    def broken(self):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(EvolveRun, "_flush", broken)
    out = tmp_path / "run"
    assert main(["run", "bilat-pool-1", "--out", str(out), "--set", "pool_size=30", "--set",
                 "individuals=60", "--set", "summary_every=30"]) == 2
    lock = RunLock(RunFolder(out)).acquire()  # not still held by the failed run
    lock.release()


def test_pid_file_is_the_holders(tmp_path):
    folder = RunFolder(tmp_path)
    lock = RunLock(folder).acquire()
    assert Path(folder.lock_owner).read_text() == f"{os.getpid()}\n"
    lock.release()
    assert not folder.lock_owner.exists()
