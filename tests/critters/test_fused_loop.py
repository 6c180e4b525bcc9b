"""The fused compiled loop helpers (breeding over a flat program store, a batch's
replacement draws) against their Python definitions: the same children, parents and slots,
and the same generator state after each call."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from coevo.critters.species import ProgramStore, breed_unique, program_store
from coevo.lang.generate import GeneratorConfig, random_program
from coevo.lang.program import Program
from coevo.lang.variation import VariationConfig, breed
from coevo.limits import TriesExhaustedError
from coevo.pools import kernels as pk
from coevo.pools import selection
from coevo.pools.pool import Pool

ODD_TERMINALS = (0.0, -0.0, 0.01, 2.0, -3.5, 1e-300, 123456789.0, 2.0 ** 60, 1 / 3)
GEN = GeneratorConfig(terminals=ODD_TERMINALS, max_depth=5, max_size=60)


def same_state(a: np.random.Generator, b: np.random.Generator) -> bool:
    return a.bit_generator.state == b.bit_generator.state


def make_pool(seed: int, n: int) -> Pool[Program]:
    rng = np.random.default_rng(seed)
    pool: Pool[Program] = Pool(key=lambda p: p.text)
    while len(pool) < n:
        p = random_program(rng, GEN)
        if p.text not in pool:
            pool.add(p, len(pool), float(rng.random()))
    return pool


def python_breed_unique(rng, pool, n, select, tsize, var, max_tries, pf):
    """The definition: two selections, ``breed``, the size limit and uniqueness."""
    kids, parents, pending = [], [], set()
    for _ in range(n):
        for _ in range(max_tries):
            a, b = select(rng, pf, tsize), select(rng, pf, tsize)
            child = breed(rng, pool.genomes[a], pool.genomes[b], var, GEN)
            if len(child) > var.max_size or child.text in pool or child.text in pending:
                continue
            pending.add(child.text)
            kids.append(child)
            parents.append((pool.ids[a], pool.ids[b]))
            break
        else:
            raise TriesExhaustedError("exhausted")
    return kids, np.asarray(parents, dtype=np.int64).reshape(-1, 2)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["tournament", "random"]),
       st.sampled_from([1.0, 0.6]), st.sampled_from([0.9, 0.0]), st.sampled_from([200, 40, 12]))
def test_compiled_breeding_over_the_store_is_the_python_loop(seed, rule, rate, p_int, limit):
    var = VariationConfig(crossover_rate=rate, p_internal=p_int, max_size=limit)
    pool = make_pool(seed, 25)
    select = selection.SELECTION[rule]
    a, b = np.random.default_rng(seed), np.random.default_rng(seed)
    for step in range(6):
        pf = pool.fitness.copy()
        try:
            want = python_breed_unique(a, pool, 3, select, 7, var, 50, pf)
        except TriesExhaustedError:
            want = None
        try:
            got = breed_unique(b, pool, 3, select, 7, var, GEN, 50, pf)
        except TriesExhaustedError:
            got = None
        assert (want is None) == (got is None) and same_state(a, b)
        if want is None:
            return
        assert [k.text for k in got[0]] == [k.text for k in want[0]]
        assert np.array_equal(got[1], want[1])
        for k, kid in enumerate(got[0]):  # the pool changes: the store must follow it
            pool.replace((step * 3 + k) % len(pool), kid, 1000 + 3 * step + k, 0.5 + k / 10)


def test_store_follows_the_pool_and_grows_for_long_programs():
    pool = make_pool(3, 10)
    store = program_store(pool)
    rng = np.random.default_rng(1)
    big = None
    while big is None:
        p = random_program(rng, GeneratorConfig(max_depth=9, max_size=500))
        if len(p) > store.ops.shape[1]:
            big = p
    pool.replace(4, big, 99, 0.1)
    store = program_store(pool)
    assert isinstance(store, ProgramStore) and not pool.changed
    for s, g in enumerate(pool.genomes):
        m = int(store.lens[s])
        assert m == len(g)
        assert np.array_equal(store.ops[s, :m], g.op)
        assert np.array_equal(store.ars[s, :m], g.arity)
        assert np.array_equal(store.vals[s, :m].view(np.int64), g.value.view(np.int64))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 9), st.booleans())
def test_batch_replacement_is_one_draw_per_insertion(seed, size, update):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    f = rng.choice([0.0, 0.25, 0.5, 1.0], n) if rng.random() < 0.5 else rng.random(n)
    if rng.random() < 0.2:
        f[rng.integers(n)] = np.nan
    k = int(rng.integers(1, 12))
    fits = rng.random(k)
    take = rng.random(k) < 0.8
    for name, code in selection.REPLACEMENT.compiled():
        a, b = np.random.default_rng(seed + 1), np.random.default_rng(seed + 1)
        want, live = [], f.copy()
        for i in range(k):
            if not take[i]:
                want.append(-1)
                continue
            slot = selection.REPLACEMENT[name](a, live, size)
            want.append(slot)
            if update:
                live[slot] = fits[i]
        got = pk.replace_slots(b, f.copy(), size, code, fits, take, update)
        assert got.tolist() == want and same_state(a, b), name


def _gp_pair(cfg, seed):
    import coevo
    from coevo.critters.gp import SteadyStateGP

    course = coevo.course("bilateral-c2")
    cases = [(course.segments, (12.0, 2.0, 0.25))]
    a, b = SteadyStateGP(cfg, cases, seed), SteadyStateGP(cfg, cases, seed)
    a.step()
    b.step()
    return a, b


@settings(max_examples=6, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["always", "if_better"]),
       st.sampled_from(["inverse_tournament", "worst", "random"]),
       st.sampled_from(["tournament", "random"]), st.sampled_from([200, 30]),
       st.sampled_from([False, True]))
def test_compiled_births_are_the_steps(seed, insertion, replacement, select, limit, noisy):
    """``step_many`` (one compiled call for many births) gives the births, the pool and
    the generators' states that ``step`` gives one birth at a time."""
    from coevo.critters.gp import GPConfig
    from coevo.engine.noise import NoiseConfig

    cfg = GPConfig(pool_size=60, individuals=460, batch_size=1, insertion=insertion,
                   replacement=replacement, selection=select,
                   variation=VariationConfig(max_size=limit),
                   generator=GeneratorConfig(max_size=30),
                   noise=NoiseConfig(sensor=0.05, motor=0.01) if noisy else NoiseConfig())
    a, b = _gp_pair(cfg, seed)
    assert b._compiled_loop()
    ba, bb = [], []
    while not a.done:
        ba.append(a.step())
    while not b.done:
        bb.append(b.step_many(150))
    assert len(bb) == 3
    for f in ("ids", "parents", "case_score", "case_steps", "case_cause", "case_cells",
              "fitness", "inserted", "replaced"):
        x = np.concatenate([getattr(z, f) for z in ba])
        y = np.concatenate([getattr(z, f) for z in bb])
        assert x.dtype == y.dtype and np.array_equal(x, y), f
    assert sum(z.critter_steps for z in ba) == sum(z.critter_steps for z in bb)
    assert [p.text for z in ba for p in z.programs] == [p.text for z in bb for p in z.programs]
    assert a.pool.keys == b.pool.keys and a.pool.ids == b.pool.ids
    assert np.array_equal(a.pool.fitness, b.pool.fitness)
    assert all(np.array_equal(x, y) for x, y in zip(a.case_score, b.case_score, strict=True))
    assert same_state(a.rng_breed, b.rng_breed) and same_state(a.rng_replace, b.rng_replace)


