"""The paper's static claims checked on every start of a discretised sweep.

Each check takes one start's ``Classification`` and returns None when the
claim holds there, or a dict saying how it fails (a witness the report can
show).  The Z3 claims of ``proofs.claims`` cover real positions for a fixed
n; these cover a tick grid, exhaustively, and the two are compared in tests.
"""

from __future__ import annotations

from fractions import Fraction

from model.algorithms.circle import plan
from model.algorithms.options import resolve_options
from model.classes import Classification
from model.costs import anchored_cost, anchored_costs, anchored_targets, polygon_through
from model.geometry import Ring, Segment
from model.segment import assignment, assignment_from_b, brute_force_cost, cost
from model.symmetry import mirror_index, robots_on_line, rotation_classes


def _half_grid_costs(ring: Ring) -> list[tuple[Fraction, int]]:
    """(theta, 2 x cheapest matching cost) for every half-tick rotation theta of the n-gon.

    Computed in doubled integer coordinates (exact, and far cheaper than
    Fractions).  The cost is piecewise linear in theta with breakpoints on
    half ticks, so a flat optimal stretch always contains half-tick rotations.
    The cheapest matching keeps the cyclic order (``model.costs.matching_cost``;
    the tests check it against all n! bijections).
    """
    m, n = ring.ticks, ring.n
    mm, side2 = 2 * m, 2 * m // n
    ps = [2 * x for x in ring.positions]
    out = []
    for k in range(side2):
        vs = sorted((k + j * side2) % mm for j in range(n))
        best = None
        for s in range(n):
            c = 0
            for j in range(n):
                d = (vs[(j + s) % n] - ps[j]) % mm
                c += d if d <= mm - d else mm - d
            if best is None or c < best:
                best = c
        out.append((Fraction(k, 2), best))
    return out


def r02_literal(c: Classification):
    """Result r-02 as written: every optimal assignment leaves some robot where it is."""
    ring = c.ring
    pos = set(ring.positions)
    for theta, cost2 in _half_grid_costs(ring):
        if cost2 != 2 * c.d_star:
            continue
        verts = polygon_through(ring, theta)
        if not any(v in pos for v in verts):
            return {"text": f"the polygon at rotation {theta} ticks costs D* = {c.d_star} and no robot is on it",
                    "polygon": list(verts)}
    return None


def r02_exists(c: Classification):
    """r-02 (some optimal assignment fixes a robot), i.e. the global optimum equals min_i D_{r_i}."""
    best2 = min(cost2 for _, cost2 in _half_grid_costs(c.ring))
    if best2 < 2 * c.d_star:
        return {"text": f"a polygon off the robots costs {Fraction(best2, 2)} < min D_r = {c.d_star}"}
    return None


def l5(c: Classification):
    """Lemma l-5: a robot and its mirror image have the same anchored cost."""
    ring = c.ring
    costs = anchored_costs(ring)
    for cc in c.reflections:
        for i in range(ring.n):
            j = mirror_index(ring, cc, i)
            if costs[i] != costs[j]:
                return {"text": f"D at {ring.positions[i]} is {costs[i]} but at its mirror {ring.positions[j]} it is {costs[j]}"}
    return None


def l6(c: Classification):
    """Lemma l-6: one line of symmetry and a unique optimal assignment -> the extremal robot is on the line."""
    if c.lines_of_symmetry != 1 or not c.unique_optimum:
        return None
    if c.extremal[0] not in robots_on_line(c.ring, c.reflections[0]):
        return {"text": f"the only extremal robot, at {c.ring.positions[c.extremal[0]]}, is off the line"}
    return None


def obs_two_on_los(c: Classification):
    """Observation obs-two-on-los: I2 with two robots on the line -> both extremal, on one polygon."""
    if c.cls != "I2":
        return None
    on = robots_on_line(c.ring, c.reflections[0])
    if len(on) != 2:
        return None
    ring = c.ring
    if not all(i in c.extremal for i in on):
        return {"text": f"the robots on the line, at {[ring.positions[i] for i in on]}, are not both extremal"}
    if polygon_through(ring, ring.positions[on[0]]) != polygon_through(ring, ring.positions[on[1]]):
        return {"text": "the two robots on the line lie on different polygons"}
    return None


def obs_multi_los(c: Classification):
    """Observation obs-multi-los as the algorithm uses it: I5 -> the robots are already uniform."""
    if c.cls == "I5" and not c.uniform:
        return {"text": "an I5 start that is not a regular n-gon (alg:global-minsum stops here)"}
    return None


