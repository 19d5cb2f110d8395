"""Re-check a Z3 model of a claim's negation in the exact integer model (model/).

A model gives exact rationals.  They become ticks: m = lcm(n, denominators)
(lcm(2n, ...) on the segment), so every position, polygon vertex, target and
move amount is a whole tick.  Each ``check_*`` returns ``(witness, failure,
description)``: ``failure`` is None when model/ confirms the violation, else
why it does not (the caller then reports UNKNOWN: a bug in the encoding).
"""

from __future__ import annotations

from fractions import Fraction
from math import lcm

from model.algorithms.circle import plan
from model.algorithms.options import resolve_options
from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.costs import (anchored_cost, anchored_targets, brute_matching_cost, d_star, matching_cost,
                         polygon_through)
from model.geometry import Ring, Segment, arc_dist
from model.segment import assignment, assignment_from_b, brute_force_cost, cost

OPT = resolve_options()


def fr(q: Fraction) -> str:
    return f"{q.numerator}/{q.denominator}" if q.denominator != 1 else str(q.numerator)


def _ticks(base: int, values) -> int:
    return lcm(base, *(Fraction(v).denominator for v in values))


def _witness(m, x, moves=None, detail=None) -> dict:
    return {"ticks": m, "positions": [int(q * m) for q in x], "fractions": [fr(q) for q in x],
            "moves": moves or {}, "detail": detail or {}}


def _ring(n, vals, extra=()):
    x = vals["x"]
    m = _ticks(n, [*x, *extra])
    return Ring(m, tuple(int(q * m) for q in x)), m


# --- static circle claims -----------------------------------------------------