def test_program_hash_and_sameness_follow_the_text():
    """Equal text exactly when the compiled loop's comparison says so (signed zeros,
    arities and constants' bits apart)."""
    from coevo.critters.compiled import _same, program_hash
    from coevo.lang.program import parse

    texts = ["(+ -0.0 0)", "(+ 0 0)", "(+ 0 -0.0)", "(+)", "(+ 1)", "(+ 1 2)", "(+ (+ 1) 2)",
             "(+ 1 (+ 2))", "(turn 0.1)", "(turn 0.10000000000000002)", "(abs 1)",
             "(- 1 2)", "(iflte 1 2 3 4)"]
    progs = [parse(t) for t in texts]
    rng = np.random.default_rng(0)
    progs += [random_program(rng, GEN) for _ in range(200)]
    # writable copies, as the compiled loops hold their pools' arrays (their signature)
    arrays = {id(p): (p.op.copy(), p.arity.copy(), p.value.view(np.int64).copy()) for p in progs}
    for p in progs:
        for q in progs:
            same = bool(_same(*arrays[id(p)], len(p), *arrays[id(q)], len(q)))
            assert same == (p.text == q.text), (p.text, q.text)
            if same:
                assert (program_hash(p.op, p.arity, p.value.view(np.int64), len(p))
                        == program_hash(q.op, q.arity, q.value.view(np.int64), len(q)))


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_printing_many_programs_is_printing_each(seed):
    from coevo.lang.program import print_python, print_texts

    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=tuple(rng.random(5) * 10.0 ** rng.integers(-5, 5, 5)),
                          max_depth=5, max_size=60)
    progs = [random_program(rng, cfg) for _ in range(int(rng.integers(1, 40)))]
    off = np.zeros(len(progs) + 1, np.int64)
    np.cumsum([len(p) for p in progs], out=off[1:])
    texts = print_texts(np.concatenate([p.op for p in progs]),
                        np.concatenate([p.arity for p in progs]),
                        np.concatenate([p.value for p in progs]), off)
    assert texts == [print_python(p.op, p.arity, p.value) for p in progs]


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_bytecode_of_many_programs_is_each_programs(seed):
    from coevo.lang.program import prepare_code

    rng = np.random.default_rng(seed)
    progs = [random_program(rng, GEN) for _ in range(int(rng.integers(1, 30)))]
    fresh = [Program(p.op, p.arity, p.value) for p in progs]
    for p in fresh[::3]:
        p.size  # noqa: B018 - some with their sizes already
    prepare_code(fresh)
    for p, q in zip(progs, fresh, strict=True):
        assert "run_code" in q.__dict__
        assert p.size.dtype == q.size.dtype and np.array_equal(p.size, q.size)
        for x, y in zip(p.run_code, q.run_code, strict=True):
            assert x.dtype == y.dtype and np.array_equal(x.view(np.uint8), y.view(np.uint8))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 9), st.integers(1, 30), st.integers(1, 6))
