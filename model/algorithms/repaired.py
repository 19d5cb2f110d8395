"""A repaired MinSumUniformCircleFormation (``--algorithm repaired``; docs/repaired-algorithm.md).

One rule for every class, computed afresh from each snapshot (the robot is
oblivious) in the observing robot's frame:

1. The *admissible polygons* are the optimal polygons on the tick grid
   (matching cost D*) that every symmetry of the configuration maps onto
   themselves.  With none, nobody moves: the adversary can keep the run
   symmetric (Lemma lemma-8's argument), so no algorithm reaches a polygon.
2. A *candidate* is a robot, a direction and an admissible polygon P such
   that the first tick lowers the cost of P by one (some optimal assignment
   sends the robot that way); its destination is the nearest vertex of P that
   way, the arc to it is free (no robot on it, the destination included), and
   wherever the adversary stops the robot on it no symmetry moves P.
3. Candidates are ranked.  First come the *catch-up* candidates of an
   asymmetric configuration that reads as a mirror pair's partial move: robot
   a moved back k free ticks (each raising the cost of P by one) gives a
   configuration S with a reflection that maps a to another robot b and fixes
   P, where a's move ranks first (before consistency); b's candidate the mirror
   way is then a catch-up candidate, smaller k first.  Then the others, by: the *trail* of the robot and its images (how
   far they can be moved back together along their paths: how far a pair may
   already have come; longest first, and among those with a trail the farthest
   destination first; symmetric configurations only), the optimal
   polygons left after the first tick (fewest first), the symmetries after it
   (most first), the distance, the view of the robot, and last the signature of
   P (its vertices seen from the robots of smallest view).
4. The first candidate in that order that is *consistent* fixes P: its first
   tick leaves P the only optimal polygon, or the plan of the configuration
   after that tick fixes P again and either moves the robot on to the same
   vertex or moves others only, which can move at the same time as the rest of
   the robot's move (the check of rule 5, on all of them); and every snapshot
   on the way fixes P again, with movers that pass the check of rule 5 together
   with what is left of the moves still under way.
5. The robots with candidates of the same rank towards P (images of one
   another under a symmetry) move together, if every partial progress of
   theirs keeps them apart, lowers the cost of P tick by tick and leaves no
   symmetry that moves P; otherwise the next candidate is tried.

Why the polygon stays fixed under ASYNC: a tick that lowers the cost of P by
one cannot make a non-optimal polygon optimal (a tick changes any cost by at
most one), so the optimal polygons only ever shrink towards P; once P is the
only one, every later snapshot fixes P again, and rules 4 and 5 cover the
ticks before that.  Why rule 3 puts catch-up and trails first: a mirror pair
that the adversary has moved unequally, or equally part of the way, has robots
that may still hold moves from an earlier snapshot, and no oblivious robot can
see them.  Ranking by the pair's progress (the lagging partner catches up, the
pair with the longer trail goes on) makes the snapshots on the way choose that
pair and its polygon again, where the greedy rank (fewest polygons left) chose
another pair or polygon and left the pending moves inconsistent (0,1,3,4 @ 16).
"""

from __future__ import annotations

import functools
from itertools import product

from model.algorithms.circle import Move, Plan, _free
from model.algorithms.frame import CircleView, Decision, SegmentView
from model.algorithms.line import OneDimMinSumL
from model.algorithms.options import resolve_options
from model.costs import is_invariant, polygon_through
from model.geometry import IDENTITY, Ring
from model.symmetry import symmetry_group
from model.views import view, view_minus, view_plus

ROUTINE = "RepairedMinSumC"


def tick_polygons(ring: Ring) -> tuple[tuple[int, ...], ...]:
    """Every regular n-gon with its vertices on ticks: one per rotation in [0, m/n)."""
    return tuple(polygon_through(ring, r) for r in range(ring.side))


def optimal_tick_polygons(ring: Ring) -> tuple[tuple[tuple[int, ...], ...], int]:
    """The tick polygons of least matching cost, and that cost (D*, by Results r-02 and r-2:value)."""
    costs = {p: _cost(ring.positions, p, ring.ticks) for p in tick_polygons(ring)}
    best = min(costs.values())
    return tuple(p for p, c in costs.items() if c == best), best


