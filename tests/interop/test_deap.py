"""DEAP interop: programs round-trip through DEAP trees unchanged, and a DEAP algorithm
evolving critters with our evaluation gives each individual the score ``coevo evaluate``
gives it."""

from __future__ import annotations

import copy
import random

import numpy as np
import pytest

pytest.importorskip("deap")  # an optional extra; the test and dev extras install it

from deap import algorithms, base, creator, gp, tools  # noqa: E402

from coevo.analysis.suite import evaluate, suite_courses  # noqa: E402
from coevo.cli import main  # noqa: E402
from coevo.interop.deap import Evaluator, from_tree, primitive_set, to_tree  # noqa: E402
from coevo.lang.generate import GeneratorConfig, ramped_programs  # noqa: E402
from coevo.lang.program import Program, ProgramError, parse  # noqa: E402
from coevo.lang.variation import VariationConfig, breed  # noqa: E402


def _same(a: Program, b: Program) -> bool:
    return (a.text == b.text and np.array_equal(a.op, b.op)
            and np.array_equal(a.arity, b.arity)
            and a.value.tobytes() == b.value.tobytes())  # bit for bit: -0.0 is not 0.0


def _programs(n: int) -> list[Program]:
    """``n`` programs: ramped half-and-half with + - * at 1, 2 and 3 arguments, on the
    paper's terminals and on random constants, and children of crossover and mutation."""
    rng = np.random.default_rng(np.random.SeedSequence(27))
    out: list[Program] = []
    configs = [GeneratorConfig(), GeneratorConfig(variadic_arity=1),
               GeneratorConfig(variadic_arity=3, max_depth=4),
               GeneratorConfig(terminals=(-0.0, 1e-300, -2.5, 0.3, 7.0))]
    for cfg in configs:
        out += ramped_programs(rng, n // 8, cfg)
    var = VariationConfig(mutation_rate=1.0)
    while len(out) < n:
        a, b = rng.integers(len(out), size=2)
        child = breed(rng, out[a], out[b], var, configs[int(rng.integers(len(configs)))])
        if len(child) <= var.max_size:
            out.append(child)
    return out[:n]


def test_1000_random_programs_round_trip_unchanged():
    pset = primitive_set()
    progs = _programs(1000)
    assert len({p.text for p in progs}) > 900
    arities = {int(a) for p in progs for o, a in zip(p.op, p.arity, strict=True) if o in (1, 2, 3)}
    assert {1, 2, 3} <= arities
    for p in progs:
        tree = to_tree(p, pset)
        assert len(tree) == len(p)
        assert _same(from_tree(tree), p), p.text
        assert _same(from_tree(copy.deepcopy(tree)), p)  # as DEAP copies individuals


def test_odd_programs_round_trip_and_foreign_nodes_are_refused():
    for text in ("0", "-0.0", "(+)", "(*)", "(- 2)", "(+ 1 2 3 4 5 6)",
                 "(iflte 1 2 (turn 0.5) (look-for-obstacle 1e-300))"):
        p = parse(text)
        assert _same(from_tree(to_tree(p)), p), text
    pset = primitive_set()
    t = to_tree("(turn (+ 0.1 0.5))", pset)
    assert str(t) == "turn(add2(0.1, 0.5))"
    assert t[1] in pset.primitives[object] and t[2] in pset.terminals[object]
    alien = gp.PrimitiveTree([gp.Primitive("sin", [object], object), t[2]])
    with pytest.raises(ProgramError, match="'sin'"):
        from_tree(alien)
    with pytest.raises(ProgramError, match="numeric constant"):
        from_tree([gp.Terminal("x", True, object)])
    with pytest.raises(TypeError, match="Evaluator"):
        gp.compile(t, pset)


def _scores_by_cli(text: str, capsys) -> float:
    assert main(["evaluate", text, "--aggregate", "mean"]) == 0
    row = next(r for r in capsys.readouterr().out.splitlines() if "(suite)" in r)
    return float(row.split("|")[3])


def test_ea_simple_gives_each_individual_the_score_coevo_evaluate_gives(capsys):
    if not hasattr(creator, "CoevoFitness"):
        creator.create("CoevoFitness", base.Fitness, weights=(1.0,))
        creator.create("CoevoIndividual", gp.PrimitiveTree, fitness=creator.CoevoFitness)
    pset = primitive_set()
    ev = Evaluator("heldout")
    tb = base.Toolbox()
    tb.register("expr", gp.genHalfAndHalf, pset=pset, min_=1, max_=4)
    tb.register("individual", tools.initIterate, creator.CoevoIndividual, tb.expr)
    tb.register("population", tools.initRepeat, list, tb.individual)
    tb.register("evaluate", ev)
    tb.register("map", ev.map)
    tb.register("select", tools.selTournament, tournsize=3)
    tb.register("mate", gp.cxOnePoint)
    tb.register("expr_mut", gp.genFull, min_=0, max_=2)
    tb.register("mutate", gp.mutUniform, expr=tb.expr_mut, pset=pset)
    random.seed(27)
    pop = tb.population(n=16)
    hof = tools.HallOfFame(3)
    pop, log = algorithms.eaSimple(pop, tb, cxpb=0.7, mutpb=0.3, ngen=2, halloffame=hof,
                                   verbose=False)
    assert [r["gen"] for r in log] == [0, 1, 2]
    everyone = [*pop, *hof]
    texts = [from_tree(ind).text for ind in everyone]
    truth = evaluate({t: t for t in texts},
                     suite_courses("heldout"), aggregates=("mean",)).summary
    truth = truth[truth["course"] == "(suite)"].set_index("program")["mean"]
    for ind, text in zip(everyone, texts, strict=True):
        assert ind.fitness.valid
        assert ind.fitness.values[0] == truth[text], text  # exactly
    for ind, text in list(zip(everyone, texts, strict=True))[:8]:  # as printed, 3 decimals
        assert round(ind.fitness.values[0], 3) == _scores_by_cli(text, capsys), text
    # one at a time (not batched) is the same score
    assert ev(pop[0]) == pop[0].fitness.values
