"""The sweep's locks are filelock's (one lock mechanism in the project): a run's lock is
waited for and excludes any other holder; the driver's lock refuses a second driver."""

from __future__ import annotations

import threading

import pytest
from filelock import FileLock, Timeout

from coevo.runs.config import ConfigError
from coevo.studies import sweep


def test_a_run_lock_excludes_other_holders_until_released(tmp_path):
    path = str(tmp_path / ".locks" / "run.lock")
    held, release = threading.Event(), threading.Event()

    def holder():
        with sweep._locked(path):
            held.set()
            release.wait(10)

    t = threading.Thread(target=holder)
    t.start()
    assert held.wait(10)
    with pytest.raises(Timeout):
        FileLock(path, timeout=0).acquire()  # another thread: a separate OS lock
    release.set()
    t.join(10)
    lock = FileLock(path, timeout=0)
    lock.acquire()
    lock.release()


def test_a_run_lock_waits_for_its_holder(tmp_path):
    path = str(tmp_path / "run.lock")
    order = []

    def attempt(name):
        with sweep._locked(path):
            order.append(f"{name} in")
            order.append(f"{name} out")

    first = FileLock(path, timeout=0)
    first.acquire()
    t = threading.Thread(target=attempt, args=("second",))
    t.start()
    t.join(0.3)
    assert t.is_alive() and order == []  # waiting
    first.release()
    t.join(10)
    assert order == ["second in", "second out"]


def test_a_second_driver_is_refused(tmp_path):
    other = FileLock(str(tmp_path / sweep.LOCKS / "driver.lock"), timeout=0)
    (tmp_path / sweep.LOCKS).mkdir()
    result = []

    def driver():
        try:
            with sweep._driver_lock(tmp_path):
                result.append("ran")
        except ConfigError as e:
            result.append(str(e))

    other.acquire()
    try:
        t = threading.Thread(target=driver)
        t.start()
        t.join(10)
    finally:
        other.release()
    assert "another `coevo sweep` is running" in result[0]
    with sweep._driver_lock(tmp_path):  # free again
        pass
