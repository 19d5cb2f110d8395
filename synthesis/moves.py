"""What a synthesised algorithm may decide: one choice per view, among the moves that can be min-sum.

A view is what a robot sees in its own frame (``CircleView.offsets``: itself at
0).  The adversary picks the frame's orientation, so the algorithm answers for a
*view key*, the smaller of the view and its mirror image, and the answer for the
mirror view is the mirrored answer.  Nothing is lost by this: an algorithm that
answers the two orientations of a view inconsistently only gives the adversary
more runs, so if it solves a start, the consistent algorithm that keeps one of
its two answers solves it too.  When a view equals its mirror (the robot is on an
axis of symmetry of the configuration) the adversary still picks which way the
answer points, and the explorer explores both.

A choice is ``None`` (stay) or ``(target, direction)`` in the key's frame.  The
candidate moves of a key (``candidates``) are the moves along which every tick
lowers D* by exactly one and no robot stands in the way, judged in the
configuration the robot sees.  No min-sum algorithm can use any other move at a
view it ever looks at: right after that Look the adversary may run this robot
alone, tick by tick, while nobody else moves, and then each tick is judged in
exactly that configuration (a tick that does not lower D* by one violates
min_sum, a tick onto a robot is a collision).  An entry for a view that is never
looked at can be replaced by "stay" without changing any run.  So an algorithm
solving a set of starts exists iff one exists whose every answer is a candidate:
this is what makes an UNSOLVABLE verdict mean "no algorithm at all" (under
ASYNC and SSYNC, where the adversary may activate a robot alone; not under FSYNC).
"""

from __future__ import annotations

import functools

from model.algorithms.frame import Decision
from model.algorithms.table import DecisionTable, regular_polygon
from model.costs import d_star
from model.geometry import Ring

Choice = tuple[int, int] | None  # (target, direction) in the key's frame, or None: stay
Key = tuple[int, ...]


def mirror(view: Key, m: int) -> Key:
    return tuple(sorted((-x) % m for x in view))


def view_key(view: Key, m: int) -> Key:
    return min(view, mirror(view, m))


def normal(key: Key, choice: Choice, m: int) -> Choice:
    """A symmetric key's (t, -1) and (m - t, +1) are the same answer (the adversary picks the orientation)."""
    if choice is None or choice[1] == 1 or key != mirror(key, m):
        return choice
    return ((m - choice[0]) % m, 1)


@functools.lru_cache(maxsize=None)
def _dstar(m: int, positions: tuple[int, ...]) -> int:
    return d_star(Ring(m, positions))


def candidates(key: Key, m: int) -> tuple[Choice, ...]:
    """Stay, then every move that can be min-sum from this view (module docstring), nearest first."""
    out: list[Choice] = [None]
    occupied = set(key)
    start = _dstar(m, key)
    symmetric = key == mirror(key, m)
    for d in ((1,) if symmetric else (1, -1)):
        for k in range(1, m):
            y = (d * k) % m
            if y in occupied or _dstar(m, tuple(sorted(set(key[1:]) | {y}))) != start - k:
                break
            out.append((y, d))
    return tuple(out)


def world_choice(positions: tuple[int, ...], x: int, target: int | None, direction: int | None,
                 m: int) -> tuple[Key, Choice]:
    """The (key, choice) a robot at ``x`` used when its Look at ``positions`` committed to ``target``
    along ``direction`` (world coordinates; ``target`` None: a null move)."""
    plus = tuple(sorted((p - x) % m for p in positions))
    minus = tuple(sorted((x - p) % m for p in positions))
    key = min(plus, minus)
    if target is None:
        return key, None
    if key == plus:
        return key, normal(key, ((target - x) % m, direction), m)
    return key, normal(key, ((x - target) % m, -direction), m)


def keys_of(positions: tuple[int, ...], m: int) -> tuple[Key, ...]:
    """The view key of every robot of a configuration, in the order of ``positions``."""
    return tuple(world_choice(positions, x, None, None, m)[0] for x in positions)


def decision(view: Key, key: Key, choice: Choice, n: int, m: int) -> Decision | None:
    """A key's choice as the Decision of a robot whose view (in its frame) is ``view``."""
    if choice is None:
        return None
    t, d = choice if view == key else ((m - choice[0]) % m, -choice[1])
    return Decision(t, d, regular_polygon(t, n, m), "table")


def to_table(choices: dict[Key, Choice], n: int, m: int) -> DecisionTable:
    """The decision table (both orientations of every key) of the keys' choices; stays are left out."""
    entries = {}
    for key, c in choices.items():
        if c is None:
            continue
        for view in {key, mirror(key, m)}:
            entries[view] = decision(view, key, c, n, m)
    return DecisionTable(m, n, tuple(sorted(entries.items())))


def choice_json(c: Choice):
    return None if c is None else {"target": c[0], "direction": c[1]}


def choice_from_json(d) -> Choice:
    return None if d is None else (int(d["target"]), int(d["direction"]))
