"""One judge for every property (``properties``): what an edge, a state or a start of the explored graph violates.

The expanders (``semantics``' transitions for the generic loop and traces, ``AsyncCodec`` for the compact
loop, ``kernel.k_expand`` for the compiled kernel and the joint graphs) say what happened on each edge as an
*event*, a tuple of ints (fields ``EV_*``): its kind (``LOOK``, ``MOVE``, ``STOP``, or a synchronous
``ROUND`` as a whole), the robot that acted, the tick it acted from and the tick it is at after, its
destination and direction, the robot hit (-1: none), the ticks moved, and D* before and after (``NO_D``
where the edge moves nobody or collides).  ``judge_edge`` turns an event into the bit set of the
properties it violates (bit k: ``PROPERTY_NAMES[k]``); ``judge_deadlock``, ``judge_goal`` and
``judge_start`` do the same for a deadlock, a goal state and the start.  ``judge_edge`` and
``judge_deadlock`` are written in the subset of Python that numba compiles, calling no other function:
the kernel compiles these same functions (``kernel``), and tests/test_judge.py holds the two builds equal.

What a property's violation says is written here too (``EDGE_MESSAGES``, with ``violations``' records),
from the event and a ``Context``, so that the loops record violations without knowing the properties:
a new property is a record in ``properties`` and its rule and message here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from model.classes import class_of
from model.costs import matching_cost
from scheduler_explorer.domain import violations as V
from scheduler_explorer.domain.async_rule import LOOK, MOVE, STOP
from scheduler_explorer.domain.properties import PROPERTIES, PROPERTY_NAMES

ROUND = 4  # a synchronous round as a whole (its Looks and moves are events of their own)
DEADLOCK = 5  # not an edge: the kernel records a deadlock state's violation as this event
# the fields of an event
EV_KIND, EV_ACTOR, EV_FROM, EV_TO, EV_TARGET, EV_DIRECTION, EV_HIT, EV_TICKS, EV_BEFORE, EV_AFTER = range(10)
EV_SIZE = 10
NO_D = -1  # D* not computed: the edge moves nobody, or collides
NO_TICK = -1  # a position an event does not have

N_PROPS = len(PROPERTY_NAMES)
BIT = {p: 1 << k for k, p in enumerate(PROPERTY_NAMES)}
COLLISION_FREE, MIN_SUM, TARGET_INVARIANCE = BIT["collision_free"], BIT["min_sum"], BIT["target_invariance"]
TERMINATES, REACHES_OPTIMUM, SHORTEST_PATHS = BIT["terminates"], BIT["reaches_optimum"], BIT["shortest_paths"]
# the properties the run alone decides (``Property.depends_on``): a joint graph's reach bits, a summary's flags
RUN_BITS = sum(BIT[p.name] for p in PROPERTIES if not p.depends_on)
NO_ALLOWED = -1  # ``checks``' allowed bits when the start fixes no single polygon (target_invariance unchecked)


def checks(allowed, m: int, circle: bool) -> tuple[int, int, int]:
    """What ``judge_edge`` needs of the start: the bits of its fixed polygon's vertices (``NO_ALLOWED``: none
    fixed), the ticks, and the domain (1: the circle)."""
    bits = NO_ALLOWED if allowed is None else sum(1 << t for t in set(allowed))
    return bits, m, 1 if circle else 0


def arc(a, b, m, circle):
    """Ticks between a and b: the shorter arc on the circle, |a - b| on the segment."""
    d = a - b if a >= b else b - a
    if circle and 2 * d > m:
        d = m - d
    return d


def judge_edge(ev, chk):
    """The bit set of the properties the edge ``ev`` violates; ``chk`` = ``checks(...)``.

    Ordered by the kinds of edge (the Python loops call it on every edge)."""
    kind, actor, x, y, target, direction, hit, ticks, before, after = ev
    if hit >= 0:  # a collision decides its edge: with two robots on one point nothing else is defined
        return COLLISION_FREE
    bits = 0
    if before != NO_D and before - after != ticks:
        bits = MIN_SUM
    if kind == MOVE:  # ``arc`` written out: a compiled judge calls no Python
        a = x - target if x >= target else target - x
        b = y - target if y >= target else target - y
        if chk[2]:
            if 2 * a > chk[1]:
                a = chk[1] - a
            if 2 * b > chk[1]:
                b = chk[1] - b
        if a - b != ticks:
            bits |= SHORTEST_PATHS
    elif kind == LOOK and chk[0] != NO_ALLOWED and (chk[0] >> target) & 1 == 0:
        bits |= TARGET_INVARIANCE
    return bits


def silent_kinds(chk) -> frozenset:
    """The kinds of edge ``judge_edge`` finds nothing in, whatever else they carry, under ``chk``: a loop may
    leave them unjudged (no rule reads a Stop; a Look only where the start fixed a polygon).  A rule that
    reads them takes them out here (tests/test_judge.py checks this against ``judge_edge``)."""
    return frozenset({STOP} if chk[0] != NO_ALLOWED else {STOP, LOOK})


def judge_deadlock():
    """The bit set a deadlock violates (every robot idle, none would move, not the goal)."""
    return TERMINATES


def judge_goal(start, pos, m: int, circle: bool, d_start: int) -> int:
    """The bit set a goal state at ``pos`` violates for ``start``: on the circle, a polygon that costs more
    than the start's D* (the segment's goal is 1dMinSumL's targets, optimal by Result r-1)."""
    return REACHES_OPTIMUM if circle and matching_cost(start, pos, m) != d_start else 0


