"""The curated public API: what the README uses is there, and courses go by name."""

from __future__ import annotations

import coevo


def test_dir_lists_the_lazily_loaded_names():
    names = dir(coevo)
    for name in coevo.__all__:
        assert name in names, name
        assert getattr(coevo, name) is not None


def test_a_course_can_be_named_wherever_one_is_taken():
    prog = coevo.parse("(turn 0.05)")
    by_name = coevo.simulate(prog, "bilateral")
    by_object = coevo.simulate(prog, coevo.course("bilateral"))
    assert (by_name.steps, by_name.cause, by_name.cells) == (by_object.steps, by_object.cause,
                                                             by_object.cells)
    batch = coevo.simulate_batch([prog], "open-40")
    same = coevo.simulate_batch([prog], coevo.course("open-40"))
    assert batch.steps.tolist() == same.steps.tolist()
    mixed = coevo.simulate_batch([prog], ["bilateral", coevo.course("open-40")])
    assert mixed.steps.shape == (1, len(coevo.course("bilateral").starts)
                                 + len(coevo.course("open-40").starts))
