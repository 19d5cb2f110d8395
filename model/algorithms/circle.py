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
``MinSumUniformCircleFormation`` is the algorithm for one reading; its steps
``free``, ``route`` and ``ranking_views`` are methods so that a planted bug
(``model.algorithms.bugs``) is the paper's algorithm with one step wrapped.
``plan`` and ``decide`` are the paper's algorithm itself.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.algorithms.frame import CircleView, Decision
from model.classes import class_of
from model.costs import anchored_costs, anchored_targets, polygon_through
from model.geometry import Ring
from model.symmetry import reflections, robots_on_line, rotation_order
from model.views import view, view_plus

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


def _route(ring: Ring, j: int, target: int, opt, free=None) -> tuple[int, int] | None:
    """(direction, distance) of robot j's free path to ``target``, or None if it has none.

    ``free(ring, j, direction, dist)`` says whether an arc is free (default: ``_free`` as option
    ``free_path`` reads it)."""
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
    closed = opt["free_path"] == "closed"
    for direction, dist in routes:
        if _free(ring, j, direction, dist, closed) if free is None else free(ring, j, direction, dist):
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


def _select(cands: list[Move], key, opt) -> tuple[Move, ...]:
    """Movers among candidates: smallest distance, then smallest view ``key[robot]`` (option ``tiebreak``)."""
    if not cands:
        return ()
    if opt["tiebreak"] == "conjunctive":
        dmin = min(mv.distance for mv in cands)
        vmin = min(key[mv.robot] for mv in cands)
        return tuple(mv for mv in cands if mv.distance == dmin and key[mv.robot] == vmin)
    best = min((mv.distance, key[mv.robot]) for mv in cands)
    return tuple(mv for mv in cands if (mv.distance, key[mv.robot]) == best)


def _stop(routine: str) -> Plan:
    return Plan(routine, None, (), ())


class MinSumUniformCircleFormation:
    """The paper's algorithm for one reading of every option (``opt``: ``resolve_options``' dict).

    ``free``, ``route`` and ``ranking_views`` are the steps a planted bug wraps; nothing else differs."""

    def __init__(self, opt: dict):
        self.opt = opt

    def free(self, ring: Ring, j: int, direction: int, dist: int) -> bool:
        """Whether robot j's arc of ``dist`` ticks along ``direction`` is a free path (option ``free_path``)."""
        return _free(ring, j, direction, dist, self.opt["free_path"] == "closed")

    def route(self, ring: Ring, j: int, target: int) -> tuple[int, int] | None:
        """(direction, distance) robot j travels to ``target``, or None (options ``antipodal``, ``path``)."""
        return _route(ring, j, target, self.opt, self.free)

    def ranking_views(self, vs: list, fv: list) -> list:
        """The view of each robot that ranks it (the extremal robot fixing the polygon, ties between
        candidates): the paper's view ``vs``; ``fv`` is each robot's clockwise view in this frame."""
        return vs

    def candidates(self, ring: Ring, targets, exclude=()) -> list[Move]:
        out = []
        for j, t in enumerate(targets):
            if j in exclude:
                continue
            r = self.route(ring, j, t)
            if r is not None:
                out.append(Move(j, t, r[0], r[1]))
        return out

    def plan(self, ring: Ring) -> Plan:
        """The decision of MinSumUniformCircleFormation for every robot of ``ring``."""
        opt = self.opt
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
        key = self.ranking_views(vs, fv)

        def by_view(indices):
            return min(indices, key=lambda i: (key[i], fv[i], i))

        def single(routine: str, e: int, exclude=()) -> Plan:
            cands = self.candidates(ring, anchored_targets(ring, e), exclude)
            return Plan(routine, e, polygon_through(ring, ring.positions[e]), _select(cands, key, opt))

        if cls == "I1":
            if len(ext) == 1:
                return single("AsymU1dMinSumC", ext[0])
            if opt["extremal_choice"] == "min_view":
                return single("AsymM1dMinSumC", by_view(ext))
            return self._min_free_distance(ring, ext, vs, fv, key)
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
        cands = self.candidates(ring, anchored_targets(ring, e), exclude=set(ext))
        if opt["rotsym_movers"] == "all_free":
            moves = tuple(cands)
        else:
            moves = _select(cands, key, opt)
        return Plan("RotSymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), moves)

    def _min_free_distance(self, ring, ext, vs, fv, key) -> Plan:
        best = None
        for e in sorted(ext, key=lambda i: (vs[i], fv[i], i)):
            cands = self.candidates(ring, anchored_targets(ring, e))
            d = min((mv.distance for mv in cands), default=None)
            if d is not None and (best is None or d < best[0]):
                best = (d, e, cands)
        if best is None:
            e = min(ext, key=lambda i: (vs[i], fv[i], i))
            return Plan("AsymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), ())
        _, e, cands = best
        return Plan("AsymM1dMinSumC", e, polygon_through(ring, ring.positions[e]), _select(cands, key, self.opt))

    def decide(self, view_: CircleView) -> Decision | None:
        """One robot's Look-Compute: its view in its own frame -> a move in that frame, or None."""
        ring = Ring(view_.ticks, view_.offsets)
        me = ring.positions.index(0)
        p = self.plan(ring)
        mv = p.move_of(me)
        if mv is None:
            return None
        return Decision(mv.target, mv.direction, p.polygon, p.routine)


def plan(ring: Ring, opt: dict) -> Plan:
    """The paper's decision for every robot of ``ring`` (``opt``: every option in force)."""
    return MinSumUniformCircleFormation(opt).plan(ring)


def decide(view_: CircleView, opt: dict) -> Decision | None:
    """The paper's decision for one robot, from its view."""
    return MinSumUniformCircleFormation(opt).decide(view_)
