"""Synthesis along a ladder of grids: every start of m ticks decided scaled by k onto k·m ticks, k = 1..K.

A grid restricts both sides: the algorithm may only target ticks, the adversary
may only stop robots on ticks.  So a verdict on k·m ticks says exactly this:
SOLVABLE, some table beats every adversary whose stops are multiples of
1/(k·m) of a turn, hence also every coarser adversary whose grid divides k·m
(its runs are among the fine grid's); UNSOLVABLE, no algorithm whose targets
lie on the k·m grid beats them all.  A finer grid strengthens both sides, so a
verdict may change either way, and only the sequence of verdicts as the grid gets
finer tells a property of the start from an artefact of one grid.

Rungs form a lattice, not a line: k·m refines j·m only when j divides k (48
ticks does not refine 32: a half tick of 16 is a tick of 32, not of 48).  The
rungs are named by their factors k; ``chains(K)`` lists the maximal chains of
divisibility from 1 (K = 4: 1 -> 2 -> 4 and 1 -> 3).

The sorting rule, written once (``sort_start``).  A start is judged along its
*sorting chain* (``sorting_chain``): the longest maximal chain holding a rung on
which every vertex of every invariant optimal polygon of the start is a tick
(``needed_factor``: 2 when one lies on half ticks; ties go to the chain of
smaller factors; when no chain within K holds such a rung, the longest chain).
Then, with S = SOLVABLE and U = UNSOLVABLE:

- ``Group.SOLVABLE``: the chain's verdicts are S from some rung on to its end
  (``since``: the first such rung): evidence that the start is solvable on the
  real circle;
- ``Group.UNSOLVABLE``: U on every rung of the ladder, on the chain or not:
  evidence that it is not;
- ``Group.ARTEFACT``: anything else (the verdict is a property of a grid);
- ``Group.UNDECIDED``: a rung is UNKNOWN (its budget ran out) and the group
  depends on what that rung would say: an UNKNOWN is never guessed, it is
  replaced by S and by U in turn, and the start gets a group only when every
  replacement gives the same one (``since`` is then the latest).

Speed.  The rungs are decided coarse first.  Every clause a rung learned is a
run of every finer rung it divides (``transfer``), and a start's table on a
coarser rung dividing this one is a table of candidate moves there too; with
``share``, each rung starts from the clauses of the coarser rungs dividing it and
tries that table first (``synthesize``'s ``hint``).  Either changes the speed,
never the verdict; measured on 4 @ 16 (docs/synthesis.md) both cost iterations
(the solver is pushed away from the defaults it learns best from), so ``share``
is off by default.
"""

from __future__ import annotations

import enum
import itertools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from model.classes import classify
from model.geometry import Ring
from model.verdicts import Solvability
from synthesis.cegar import Budget, Result
from synthesis.moves import Choice, Key
from synthesis.plan import Scope, decide_rung
from synthesis.transfer import refined


class Group(enum.StrEnum):
    """How a start's verdicts along the ladder sort it (module docstring)."""

    SOLVABLE = "stable SOLVABLE"
    UNSOLVABLE = "stable UNSOLVABLE"
    ARTEFACT = "grid artefact"
    UNDECIDED = "undecided"


def chains(K: int) -> tuple[tuple[int, ...], ...]:
    """The maximal chains of divisibility of the factors 1..K that start at 1, each coarse first, sorted."""
    if K < 1:
        raise ValueError(f"a ladder has at least one rung, got {K}")

    def covers(f: int) -> list[int]:  # the multiples of f up to K with no factor strictly between
        ms = [g for g in range(2 * f, K + 1, f)]
        return [g for g in ms if not any(g % h == 0 for h in ms if h < g)]

    out = []

    def walk(path):
        nxt = covers(path[-1])
        if not nxt:
            out.append(tuple(path))
        for g in nxt:
            walk(path + [g])

    walk([1])
    return tuple(sorted(out))


def needed_factor(polygons) -> int:
    """The least k such that every vertex of these polygons (positions on m ticks, ints or Fractions) is a
    tick of k·m; 1 without polygons."""
    return math.lcm(1, *(getattr(v, "denominator", 1) for p in polygons for v in p))


def sorting_chain(K: int, need: int) -> tuple[int, ...]:
    """The chain a start is judged along (module docstring)."""
    cs = chains(K)
    holding = [c for c in cs if any(f % need == 0 for f in c)] or list(cs)
    return min(holding, key=lambda c: (-len(c), c))


@dataclass(frozen=True)
class Sorted:
    group: Group
    since: int | None  # Group.SOLVABLE: the factor of the first rung from which the chain is SOLVABLE


def _sort_decided(verdicts: Mapping[int, Solvability], chain: Sequence[int]) -> Sorted:
    if all(v == Solvability.UNSOLVABLE for v in verdicts.values()):
        return Sorted(Group.UNSOLVABLE, None)
    since = None
    for f in reversed(chain):
        if verdicts[f] != Solvability.SOLVABLE:
            break
        since = f
    return Sorted(Group.ARTEFACT, None) if since is None else Sorted(Group.SOLVABLE, since)