def test_uniform_rows_are_the_sampler_draws(seed, k, n_pool, rows):
    from coevo.coevolution.sampling import Sampler

    s = Sampler("uniform", 7)
    f = np.random.default_rng(seed).random(n_pool)
    a, b = np.random.default_rng(seed + 7), np.random.default_rng(seed + 7)
    want = [s.draw(a, f, 3, k) for _ in range(rows)]
    got = s.draw_rows(b, f, 3, k, rows)
    assert got == want and same_state(a, b)
    mixed = Sampler("uniform:0.5,hall_of_fame:0.5", 7)
    assert mixed.draw_rows(b, f, 3, k, rows) == [mixed.draw(a, f, 3, k) for _ in range(rows)]
    assert same_state(a, b)


def test_compiled_births_raise_where_step_raises():
    """A converged pool: ``step_many`` returns the births made before the one that found no
    new child, then raises as ``step`` does at that birth, with the same draws."""
    from coevo.critters.gp import GPConfig

    cfg = GPConfig(pool_size=8, individuals=5000, batch_size=1, max_breed_tries=3,
                   variation=VariationConfig(max_size=6),
                   generator=GeneratorConfig(max_size=6, min_depth=1, max_depth=2))
    a, b = _gp_pair(cfg, 4)
    made_a = 0
    try:
        while True:
            a.step()
            made_a += 1
    except TriesExhaustedError:
        pass
    made_b = 0
    try:
        while True:
            made_b += len(b.step_many(1000).ids)
    except TriesExhaustedError:
        pass
    assert 0 < made_a == made_b and a.born == b.born
    assert same_state(a.rng_breed, b.rng_breed) and same_state(a.rng_replace, b.rng_replace)


