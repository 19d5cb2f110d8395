"""What an algorithm is: the one protocol every algorithm satisfies, built in or a user's plug-in.

An oblivious, anonymous, disoriented robot decides from its view alone.  So an algorithm is an
object with this method (the signature is stable; docs/your-algorithm.md is the tutorial)::

    decide_circle(view: CircleView) -> Decision | None

``view.offsets`` are the positions of all n robots relative to the robot deciding (itself at 0),
sorted, in ticks of its own frame; ``view.ticks`` is m.  The adversary orients the frame, so the
algorithm is asked under both orientations.  The answer is a ``Decision`` in the same frame (target
in ticks, an ``int``, or an exact ``Fraction`` for a point between ticks; direction +1 the frame's
clockwise or -1; the polygon it heads for; a routine name), or None: stay.  Two more members are
optional:

* ``decide_segment(view: SegmentView) -> Decision | None``: the same on the segment [0, m]
  (``SegmentView``: the length, every robot's point, the index of the robot deciding).  Without it
  the algorithm is for the circle only: ``verify check`` says the segment rows were not explored,
  and ``verify explore --segment`` refuses it.
* ``grid_independent: bool``, default False.  True claims that the algorithm is a function of real
  positions: on the configuration scaled by k onto k·m ticks it decides k times what it decides on
  m ticks.  Only then is a run on the grid a run on the real circle; the real-circle scopes of the
  reports (``model.scope``) say so, and the continuous simulator (``verify simulate``) takes it.
  Without the claim every explored verdict says "this grid only (NAME does not declare
  grid_independent = True)".  ``model.algorithms.grid_independence.compare_grids`` tests a claim, and
  tests/test_grid_independence.py runs it on every registered algorithm.

A plain Python function ``f(view) -> Decision | None`` is an algorithm too: it is ``decide_circle``
of an algorithm for the circle only, and ``f.grid_independent = True`` makes the claim.

Every algorithm is defined this way: ``paper`` (``model.algorithms.paper.Paper``), the planted bugs
(``model.algorithms.bugs``, the paper with one step wrapped), ``repaired``, ``repaired-real``, and a
decision table (``DecisionTable``).  ``model.algorithms.registry`` gives each a name; a user's
algorithm is named by an import path (``--algorithm MODULE:NAME``) or by an entry point of the group
``minsum_verify.algorithms``.  ``as_algorithm`` checks what such a name loads, and ``Checked`` checks
every decision it returns: a bad one is an ``InputError`` naming the view, not a failure deep in a loop.
"""

from __future__ import annotations

import inspect
import os
import traceback
from dataclasses import dataclass
from fractions import Fraction
from typing import Callable, Protocol, runtime_checkable

from model.algorithms.frame import CircleView, Decision
from model.errors import InputError


@runtime_checkable
class Algorithm(Protocol):
    """``decide_circle`` (required); ``decide_segment`` and ``grid_independent`` are optional (module docstring)."""

    def decide_circle(self, view: CircleView) -> Decision | None:
        ...


def claims_grid_independence(alg, name: str = "the algorithm") -> bool:
    """An algorithm's ``grid_independent`` (False when it has none); InputError unless it is a bool."""
    claim = getattr(alg, "grid_independent", False)
    if not isinstance(claim, bool):
        raise InputError(f"{name}: grid_independent must be True or False, got {claim!r}")
    return claim


def has_segment(alg) -> bool:
    """Whether an algorithm decides on the segment too (it has ``decide_segment``)."""
    return getattr(alg, "decide_segment", None) is not None


@dataclass(frozen=True)
class FunctionAlgorithm:
    """A plain function as an algorithm: ``decide_circle`` is the function; its ``grid_independent``, the claim."""

    function: Callable[[CircleView], Decision | None]

    @property
    def grid_independent(self):
        return getattr(self.function, "grid_independent", False)

    def decide_circle(self, view: CircleView) -> Decision | None:
        return self.function(view)


def _takes_one_view(f, what: str, name: str) -> None:
    if not callable(f):
        raise InputError(f"{name}: {what} is not callable")
    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):  # some callables implemented in C have none: they are called as they are
        return
    try:
        sig.bind(None)
    except TypeError:
        raise InputError(f"{name}: {what} must take one argument, the robot's view, not {sig}") from None