def judge_start(polygons) -> int:
    """The bit set the start violates when its Looks name ``polygons``: more than one fixes no polygon."""
    return TARGET_INVARIANCE if len(polygons) > 1 else 0


def may_cycle(seen: int, delta: int) -> bool:
    """Whether a fair cycle can avoid the goal (terminates' other half), given the bits ``seen`` violated.

    Without a min_sum violation every edge lowers 3 * D* + sum(2 idle, 1 committed but not moved, 3 moved)
    (a Look by 1, a Stop by 1, a Move by at least 3 - 2), and that is invariant under the reduction, so the
    graph is acyclic; a Stop needs δ >= 1 moved ticks for this."""
    return bool(seen & MIN_SUM) or delta < 1


def names(bits: int) -> list[str]:
    return [p for k, p in enumerate(PROPERTY_NAMES) if (bits >> k) & 1]


def bits_of(props) -> int:
    """The bit set of some property names (e.g. a ``Recorder``'s ``first``)."""
    return sum(BIT[p] for p in set(props))


def look_event(actor, x, target, direction):
    return (LOOK, actor, x, x, target, direction, -1, 0, NO_D, NO_D)


def deadlock_event():
    return (DEADLOCK, -1, NO_TICK, NO_TICK, NO_TICK, 0, -1, 0, NO_D, NO_D)


_KINDS = {"look": LOOK, "move": MOVE, "stop": STOP}


def transition_events(state, tr, before, after, sync: bool) -> list[tuple]:
    """The events of a transition ``tr`` (``semantics.Transition``) from ``state``, D* ``before`` and ``after``
    it (``NO_D`` where it moves nobody or collides): ASYNC, its one step; a synchronous round (``sync``), the
    round as a whole, then each Look that committed and each robot's move."""
    hit = -1 if tr.collision is None else tr.collision[1]
    if not sync:
        st = tr.steps[0]
        i = st.robot
        x, tg, d, _ = state[i]
        if st.action == "look":
            return [look_event(i, x, st.target, st.direction)]
        y = tr.next[i][0]
        return [(_KINDS[st.action], i, x, y, tg, d, hit, tr.moved_ticks, before, after)]
    actor = tr.actors[0] if tr.collision is None else tr.collision[0]
    out = [(ROUND, actor, NO_TICK, NO_TICK, NO_TICK, 0, hit, tr.moved_ticks, before, after)]
    looks = {st.robot: st for st in tr.steps if st.action == "look" and st.target is not None}
    for st in looks.values():
        out.append(look_event(st.robot, state[st.robot][0], st.target, st.direction))
    for i, st in looks.items():
        ticks = sum(1 for s in tr.steps if s.action == "move" and s.robot == i)
        if ticks:
            out.append((MOVE, i, state[i][0], tr.next[i][0], st.target, st.direction, -1, ticks, NO_D, NO_D))
    return out


def judge_events(events, chk) -> list[tuple[int, tuple]]:
    """(bits, event) of each event of one edge that violates something; a collision decides its edge."""
    out = []
    for ev in events:
        bits = judge_edge(ev, chk)
        if bits & COLLISION_FREE:
            return [(bits, ev)]
        if bits:
            out.append((bits, ev))
    return out


# --- what a violation says ------------------------------------------------------------------------