def test_large_size_limits_go_batch_by_batch():
    """A store beyond the compiled loop's bound (pool size times size limit) is not made:
    ``step_many`` is ``step`` then."""
    from coevo.critters.gp import _STORE_NODES, GPConfig

    cfg = GPConfig(pool_size=60, individuals=70, batch_size=1,
                   variation=VariationConfig(max_size=_STORE_NODES // 60 + 1),
                   generator=GeneratorConfig(max_size=30))
    a, b = _gp_pair(cfg, 3)
    assert not b._compiled_loop()
    assert len(b.step_many().ids) == 1
    a.step()
    assert a.pool.keys == b.pool.keys


def _batch_one_pair(seed):
    """Two runs of batches of one after their initial pool: one to step, one to run in the
    compiled loop."""
    from coevo.critters.gp import GPConfig

    return _gp_pair(GPConfig(pool_size=60, individuals=460, batch_size=1,
                             variation=VariationConfig(max_size=80),
                             generator=GeneratorConfig(max_size=30)), seed)


def test_the_pool_the_compiled_loop_leaves_unsettled_reads_the_same():
    """Between compiled calls the pool's new members are store rows only: the summary's
    reads (best, sizes, texts) and the checkpoint state printed by another printer are
    what the one-at-a-time run's pool gives, at every call, and reading them settles
    nothing (the run goes on to the same end)."""
    from coevo.lang.program import Printer

    a, b = _batch_one_pair(11)
    printer = Printer()
    while not b.done:
        b.step_many(100)
        while a.born < b.born:
            a.step()
        assert b._stale  # left as rows
        best = b.best_slot()
        assert best == a.pool.best() and b.member_id(best) == a.pool.ids[best]
        assert b.member_text(best) == a.pool.keys[best]
        assert b.member_sizes().tolist() == [len(g) for g in a.pool.genomes]
        assert b.snapshot().state(printer) == a.state()
        assert b._stale  # still: nothing above settled the pool
    assert b.pool.keys == a.pool.keys and not b._stale
    assert [g.text for g in b.pool.genomes] == a.pool.keys


def test_a_checkpoint_prints_no_child_the_births_table_printed():
    """The texts a run's births table printed for the compiled loop's children are the ones
    its checkpoints take (:class:`PrintedTexts`): each child printed once, and the state is
    the one-at-a-time run's; a child the table did not print is printed, once."""
    from coevo.lang.program import Printer

    a, b = _batch_one_pair(12)
    printed = []

    class Counting(Printer):
        def texts(self, op, arity, value, off):
            printed.append(len(off) - 1)
            return super().texts(op, arity, value, off)

    printer, dropped = Counting(), 0
    while not b.done:
        births = b.step_many(100)
        while a.born < b.born:
            a.step()
        texts = births.texts(printer)
        ins = np.flatnonzero(births.inserted)
        keep = ins[:-1]  # the last child inserted left out (it is in the pool): printed
        b.printed.add(births.ids[keep].tolist(), [texts[k] for k in keep.tolist()])
        printed.clear()
        stale = {b.member_id(s) for s in b._stale}
        missing = bool(ins.size) and int(births.ids[ins[-1]]) in stale
        assert b.snapshot().state(printer) == a.state()
        assert sum(printed) == int(missing)
        dropped += int(missing)
        printed.clear()
        assert b.snapshot().state(printer) == a.state()  # now every text is kept
        assert sum(printed) == 0
    assert dropped > 0
