"""The evaluator of a coevolution: newborns of one pool meet opponents drawn from the pools
of the other role, and every encounter is scored once for both sides.

A newborn meets ``k`` opponents (the run's ``encounters``) from *each* pool of the other
role, drawn by its own pool's sampling rule from that pool; with one pool per role (the
shipped runs) that is ``k`` opponents in all. Each meeting of a batch with one opposing
pool is one call of :meth:`~coevo.coevolution.encounters.Encounters.play` (host members
first: the role tuple), and its scores are credited to the opponents before the newborns
are told theirs. All draws come from the run's ``opponents`` stream, in pool order.
"""

from __future__ import annotations

import numpy as np

from coevo.coevolution.encounters import ROLES, Encounters
from coevo.coevolution.sampling import shared_sample
from coevo.driver.pool import EncounterPool
from coevo.pools.contract import Asked, Told


def distinct_opponents(opps: list[list[tuple[int, object]]]):
    """The distinct opponents ``(id, genome)`` of a batch's newborns, in first-met order, and
    ``(newborn, opponent index)`` for every encounter, newborn by newborn."""
    unique: list[tuple[int, object]] = []
    index: dict[int, int] = {}
    which: list[tuple[int, int]] = []
    for i, row in enumerate(opps):
        for ident, genome in row:
            if ident not in index:
                index[ident] = len(unique)
                unique.append((ident, genome))
            which.append((i, index[ident]))
    return unique, which


def distinct_slots(pool, picks: np.ndarray, r: int):
    """:func:`distinct_opponents` of opponents given as pool slots ``picks`` ``(n, k)`` (a
    slot is one id while the batch plays): the distinct ``(id, genome)`` in first-met order,
    the pairs ``(n * k, 2)`` (column ``r``: the newborn, the other: the opponent's index)
    and the opponents' ids, newborn by newborn."""
    n, k = picks.shape
    flat = picks.ravel().tolist()
    index: dict[int, int] = {}
    for s in flat:  # first met first
        if s not in index:
            index[s] = len(index)
    ids, genomes = pool.ids, pool.genomes
    distinct = [(ids[s], genomes[s]) for s in index]
    pairs = np.empty((n * k, 2), dtype=np.int64)
    pairs[:, r] = np.repeat(np.arange(n, dtype=np.int64), k)
    pairs[:, 1 - r] = [index[s] for s in flat]
    return distinct, pairs, [ids[s] for s in flat]