@dataclass
class Context:
    """What the messages need besides an event: the exploration's oracle and start, the polygon it fixed
    (``allowed``, None if none), and ``state(k)``, the reduced state k as a tuple of robots."""

    spec: object  # oracle.DomainSpec
    oracle: object
    start: tuple
    d_start: int
    allowed: object
    state: Callable[[int], tuple]

    def decision_polygon(self, src: int, actor: int, target: int, direction: int):
        """The polygon of the decision a Look of ``actor`` at state ``src`` committed to (the first of its
        decisions with that target and direction)."""
        state = self.state(src)
        order = sorted(range(len(state)), key=lambda i: state[i][0])
        for c in self.oracle.choices(tuple(sorted(r[0] for r in state)))[order.index(actor)]:
            if c is not None and c[0] == target and c[1] == direction:
                return c[2]
        return ()


def _collision(src, dst, ev, ctx):
    return V.collision(src, dst, ev[EV_ACTOR], ev[EV_HIT], ev[EV_TO] if ev[EV_KIND] == MOVE else None)


def _min_sum(src, dst, ev, ctx):
    return V.min_sum(src, dst, ev[EV_BEFORE], ev[EV_AFTER], ev[EV_TICKS])


def _off_polygon(src, dst, ev, ctx):
    its = ctx.decision_polygon(src, ev[EV_ACTOR], ev[EV_TARGET], ev[EV_DIRECTION])
    return V.off_polygon(src, dst, ev[EV_ACTOR], ev[EV_TARGET], ctx.allowed, its)


def _detour(src, dst, ev, ctx):
    m, circle = ctx.spec.ticks, ctx.spec.domain == "circle"
    robot, x, y, t, ticks = ev[EV_ACTOR], ev[EV_FROM], ev[EV_TO], ev[EV_TARGET], ev[EV_TICKS]
    before, after = arc(x, t, m, circle), arc(y, t, m, circle)
    return V.Violation("shortest_paths", src, dst, {
        "text": f"robot {robot} moves {ticks} tick(s) from {x} to {y}, but its distance to its destination {t} "
                f"goes from {before} to {after}",
        "robot": robot, "from": x, "to": y, "target": t, "distance_before": before, "distance_after": after})


# property -> its violation on an edge, as (src, dst state, event, context) -> Violation
EDGE_MESSAGES = {"collision_free": _collision, "min_sum": _min_sum, "target_invariance": _off_polygon,
                 "shortest_paths": _detour}


def edge_violation(prop: str, src: int, dst, ev, ctx: Context) -> V.Violation:
    return EDGE_MESSAGES[prop](src, dst, ev, ctx)


def deadlock_violation(src: int, ctx: Context) -> V.Violation:
    pos = tuple(r[0] for r in ctx.state(src))
    circle = ctx.spec.domain == "circle"
    return V.deadlock(src, pos, ctx.oracle.d_star(pos), class_of(ctx.spec.config(pos)) if circle else None)


def goal_violation(src: int, ctx: Context) -> V.Violation:
    pos = tuple(r[0] for r in ctx.state(src))
    return V.off_optimum(src, pos, matching_cost(ctx.start, pos, ctx.spec.ticks), ctx.d_start)


def record_edge(rec: V.Recorder, bits: int, src: int, dst: int, ev, ctx: Context) -> None:
    """Each property of ``bits`` violated once more, by the edge ``src`` -> ``dst`` (state indices)."""
    for p in names(bits):
        rec.add(p, 1, lambda p=p: edge_violation(p, src, ctx.state(dst), ev, ctx))


def record_state(rec: V.Recorder, bits: int, src: int, make) -> None:
    """Each property of ``bits`` violated once more by the state ``src``; ``make(prop)`` builds its record."""
    for p in names(bits):
        rec.add(p, 1, lambda p=p: make(p))


def record_start(rec: V.Recorder, polygons) -> None:
    if judge_start(polygons) & TARGET_INVARIANCE:
        rec.flag(V.start_polygons(polygons))


def from_row(prop: str, row, ctx: Context) -> V.Violation:
    """The violation a kernel's first-violation row ``[src, dst, event...]`` records (a deadlock: dst -1)."""
    src, dst, ev = int(row[0]), int(row[1]), tuple(int(v) for v in row[2:2 + EV_SIZE])
    if ev[EV_KIND] == DEADLOCK:
        return deadlock_violation(src, ctx)
    return edge_violation(prop, src, ctx.state(dst), ev, ctx)
