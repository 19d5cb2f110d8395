"""Moves to a point that is not a tick of the explored grid, and what they do to a start's verdicts.

A grid-independent algorithm may decide to move to a point between two ticks (a half tick, say).
The explorer never rounds that point nor turns the move into a stay: the oracle lists such a Look
as a null decision so that the loops, which hold ticks only, can go on, and records it
(``OffGridLook``); after the loop, ``first_off_grid`` finds the first explored state where an idle
robot has such a Look.  From then on the graph lacks that robot's real move, so:

* a HOLDS is not a claim about every execution of the grid: the start's HOLDS become UNKNOWN;
* a REFUTED of an "always" property stands: its witness is a path of real moves (an absorbed Look
  is a self-loop, never a step of a path), and replay re-checks every Look of it;
* a REFUTED of an "eventually" property (a deadlock, a fair cycle) may rest on the missing move,
  so it becomes UNKNOWN as well.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction


@dataclass(frozen=True)
class OffGridLook:
    """One robot's decision (in one frame orientation) whose target is not a tick, in world ticks."""

    position: int  # where the robot stands
    target: Fraction  # the exact point it would move to


@dataclass(frozen=True)
class OffGridState:
    """The first explored state where an idle robot would Look and move off the grid."""

    state: int  # index in the exploration's state list
    positions: tuple[int, ...]
    look: OffGridLook
    ticks: int

    @property
    def finer(self) -> int:
        """The coarsest grid that holds the target: k·m ticks."""
        return self.ticks * self.look.target.denominator

    def reason(self) -> str:
        """Why the start's verdicts on this grid are UNKNOWN (the one wording, read everywhere)."""
        t = self.look.target
        return (f"off-grid move at state {self.state} {list(self.positions)}: the robot at tick {self.look.position} "
                f"would move to the point {t.numerator}/{t.denominator}, between two ticks; explore on "
                f"{self.finer // self.ticks}·{self.ticks} = {self.finer} ticks")


# Summaries and joint graphs keep no states a pass could read, so they do not find off-grid Looks: refused.
NOT_TRACKED = "summaries and joint graphs do not track off-grid moves: explore these starts without them"


def off_grid_target(x) -> Fraction | None:
    """``x`` as an exact Fraction when it is not an integer (a tick), else None."""
    if isinstance(x, int):
        return None
    f = Fraction(x)
    return None if f.denominator == 1 else f


def on_grid(x):
    """An integral point as an int (a Decision may state a tick as ``Fraction(k)``), else ``x`` itself."""
    return int(x) if not isinstance(x, int) and Fraction(x).denominator == 1 else x


def first_off_grid(states, oracle, ticks: int) -> OffGridState | None:
    """The first state (in exploration order) with an idle robot whose Look the oracle found off the grid."""
    for idx, s in enumerate(states):
        idle = {r[0] for r in s if r[1] < 0}
        if not idle:
            continue
        positions = tuple(sorted(r[0] for r in s))
        for look in oracle.off_grid_at(positions):
            if look.position in idle:
                return OffGridState(idx, positions, look, ticks)
    return None
