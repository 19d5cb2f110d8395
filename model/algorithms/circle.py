"""Reference implementation of MinSumUniformCircleFormation (Algorithm alg:global-minsum).

The robot is oblivious: ``plan`` looks only at the configuration it is given
(in the observing robot's frame, where +1 is the frame's clockwise) and
classifies it afresh, exactly as alg:global-minsum does with R(t0); a robot
cannot tell the start from the middle of a run.  Dispatch:

* I1, |E'| = 1  -> AsymU1dMinSumC (alg:AsymU1dMinSumC)
* I1, |E'| > 1  -> AsymM1dMinSumC (alg:AsymM1dMinSumC)
* I2            -> SymU1dMinSumC  (alg:SymU1dMinSumC)
* I4            -> RotSymM1dMinSumC (alg:rotsym-minsum)
* I3, I6        -> stop (option ``unsolvable``)
* I5            -> stop (option ``i5``)

Every reading of an ambiguous line is an option of ``model.algorithms.options``.
``variant`` plants a known bug for the tests of the explorer; the paper's
algorithm is ``variant=None``.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.algorithms.frame import CircleView, Decision
from model.classes import class_of
from model.costs import anchored_costs, anchored_targets, polygon_through
from model.geometry import Ring
from model.symmetry import reflections, robots_on_line, rotation_order
from model.views import view, view_plus

VARIANTS = ("no_free_path", "longer_arc", "orientation_tie")


@dataclass(frozen=True)
class Move:
    robot: int
    target: int
    direction: int
    distance: int


@dataclass(frozen=True)
class Plan:
    """What the algorithm decides for a whole configuration, in its coordinates."""

    routine: str
    anchor: int | None
    polygon: tuple[int, ...]
    moves: tuple[Move, ...]

    def move_of(self, robot: int) -> Move | None:
        for mv in self.moves:
            if mv.robot == robot:
                return mv
        return None


def _route(ring: Ring, j: int, target: int, opt, variant) -> tuple[int, int] | None:
    """(direction, distance) of robot j's free path to ``target``, or None if it has none."""
    m, p = ring.ticks, ring.positions
    x = p[j]
    cw = (target - x) % m
    if cw == 0:
        return None
    ccw = m - cw
    if cw < ccw:
        routes = [(1, cw), (-1, ccw)]
    elif ccw < cw:
        routes = [(-1, ccw), (1, cw)]
    elif opt["antipodal"] == "frame":
        routes = [(1, cw), (-1, ccw)]
    else:
        return None
    if opt["path"] == "shortest":
        routes = routes[:1]
    for direction, dist in routes:
        if variant == "no_free_path" or _free(ring, j, direction, dist, opt["free_path"] == "closed"):
            if variant == "longer_arc":
                # Checks the arc it meant to take, then travels the other one.
                return -direction, m - dist
            return direction, dist
    return None


def _free(ring: Ring, j: int, direction: int, dist: int, closed: bool) -> bool:
    m, p = ring.ticks, ring.positions
    x = p[j]
    for k, q in enumerate(p):
        if k == j:
            continue
        off = (direction * (q - x)) % m
        if off < dist or (closed and off == dist):
            return False
    return True


def _candidates(ring: Ring, targets, opt, variant, exclude=()) -> list[Move]:
    out = []
    for j, t in enumerate(targets):
        if j in exclude:
            continue
        r = _route(ring, j, t, opt, variant)
        if r is not None:
            out.append(Move(j, t, r[0], r[1]))
    return out


def _select(cands: list[Move], vs, opt, variant, frame_views) -> tuple[Move, ...]:
    """Movers among candidates: smallest distance, then smallest view (option ``tiebreak``)."""
    if not cands:
        return ()
    key = (lambda mv: frame_views[mv.robot]) if variant == "orientation_tie" else (lambda mv: vs[mv.robot])
    if opt["tiebreak"] == "conjunctive":
        dmin = min(mv.distance for mv in cands)
        vmin = min(key(mv) for mv in cands)
        return tuple(mv for mv in cands if mv.distance == dmin and key(mv) == vmin)
    best = min((mv.distance, key(mv)) for mv in cands)
    return tuple(mv for mv in cands if (mv.distance, key(mv)) == best)


