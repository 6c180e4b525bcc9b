"""The compiled static breeding (``coevo.layouts.compiled``) and the byte keys against the
NumPy code they replaced, ``tests/layout_ops_ref.py`` (a frozen copy): the same offspring
bits, the same generator state after every call, the same errors, and keys equal exactly
when the old text keys were."""

from __future__ import annotations

import dataclasses
import functools
import math

import layout_ops_ref as ref
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coevo.layouts import compiled, operators
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.operators import random_layout, random_segment, vary
from coevo.limits import TriesExhaustedError

SETTINGS = settings(max_examples=300, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

#: arenas with walls at zero (both signs), negative, small and thin
BASES = [
    LayoutConfig(min_segments=0),
    LayoutConfig(arena=(-0.0, -0.0, 8.0, 8.0), starts=((2.0, 2.0, 0.1),), min_segments=0,
                 min_length=1e-12, max_length=12.0),
    LayoutConfig(arena=(-3.0, 1.0, 13.0, 11.0), starts=((5.0, 6.0, 0.25),), min_segments=0,
                 min_length=0.5, max_length=20.0),
    LayoutConfig(arena=(0.0, 0.0, 4.0, 5.0), starts=((1.0, 1.0, 0.0),), min_segments=0,
                 min_length=4.0, max_length=6.5),
]
#: no added segment fits (40 <= length and a width of 1): random_segment gives up
CRAMPED = LayoutConfig(arena=(0.0, 0.0, 1.0, 40.0), starts=((0.5, 20.0, 0.25),),
                       min_segments=0, min_length=40.0, max_length=100.0, max_material=1e3)

probability = st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 1.0))
#: built once: a strategy made inside a draw is validated afresh every time, most of an
#: example's cost
ANY_BASE = st.sampled_from([*BASES, CRAMPED])
SIGMA_MOVE = st.sampled_from([0.0, 1e-300, 0.01, 1.0, 4.0])
SIGMA_ROTATE = st.sampled_from([0.0, 0.05, 0.5, 3.0])
ULP_WAY = st.sampled_from([math.inf, -math.inf])
KEY_SIZES = st.sampled_from([3, 9, 80])


@st.composite
def configs(draw) -> LayoutConfig:
    base = draw(ANY_BASE)
    return dataclasses.replace(
        base, p_crossover=draw(probability), p_move_endpoint=draw(probability),
        p_move_segment=draw(probability), p_rotate_segment=draw(probability),
        p_add=draw(probability), p_delete=draw(probability),
        sigma_move=draw(SIGMA_MOVE),
        sigma_rotate=draw(SIGMA_ROTATE))


def _edges(lo: float, hi: float) -> list[float]:
    return [lo, hi, -0.0, 0.0, math.nextafter(lo, math.inf), math.nextafter(hi, -math.inf),
            math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf), 0.5 * (lo + hi)]


@functools.cache
def _coord(lo_hex: str, hi_hex: str) -> st.SearchStrategy[float]:
    """A coordinate between two walls, on or near them or off the arena. Built once per
    pair of walls (keyed by their hex text, so that -0.0 and 0.0 stay apart): hypothesis
    spends most of a fresh strategy's time validating it, not drawing from it."""
    lo, hi = float.fromhex(lo_hex), float.fromhex(hi_hex)
    return st.one_of(st.sampled_from(_edges(lo, hi)), st.floats(lo, hi),
                     st.floats(lo - 5.0, hi + 5.0))


@st.composite
def layouts(draw, cfg: LayoutConfig, max_size: int = 9) -> Layout:
    """Parents as the breeding meets them, and worse: near and on the walls, off the arena,
    with equal endpoints, empty or of one segment."""
    x0, y0, x1, y1 = cfg.arena

    def coord(lo: float, hi: float):
        return _coord(float(lo).hex(), float(hi).hex())

    rows = []
    for _ in range(draw(st.integers(0, max_size))):
        a = [draw(coord(x0, x1)), draw(coord(y0, y1))]
        b = a if draw(st.integers(0, 5)) == 0 else [draw(coord(x0, x1)), draw(coord(y0, y1))]
        rows.append(a + b)
    return Layout(np.array(rows, dtype=np.float64).reshape(-1, 4))


