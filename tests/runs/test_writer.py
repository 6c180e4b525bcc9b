"""The background writer: jobs in order, one at a time, errors raised in the run's thread,
nothing written after a failed job."""

from __future__ import annotations

import threading
import time

import pytest

from coevo.runs.io import OrderedWriter


def test_jobs_run_in_order_one_at_a_time():
    w, done, running = OrderedWriter(), [], []

    def job(k):
        def run():
            running.append(k)
            assert len(running) == 1 and threading.current_thread().name == "coevo-writer"
            time.sleep(0.01 * (3 - k % 3))
            done.append(k)
            running.remove(k)
        return run

    for k in range(6):
        w.submit(job(k))
    w.wait()
    assert done == list(range(6))
    w.wait()  # nothing in flight: returns


def test_an_error_is_raised_once_and_stops_later_jobs():
    w, done = OrderedWriter(), []

    def broken():
        raise OSError(28, "No space left on device")

    w.submit(broken)
    with pytest.raises(OSError, match="No space"):
        w.submit(lambda: done.append("after"))  # waits for the broken job first
    assert done == []
    w.wait()  # raised once
    w.submit(lambda: done.append("later"))
    w.wait()
    assert done == ["later"]


def test_without_background_a_job_runs_in_submit():
    w, done = OrderedWriter(background=False), []
    w.submit(lambda: done.append(threading.current_thread().name))
    assert done == [threading.current_thread().name]


def test_one_thread_runs_every_job_and_close_ends_it():
    w, seen = OrderedWriter(), []
    for _ in range(4):
        w.submit(lambda: seen.append(threading.get_ident()))
    w.wait()
    assert len(seen) == 4 and len(set(seen)) == 1  # not a thread per job
    thread = w._thread
    assert thread is not None and thread.is_alive()
    w.close()
    assert not thread.is_alive() and w._thread is None
    w.submit(lambda: seen.append(threading.get_ident()))  # a new thread after close
    w.close()
    assert len(seen) == 5


def test_close_raises_the_last_jobs_error_and_still_ends_the_thread():
    w = OrderedWriter()

    def broken():
        raise OSError(28, "No space left on device")

    w.submit(broken)
    thread = w._thread
    with pytest.raises(OSError, match="No space"):
        w.close()
    assert not thread.is_alive()