def as_algorithm(obj, name: str):
    """``obj`` (what ``name`` loads) as an algorithm of the protocol, its decisions ``Checked``; InputError
    saying what is wrong when it is none."""
    if isinstance(obj, type):
        raise InputError(f"{name} is a class: name an instance of it (for example rule = {obj.__name__}())")
    if getattr(obj, "decide_circle", None) is None:
        if not inspect.isfunction(obj):
            raise InputError(f"{name} is {_kind(obj)}, not an algorithm: it has no decide_circle(view) method "
                             "and is not a function of the view")
        _takes_one_view(obj, "the function", name)
        obj = FunctionAlgorithm(obj)
    else:
        _takes_one_view(obj.decide_circle, "decide_circle", name)
    if has_segment(obj):
        _takes_one_view(obj.decide_segment, "decide_segment", name)
    claims_grid_independence(obj, name)
    return Checked(obj, name)


def _kind(obj) -> str:
    kind = "module" if inspect.ismodule(obj) else type(obj).__name__
    return f"{'an' if kind[:1].lower() in 'aeiou' else 'a'} {kind}"


@dataclass(frozen=True)
class Checked:
    """A user's algorithm with every decision it returns checked (``check_decision``)."""

    inner: object
    name: str

    @property
    def grid_independent(self) -> bool:
        return claims_grid_independence(self.inner, self.name)

    @property
    def decide_segment(self):
        if not has_segment(self.inner):
            return None
        return lambda view: check_decision(self._call(self.inner.decide_segment, view), view, self.name)

    def decide_circle(self, view: CircleView) -> Decision | None:
        return check_decision(self._call(self.inner.decide_circle, view), view, self.name)

    def _call(self, decide, view):
        try:
            return decide(view)
        except Exception as e:  # the user's code failed: one line that says where, and on which view
            raise InputError(f"{_where(view, self.name)} raised {type(e).__name__}: {e}{_line_of(e)}; call it on "
                             "that view in Python for the traceback") from None


_OURS = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the folder of model/


def _line_of(e: BaseException) -> str:
    """`` (file, line N)`` of the innermost frame of ``e`` in the user's code (not in this package), with the
    innermost frame of all when that one is elsewhere."""
    tb = traceback.extract_tb(e.__traceback__)[1:]  # the first is ``Checked._call``
    if not tb:
        return ""
    theirs = [f for f in tb if not f.filename.startswith("<")
              and not os.path.abspath(f.filename).startswith(os.path.join(_OURS, "model") + os.sep)]
    at = theirs[-1] if theirs else tb[-1]
    inner = "" if at is tb[-1] else f", in {tb[-1].filename}, line {tb[-1].lineno}"
    return f" ({at.filename}, line {at.lineno}{inner})"


def _where(view, name: str) -> str:
    if isinstance(view, CircleView):
        return f"{name} on the view {list(view.offsets)} of {view.ticks} ticks"
    return f"{name} for robot {view.me} of {list(view.positions)} on the segment [0, {view.length}]"


def _is_point(x) -> bool:
    return isinstance(x, (int, Fraction)) and not isinstance(x, bool)


def check_decision(d, view, name: str) -> Decision | None:
    """``d`` if it is None or a well-formed ``Decision`` for ``view`` (a tuple polygon, exact numbers in
    range, a move that goes somewhere); InputError naming the algorithm, the view and the fault otherwise."""
    if d is None:
        return None
    circle = isinstance(view, CircleView)
    where = _where(view, name)
    if not isinstance(d, Decision):
        raise InputError(f"{where} returned {d!r}: an algorithm returns a Decision or None")
    m = view.ticks if circle else view.length
    here = 0 if circle else view.positions[view.me]
    for what, x in [("the target", d.target)] + [("a vertex of the polygon", v) for v in _points(d.polygon, where)]:
        if not _is_point(x):
            raise InputError(f"{where}: {what} is {x!r}, not a whole number or a Fraction (positions are exact)")
        if not (0 <= x < m if circle else 0 <= x <= m):
            raise InputError(f"{where}: {what} {x} is outside {'[0, m)' if circle else '[0, length]'} ({m} ticks)")
    if d.target == here:
        raise InputError(f"{where}: the target is the robot's own position (return None to stay)")
    if d.direction not in (1, -1) or isinstance(d.direction, bool):
        raise InputError(f"{where}: the direction is {d.direction!r}, not 1 or -1")
    if not circle and (d.target > here) != (d.direction == 1):
        raise InputError(f"{where}: the direction {d.direction} leads away from the target {d.target}")
    if not isinstance(d.routine, str):
        raise InputError(f"{where}: the routine is {d.routine!r}, not a str")
    return d if isinstance(d.polygon, tuple) else Decision(d.target, d.direction, tuple(d.polygon), d.routine)


def _points(polygon, where: str) -> tuple:
    try:
        return tuple(polygon)
    except TypeError:
        raise InputError(f"{where}: the polygon is {polygon!r}, not a sequence of points") from None
