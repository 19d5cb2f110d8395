"""What an explored verdict covers on the real circle, in words defined once.

The explorer runs on a grid of m ticks: robots stop, and are seen by a Look, only at multiples
of 1/m of a turn, and are stopped at least δ ticks along a move.  What that says about robots on
the real circle depends on the algorithm and the verdict:

* an algorithm that is a function of real positions (``Algorithm.grid_independent``: the paper's
  and the bug-* variants) decides on the grid exactly as on the real circle, so a grid execution
  that violates a property is an execution of the real circle, legal for every δ up to the
  grid's δ (REFUTED); and a property that holds on every execution of a grid holds on exactly
  those real executions whose stops (and the positions its Looks see) lie on that grid (HOLDS).
  The refinement ladder (``scheduler_explorer.sweeps.ladder``) explores the same starts on k·m ticks,
  k = 1..K; its HOLDS covers the union of those grids' executions, which contains the executions
  of the K·m grid but is not the executions of one grid (48 ticks does not refine 32);
* a decision table, or any algorithm whose decisions depend on the grid (``repaired``), is not one
  algorithm of the real circle: whatever it is found to do holds for this grid only.  So is a user's
  algorithm (``model.algorithms.protocol``) that does not claim ``grid_independent``: its texts say
  "this grid only (NAME does not declare grid_independent = True)".

A refutation is re-checked in continuous semantics by the simulator when that check runs
(``Scope.rechecked_real``); until then the text does not say it was.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from model.verdicts import Verdict

GRID_ONLY = "this grid only"
SEES = "its Looks see robots only at such points"
RECHECKED = "re-checked by the simulator"
NOT_REPRODUCED = "the continuous simulator did not reproduce"
UNDECIDED = "undecided on the real circle"


def _turn(q: Fraction) -> str:
    return str(q) if q.denominator != 1 else str(q.numerator)


@dataclass(frozen=True)
class Scope:
    """The facts a real-circle scope depends on: the algorithm's kind, the grid, the ladder, δ."""

    algorithm: str
    grid_independent: bool
    ticks: int  # m, the grid of the starts (the ladder's first rung)
    ladder: int = 1  # K: the rungs are k·m ticks, k = 1..K
    delta: int = 1  # δ in ticks of each rung (every rung keeps the same number of ticks)
    rigid: bool = False
    table: bool = False  # a decision table (``table:FILE``): made for one grid
    # Hook for the continuous simulator: None while no simulator re-executed the refuting trace,
    # True when it reproduced the violation there, False when it did not.
    rechecked_real: bool | None = None
    # Why it holds for the grid only, when the algorithm is not grid-independent (``Algorithm.grid_bound``:
    # a plug-in that does not claim grid independence says so); None: the words below.
    grid_bound: str | None = None

    @property
    def rungs(self) -> tuple[int, ...]:
        return tuple(k * self.ticks for k in range(1, self.ladder + 1))

    def grids(self) -> str:
        r = self.rungs
        return f"{r[0]} ticks" if len(r) == 1 else f"{', '.join(map(str, r[:-1]))} and {r[-1]} ticks"

    def grid_only(self) -> str:
        """The scope of everything a grid-dependent algorithm is found to do."""
        why = self.grid_bound or ("a decision table belongs to the grid it was made on" if self.table else
                                  f"{self.algorithm} is not a function of real positions")
        where = "" if self.ladder == 1 else f", on each of {self.grids()} alone"
        return f"{GRID_ONLY}{where} ({why})"


def scope_of(algorithm, ticks: int, ladder: int = 1, delta: int = 1, rigid: bool = False,
             rechecked_real: bool | None = None) -> Scope:
    """The ``Scope`` of an ``model.algorithms.registry.Algorithm`` explored on ``ticks`` (and its ladder)."""
    return Scope(algorithm.name, algorithm.grid_independent, ticks, ladder, delta, rigid,
                 algorithm.table is not None, rechecked_real, getattr(algorithm, "grid_bound", None))


def holds_text(s: Scope) -> str:
    """What a HOLDS covers: every execution whose stops lie on one of the explored grids."""
    if not s.grid_independent:
        return s.grid_only()
    m, big = s.ticks, s.ladder * s.ticks
    move = "" if s.delta == 1 or s.rigid else f", each stop at least {s.delta} ticks of its grid along the move"
    rigid = " (rigid moves)" if s.rigid else ""
    if s.ladder == 1:
        return f"every execution{rigid} whose stops are multiples of 1/{m}{move} ({SEES})"
    return (f"every execution{rigid} whose stops are multiples of 1/(k·{m}) for one k = 1..{s.ladder}, that is on the "
            f"grid of {s.grids().replace(' and ', ' or ')}{move} ({SEES}); so every execution whose stops are "
            f"multiples of 1/{big}")


def refuted_text(s: Scope, witness_ticks: int | None = None) -> str:
    """What a REFUTED shows: the witness, found on ``witness_ticks`` (default the first rung)."""
    w = witness_ticks or s.ticks
    if not s.grid_independent:
        return s.grid_only()
    if s.rechecked_real is False:
        return f"an execution on {w} ticks that {NOT_REPRODUCED}: {GRID_ONLY}"
    moves = "rigid moves" if s.rigid else f"any δ ≤ {_turn(Fraction(s.delta, w))}"
    checked = f", {RECHECKED}" if s.rechecked_real else ""
    return f"an execution of the real circle (stops at multiples of 1/{w}, {moves}){checked}"


def unknown_text(s: Scope, reasons: Sequence[str] = ()) -> str:
    """What an UNKNOWN says: nothing about the real circle, and why."""
    why = "; ".join(reasons) or "not decided"
    return f"{s.grid_only()}: undecided ({why})" if not s.grid_independent else f"{UNDECIDED} ({why})"


def verdict_text(verdict: Verdict, s: Scope, *, witness_ticks: int | None = None, reasons: Sequence[str] = ()) -> str:
    """The real-circle scope of one verdict (``holds_text``, ``refuted_text``, ``unknown_text``)."""
    if verdict is Verdict.HOLDS:
        return holds_text(s)
    if verdict is Verdict.REFUTED:
        return refuted_text(s, witness_ticks)
    return unknown_text(s, reasons)


def static_text(n: int, *, z3: bool, enumeration_ticks: int | None, segment_length: int | None,
                synthesis_ticks: tuple[int, ...] = ()) -> str:
    """What a row decided without running the algorithm on the circle covers: Z3 over real positions, every
    real configuration of n robots; an enumeration, the configurations of its grid (or the segment's points);
    synthesis, decision tables and adversaries of its grids."""
    parts = []
    if synthesis_ticks:
        grids = " and ".join(map(str, synthesis_ticks))
        parts.append(f"synthesis: {GRID_ONLY} ({grids} ticks: tables that target ticks, adversaries that stop on them)")
    if z3:
        parts.append(f"Z3: every real configuration of {n} robots")
    if enumeration_ticks is not None:
        parts.append(f"enumeration: the configurations on {enumeration_ticks} ticks only")
    if segment_length is not None:
        parts.append(f"the segment [0, {segment_length}] on its integer points only, not the circle")
    return "; ".join(parts) or "not decided on the real circle"


def off_grid_line(count: int) -> str:
    """The ledger's count of starts left UNKNOWN by a Look whose move leaves the grid."""
    return f"{count} start{'' if count == 1 else 's'} UNKNOWN: off-grid move"
