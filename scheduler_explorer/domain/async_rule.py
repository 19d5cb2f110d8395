"""The ASYNC step rule, written once.

Every loop that expands ASYNC states takes its per-robot outcomes from here:
``semantics._async`` (the generic loop) and ``apply_step`` (replay) call these
functions on robot tuples; ``AsyncCodec`` (the compact Python loop) and the
compiled kernel read tables that ``robot_tables`` derives from them, one entry
per robot code of their encoding.  So a change of the rule is an edit here, and
the loops cannot drift apart.

A robot is ``(pos, target, direction, moved)``; an idle robot has
``target = -1, direction = 0, moved = 0``, and ``moved`` counts the ticks
moved since the Look, capped at δ (nothing else depends on it).

The successors of a state, in the order every loop yields them (traces and the
breadth-first numbering depend on it): robots in index order; for an idle robot
its Look under each distinct decision the oracle lists (a null decision is a
self-loop); for a committed robot its one-tick Move, then, if allowed, its Stop.
A Move onto a tick held by another robot is a collision.
"""

from __future__ import annotations

IDLE = (-1, 0, 0)  # target, direction, moved of an idle robot
SELF, LOOK, MOVE, STOP = 0, 1, 2, 3  # kinds of successor


def look(x: int, target: int, direction: int) -> tuple[int, int, int, int]:
    """The robot at ``x`` after a Look that commits to ``target`` along ``direction``."""
    return (x, target, direction, 0)


def step_tick(x: int, d: int, m: int, circle: bool) -> int:
    """One tick from ``x`` along ``d``: around the ring, or along the segment."""
    return (x + d) % m if circle else x + d


def move(robot: tuple[int, int, int, int], m: int, circle: bool, delta: int) -> tuple[int, int, int, int]:
    """A committed robot after one tick along its direction; arriving makes it idle."""
    x, tg, d, mv = robot
    y = step_tick(x, d, m, circle)
    if y == tg:
        return (y,) + IDLE
    return (y, tg, d, min(mv + 1, delta))


def can_stop(robot: tuple[int, int, int, int], rigid: bool, delta: int) -> bool:
    """Whether the adversary may stop this committed robot now (non-rigid motion, at least δ moved)."""
    return robot[1] >= 0 and not rigid and robot[3] >= delta


def stop(robot: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
    """A stopped robot: idle where it is."""
    return (robot[0],) + IDLE


def robot_tables(robots, code, m: int, circle: bool, delta: int, rigid: bool):
    """Per robot code of an encoding: (code after its Move, tick it moves to, whether the Move crosses
    tick 0, code after its Stop or -1).  ``robots`` lists the robot of every code, ``code`` encodes one.

    Idle codes get -1 everywhere: they do not move.
    """
    after_move, move_to, wraps, after_stop = [], [], [], []
    for r in robots:
        if r is None or r[1] < 0:
            after_move.append(-1)
            move_to.append(-1)
            wraps.append(0)
            after_stop.append(-1)
            continue
        nxt = move(r, m, circle, delta)
        if not circle and not 0 <= nxt[0] <= m:  # no state of the segment holds such a robot
            after_move.append(-1)
            move_to.append(-1)
            wraps.append(0)
            after_stop.append(-1)
            continue
        after_move.append(code(nxt))
        move_to.append(nxt[0])
        wraps.append(1 if circle and abs(nxt[0] - r[0]) != 1 else 0)
        after_stop.append(code(stop(r)) if can_stop(r, rigid, delta) else -1)
    return after_move, move_to, wraps, after_stop