def _plain(state):
    """A bit generator's state, comparable with ``==`` (some hold arrays)."""
    if isinstance(state, dict):
        return {k: _plain(v) for k, v in state.items()}
    return state.tolist() if isinstance(state, np.ndarray) else state


def outcome(fn, rng: np.random.Generator):
    """What ``fn(rng)`` gave (its array's bits, or its error) and the generator's state."""
    try:
        out = fn(rng)
    except (TriesExhaustedError, ValueError, OverflowError) as e:
        return ("error", type(e), str(e)), _plain(rng.bit_generator.state)
    arr = out.segments if isinstance(out, Layout) else out
    assert arr.dtype == np.float64
    return ("ok", arr.shape, np.ascontiguousarray(arr).view(np.int64).tobytes()), \
        _plain(rng.bit_generator.state)


def same_vary(seed: int, mother: Layout, father: Layout, cfg: LayoutConfig) -> None:
    want = outcome(lambda r: ref.vary(r, mother, father, cfg), np.random.default_rng(seed))
    got = outcome(lambda r: vary(r, mother, father, cfg), np.random.default_rng(seed))
    assert got == want


@st.composite
def breeding(draw):
    cfg = draw(configs())
    return cfg, draw(layouts(cfg)), draw(layouts(cfg)), draw(st.integers(0, 2**63))


@SETTINGS
@given(breeding())
def test_vary_draws_and_bits_are_the_reference_ones(case):
    cfg, mother, father, seed = case
    same_vary(seed, mother, father, cfg)


@settings(max_examples=100, deadline=None)
@given(breeding())
def test_vary_with_the_split_always_in_numpy_is_the_reference(case):
    """The fallback (every row within the margin: NumPy splits) draws the same too."""
    cfg, mother, father, seed = case
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(compiled, "MARGIN", math.inf)
        same_vary(seed, mother, father, cfg)


def test_a_midpoint_on_the_line_goes_to_numpy(monkeypatch):
    """A segment whose midpoint is the crossover's point of the line: the compiled side test
    cannot be sure of BLAS's rounding, so NumPy splits (and the result is the reference's)."""
    cfg = dataclasses.replace(BASES[0], p_crossover=1.0)
    calls = []
    split = operators._split
    monkeypatch.setattr(operators, "_split", lambda *a: calls.append(1) or split(*a))
    for seed in range(20):
        peek = np.random.default_rng(seed)
        peek.random()
        peek.uniform(0.0, 2.0 * math.pi)
        cx, cy = peek.uniform(0.0, 40.0), peek.uniform(0.0, 40.0)
        mother = Layout([[cx - 1.0, cy - 2.0, cx + 1.0, cy + 2.0], [1.0, 1.0, 3.0, 3.0]])
        father = Layout([[cx, cy, cx, cy], [30.0, 30.0, 31.0, 39.0]])
        same_vary(seed, mother, father, cfg)
    assert len(calls) == 20


def test_vary_on_the_layouts_of_a_run_is_the_reference():
    cfg = LayoutConfig()
    rng = np.random.default_rng(7)
    pool = [random_layout(rng, cfg)[0] for _ in range(20)]
    for seed in range(300):
        a, b = pool[seed % 20], pool[(5 * seed + 3) % 20]
        same_vary(seed, a, b, cfg)
        pool[seed % 20] = vary(np.random.default_rng(seed), a, b, cfg)


def test_cramped_add_fails_as_the_reference():
    cfg = dataclasses.replace(CRAMPED, p_add=1.0)
    lay = Layout([[0.5, 1.0, 0.5, 39.0]])
    want = outcome(lambda r: ref.vary(r, lay, lay, cfg), np.random.default_rng(3))
    assert want[0][0] == "error"
    assert outcome(lambda r: vary(r, lay, lay, cfg), np.random.default_rng(3)) == want


