"""The repaired algorithm on real positions (``--algorithm repaired-real``; docs/repaired-algorithm.md).

The rule of ``repaired`` restated for robots that can be stopped anywhere: every position is an exact
fraction of a turn (a ``Fraction`` in [0, 1)), and no step counts ticks.  The view's grid is used once,
to turn the view into fractions of a turn and the decision back into ticks; so the decision on
(k·C, k·m) is k times the decision on (C, m) by construction.

The tick notions of ``repaired`` and what replaces each (the arguments are in the doc):

* "the optimal polygons on ticks" -> the polygon family ``F``: the polygons through a robot or its
  antipode (the breakpoints of the piecewise-linear cost, where D* is attained), the invariant
  polygons of every symmetry of the configuration, and those of every *reading* (a configuration one
  robot moved back along its free arc has a reflection mapping it to another robot);
  the optimal set itself is the exact union of optimal points and flat intervals (``repaired_geometry``).
* "the first tick lowers the cost of P by one" -> the one-sided derivative of the cost is -1, and
  "every tick of the path does" -> the cost on arrival is the cost minus the distance (the cost is
  1-Lipschitz in each robot, so the end point decides the whole path);
* "wherever the adversary stops it, no symmetry moves P" -> the finitely many points of the path where
  the configuration is symmetric, solved exactly (``symmetric_stops``); for several movers, the
  symmetric subsets of their box of partial progress, by exact linear algebra (``repaired_boxes``);
* "moved back k free ticks" (trail, catch-up) -> moved back by a real t, with the last t where the cost
  rises at the full rate found from the cost's linear pieces;
* "the snapshot after the first tick" (lookahead) -> the decision at every sample point of the path:
  its breakpoints (``path_events``) and the midpoint of each open piece between them, each decided by
  the checked rule under the hypothesis that the move being checked is consistent (``plan``), so that
  the chain of lookaheads ends.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction

from model.algorithms.repaired_boxes import symmetric_box_moves_polygon
from model.algorithms.frame import CircleView, Decision, SegmentView
from model.algorithms.line import OneDimMinSumL
from model.algorithms.options import resolve_options
from model.algorithms.repaired_geometry import (
    HALF, ONE, Sym, canonical_rotation, cost, cost_end_of_full_rate, d_star, invariant_offsets,
    is_invariant, moved, optimal_set, rate, symmetries, vertices, view, view_plus,
)

ROUTINE = "RepairedRealMinSumC"


@dataclass(frozen=True)
class RMove:
    robot: int
    target: Fraction
    direction: int
    distance: Fraction


@dataclass(frozen=True)
class RPlan:
    routine: str
    theta: Fraction | None
    moves: tuple[RMove, ...]

    def move_of(self, robot: int) -> RMove | None:
        for mv in self.moves:
            if mv.robot == robot:
                return mv
        return None


DONE = RPlan("done", None, ())


def _free_to(pos, j: int, d: int, dist: Fraction) -> bool:
    """No other robot on the arc from robot j, ``dist`` in direction d, its end included."""
    x = pos[j]
    return all(k == j or not (0 < (d * (q - x)) % ONE <= dist) for k, q in enumerate(pos))


def _free_back(pos, j: int, d: int) -> Fraction:
    """The length of the free arc behind robot j (direction -d), up to the next robot, excluded."""
    x = pos[j]
    return min((d * (x - q)) % ONE for k, q in enumerate(pos) if k != j)


def _nearest_vertex(x: Fraction, d: int, theta: Fraction, n: int) -> Fraction:
    return min(f for v in vertices(theta, n) if (f := (d * (v - x)) % ONE) > 0)


def symmetric_stops(pos, j: int, d: int, dist: Fraction) -> list[Fraction]:
    """Every t in [0, dist] at which robot j moved t in direction d leaves a symmetric configuration.

    A symmetry of the moved configuration maps robot j to some robot b: a reflection with axis sum
    y + p_b, or (b = j) a reflection through y, or a rotation; each pins y by one linear equation in the
    positions of the others (a pair a, c they map onto each other), so the candidates are finite and
    each is checked exactly."""
    x = pos[j]
    return sorted(t for y in _symmetric_points(tuple(pos), j) if (t := (d * (y - x)) % ONE) <= dist)


@functools.lru_cache(maxsize=1 << 15)
def _symmetric_points(pos, j: int) -> tuple[Fraction, ...]:
    """The points y of the circle where robot j at y leaves a symmetric configuration."""
    others = [q for k, q in enumerate(pos) if k != j]
    ys = set()
    for a in others:
        for c in others:
            for b in others:
                ys.add((a + c - b) % ONE)  # reflection j <-> b with a <-> c
                ys.add((b + a - c) % ONE)  # rotation taking c to a and b to j
            ys.add(((a + c) / 2) % ONE)
            ys.add(((a + c) / 2 + Fraction(1, 2)) % ONE)
    others_set = set(others)
    return tuple(sorted(y for y in ys if y not in others_set and len(symmetries(moved(pos, j, y))) > 1))


def path_events(pos, j: int, d: int, dist: Fraction, theta: Fraction) -> list[Fraction]:
    """The breakpoints of robot j's path where the lookahead looks (as distances t in [0, dist]): the
    points where the moving robot meets, up to a multiple of 1/(2n), another robot or a vertex of P.
    There the polygons through a robot or its antipode change their assignment and the cost terms of P
    break.  They depend on where the others are, not on where the robot is, so a snapshot further
    along the path finds the same ones ahead of it.  (The symmetric points of the path are checked
    apart, by ``symmetric_stops``; as lookahead points they would let two robots that approach a
    mirror position look ahead at each other's ever closer symmetric points without end.)"""
    n, x = len(pos), pos[j]
    step = Fraction(1, 2 * n)
    ts = set()
    for a in [q for k, q in enumerate(pos) if k != j] + [theta]:
        t = (d * (a - x)) % step
        while t <= dist:
            ts.add(t)
            t += step
    return sorted(ts)


def path_samples(pos, j: int, d: int, dist: Fraction, theta: Fraction) -> list[Fraction]:
    """Where the lookahead looks (distances t in (0, dist]): every breakpoint of the path ahead
    (``path_events``, the arrival included) and the midpoint of every open piece between two.  The
    adversary can stop the robot at any of them, so each snapshot is checked, not the first alone: a
    plan that holds after the first breakpoint can change at the second (0,2,12,18 @ 32)."""
    ev = sorted(set(path_events(pos, j, d, dist, theta)) | {Fraction(0), dist})
    out = set(ev[1:])
    out.update((a + b) / 2 for a, b in zip(ev, ev[1:]))
    return sorted(out)


def family(pos, group) -> dict[Fraction, frozenset[int]]:
    """The polygon family F (module docstring): offset in [0, 1/n) -> the robots that may move towards
    it.  A robot may aim only at a polygon that its own move does not carry away: one through (the
    antipode of) another robot, an invariant polygon of the configuration (not for a robot on the axis,
    whose move leaves no reading behind), or that of a reading of its own partial move.  Otherwise a
    robot could chase a polygon that moves with it (half of the axis of a reading that it is part of)."""
    n = len(pos)
    side = Fraction(1, n)
    out: dict[Fraction, set[int]] = {}
    for j, x in enumerate(pos):
        for q in (x % side, (x + HALF) % side):
            out.setdefault(q, set()).update(k for k in range(n) if k != j)
    for g in group:
        off_axis = {k for k, x in enumerate(pos) if g.apply(x) != x}
        for q in invariant_offsets(g, n):
            out.setdefault(q, set()).update(off_axis)
    for _, a, _, s in readings(pos):
        for q in invariant_offsets(Sym(-1, s), n):
            out.setdefault(q, set()).add(a)
    return {q: frozenset(v) for q, v in out.items()}


def readings(pos):
    """Every way to read ``pos`` as a mirror pair's partial move: (t, a, d, s) such that robot a moved
    back t (0 < t, along its free arc) gives a configuration with the reflection x -> s - x mapping a to
    another robot.  The axis is pinned by a third robot and its image, so t comes from finitely many
    linear equations."""
    n = len(pos)
    out = []
    for a, x in enumerate(pos):
        rest = [q for k, q in enumerate(pos) if k != a]
        for d in (1, -1):
            lb = _free_back(pos, a, d)
            seen = set()
            for b in rest:
                c = next(q for q in rest if q != b) if n > 2 else None
                for e in rest:
                    if c is None or e == b:
                        continue
                    z = (c + e - b) % ONE
                    t = (d * (x - z)) % ONE
                    if not 0 < t < lb or (t, b) in seen:
                        continue
                    s = (z + b) % ONE
                    back = moved(pos, a, z)
                    if set(back) == {(s - q) % ONE for q in back}:
                        seen.add((t, b))
                        out.append((t, a, d, s))
    return out


def _candidates(pos, theta: Fraction, best: Fraction, opt, allowed):
    """(optimal set left after the robot starts, Move) of every candidate towards the polygon ``theta``
    among the robots ``allowed`` to aim at it (``family``)."""
    n = len(pos)
    out = []
    for j, x in enumerate(pos):
        if j not in allowed:
            continue
        for d in (1, -1):
            if rate(pos, j, d, theta) != -1:
                continue
            dist = _nearest_vertex(x, d, theta, n)
            if not _free_to(pos, j, d, dist):
                continue
            y = (x + d * dist) % ONE
            if cost(moved(pos, j, y), theta) != best - dist:
                continue
            if not all(is_invariant(theta, symmetries(moved(pos, j, (x + d * t) % ONE)), n)
                       for t in symmetric_stops(pos, j, d, dist) if t > 0):
                continue
            out.append((_left(pos, j, d, opt), RMove(j, y, d, dist)))
    return out


def _left(pos, j: int, d: int, opt) -> tuple[int, int]:
    """Rank (a): the optimal set once robot j has started in direction d, as (flat intervals, points):
    the members of the optimal set whose cost falls at the full rate (the others fall behind at once)."""
    pts, ivs = opt
    n = len(pos)
    side = Fraction(1, n)
    ni = sum(1 for lo, hi in ivs if rate(pos, j, d, (lo + (hi - lo) / 2) % side) == -1)
    npt = sum(1 for q in pts if rate(pos, j, d, q) == -1)
    return ni, npt


def _movers_of(pos, group, j: int, d: int) -> dict[int, int]:
    out = {}
    for g in group:
        y = g.apply(pos[j])
        out[pos.index(y)] = g.sign * d
    return out


def _trail(pos, theta, group, j: int, d: int, c: Fraction) -> Fraction:
    """How far robot j and its images can be moved back together with the cost of the polygon rising at
    the full rate (one per robot) and no two meeting: how far a symmetric group may have come."""
    movers = _movers_of(pos, group, j, d)
    return cost_end_of_full_rate(pos, {r: -e for r, e in movers.items()}, theta, c)


def _static_key(pos, theta, group, left, mv: RMove, best) -> tuple:
    tr = _trail(pos, theta, group, mv.robot, mv.direction, best) if len(group) > 1 else Fraction(0)
    return (-tr, -mv.distance if tr else 0, left, mv.distance)


def _admissible(pos, group):
    n = len(pos)
    best = d_star(pos)
    opt = optimal_set(pos, best)
    fam = family(pos, group)
    adm = {q: fam[q] for q in sorted(fam) if _in_optimal(q, opt, n) and is_invariant(q, group, n)}
    return best, opt, adm


def _in_optimal(q, opt, n) -> bool:
    pts, ivs = opt
    side = Fraction(1, n)
    return q in pts or any(lo < q < hi or lo < q + side < hi for lo, hi in ivs)


def _leads(pos, theta, x, d) -> bool:
    """Whether the robot at ``x`` moving ``d`` towards ``theta`` is among the movers that the ranking
    alone takes in the symmetric configuration ``pos`` (rule 5's check of movers together included,
    consistency not).  Not "ranks first by the key": when the first pair fails rule 5 the pair that
    does move is the one a run can have under way (0,2,14,16 @ 32: the pair 0, 16 ranks first, the
    pair 2, 14 moves, and reading 0,3,12,16 as the other pair's move deadlocked the start)."""
    srt = tuple(sorted(pos))
    p = plan(srt, False)  # a symmetric pos has no catch-up candidates, so this does not recurse
    return p.routine == ROUTINE and p.theta == theta and any(
        srt[mv.robot] == x and mv.direction == d for mv in p.moves)


def _lagging(pos, best):
    """The catch-up candidates: (lag, polygon, robot b, its direction)."""
    n = len(pos)
    out = []
    for t, a, d, s in readings(pos):
        z = (pos[a] - d * t) % ONE
        back = moved(pos, a, z)
        b = pos.index((s - z) % ONE)
        for q in invariant_offsets(Sym(-1, s), n):
            if cost(pos, q) == best and cost(back, q) == best + t and _leads(back, q, z, d):
                out.append((t, q, b, -d))
    return out


def _signature(pos, theta, vs) -> tuple:
    n = len(pos)
    out = []
    poly = vertices(theta, n)
    for i, x in enumerate(pos):
        for o in (1, -1):
            if view_plus(pos, i, o) == vs[i]:
                out.append((vs[i], tuple(sorted((o * (v - x)) % ONE for v in poly))))
    return min(out)


@functools.lru_cache(maxsize=1 << 15)
def together(pos, theta, c: Fraction, moves: tuple[RMove, ...], ahead: bool = False) -> bool:
    """Whether robots that move at once stay safe however far each has got (rule 5): no two meet, the
    cost of the polygon falls by the progress made (decided at the far corner of the box of partial
    progress: the cost is 1-Lipschitz in each robot), and no symmetric point of the box moves the
    polygon (``repaired_boxes``).  With ``ahead``, the snapshots at the sample points of the box must also fix
    the polygon again, with movers safe together with what is left of the moves under way."""
    n = len(pos)
    for a in moves:
        for b in moves:
            if a.robot < b.robot and a.direction == -b.direction:
                gap = (a.direction * (pos[b.robot] - pos[a.robot])) % ONE
                if a.distance + b.distance >= gap:
                    return False
    end = list(pos)
    for mv in moves:
        end[mv.robot] = mv.target
    if len(set(end)) < n or cost(tuple(end), theta) != c - sum(mv.distance for mv in moves):
        return False
    if symmetric_box_moves_polygon(pos, moves, theta):
        return False
    if ahead:
        for ks in _box_samples(pos, moves, theta):
            if not any(ks):
                continue
            p2 = list(pos)
            for mv, k in zip(moves, ks):
                p2[mv.robot] = (pos[mv.robot] + mv.direction * k) % ONE
            if not _fits(tuple(p2), theta, c - sum(ks), moves, ks):
                return False
    return True


def _box_samples(pos, moves, theta):
    """Sample points of the box of partial progress: each mover at each of its breakpoints
    (``path_events``, with its start and its far end), the others all at the start or all arrived.
    Not every point of the box: the doc says what this leaves out."""
    axes = []
    for mv in moves:
        ev = set(path_events(pos, mv.robot, mv.direction, mv.distance, theta)) | {Fraction(0), mv.distance}
        axes.append(sorted(ev))
    pts = set()
    q = len(moves)
    for j, ax in enumerate(axes):
        for k in ax:
            for rest in (0, 1):
                pts.add(tuple(k if i == j else (axes[i][-1] if rest else 0) for i in range(q)))
    return sorted(pts)


def _fits(p2, theta, c, moves, ks) -> bool:
    order = sorted(range(len(p2)), key=lambda i: p2[i])
    srt = tuple(p2[i] for i in order)
    if len(set(srt)) < len(srt):
        return False
    idx = {i: k for k, i in enumerate(order)}
    nxt = plan(srt, False)
    if srt == tuple(sorted(vertices(theta, len(srt)))):
        return True
    if nxt.routine != ROUTINE or nxt.theta != theta:
        return False
    left = {}
    for mv, k in zip(moves, ks):
        if k < mv.distance:
            j = idx[mv.robot]
            left[j] = RMove(j, mv.target, mv.direction, mv.distance - k)
    for mv in nxt.moves:
        if mv.robot in left:
            if (mv.target, mv.direction) != (left[mv.robot].target, left[mv.robot].direction):
                return False
        else:
            left[mv.robot] = mv
    return len(left) < 2 or together(srt, theta, c, tuple(left.values()))


def plan(pos: tuple[Fraction, ...], checked: bool = True, assumed: frozenset = frozenset()) -> RPlan:
    """The decision for every robot of the configuration ``pos`` (sorted fractions of a turn).

    ``checked=False`` is the ranking alone (rule 4 skipped).  ``assumed`` is the lookahead's
    hypothesis: the moves (target, direction, polygon) whose consistency is being checked further up
    the chain, taken as consistent here.  Without it the checked rule does not end on the real circle:
    the snapshot's continuation of the move is checked at snapshots ever closer to the next breakpoint,
    and two robots that approach a position pinned by each other look at each other's ever closer
    points (0,1,2.5,14.5 @ 16); with it every step of the chain adds a move to the hypothesis, and
    a chain that comes back to a move it is checking accepts it (coinductively, as a bisimulation check
    does; the rule is not monotone, so nothing proves this is a greatest fixed point).  The robot's own
    decision is the one with no hypothesis."""
    cpos, alpha, i0 = canonical_rotation(pos)
    n = len(pos)
    side = Fraction(1, n)
    # the hypothesis only matters to the checked rule; dropping it otherwise keeps one cache entry
    ca = frozenset(((t - alpha) % ONE, d, (q - alpha) % side) for t, d, q in assumed if checked)
    p = _plan_at(cpos, checked, ca)
    return RPlan(p.routine, None if p.theta is None else (p.theta + alpha) % side,
                 tuple(RMove((mv.robot + i0) % n, (mv.target + alpha) % ONE, mv.direction, mv.distance)
                       for mv in p.moves))


@functools.lru_cache(maxsize=1 << 16)
def _plan_at(pos: tuple[Fraction, ...], checked: bool, assumed: frozenset = frozenset()) -> RPlan:
    ranked = _ranked(pos)
    if isinstance(ranked, RPlan):
        return ranked
    best = d_star(pos)
    for q, left, mv, moves in ranked:
        # rule 5 before rule 4, the dearer check: the rule takes a candidate only if it passes both
        if len(moves) > 1 and not together(pos, q, best, moves):
            continue
        if checked and left != (0, 1) and not _consistent(pos, q, best, mv, assumed):
            continue
        return RPlan(ROUTINE, q, moves)
    return RPlan("stop:no-candidate", None, ())


@functools.lru_cache(maxsize=1 << 16)
def _ranked(pos: tuple[Fraction, ...]):
    """The candidates of ``pos`` in rank order, each with its movers (rule 5); or the plan when there
    is nothing to rank.  Kept apart from the lookahead's hypothesis, so that every hypothesis under
    which one configuration is planned shares it."""
    n = len(pos)
    side = Fraction(1, n)
    if all((pos[(i + 1) % n] - pos[i]) % ONE == side for i in range(n)):
        return DONE
    group = symmetries(pos)
    best, opt, adm = _admissible(pos, group)
    if not adm:
        return RPlan("stop:no-invariant-polygon", None, ())
    vs = [view(pos, i) for i in range(n)]
    fv = [view_plus(pos, i, 1) for i in range(n)]
    ranked = []
    if len(group) == 1:
        for t, q, b, e in _lagging(pos, best):
            if q not in adm:
                continue
            for left, mv in _candidates(pos, q, best, opt, adm[q]):
                if mv.robot == b and mv.direction == e:
                    ranked.append(((0, t, left, mv.distance, vs[mv.robot]), _signature(pos, q, vs),
                                   (fv[mv.robot], -mv.direction), q, left, mv))
    for q, allowed in adm.items():
        sig = _signature(pos, q, vs)
        for left, mv in _candidates(pos, q, best, opt, allowed):
            key = (1,) + _static_key(pos, q, group, left, mv, best) + (vs[mv.robot],)
            ranked.append((key, sig, (fv[mv.robot], -mv.direction), q, left, mv))
    ranked.sort(key=lambda r: r[:3])
    out = []
    for rank, sig, _, q, left, mv in ranked:
        moves = {}
        for r2, s2, _, q2, _, mv2 in ranked:
            if r2 == rank and s2 == sig and q2 == q and mv2.robot not in moves:
                moves[mv2.robot] = mv2
        out.append((q, left, mv, tuple(moves[j] for j in sorted(moves))))
    return tuple(out)


# How many moves the lookahead's hypothesis may hold: a chain longer than that compares its last
# snapshot with the ranking alone, which bounds the work (each step multiplies it by the samples).
DEPTH = 3


def _consistent(pos, q, best, mv: RMove, assumed: frozenset = frozenset()) -> bool:
    """Rule 4 on real positions: at every sample point of the path (``path_samples``) the decision of
    the snapshot fixes the polygon again and moves the robot on, or leaves it and moves others that are
    safe with the rest of its move.  The snapshot is decided by the checked rule under the hypothesis
    that this move is consistent (``plan``)."""
    key = (mv.target, mv.direction, q)
    if key in assumed:
        return True
    hyp = assumed | {key}
    return all(_snapshot_fits(pos, q, best, mv, t, hyp)
               for t in path_samples(pos, mv.robot, mv.direction, mv.distance, q))


def _snapshot_fits(pos, q, best, mv: RMove, t: Fraction, hyp: frozenset) -> bool:
    n = len(pos)
    y = (pos[mv.robot] + mv.direction * t) % ONE
    after = tuple(sorted(moved(pos, mv.robot, y)))
    if after == tuple(sorted(vertices(q, n))):
        return True
    nxt = plan(after, len(hyp) <= DEPTH, hyp)
    if nxt.routine != ROUTINE or nxt.theta != q:
        return False
    if t == mv.distance:
        return True
    j = after.index(y)
    cont = nxt.move_of(j)
    if cont is None:
        rest = RMove(j, mv.target, mv.direction, mv.distance - t)
        return together(after, q, best - t, (rest,) + nxt.moves, True)
    return (cont.target, cont.direction) == (mv.target, mv.direction)


def decide(view_: CircleView) -> Decision | None:
    """One robot's Look-Compute: its view in its own frame -> a move in that frame (exact points, in
    ticks of the view's grid), or None."""
    m = view_.ticks
    pos = tuple(Fraction(x, m) for x in view_.offsets)
    p = plan(pos)
    mv = p.move_of(0)
    if mv is None:
        return None
    n = len(pos)
    return Decision(_ticks(mv.target * m), mv.direction, tuple(_ticks(v * m) for v in vertices(p.theta, n)), ROUTINE)


def _ticks(x: Fraction) -> int | Fraction:
    return x.numerator if x.denominator == 1 else x


class RepairedReal:
    """``--algorithm repaired-real`` (``model.algorithms.protocol``): ``decide`` on the circle, 1dMinSumL as
    the default options read it on the segment; no options.  Grid-independent: every position is a
    fraction of a turn, so the grid only names the points (tests/test_grid_independence.py)."""

    grid_independent = True
    _line = OneDimMinSumL(resolve_options())

    def decide_circle(self, view: CircleView) -> Decision | None:
        return decide(view)

    def decide_segment(self, view: SegmentView) -> Decision | None:
        return self._line.decide(view)


REPAIRED_REAL = RepairedReal()