def _cost(positions, poly, m: int) -> int:
    """``costs.matching_cost`` with its arithmetic inlined: this runs in the innermost loop of every plan."""
    ps, vs = sorted(positions), sorted(poly)
    n = len(ps)
    best = None
    for s in range(n):
        tot = 0
        for j in range(n):
            d = (ps[j] - vs[(j + s) % n]) % m
            tot += d if d + d <= m else m - d
        if best is None or tot < best:
            best = tot
    return best


def _symmetries(positions, m: int) -> tuple:
    """``symmetry_group`` of the robots at ``positions``, with a quick answer for the usual asymmetric case:
    a symmetry maps the cyclic sequence of gaps onto itself or onto its reverse."""
    ps = sorted(positions)
    n = len(ps)
    gaps = [(ps[(i + 1) % n] - ps[i]) % m for i in range(n)]
    if m < 256:
        g = bytes(gaps)
        if g not in (g + g)[1:-1] and g not in bytes(gaps[::-1]) * 2:
            return (IDENTITY,)
    return symmetry_group(Ring(m, tuple(ps)))


def _moved(positions: tuple[int, ...], j: int, y: int) -> tuple[int, ...]:
    return positions[:j] + (y,) + positions[j + 1:]


def _signature(ring: Ring, poly: tuple[int, ...], vs) -> tuple:
    """The polygon's vertices as the robots of smallest view see them: equal only for symmetric images."""
    m, p = ring.ticks, ring.positions
    out = []
    for i in range(ring.n):
        for o, side_view in ((1, view_plus), (-1, view_minus)):
            if side_view(ring, i) == vs[i]:
                out.append((vs[i], tuple(sorted((o * (v - p[i])) % m for v in poly))))
    return min(out)


def _candidates(ring: Ring, poly: tuple[int, ...], optimal, best: int):
    """(optimal polygons left after the first tick, symmetries after it, Move) of every candidate towards ``poly``."""
    m, p = ring.ticks, ring.positions
    occupied = set(p)
    verts = set(poly)
    out = []
    for j, x in enumerate(p):
        for d in (1, -1):
            y = (x + d) % m
            if y in occupied:
                continue
            after = _moved(p, j, y)
            if _cost(after, poly, m) != best - 1:
                continue
            dist = next(k for k in range(1, m + 1) if (x + d * k) % m in verts)
            if not _free(ring, j, d, dist, True):
                continue
            # Wherever the adversary stops it, the robot must not leave a symmetry that moves the polygon:
            # the robots would then fix its images too (the I1'' -> I3/I6 runs of AsymM1dMinSumC).
            if not all(is_invariant(poly, _symmetries(_moved(p, j, (x + d * k) % m), m), m) for k in range(1, dist + 1)):
                continue
            still = sum(1 for q in optimal if _cost(after, q, m) == best - 1)
            out.append((still, len(_symmetries(after, m)), Move(j, (x + d * dist) % m, d, dist)))
    return out


def _trail(ring: Ring, poly, group, j: int, d: int, cost: int) -> int:
    """How far robot ``j`` and its images under ``group`` can be moved back together, each tick back
    raising the cost of ``poly`` by one per robot, without meeting: how far they may have come."""
    m, p = ring.ticks, ring.positions
    movers = {}
    for g in group:
        movers[p.index(g.apply(p[j], m))] = g.sign * d
    k = 0
    while k < m:
        pos = list(p)
        for r, e in movers.items():
            pos[r] = (p[r] - e * (k + 1)) % m
        if len(set(pos)) < len(pos) or _cost(pos, poly, m) != cost + len(movers) * (k + 1):
            break
        k += 1
    return k