def test_an_overflowing_offspring_raises_as_layout_does():
    cfg = dataclasses.replace(BASES[0], p_crossover=0.0, p_move_endpoint=0.0,
                              p_move_segment=0.0, p_rotate_segment=1.0, p_add=0.0,
                              p_delete=0.0)
    lay = Layout([[1.7e308, 1.7e308, 1.7e308, 1.7e308]])
    with pytest.raises(Exception) as want, np.errstate(over="ignore", invalid="ignore"):
        Layout(ref.vary(np.random.default_rng(0), lay, lay, cfg))
    with pytest.raises(type(want.value), match="not finite"):
        vary(np.random.default_rng(0), lay, lay, cfg)


def test_offspring_are_read_only_c_contiguous_and_keyed_like_layouts():
    cfg = LayoutConfig()
    rng = np.random.default_rng(1)
    a, b = random_layout(rng, cfg)[0], random_layout(rng, cfg)[0]
    for seed in range(50):
        kid = vary(np.random.default_rng(seed), a, b, cfg)
        assert kid.segments.flags.c_contiguous and not kid.segments.flags.writeable
        assert kid.starts is None and kid.motion is None and kid.segments.dtype == np.float64
        again = Layout(kid.segments)
        assert again.key == kid.key and np.array_equal(again.segments, kid.segments)


def test_clip_is_numpys_down_to_the_sign_of_zero():
    """random_segment's clamp (the hair case is rare, a zero of the other sign rarer)."""
    vals = [-0.0, 0.0, -1.0, 1.0, 5e-324, -5e-324, 2.0]
    for x in vals:
        for lo in vals:
            for hi in vals:
                if lo <= hi:
                    want = np.clip(np.array([x, 9.0, x, 9.0])[0::2], lo, hi)[0]
                    got = compiled._clip(x, lo, hi)
                    assert np.float64(got).tobytes() == want.tobytes(), (x, lo, hi)


@SETTINGS
@given(st.sampled_from([*BASES, CRAMPED]), st.integers(0, 2**63))
def test_random_segment_is_the_reference(cfg, seed):
    want = outcome(lambda r: ref.random_segment(r, cfg), np.random.default_rng(seed))
    assert outcome(lambda r: random_segment(r, cfg), np.random.default_rng(seed)) == want


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(BASES), st.integers(0, 2**63))
def test_random_layout_is_the_reference(cfg, seed):
    cfg = dataclasses.replace(cfg, max_tries=200)

    def run(fn, r):
        try:
            lay, rej = fn(r, cfg)
        except TriesExhaustedError as e:
            return ("error", str(e)), r.bit_generator.state
        return ("ok", lay.segments.tobytes(), sorted(rej.items())), r.bit_generator.state

    want = run(ref.random_layout, np.random.default_rng(seed))
    assert run(random_layout, np.random.default_rng(seed)) == want


# ---------------------------------------------------------------- keys

def _variant(draw, segs: np.ndarray) -> np.ndarray:
    """``segs`` changed in ways that keep its key (row order, endpoint order, the sign of a
    zero) or may not (a coordinate one ulp off, a row dropped or doubled)."""
    out = segs.copy()
    if len(out) and draw(st.booleans()):
        out = out[draw(st.permutations(range(len(out))))]
    for i in range(len(out)):
        if draw(st.booleans()):
            out[i] = out[i, [2, 3, 0, 1]]
    out[out == 0.0] = np.where(draw(st.booleans()), -0.0, 0.0)
    change = draw(st.integers(0, 6))
    if len(out) and change == 0:
        i, j = draw(st.integers(0, len(out) - 1)), draw(st.integers(0, 3))
        out[i, j] = math.nextafter(out[i, j], draw(ULP_WAY))
    elif len(out) and change == 1:
        out = np.delete(out, draw(st.integers(0, len(out) - 1)), axis=0)
    elif len(out) and change == 2:
        out = np.vstack([out, out[draw(st.integers(0, len(out) - 1))]])
    return out


