"""The documented maxima of every size a configuration or a caller can set.

Each is checked before any work (a configuration is refused when it is loaded, an engine
call before anything is allocated), so a typo such as ``critters.pool_size=1000000000000``
ends in one line naming the key and its maximum, not a hang. They are generous: each is
100 or more times what the shipped experiments use. Past them, a run's memory estimate is
also checked against the machine's available memory (:mod:`coevo.runs.memory`).

This module imports nothing from the package, so every layer may read it.
"""

from __future__ import annotations

#: name -> (maximum, what it bounds). The README's "Bounds" table is this one.
LIMITS: dict[str, tuple[int, str]] = {
    "pool_size": (100_000, "individuals in one pool (the paper: 1000)"),
    "batch_size": (10_000, "offspring bred and evaluated together"),
    "individuals": (10_000_000, "individuals evaluated in a single-pool run (the paper: 40000)"),
    "epochs": (10_000, "epochs of a coevolution run (shipped: 100)"),
    "encounters": (1_000, "opponents each newborn meets (shipped: 5)"),
    "step_limit": (100_000, "steps of one trial (the paper: 300)"),
    "segments": (10_000, "segments of a course or a layout, walls included (shipped: 4-40)"),
    "starts": (1_000, "start poses of a course or of the layouts (fitness cases)"),
    "cases": (1_000, "fitness cases of a single-pool experiment (the paper: 1 or 3)"),
    "tournament_size": (10_000, "tournament, replacement and sampling sizes"),
    "program_size": (100_000, "nodes of a program (generator and variation max_size)"),
    "tree_nodes": (1_000_000, "nodes the generator's deepest full tree may reach "
                              "(bounds max_depth for the arities in use)"),
    "tries": (1_000_000, "draws allowed to breed or generate one valid offspring"),
    "seed": (2**63 - 1, "the seed (TOML integers are 64-bit); seeds are >= 0"),
}

MAX_POOL_SIZE = LIMITS["pool_size"][0]
MAX_BATCH_SIZE = LIMITS["batch_size"][0]
MAX_INDIVIDUALS = LIMITS["individuals"][0]
MAX_EPOCHS = LIMITS["epochs"][0]
MAX_ENCOUNTERS = LIMITS["encounters"][0]
MAX_STEP_LIMIT = LIMITS["step_limit"][0]
MAX_SEGMENTS = LIMITS["segments"][0]
MAX_STARTS = LIMITS["starts"][0]
MAX_CASES = LIMITS["cases"][0]
MAX_TOURNAMENT = LIMITS["tournament_size"][0]
MAX_PROGRAM_SIZE = LIMITS["program_size"][0]
MAX_TREE_NODES = LIMITS["tree_nodes"][0]
MAX_TRIES = LIMITS["tries"][0]
MAX_SEED = LIMITS["seed"][0]


def check_max(name: str, value, maximum: int, low: int | None = None) -> None:
    """Raise ValueError naming ``name`` when ``value`` is above ``maximum`` (or below
    ``low``)."""
    if low is not None and value < low:
        raise ValueError(f"{name} must be at least {low}, got {value}")
    if value > maximum:
        raise ValueError(f"{name} is {value}, above its maximum {maximum:_} "
                         "(see the README's Bounds)")


def markdown() -> str:
    """The bounds as a Markdown table (the README's)."""
    rows = ["| bound | maximum | what it bounds |", "|---|---|---|"]
    rows += [f"| `{k}` | {v:_} | {what} |" for k, (v, what) in LIMITS.items()]
    return "\n".join(rows)


class TriesExhaustedError(RuntimeError):
    """A bounded search (generating or breeding a valid, unique genome) ran out of tries:
    the configuration leaves too few valid or unique genomes for the pool it asks for. The
    command line reports it in one line; the message says which bound to change."""
