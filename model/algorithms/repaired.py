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
3. Candidates are ranked by: the optimal polygons left after the first tick
   (fewest first), the symmetries after it (most first: a mirror image that
   lags behind catches up), the distance, the view of the robot, and last the
   signature of P (its vertices seen from the robots of smallest view).
4. The first candidate in that order that is *consistent* fixes P: its first
   tick leaves P the only optimal polygon, or the plan of the configuration
   after that tick fixes P again and either moves the robot on to the same
   vertex or moves others only, which can move at the same time as the rest of
   the robot's move (the check of rule 5, on all of them).
5. The robots with candidates of the same rank towards P (images of one
   another under a symmetry) move together, if every partial progress of
   theirs keeps them apart, lowers the cost of P tick by tick and leaves no
   symmetry that moves P; otherwise the next candidate is tried.

Why the polygon stays fixed under ASYNC: a tick that lowers the cost of P by
one cannot make a non-optimal polygon optimal (a tick changes any cost by at
most one), so the optimal polygons only ever shrink towards P; once P is the
only one, every later snapshot fixes P again, and rules 4 and 5 cover the
ticks before that.
"""

from __future__ import annotations

from itertools import product

from model.algorithms.circle import Move, Plan, _free
from model.algorithms.frame import CircleView, Decision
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


def _together(ring: Ring, poly: tuple[int, ...], cost: int, moves: tuple[Move, ...], memo: dict | None = None) -> bool:
    """Whether robots that move at once stay safe however far each has got: no two on one tick, every
    tick lowering the cost of ``poly`` by one, no symmetry that moves it, and (with ``memo``, for a robot
    left to finish its move while others start theirs) every snapshot on the way fixing ``poly`` again."""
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
        if memo is not None and not seen.is_uniform() and _plan_of(seen, memo).polygon != poly:
            return False
    return True


def _plan_of(ring: Ring, memo: dict) -> Plan:
    """``plan(ring)``, computed once per top-level decision."""
    key = ring.positions
    if key not in memo:
        memo[key] = None  # D* falls along every chain of plans, so none comes back here unfinished
        memo[key] = plan(ring, memo)
    return memo[key]


def plan(ring: Ring, memo: dict | None = None) -> Plan:
    """The repaired algorithm's decision for every robot of ``ring`` (coordinates of ``ring``)."""
    memo = {} if memo is None else memo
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
    for poly in admissible:
        sig = _signature(ring, poly, vs)
        for still, sym, mv in _candidates(ring, poly, optimal, best):
            # The frame's own clockwise breaks the ties the view cannot (a robot on a line of symmetry
            # with two mirror-image moves): that choice is the adversary's, through the frame.
            ranked.append(((still, -sym, mv.distance, vs[mv.robot]), sig, (fv[mv.robot], -mv.direction), poly, mv))
    ranked.sort(key=lambda r: r[:3])
    m = ring.ticks
    for rank, sig, _, poly, mv in ranked:
        if rank[0] != 1:
            after = Ring(m, tuple(sorted(_moved(ring.positions, mv.robot, (ring.positions[mv.robot] + mv.direction) % m))))
            key = after.positions
            nxt = _plan_of(after, memo)
            if nxt.routine != ROUTINE or nxt.polygon != poly:
                continue
            if mv.distance > 1:
                # The robot has not arrived: the next plan must move it on to the same vertex, or leave it
                # be while its movers and the rest of its move stay safe together (rule 5's check).
                j = key.index((ring.positions[mv.robot] + mv.direction) % m)
                cont = nxt.move_of(j)
                if cont is None:
                    rest = Move(j, mv.target, mv.direction, mv.distance - 1)
                    if not _together(after, poly, best - 1, (rest,) + nxt.moves, memo):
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