def lemma_extremal_rot(c: Classification):
    """Lemma lemma-extremal-rot: in I4 all extremal robots are in one rotational class."""
    if c.cls != "I4":
        return None
    classes = [cl for cl in rotation_classes(c.ring) if set(cl) & set(c.extremal)]
    if len(classes) > 1:
        return {"text": f"extremal robots in {len(classes)} rotational classes",
                "classes": [[c.ring.positions[i] for i in cl] for cl in classes]}
    return None


def obs_rot_no_unique(c: Classification):
    """Observation obs-rot-no-unique: in I4 the optimal assignment is not unique."""
    if c.cls == "I4" and c.unique_optimum:
        return {"text": "an I4 start with a unique extremal robot"}
    return None


def lemma8(c: Classification):
    """Lemma lemma-8: one line of symmetry through no robot -> no optimal polygon invariant under the symmetries."""
    if c.lines_of_symmetry == 1 and not robots_on_line(c.ring, c.reflections[0]) and c.solvable:
        return {"text": "an optimal polygon is invariant under the symmetry: the symmetric-execution argument does not apply",
                "polygon": list(c.invariant_optimal_polygons[0])}
    return None


def unsolvable_class(cls: str):
    def check(c: Classification):
        if c.cls == cls and c.solvable:
            return {"text": f"an {cls} start with an optimal polygon invariant under its symmetries",
                    "polygon": list(c.invariant_optimal_polygons[0])}
        return None
    check.__doc__ = f"thm-main: every {cls} start is unsolvable (no invariant optimal polygon)."
    return check


def solvable_class(cls: str):
    def check(c: Classification):
        if c.cls == cls and not c.solvable:
            return {"text": f"an {cls} start with no optimal polygon invariant under its symmetries"}
        return None
    check.__doc__ = f"thm-main converse: every {cls} start has an invariant optimal polygon."
    return check


def l4(c: Classification):
    """Lemma l-4: when the chosen candidate arrives, the assignment anchored at it equals the one anchored at r_e."""
    ring = c.ring
    p = plan(ring, resolve_options())
    if p.anchor is None or not p.moves:
        return None
    mv = p.moves[0]
    pos = list(ring.positions)
    pos[mv.robot] = mv.target
    after = Ring(ring.ticks, tuple(sorted(pos)))
    e = after.positions.index(ring.positions[p.anchor])
    j = after.positions.index(mv.target)
    if anchored_targets(after, e) != anchored_targets(after, j) or anchored_cost(after, e) != anchored_cost(after, j):
        return {"text": f"after robot {ring.positions[mv.robot]} arrives at {mv.target}, anchoring at it differs from anchoring at {ring.positions[p.anchor]}"}
    return None


CIRCLE_CHECKS = {
    "r-02": r02_literal,
    "r-02:exists": r02_exists,
    "r-2": r02_literal,  # literal r-2 fails exactly where a non-anchored polygon is optimal (our grid witness)
    "r-2:value": r02_exists,
    "l-4": l4,
    "l-5": l5,
    "l-6": l6,
    "obs-two-on-los": obs_two_on_los,
    "obs-multi-los": obs_multi_los,
    "lemma-extremal-rot": lemma_extremal_rot,
    "obs-rot-no-unique": obs_rot_no_unique,
    "lemma-8": lemma8,
    "thm-main:I3": unsolvable_class("I3"),
    "thm-main:I6": unsolvable_class("I6"),
    "thm-main:I1": solvable_class("I1"),
    "thm-main:I2": solvable_class("I2"),
    "thm-main:I4": solvable_class("I4"),
    "thm-main:I5": solvable_class("I5"),
}


def r1(seg: Segment):
    """Result r-1: the order-preserving assignment to (2i-1)m/(2n) is optimal."""
    if seg.n <= 7 and brute_force_cost(seg) != cost(seg):
        return {"text": f"a bijection costs {brute_force_cost(seg)} < {cost(seg)}"}
    return None


def obs_endpoint(seg: Segment):
    """Observation obs-endpoint-invariant: ordering from a or from b gives the same assignment."""
    if assignment(seg) != assignment_from_b(seg):
        return {"text": "the assignments from the two endpoints differ"}
    return None


SEGMENT_CHECKS = {"r-1": r1, "obs-endpoint-invariant": obs_endpoint}