def _lagging(ring: Ring, optimal, best: int):
    """The catch-up candidates of rule 3, as (lag, P, b, direction of b).

    The configuration is read as a mirror pair's partial move: robot ``a`` moved back ``lag`` ticks along
    free ticks (each raising the cost of P by one) gives a configuration S with a reflection that maps
    ``a`` to another robot ``b`` and fixes P, and ``a``'s move ranks first in S (``_leads``); ``b`` then
    moves the mirror way."""
    m, p = ring.ticks, ring.positions
    occupied = set(p)
    out = []
    for a, x in enumerate(p):
        for d in (1, -1):
            live = set(optimal)
            for k in range(1, m):
                z = (x - d * k) % m
                if z in occupied:
                    break
                back = _moved(p, a, z)
                live = {q for q in live if _cost(back, q, m) == best + k}
                if not live:
                    break
                for g in _symmetries(back, m):
                    if g.sign == -1 and g.apply(z, m) != z:
                        s = Ring(m, tuple(sorted(back)))
                        out.extend((k, q, p.index(g.apply(z, m)), -d) for q in live
                                   if is_invariant(q, (g,), m) and _leads(s, q, z, d))
    return out


def _static_key(ring: Ring, poly, group, still: int, sym: int, mv: Move, best: int) -> tuple:
    """Ranks (t), (a), (b), (c) of a candidate (docs/repaired-algorithm.md); the trail counts only in a
    symmetric configuration, where a pair that has come part of the way may still be moving."""
    tr = _trail(ring, poly, group, mv.robot, mv.direction, best) if len(group) > 1 else 0
    return (-tr, -mv.distance if tr else 0, still, -sym, mv.distance)


def _leads(ring: Ring, poly, x: int, d: int) -> bool:
    """Whether the robot at ``x`` moving ``d`` towards ``poly`` ranks first in ``ring`` (before consistency):
    only then can a catch-up configuration have come from ``ring`` by its move."""
    group = symmetry_group(ring)
    optimal, best = optimal_tick_polygons(ring)
    keys = []
    for q in optimal:
        if is_invariant(q, group, ring.ticks):
            for still, sym, mv in _candidates(ring, q, optimal, best):
                key = _static_key(ring, q, group, still, sym, mv, best)
                keys.append((key, q, ring.positions[mv.robot], mv.direction))
    if not keys:
        return False
    top = min(k[0] for k in keys)
    return any(k == (top, poly, x, d) for k in keys)


def _together(ring: Ring, poly: tuple[int, ...], cost: int, moves: tuple[Move, ...], ahead: bool = False) -> bool:
    """Whether robots that move at once stay safe however far each has got: no two on one tick, every
    tick lowering the cost of ``poly`` by one, no symmetry that moves it, and (with ``ahead``, for a robot
    left to finish its move while others start theirs) every snapshot on the way passing ``_fits``."""
    m, p = ring.ticks, ring.positions
    for ks in product(*(range(mv.distance + 1) for mv in moves)):
        if not any(ks):
            continue
        pos = list(p)
        for mv, k in zip(moves, ks):
            pos[mv.robot] = (p[mv.robot] + mv.direction * k) % m
        if len(set(pos)) < len(pos) or _cost(pos, poly, m) != cost - sum(ks):
            return False
        if not is_invariant(poly, _symmetries(pos, m), m):
            return False
        seen = Ring(m, tuple(sorted(pos)))
        if ahead and not seen.is_uniform() and not _fits(seen, poly, cost - sum(ks), moves, ks, pos):
            return False
    return True


def _fits(seen: Ring, poly, cost: int, moves: tuple[Move, ...], ks, pos) -> bool:
    """Whether the plan of a snapshot taken on the way fixes ``poly`` again and its movers are safe
    together with what is left of the moves still under way (robots that looked earlier)."""
    nxt = plan(seen)
    if nxt.polygon != poly:
        return False
    left = {}
    for mv, k in zip(moves, ks):
        if k < mv.distance:
            j = seen.positions.index(pos[mv.robot])
            left[j] = Move(j, mv.target, mv.direction, mv.distance - k)
    for mv in nxt.moves:
        if mv.robot in left:
            if (mv.target, mv.direction) != (left[mv.robot].target, left[mv.robot].direction):
                return False
        else:
            left[mv.robot] = mv
    return len(left) < 2 or _together(seen, poly, cost, tuple(left.values()))


def plan(ring: Ring) -> Plan:
    """The repaired algorithm's decision for every robot of ``ring`` (coordinates of ``ring``)."""
    return _plan_at(ring.ticks, ring.positions)