class EncounterEvaluator:
    """Scores newborns by encounters over role tuples ``(host, parasite)``.

    ``play`` is the run's :class:`Encounters` (the engine's batch entry point, the score,
    the virulence, the starts); ``rng`` the run's stream of opponent draws; ``k`` the
    opponents a newborn meets from each pool of the other role."""

    def __init__(self, play: Encounters, rng: np.random.Generator, k: int):
        self.play, self.rng, self.k = play, rng, k
        #: after :meth:`initial`: each describing pool's initial members' descriptors (the
        #: mean over every initial encounter of each), by pool name
        self.initial_descriptors: dict[str, np.ndarray] = {}

    @property
    def count(self) -> int:
        """Encounters played so far (the next encounter's number)."""
        return self.play.count

    @count.setter
    def count(self, n: int) -> None:
        self.play.count = n

    def forget(self) -> None:
        """Drop what is cached of the pools' members (after a checkpoint is loaded)."""
        self.play.forget()

    @staticmethod
    def opposing(pools: list[EncounterPool], me: EncounterPool) -> list[EncounterPool]:
        """The pools ``me`` meets: every pool of the other role, in pool order."""
        return [p for p in pools if p.role != me.role]

    def _play(self, log, members, pairs, initiator: str, host_pool: str,
              parasite_pool: str, describe: bool = False):
        scores, survived, rows, work = self.play.play(
            members, np.asarray(pairs, dtype=np.int64).reshape(-1, 2), log.epoch, initiator,
            parasite_pool, host_pool, describe=describe)
        log.encounters.extend(rows)
        log.critter_steps += work
        return scores, survived

    # -- epoch 0 -----------------------------------------------------------------------
    def initial(self, pools: list[EncounterPool], members: list[list], log) -> list[list]:
        """Each initial member of each pool meets ``k`` initial members of each pool of the
        other role (drawn in pool order, then member order); every encounter is recorded
        for both sides. Returns every pool's records, member by member."""
        k, opp = self.k, self.rng
        index = {p.name: i for i, p in enumerate(pools)}
        # matchups (host pool, parasite pool) in the order first drawn, with their pairs
        matchups: dict[tuple[int, int], list[list[int]]] = {}
        for a, me in enumerate(pools):
            r = ROLES.index(me.role)
            for other in self.opposing(pools, me):
                b = index[other.name]
                n_other = len(members[b])
                key = (a, b) if r == 0 else (b, a)
                pairs = matchups.setdefault(key, [])
                for m in range(len(members[a])):
                    for j in opp.choice(n_other, size=min(k, n_other), replace=False):
                        pair = [0, 0]
                        pair[r], pair[1 - r] = m, int(j)
                        pairs.append(pair)
        records: list[list[list]] = [[[] for _ in m] for m in members]
        sums: dict[int, np.ndarray] = {}
        counts: dict[int, np.ndarray] = {}
        for (h, p), pairs in matchups.items():
            describe = pools[h].describes
            scores, _ = self._play(log, [members[h], members[p]], pairs, "initial",
                                   pools[h].name, pools[p].name, describe)
            if describe:  # every encounter of each host member, summed in play order
                desc = self.play.descriptors
                if h not in sums:
                    sums[h] = np.zeros((len(members[h]), desc.shape[1]))
                    counts[h] = np.zeros(len(members[h]))
                for t, pair in enumerate(pairs):
                    sums[h][pair[0]] += desc[t]
                    counts[h][pair[0]] += 1
            for t, pair in enumerate(pairs):
                for r, (me, other) in enumerate(((h, p), (p, h))):
                    opponent = members[other][pair[1 - r]][0]
                    if pools[other].key_of != (1, 0):
                        opponent = int(pools[other].keys([opponent])[0])
                    records[me][pair[r]].append((opponent, float(scores[t, r])))
        self.initial_descriptors = {
            pools[h].name: sums[h] / np.maximum(counts[h], 1.0)[:, None] for h in sums}
        return records

    # -- a batch of newborns -----------------------------------------------------------
    def _opponents(self, me: EncounterPool, other: EncounterPool,
                   n: int) -> list[list[tuple[int, object]]]:
        """For ``n`` newborns of ``me``: ``k`` opponents ``(id, genome)`` from ``other``."""
        k = self.k
        if me.sampler.shared:  # one set for the batch, chosen from the recorded scores
            # an opponent defeated a member where its own recorded score was above one half
            defeated = [{o for o, v in rec if v > 0.5} for rec in other.records]
            alive = (set(me.slot_of) if me.key_of == (1, 0)
                     else set(me.keys(list(me.slot_of)).tolist()))
            picks = shared_sample(self.rng, defeated, alive, k)
            row = [(other.pool.ids[j], other.pool.genomes[j]) for j in picks]
            return [row] * n
        out = []
        rows = me.sampler.draw_rows(self.rng, other.pool.fitness, len(other.hof), k,
                                    1 if me.cfg.batch_opponents else n)
        ids, genomes = other.pool.ids, other.pool.genomes
        for picks in rows:
            out.append([(ids[i], genomes[i]) if where == "pool"
                        else (other.hof[i]["id"], other.hof_genomes[i]) for where, i in picks])
        return out * n if me.cfg.batch_opponents else out

    def _opponent_slots(self, me: EncounterPool, other: EncounterPool,
                        n: int) -> np.ndarray | None:
        """:meth:`_opponents` as an ``(n, k)`` array of ``other``'s slots, when the rule
        draws pool members alone (``uniform``: the same draws); None otherwise, having
        drawn nothing."""
        if me.sampler.shared:
            return None
        rows = 1 if me.cfg.batch_opponents else n
        picks = me.sampler.draw_slots(self.rng, other.pool.fitness, self.k, rows)
        if picks is not None and me.cfg.batch_opponents:
            picks = np.repeat(picks, n, axis=0)
        return picks

    def evaluate(self, pools: list[EncounterPool], me: EncounterPool, asked: Asked,
                 log) -> Told:
        """Play ``asked``'s newborns against opponents from each opposing pool, credit the
        opponents, and return what the newborns scored (``k`` columns per opposing pool,
        in pool order)."""
        n, k = len(asked), self.k
        r = ROLES.index(me.role)
        newborns = list(zip(asked.ids, asked.genomes, strict=True))
        met = me.keys(np.repeat(np.asarray(asked.ids, dtype=np.int64), k))
        opponents, scores, survived, described = [], [], [], []
        for other in self.opposing(pools, me):
            picks = self._opponent_slots(me, other, n)
            if picks is None:
                opps = self._opponents(me, other, n)
                distinct, which = distinct_opponents(opps)
                pairs = np.empty((len(which), 2), dtype=np.int64)
                if which:
                    w = np.asarray(which, dtype=np.int64)
                    pairs[:, r], pairs[:, 1 - r] = w[:, 0], w[:, 1]
                opp_ids = [oid for row in opps for oid, _ in row]  # newborn by newborn
            else:  # the same opponents, pairs and order, from the slots drawn
                distinct, pairs, opp_ids = distinct_slots(other.pool, picks, r)
            members: list = [None, None]
            members[r], members[1 - r] = newborns, distinct
            host, parasite = (me, other) if r == 0 else (other, me)
            s, lived = self._play(log, members, pairs, me.name, host.name, parasite.name,
                                  me.describes)
            if me.describes:  # newborn by newborn, k each (the pairs' order)
                described.append(self.play.descriptors.reshape(n, k, -1))
            # the opponents are credited before any insertion: inserting reads and changes
            # only the newborns' pool's fitness, so the order between the two does not matter
            other.credit(opp_ids, met, s[:, 1 - r])
            opponents.append(other.keys(np.asarray(opp_ids, dtype=np.int64)).reshape(n, k))
            scores.append(np.ascontiguousarray(s[:, r]).reshape(n, k))
            survived.append(np.asarray(lived).reshape(n, k))
        # a describing pool's newborn: the mean descriptor over all its encounters
        detail = np.concatenate(described, axis=1).mean(axis=1) if described else None
        if len(scores) == 1:
            return Told(opponents[0], scores[0], survived[0], detail)
        return Told(np.concatenate(opponents, axis=1),
                    np.ascontiguousarray(np.concatenate(scores, axis=1)),
                    np.concatenate(survived, axis=1), detail)