def _assignment(ring, vals):
    m, n = ring.ticks, ring.n
    th = int(vals["theta"] * m)
    verts = [th + s * m // n for s in range(n)]
    targets = [verts[s] % m for s in vals["perm"]]
    c = sum(arc_dist(x, t, m) for x, t in zip(ring.positions, targets))
    return verts, targets, c


def _static_detail(ring, vals):
    verts, targets, c = _assignment(ring, vals)
    return {"polygon": sorted(v % ring.ticks for v in verts), "assignment": [[x, t] for x, t in zip(ring.positions, targets)],
            "cost": c, "d_star": d_star(ring)}


def check_optimal_assignment(n, vals, kind):
    """r-02 / r-2 literal: an optimal assignment that fixes no robot / is not anchored."""
    ring, m = _ring(n, vals, [vals["theta"]])
    verts, targets, c = _assignment(ring, vals)
    w = _witness(m, vals["x"], detail=_static_detail(ring, vals))
    best = d_star(ring)
    if c != best:
        return w, f"assignment costs {c}, D* = {best}", ""
    # brute_force_optimum's value (every tick rotation, every bijection), with the n cyclic shifts per rotation
    # that equal all n! bijections (model.costs.matching_cost): at n = 8 the brute force took about 8 s here
    grid = min(matching_cost(ring.positions, polygon_through(ring, th), m) for th in range(m // n))
    if grid < best:
        return w, f"brute force finds {grid} < D* = {best}", ""
    if kind == "fixes":
        if any(x == t for x, t in zip(ring.positions, targets)):
            return w, "the assignment fixes a robot", ""
        return w, None, f"an optimal assignment (cost D* = {best}) that fixes no robot: polygon {w['detail']['polygon']}"
    anchored = {anchored_targets(ring, i) for i in range(n)}
    if tuple(targets) in anchored:
        return w, "the assignment is an anchored one", ""
    return w, None, f"an optimal assignment robot -> vertex {w['detail']['assignment']} (cost D* = {best}) that is none of the n anchored ones"


def check_cheaper(n, vals, kind):
    """r-02:exists / r-2:value: an assignment cheaper than every polygon through a robot / than D*."""
    ring, m = _ring(n, vals, [vals["theta"]])
    verts, targets, c = _assignment(ring, vals)
    w = _witness(m, vals["x"], detail=_static_detail(ring, vals))
    bound = d_star(ring) if kind == "anchored" else min(
        brute_matching_cost(ring.positions, polygon_through(ring, x), m) for x in ring.positions)
    if c < bound:
        return w, None, f"assignment of cost {c} below {bound}"
    return w, f"assignment costs {c}, not below {bound}", ""


def check_class(n, vals, test):
    """A start whose classification satisfies ``test(ring, cls) -> description or None``."""
    extra = [vals["theta"]] if "theta" in vals else []
    ring, m = _ring(n, vals, extra)
    cls = classify(ring)
    detail = {"class": cls.subclass, "d_star": cls.d_star, "extremal": list(cls.extremal_positions()),
              "optimal_polygons": [list(p) for p in cls.optimal_polygons], "reflections": list(cls.reflections),
              "rotation_order": cls.rotation_order,
              "invariant_optimal_polygons": [[fr(Fraction(v)) for v in p] for p in cls.invariant_optimal_polygons]}
    w = _witness(m, vals["x"], detail=detail)
    desc = test(ring, cls)
    if desc is None:
        return w, f"model/ does not confirm (class {cls.subclass})", ""
    return w, None, desc


# --- segment ------------------------------------------------------------------


def check_segment(n, vals, kind):
    y = sorted(vals["y"])
    m = _ticks(2 * n, y)
    seg = Segment(m, tuple(int(q * m) for q in y))
    w = {"ticks": m, "positions": list(seg.positions), "fractions": [fr(q) for q in y], "moves": {}, "detail": {}}
    if kind == "r-1":
        bf, c = brute_force_cost(seg), cost(seg)
        w["detail"] = {"cost": c, "brute_force_cost": bf}
        return (w, None, f"a bijection of cost {bf} < {c}") if bf < c else (w, f"brute force {bf} >= {c}", "")
    a, b = assignment(seg), assignment_from_b(seg)
    w["detail"] = {"from_a": list(a), "from_b": list(b)}
    return (w, None, "the two endpoint orderings disagree") if a != b else (w, "the orderings agree", "")


# --- one move of the reference algorithm -----------------------------------------


def check_move(n, vals, routine, kind="polygon"):
    """The start is handled by ``routine`` anchored at tick 0; the movers move; the violation holds in model/."""
    movers = vals["movers"]
    ring, m = _ring(n, vals, [q for mv in movers for q in (mv["amount"], mv["target"])])
    alg = get_algorithm("paper")
    p0 = plan(ring, OPT)
    P = p0.polygon
    moves = {"routine": p0.routine, "anchor": 0, "polygon": list(P), "movers": []}
    w = _witness(m, vals["x"], moves=moves)
    if p0.routine != routine or P != polygon_through(ring, 0):
        return w, f"model/ runs {p0.routine} with polygon {list(P)}", ""
    new = list(ring.positions)
    for mv in movers:
        r, o = mv["robot"], mv["frame"]
        x, t, a = ring.positions[r], int(mv["target"] * m) % m, int(mv["amount"] * m)
        d = alg.look_circle(ring, r, o)
        moves["movers"].append({"robot": r, "from": x, "to": (x + mv["direction"] * a) % m, "target": t,
                                "direction": mv["direction"], "frame": o, "amount": a})
        if d is None or d.target != t or d.direction != mv["direction"]:
            return w, f"in model/ robot {r} (frame {o}) does not move to {t} in direction {mv['direction']}", ""
        if not 0 <= a <= (d.direction * (t - x)) % m:
            return w, f"amount {a} outside the route of robot {r}", ""
        new[r] = (x + d.direction * a) % m
    labels = sorted(range(n), key=lambda r: new[r])
    k = labels.index(0)
    if len(set(new)) < n or labels[k:] + labels[:k] != list(range(n)):
        moves["after"] = sorted(new)
        return w, None, "the movers collide or pass each other"
    after = Ring(m, tuple(new))
    moves["after"] = list(after.positions)
    if kind == "l-4":
        (r,) = [mv["robot"] for mv in movers]
        j, e = after.positions.index(new[r]), after.positions.index(new[0])
        tj, te = anchored_targets(after, j), anchored_targets(after, e)
        cj, ce = anchored_cost(after, j), anchored_cost(after, e)
        moves.update(anchored_at_arrived=list(tj), anchored_at_anchor=list(te), costs=[cj, ce])
        if tj != te or cj != ce:
            return w, None, "on arrival the assignment anchored at the arrived robot differs from the anchor's"
        return w, "on arrival both anchored assignments agree", ""
    p1 = plan(after, OPT)
    mirrored = plan(after.reflect(0), OPT)
    moves.update(class_after=classify(after).subclass, routine_after=p1.routine, polygon_after=list(p1.polygon),
                 polygon_after_mirrored_frame=sorted((-v) % m for v in mirrored.polygon))
    if p1.polygon == P and moves["polygon_after_mirrored_frame"] == list(P):
        return w, "model/: the algorithm still fixes the start polygon", ""
    what = "stops (no polygon)" if not p1.polygon else f"fixes polygon {list(p1.polygon)}"
    return w, None, (f"after the move the configuration is {moves['class_after']} and the algorithm "
                     f"({p1.routine}) {what} instead of {list(P)}")
