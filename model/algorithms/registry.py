"""Algorithms by name: the paper's, the planted bugs, the repaired rules, decision tables and plug-ins.

Every algorithm is an object of ``model.algorithms.protocol`` (``decide_circle``; optionally
``decide_segment`` and ``grid_independent``).  A name selects one:

* a built-in name of ``ALGORITHMS``: ``paper``, the ``bug-*`` variants (each a separate name, so a
  report can never confuse a planted bug with the paper), ``repaired``, ``repaired-real``;
* ``table:FILE``: a decision table (``model.algorithms.table``);
* ``MODULE:NAME``: a user's algorithm by import path (``model.algorithms.plugins``);
* any other name: an entry point of the group ``minsum_verify.algorithms`` (``plugins.GROUP``).

``Algorithm`` is the value every layer passes around: the name, the options in force, a table's
decisions, and (``rule``) the protocol object they select; it satisfies the protocol itself.  It
pickles as its name, options and table: a worker process loads the object again by name.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

from model.algorithms import plugins, repaired, repaired_real
from model.algorithms.bugs import LongerArc, NoFreePath, OrientationTie
from model.algorithms.frame import (
    CircleView, Decision, SegmentView, circle_to_world, circle_view, segment_to_world, segment_view,
)
from model.algorithms.options import resolve_options
from model.algorithms.paper import Paper
from model.algorithms.protocol import claims_grid_independence, has_segment
from model.algorithms.table import PREFIX as TABLE_PREFIX
from model.algorithms.table import DecisionTable, load_table
from model.errors import InputError
from model.geometry import Ring, Segment


@dataclass(frozen=True)
class Builtin:
    """A built-in algorithm: what it is, and how to make it for the options in force."""

    description: str
    make: Callable[[dict[str, str]], object]  # every option in force -> an algorithm of the protocol
    takes_options: bool = True  # False: not the paper's text, so none of the options that read it applies


ALGORITHMS: Mapping[str, Builtin] = MappingProxyType({
    "paper": Builtin("the paper's algorithms as written (MinSumUniformCircleFormation; 1dMinSumL on the segment)", Paper),
    "bug-no-free-path": Builtin("planted bug: candidates ignore the free-path check", NoFreePath),
    "bug-longer-arc": Builtin("planted bug: a robot checks the shorter arc for a free path, then travels the longer one",
                              LongerArc),
    "bug-orientation-tie": Builtin(
        "planted bug: the extremal robot and ties between candidates are chosen by the clockwise view of the robot's "
        "own frame instead of the view, so the two orientations can disagree", OrientationTie),
    "repaired": Builtin("a repaired MinSumUniformCircleFormation (model/algorithms/repaired.py, "
                        "docs/repaired-algorithm.md); 1dMinSumL on the segment",
                        lambda _: repaired.REPAIRED, takes_options=False),
    "repaired-real": Builtin("the repaired algorithm restated on real positions, grid-independent "
                             "(model/algorithms/repaired_real.py, docs/repaired-algorithm.md); 1dMinSumL on the segment",
                             lambda _: repaired_real.REPAIRED_REAL, takes_options=False),
})
NO_OPTIONS = "(--option applies to the paper's algorithms)"


def _rule(name: str, options: Mapping[str, str], search_cwd: bool = False):
    """The algorithm of the protocol that ``name`` selects (not a table)."""
    builtin = ALGORITHMS.get(name)
    if builtin is not None:
        return builtin.make(resolve_options(options))
    if plugins.is_import_path(name):
        return plugins.load_import_path(name, search_cwd)
    found = plugins.entry_points().get(name) if name else None
    if found:
        return plugins.load_entry_point(name, found)
    installed = sorted(n for n in plugins.entry_points() if n not in ALGORITHMS)
    raise InputError(f"unknown algorithm '{name}' (known: {', '.join(ALGORITHMS)}, {TABLE_PREFIX}FILE, MODULE:NAME for "
                     f"your own, or an entry point of {plugins.GROUP}: "
                     f"{', '.join(installed) if installed else 'none is installed'})")


@dataclass(frozen=True)
class Algorithm:
    """A named algorithm: its name, the options in force, a table's decisions; ``rule`` is the protocol object."""

    name: str
    option_items: tuple[tuple[str, str], ...] = ()
    table: DecisionTable | None = None  # ``table:FILE``: the decisions read from FILE (``table``)

    @functools.cached_property
    def rule(self):
        """The algorithm of ``model.algorithms.protocol`` behind the name (loaded on first use, never pickled)."""
        return self.table if self.table is not None else _rule(self.name, self.options)

    def __getstate__(self):
        # a worker gets the name and loads the algorithm itself: a user's object need not pickle
        return {k: v for k, v in self.__dict__.items() if k != "rule"}

    @property
    def options(self) -> dict[str, str]:
        """Every option in force (a fresh dict: the Algorithm itself stays immutable)."""
        return dict(self.option_items)

    @property
    def grid_independent(self) -> bool:
        """Whether this algorithm is a function of real positions: its decision on (k*C, k*m ticks) is k times
        its decision on (C, m).  Each algorithm says so itself (``protocol``); a plug-in that does not is not."""
        return claims_grid_independence(self.rule, self.name)

    @property
    def grid_bound(self) -> str:
        """Why what this algorithm is found to do holds for the grid only (when it is not grid-independent)."""
        if self.table is not None:
            return "a decision table belongs to the grid it was made on"
        if self.name in ALGORITHMS:
            return f"{self.name} is not a function of real positions"
        return f"{self.name} does not declare grid_independent = True"

    @property
    def circle_only(self) -> str | None:
        """Why this algorithm has no decision on the segment, or None when it has one."""
        if self.table is not None:
            return "a decision table (table:FILE) is an algorithm for the circle"
        if not has_segment(self.rule):
            return f"{self.name} is an algorithm for the circle (it has no decide_segment)"
        return None

    def decide_circle(self, v: CircleView) -> Decision | None:
        return self.rule.decide_circle(v)

    def decide_segment(self, v: SegmentView) -> Decision | None:
        if self.table is not None:
            raise InputError("a decision table is an algorithm for the circle, not the segment")
        decide = getattr(self.rule, "decide_segment", None)
        if decide is None:
            raise InputError(f"{self.name} is an algorithm for the circle, not the segment (it has no decide_segment)")
        return decide(v)

    def look_circle(self, ring: Ring, i: int, orientation: int) -> Decision | None:
        """Robot i's decision in world coordinates, its frame oriented by ``orientation``."""
        d = self.decide_circle(circle_view(ring, i, orientation))
        return None if d is None else circle_to_world(d, ring, i, orientation)

    def look_segment(self, seg: Segment, i: int, orientation: int) -> Decision | None:
        v = segment_view(seg, i, orientation)
        d = self.decide_segment(v)
        return None if d is None else segment_to_world(d, seg, orientation)


