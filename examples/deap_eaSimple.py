"""Evolve critters with DEAP's eaSimple, scored by coevo's engine.

    pip install -e '.[deap]'
    python examples/deap_eaSimple.py [--generations 40] [--population 500] [--course bilateral]

A generational GP (DEAP's ``eaSimple``: tournament selection, one-point crossover, uniform
mutation) over coevo's critter language, each individual scored as ``coevo evaluate``
scores a program: the mean trial score over every start of the course (or suite). The best
program is printed as Lisp text, which ``coevo evaluate``, ``coevo replay`` and
``coevo animate`` read. DEAP draws from Python's ``random``: ``--seed`` seeds it.
"""

from __future__ import annotations

import argparse
import operator
import random
import time

from deap import algorithms, base, creator, gp, tools

from coevo.interop.deap import Evaluator, from_tree, primitive_set


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=40)
    ap.add_argument("--population", type=int, default=500)
    ap.add_argument("--course", default="bilateral",
                    help="a course name or file, or a suite name (heldout)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    creator.create("FitnessMax", base.Fitness, weights=(1.0,))
    creator.create("Individual", gp.PrimitiveTree, fitness=creator.FitnessMax)
    pset = primitive_set()  # the paper's functions and terminals, + - * with two arguments
    evaluate = Evaluator(args.course)

    tb = base.Toolbox()
    tb.register("expr", gp.genHalfAndHalf, pset=pset, min_=2, max_=6)
    tb.register("individual", tools.initIterate, creator.Individual, tb.expr)
    tb.register("population", tools.initRepeat, list, tb.individual)
    tb.register("evaluate", evaluate)
    tb.register("map", evaluate.map)  # a generation in one compiled call
    tb.register("select", tools.selTournament, tournsize=7)
    tb.register("mate", gp.cxOnePoint)
    tb.register("expr_mut", gp.genFull, min_=0, max_=2)
    tb.register("mutate", gp.mutUniform, expr=tb.expr_mut, pset=pset)
    for op in ("mate", "mutate"):  # keep trees within the size coevo's own GP allows
        tb.decorate(op, gp.staticLimit(key=operator.attrgetter("height"), max_value=12))
        tb.decorate(op, gp.staticLimit(key=len, max_value=200))

    random.seed(args.seed)
    pop = tb.population(n=args.population)
    hof = tools.HallOfFame(1)
    stats = tools.Statistics(lambda ind: ind.fitness.values[0])
    for name, fn in (("mean", lambda v: sum(v) / len(v)), ("max", max)):
        stats.register(name, fn)
    t0 = time.perf_counter()
    algorithms.eaSimple(pop, tb, cxpb=0.8, mutpb=0.1, ngen=args.generations, stats=stats,
                        halloffame=hof, verbose=True)
    best = hof[0]
    print(f"\n{args.generations} generations of {args.population} in "
          f"{time.perf_counter() - t0:.1f} s")
    print(f"best score {best.fitness.values[0]:.4f} on {args.course}:")
    print(from_tree(best).text)


if __name__ == "__main__":
    main()