def _stop(routine: str) -> Plan:
    return Plan(routine, None, (), ())


def plan(ring: Ring, opt: dict, variant: str | None = None) -> Plan:
    """The decision of MinSumUniformCircleFormation for every robot of ``ring``."""
    if ring.is_uniform():
        return Plan("done", 0, ring.positions, ())
    refl = reflections(ring)
    w = rotation_order(ring)
    costs = anchored_costs(ring)
    best = min(costs)
    ext = tuple(i for i, c in enumerate(costs) if c == best)
    cls = class_of(ring, refl, w, ext)
    n = ring.n
    vs = [view(ring, i) for i in range(n)]
    # The frame's own clockwise view breaks ties only where the paper's order
    # cannot (mirror images): that choice is the adversary's, through the frame.
    fv = [view_plus(ring, i) for i in range(n)]

    def by_view(indices):
        if variant == "orientation_tie":
            return min(indices, key=lambda i: (fv[i], i))
        return min(indices, key=lambda i: (vs[i], fv[i], i))

    def single(routine: str, e: int, exclude=()) -> Plan:
        targets = anchored_targets(ring, e)
        cands = _candidates(ring, targets, opt, variant, exclude)
        return Plan(routine, e, polygon_through(ring, ring.positions[e]), _select(cands, vs, opt, variant, fv))

    if cls == "I1":
        if len(ext) == 1:
            return single("AsymU1dMinSumC", ext[0])
        if opt["extremal_choice"] == "min_view":
            return single("AsymM1dMinSumC", by_view(ext))
        return _min_free_distance(ring, ext, vs, fv, opt, variant)
    if cls == "I2":
        on_line = [i for i in robots_on_line(ring, refl[0]) if i in ext]
        # Two robots on the line are antipodal, hence on one polygon with the
        # same assignment; either gives the same plan.
        return single("SymU1dMinSumC", min(on_line))
    if cls in ("I3", "I6"):
        if opt["unsolvable"] == "stop":
            return _stop("stop:" + cls)
        return single("AsymM1dMinSumC", by_view(ext))
    if cls == "I5":
        if opt["i5"] == "stop":
            return _stop("stop:I5")
        on_lines = sorted({i for c in refl for i in robots_on_line(ring, c) if i in ext})
        return single("SymU1dMinSumC", by_view(on_lines))
    # I4: extremal robots stay; the polygon is that of the extremal robot of
    # smallest view (all robots of one rotational class give the same polygon).
    e = by_view(ext)
    targets = anchored_targets(ring, e)
    cands = _candidates(ring, targets, opt, variant, exclude=set(ext))
    if opt["rotsym_movers"] == "all_free":
        moves = tuple(cands)
    else:
        moves = _select(cands, vs, opt, variant, fv)
    return Plan("RotSymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), moves)


def _min_free_distance(ring, ext, vs, fv, opt, variant) -> Plan:
    best = None
    for e in sorted(ext, key=lambda i: (vs[i], fv[i], i)):
        cands = _candidates(ring, anchored_targets(ring, e), opt, variant)
        d = min((mv.distance for mv in cands), default=None)
        if d is not None and (best is None or d < best[0]):
            best = (d, e, cands)
    if best is None:
        e = min(ext, key=lambda i: (vs[i], fv[i], i))
        return Plan("AsymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), ())
    _, e, cands = best
    return Plan("AsymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), _select(cands, vs, opt, variant, fv))


def decide(view_: CircleView, opt: dict, variant: str | None = None) -> Decision | None:
    """One robot's Look-Compute: its view in its own frame -> a move in that frame, or None."""
    ring = Ring(view_.ticks, view_.offsets)
    me = ring.positions.index(0)
    p = plan(ring, opt, variant)
    mv = p.move_of(me)
    if mv is None:
        return None
    return Decision(mv.target, mv.direction, p.polygon, p.routine)