def _refuse_options(options: Mapping[str, str] | None, what: str) -> None:
    if resolve_options(options) != resolve_options():
        raise InputError(f"{what} has no interpretation options {NO_OPTIONS}")


def get_algorithm(name: str, options: Mapping[str, str] | None = None, *, search_cwd: bool = False) -> Algorithm:
    """An algorithm by name (module docstring); InputError, one line, for a name that selects none.

    ``search_cwd``: a ``MODULE:NAME`` may be a file of the current folder (for a name the user typed,
    ``--algorithm``; never for one read from a file, ``model.algorithms.plugins``)."""
    if name.startswith(TABLE_PREFIX):
        _refuse_options(options, "a decision table")
        return Algorithm(name, (), load_table(name[len(TABLE_PREFIX):]))
    builtin = ALGORITHMS.get(name)
    if builtin is not None and not builtin.takes_options:
        _refuse_options(options, f"the {name} algorithm")
        return Algorithm(name)
    if builtin is not None:
        return Algorithm(name, tuple(sorted(resolve_options(options).items())))
    alg = Algorithm(name)
    alg.__dict__["rule"] = _rule(name, {}, search_cwd)  # loaded now: a bad name is refused before any run
    _refuse_options(options, f"the {name} algorithm")
    return alg


def names() -> tuple[str, ...]:
    """Every algorithm known by a plain name: the built-ins, then the installed entry points (sorted)."""
    return tuple(ALGORITHMS) + tuple(sorted(n for n in plugins.entry_points() if n not in ALGORITHMS))