def sort_start(verdicts: Mapping[int, Solvability], chain: Sequence[int]) -> Sorted:
    """The group of a start from its verdict on every rung (by factor) and its sorting chain (module
    docstring: an UNKNOWN rung is replaced by each verdict in turn, never guessed)."""
    open_ = [f for f, v in verdicts.items() if v == Solvability.UNKNOWN]
    outcomes = [_sort_decided({**verdicts, **dict(zip(open_, vs))}, chain)
                for vs in itertools.product((Solvability.SOLVABLE, Solvability.UNSOLVABLE), repeat=len(open_))]
    groups = {o.group for o in outcomes}
    if len(groups) > 1:
        return Sorted(Group.UNDECIDED, None)
    group = groups.pop()
    return Sorted(group, max(o.since for o in outcomes) if group == Group.SOLVABLE else None)


@dataclass(frozen=True)
class Rung:
    factor: int
    ticks: int
    results: tuple[Result, ...]  # joint class problems (factor 1) and single starts, in the order decided
    seconds: float
    shared: int = 0  # clauses it was given by the coarser rungs dividing it


@dataclass(frozen=True)
class StartLadder:
    """One start of the m-tick grid on every rung: ``verdicts[k-1]`` is its verdict scaled by k on k·m ticks."""

    start: tuple[int, ...]
    cls: str
    need: int  # needed_factor of its invariant optimal polygons
    verdicts: tuple[Solvability, ...]
    chain: tuple[int, ...]
    group: Group
    since: int | None

    @property
    def differs(self) -> bool:
        return len(set(self.verdicts)) > 1

    @property
    def grids(self) -> tuple[tuple[int, Solvability], ...]:
        """(factor of the ticks, verdict) on every rung, coarse first (as ``plan.StartVerdict``)."""
        return tuple(enumerate(self.verdicts, 1))


@dataclass(frozen=True)
class LadderDecision:
    scope: Scope
    K: int
    rungs: tuple[Rung, ...]
    starts: tuple[StartLadder, ...]

    @property
    def chains(self) -> tuple[tuple[int, ...], ...]:
        return chains(self.K)

    @property
    def results(self) -> tuple[Result, ...]:
        return tuple(r for rung in self.rungs for r in rung.results)


def scaled_choices(choices, q: int) -> dict[Key, Choice]:
    """A table's choices on m ticks as the same moves on q·m ticks (scaling keeps a key the smaller of a view
    and its mirror, and keeps every move a candidate: D* scales by q and is 1-Lipschitz per robot)."""
    return {tuple(q * x for x in key): (None if c is None else (q * c[0], c[1])) for key, c in choices}


def _prior(own: dict[int, tuple], k: int, n: int) -> tuple:
    """The clauses of every rung j that divides k, refined onto rung k (``transfer.refined``)."""
    out = []
    for j in sorted(own):
        if k % j == 0:
            out.extend(refined(own[j], k // j, n))
    return tuple(out)


def decide_ladder(scope: Scope, K: int, budget: Budget, progress=None, clock=time.monotonic,
                  classified=None, share: bool = False) -> LadderDecision:
    """Every start of ``scope`` on the rungs 1..K (``plan.decide_rung`` on each, coarse first); with
    ``share``, a rung starts from the clauses of every coarser rung dividing it (refined), and a start's
    table on the finest coarser rung dividing this one that solved it is tried first.
    ``progress(text)`` hears what is decided, ``classified(done, total)`` how far the classification is."""
    m = scope.ticks
    info = {}
    for i, s in enumerate(scope.starts):
        c = classify(Ring(m, s))
        info[s] = (c.subclass, needed_factor(c.invariant_optimal_polygons))
        if classified is not None:
            classified(i + 1, len(scope.starts))
    by_class: dict[str, list[tuple[int, ...]]] = {}
    for s in scope.starts:
        by_class.setdefault(info[s][0], []).append(s)
    by_class = dict(sorted(by_class.items()))
    verdict: dict[int, dict[tuple[int, ...], Solvability]] = {}
    solved_by: dict[int, dict[tuple[int, ...], Result]] = {}
    rungs = []
    own: dict[int, tuple] = {}  # the clauses each rung learned itself
    for k in range(1, K + 1):

        def hint(fine, k=k):
            s = tuple(x // k for x in fine)
            for j in sorted((j for j in range(1, k) if k % j == 0), reverse=True):
                r = solved_by[j].get(s)
                if r is not None:
                    return scaled_choices(r.choices, k // j)
            return None

        t0 = clock()
        prior = _prior(own, k, scope.n) if share else ()
        got, results = decide_rung(scope, k, by_class, budget, progress, clock, hint if share and k > 1 else None,
                                   prior)
        own[k] = results[-1].learned[len(prior):] if results else ()
        rungs.append(Rung(k, k * m, tuple(results), clock() - t0, len(prior)))
        verdict[k] = {s: got[tuple(k * x for x in s)] for s in scope.starts}
        solved_by[k] = {}
        for r in results:
            if r.verdict == Solvability.SOLVABLE:
                for fine in r.problem.starts:
                    solved_by[k][tuple(x // k for x in fine)] = r
    out = []
    for s in scope.starts:
        cls, need = info[s]
        vs = tuple(verdict[k][s] for k in range(1, K + 1))
        chain = sorting_chain(K, need)
        srt = sort_start({k: vs[k - 1] for k in range(1, K + 1)}, chain)
        out.append(StartLadder(s, cls, need, vs, chain, srt.group, srt.since))
    return LadderDecision(scope, K, tuple(rungs), tuple(out))