@functools.lru_cache(maxsize=1 << 17)
def _plan_at(ticks: int, positions: tuple[int, ...]) -> Plan:
    """``plan`` of one exact configuration: a pure function, so its value is kept; the lookahead of rule 4
    asks for the same snapshots over and over, and D* falls along every chain of plans, so none comes
    back here unfinished."""
    ring = Ring(ticks, positions)
    if ring.is_uniform():
        return Plan("done", 0, ring.positions, ())
    group = symmetry_group(ring)
    optimal, best = optimal_tick_polygons(ring)
    admissible = [q for q in optimal if is_invariant(q, group, ring.ticks)]
    if not admissible:
        return Plan("stop:no-invariant-polygon", None, (), ())
    vs = [view(ring, i) for i in range(ring.n)]
    fv = [view_plus(ring, i) for i in range(ring.n)]
    ranked = []
    if len(group) == 1:
        for k, q, b, e in _lagging(ring, optimal, best):
            for still, sym, mv in _candidates(ring, q, optimal, best):
                if mv.robot == b and mv.direction == e:
                    ranked.append(((0, k, still, -sym, mv.distance, vs[mv.robot]), _signature(ring, q, vs),
                                   (fv[mv.robot], -mv.direction), q, mv))
    for poly in admissible:
        sig = _signature(ring, poly, vs)
        for still, sym, mv in _candidates(ring, poly, optimal, best):
            # The frame's own clockwise breaks the ties the view cannot (a robot on a line of symmetry
            # with two mirror-image moves): that choice is the adversary's, through the frame.
            key = (1,) + _static_key(ring, poly, group, still, sym, mv, best) + (vs[mv.robot],)
            ranked.append((key, sig, (fv[mv.robot], -mv.direction), poly, mv))
    ranked.sort(key=lambda r: r[:3])
    m = ring.ticks
    for rank, sig, _, poly, mv in ranked:
        if rank[-4] != 1:  # rank (a), the optimal polygons left after the first tick
            after = Ring(m, tuple(sorted(_moved(ring.positions, mv.robot, (ring.positions[mv.robot] + mv.direction) % m))))
            key = after.positions
            nxt = plan(after)
            if nxt.routine != ROUTINE or nxt.polygon != poly:
                continue
            if mv.distance > 1:
                # The robot has not arrived: the next plan must move it on to the same vertex, or leave it
                # be while its movers and the rest of its move stay safe together (rule 5's check).
                j = key.index((ring.positions[mv.robot] + mv.direction) % m)
                cont = nxt.move_of(j)
                if cont is None:
                    rest = Move(j, mv.target, mv.direction, mv.distance - 1)
                    if not _together(after, poly, best - 1, (rest,) + nxt.moves, True):
                        continue
                elif (cont.target, cont.direction) != (mv.target, mv.direction):
                    continue
        moves = {}
        for r2, s2, _, q2, mv2 in ranked:
            if r2 == rank and s2 == sig and q2 == poly and mv2.robot not in moves:
                moves[mv2.robot] = mv2
        if len(moves) > 1 and not _together(ring, poly, best, tuple(moves.values())):
            continue
        return Plan(ROUTINE, None, poly, tuple(moves[j] for j in sorted(moves)))
    return Plan("stop:no-candidate", None, (), ())


def decide(view_: CircleView) -> Decision | None:
    """One robot's Look-Compute: its view in its own frame -> a move in that frame, or None."""
    ring = Ring(view_.ticks, view_.offsets)
    p = plan(ring)
    mv = p.move_of(ring.positions.index(0))
    if mv is None:
        return None
    return Decision(mv.target, mv.direction, p.polygon, p.routine)


class Repaired:
    """``--algorithm repaired`` (``model.algorithms.protocol``): ``decide`` on the circle, 1dMinSumL as the
    default options read it on the segment.  It takes no options (it is not the paper's text), and it is
    not grid-independent: its decision on a refined grid is not always the scaled one
    (tests/test_grid_independence.py pins where)."""

    grid_independent = False
    _line = OneDimMinSumL(resolve_options())

    def decide_circle(self, view: CircleView) -> Decision | None:
        return decide(view)

    def decide_segment(self, view: SegmentView) -> Decision | None:
        return self._line.decide(view)


REPAIRED = Repaired()