#: motion rows (MOTION_COLUMNS): still, oscillating (zeros of both signs), blinking, both
MOTIONS = [(0.0,) * 8, (1.0, -0.0, 0.5, 20.0, 0.0, 0.0, 0.0, 0.0),
           (1.0, 0.0, 0.5, 20.0, 0.0, 0.0, 0.0, 0.0), (0.0, -1.0, 2.0, 50.0, 0.5, 0.0, 0.0, 0.0),
           (0.0, 0.0, 0.0, 0.0, 0.0, 30.0, 0.5, 0.25),
           (0.6, 0.8, 1.0, 40.0, 0.1, 30.0, 1.0, 0.0)]


@st.composite
def key_pairs(draw):
    cfg = draw(st.sampled_from(BASES))
    a = draw(layouts(cfg, max_size=draw(KEY_SIZES)))
    if draw(st.integers(0, 4)) == 0:
        return a, draw(layouts(cfg))
    b = Layout(_variant(draw, a.segments))
    if draw(st.booleans()):  # moving: motion rows that travel with their segments, or not
        row = st.sampled_from(MOTIONS)
        ma = np.array([draw(row) for _ in range(a.count)]).reshape(-1, 8)
        a = Layout(a.segments, motion=ma)
        if draw(st.booleans()) and b.count == a.count:
            b = Layout(b.segments, motion=ma if draw(st.booleans()) else ma[::-1])
    return a, b


@SETTINGS
@given(key_pairs())
def test_keys_are_equal_exactly_when_the_reference_keys_are(pair):
    a, b = pair
    assert (a.key == b.key) == (ref.key(a) == ref.key(b))
    assert a.key == Layout(a.segments, motion=a.motion).key  # and stable


def test_key_corner_cases_match_the_reference():
    one = [[1.0, 2.0, 3.0, 4.0]]
    lays = [
        Layout(np.zeros((0, 4))), Layout(np.zeros((0, 4)), motion=np.zeros((0, 8))),
        Layout([[0.0, 0.0, 0.0, 0.0]]), Layout([[-0.0, 0.0, 0.0, -0.0]]),
        Layout(one), Layout([[3.0, 4.0, 1.0, 2.0]]), Layout(one, motion=np.zeros((1, 8))),
        Layout(np.tile(one, (3, 1))), Layout(np.ones((1, 4)), motion=[MOTIONS[2]]),
        Layout(np.ones((1, 4)), motion=[MOTIONS[1]]), Layout(np.ones((1, 4))),
        Layout(np.ones((3, 4))),  # 3 static rows hold as many floats as one moving row
        Layout([[1.0, 2.0, 1.0, 1.0]]), Layout([[1.0, 1.0, 1.0, 2.0]]),
    ]
    for a in lays:
        for b in lays:
            assert (a.key == b.key) == (ref.key(a) == ref.key(b)), (a.segments, b.segments)


@pytest.mark.parametrize("bits", [np.random.PCG64, np.random.MT19937, np.random.Philox,
                                  np.random.SFC64, np.random.PCG64DXSM])
def test_any_bit_generator_and_a_reset_state_draw_as_the_reference(bits):
    """The kernels draw through the bit generator's pointers (read once per generator):
    every NumPy bit generator, and the same generator after its state was set back."""
    cfg = dataclasses.replace(BASES[0], p_add=0.7, p_delete=0.3)
    lay_rng = np.random.default_rng(4)
    a, b = random_layout(lay_rng, cfg)[0], random_layout(lay_rng, cfg)[0]
    old, new = np.random.Generator(bits(9)), np.random.Generator(bits(9))
    start = new.bit_generator.state
    for _ in range(2):
        new.bit_generator.state = start
        old.bit_generator.state = start
        for _ in range(30):
            want = outcome(lambda r: ref.vary(r, a, b, cfg), old)
            assert outcome(lambda r: vary(r, a, b, cfg), new) == want
        assert outcome(lambda r: ref.random_layout(r, cfg)[0], old) == \
            outcome(lambda r: random_layout(r, cfg)[0], new)
