"""Algorithms given as decision tables: a robot's view -> its move, read from a file.

An oblivious, anonymous, disoriented robot's algorithm is a function of its
view alone: the positions of all robots relative to it, in its own frame
(``frame.CircleView.offsets``, itself at 0).  A table lists that function for
the views it names; every other view gets a null move.  Robots with equal views
therefore decide alike, and the adversary's choice of frame orientation is
explored as for any algorithm.  The explorer's compact loops run a table like
any other algorithm (they only read the decision cache).

File format ``minsum-verify/algorithm-table@1`` (JSON)::

    {"format": "minsum-verify/algorithm-table@1", "ticks": 16, "n": 4,
     "entries": [{"view": [0, 1, 5, 6], "target": 15, "direction": -1, "polygon": [3, 7, 11, 15]}, ...]}

``view`` is sorted with the robot itself at 0; ``target`` and ``direction`` are
in the same frame (+1 the frame's clockwise); ``polygon`` (optional, in the
frame) is the polygon the move heads for, reported by ``target_invariance``:
a regular n-gon on the ticks (n must divide ``ticks``); without it, the
regular n-gon through ``target``.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

from model.algorithms.frame import CircleView, Decision
from model.errors import InputError

TABLE_FORMAT = "minsum-verify/algorithm-table@1"
PREFIX = "table:"


@dataclass(frozen=True)
class DecisionTable:
    """The decisions of a table algorithm for one tick count and n."""

    ticks: int
    n: int
    entries: tuple[tuple[tuple[int, ...], Decision], ...]  # sorted by view

    @functools.cached_property
    def _by_view(self) -> dict[tuple[int, ...], Decision]:
        return dict(self.entries)

    def check_grid(self, n: int, ticks: int) -> None:
        """InputError unless the table is for n robots on this many ticks."""
        if ticks != self.ticks or n != self.n:
            raise InputError(f"the decision table is for {self.n} robots on {self.ticks} ticks, not {n} on {ticks}")

    # As an algorithm (``model.algorithms.protocol``): for the circle only, and made for one grid.
    grid_independent = False

    def decide(self, view: CircleView) -> Decision | None:
        self.check_grid(len(view.offsets), view.ticks)
        return self._by_view.get(view.offsets)

    decide_circle = decide

    def to_json(self) -> dict:
        return {"format": TABLE_FORMAT, "ticks": self.ticks, "n": self.n,
                "entries": [{"view": list(v), "target": d.target, "direction": d.direction, "polygon": list(d.polygon)}
                            for v, d in self.entries]}


def regular_polygon(target: int, n: int, m: int) -> tuple[int, ...]:
    return tuple(sorted((target + k * (m // n)) % m for k in range(n)))


def table_from_json(data, where: str = "the table") -> DecisionTable:
    """A DecisionTable from its JSON form; InputError saying what is wrong otherwise."""
    if not isinstance(data, dict) or data.get("format") != TABLE_FORMAT:
        raise InputError(f"{where} is not a {TABLE_FORMAT} file")
    m, n = data.get("ticks"), data.get("n")
    if not isinstance(m, int) or not isinstance(n, int) or n < 2 or m < n:
        raise InputError(f"{where}: 'ticks' and 'n' must be integers with ticks >= n >= 2")
    if m % n:
        raise InputError(f"{where}: n = {n} does not divide ticks = {m}, so no regular n-gon lies on the ticks")
    entries = {}
    for k, e in enumerate(data.get("entries", [])):
        try:
            view = tuple(int(x) for x in e["view"])
            target, direction = int(e["target"]), int(e["direction"])
            poly = tuple(sorted(int(x) for x in e["polygon"])) if e.get("polygon") is not None else None
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{where}: entry {k} needs 'view' (list of ticks), 'target' and 'direction' (integers)") from None
        if (len(view) != n or view[0] != 0 or list(view) != sorted(set(view)) or view[-1] >= m):
            raise InputError(f"{where}: entry {k}: the view must be {n} distinct sorted ticks in [0, {m}) starting at 0")
        if not 0 < target < m or direction not in (1, -1):
            raise InputError(f"{where}: entry {k}: target must be in 1..{m - 1} and direction 1 or -1")
        if poly is not None and (len(poly) != n or not 0 <= poly[0] < m // n or poly != regular_polygon(poly[0], n, m)):
            raise InputError(f"{where}: entry {k}: the polygon {list(poly)} is not a regular {n}-gon on {m} ticks"
                             f" ({n} ticks in [0, {m}) spaced {m // n} apart)")
        if view in entries:
            raise InputError(f"{where}: entry {k}: the view {list(view)} is listed twice")
        entries[view] = Decision(target, direction, poly if poly is not None else regular_polygon(target, n, m), "table")
    return DecisionTable(m, n, tuple(sorted(entries.items())))


def load_table(path: str) -> DecisionTable:
    if not path:  # Path("") is the current directory, which would be reported as "Is a directory: '.'"
        raise InputError(f"'{PREFIX}' needs a file: {PREFIX}FILE")
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"no decision table at {path}") from None
    except IsADirectoryError:
        raise InputError(f"{path} is a directory, not a decision table file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise InputError(f"cannot read the decision table {path}: {e}") from None
    return table_from_json(data, path)


def tabulate(decide, n: int, m: int) -> DecisionTable:
    """The table of an algorithm's circle decisions (``decide(view)``) over every view of n robots on m ticks."""
    from itertools import combinations

    entries = []
    for rest in combinations(range(1, m), n - 1):
        view = (0,) + rest
        d = decide(CircleView(m, view))
        if d is not None:
            entries.append((view, Decision(d.target, d.direction, tuple(d.polygon), "table")))
    return DecisionTable(m, n, tuple(entries))
