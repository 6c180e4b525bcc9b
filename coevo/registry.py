"""Registries of named components: a configuration names them in one word.

:class:`Registry` holds any components (run kinds, species); :class:`RuleRegistry` holds
:class:`Rule` objects (selection, replacement, aggregation, sampling, scores), each carrying
its Python definition and, optionally, the code of its compiled twin, so that adding a rule
is one registration and nothing else: no side table of codes, no list of names.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T", bound=Callable)


class Registry(Generic[T]):
    """A name -> component table with a decorator to add to it and clear lookup errors."""

    def __init__(self, kind: str):
        self.kind = kind
        self._items: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        def add(fn: T) -> T:
            if name in self._items:
                raise ValueError(f"{self.kind} {name!r} is already registered")
            self._items[name] = fn
            return fn
        return add

    def __getitem__(self, name: str) -> T:
        try:
            return self._items[name]
        except KeyError:
            raise KeyError(f"unknown {self.kind} {name!r}; known: "
                           f"{', '.join(sorted(self._items))}") from None

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def names(self) -> list[str]:
        return sorted(self._items)


@dataclass(frozen=True, eq=False)
class Rule:
    """A named rule: its Python definition, which is what the rule *is*, and what the
    compiled paths need to run it without Python.

    ``code`` selects the rule's branch in the shared compiled kernel of its registry (a
    selection rule in ``pools.kernels.select``, a score in ``engine.scores._score_pairs``);
    None means the rule has no compiled twin, and every loop then runs its Python definition,
    giving the same results more slowly (a test holds every registry to that). ``fast`` is a
    quicker Python path with the definition's bits, and ``one_case_is_identity`` says that
    the rule of one number is that number (an aggregate: mean, min, max, median); both are
    used only where given.
    """

    name: str
    fn: Callable
    code: int | None = None
    fast: Callable | None = None
    one_case_is_identity: bool = False

    def __call__(self, *args, **kwargs):
        return self.fn(*args, **kwargs)

    def python_only(self, name: str | None = None) -> Rule:
        """The same definition without a compiled twin or fast path (for the checker)."""
        return Rule(name or self.name, self.fn)


#: every registry of rules, for the checker that holds compiled twins to their definitions
RULE_REGISTRIES: list[RuleRegistry] = []


class RuleRegistry(Registry[Rule]):
    """A registry whose entries are :class:`Rule` objects: registering a function wraps it,
    with its compiled code and traits, and returns the rule."""

    def __init__(self, kind: str):
        super().__init__(kind)
        RULE_REGISTRIES.append(self)

    def register(self, name: str, *, code: int | None = None, fast: Callable | None = None,
                 one_case_is_identity: bool = False) -> Callable[[Callable], Rule]:
        add = super().register(name)

        def wrap(fn: Callable) -> Rule:
            return add(Rule(name, fn, code, fast, one_case_is_identity))
        return wrap

    def add(self, rule: Rule) -> Rule:
        """Register a ready rule under its own name."""
        return super().register(rule.name)(rule)

    def compiled(self) -> list[tuple[str, int]]:
        """``(name, code)`` of the rules that have a compiled twin, by name."""
        return [(n, self._items[n].code) for n in self.names()
                if self._items[n].code is not None]

    def remove(self, name: str) -> None:
        """Drop an entry (for tests that register a rule for a while)."""
        del self._items[name]
