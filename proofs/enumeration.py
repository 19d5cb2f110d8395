"""The paper's static claims checked on every start of a discretised sweep.

Each check takes one start's ``Classification`` (one that satisfies the
claim's hypothesis, ``proofs.registry``) and returns None when the claim
holds there, or a dict saying how it fails (a witness the report can show);
``decide_circle`` / ``decide_segment`` turn them into the claim's
``ClaimResult``.  Every check decides the claim as written on its start,
not a weaker statement: the ledger counts its "holds" as evidence.  The Z3
claims of ``proofs.claims`` cover real positions for a fixed n; these cover
a tick grid, exhaustively, and the two are compared in tests.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction

from model.algorithms.circle import plan
from model.algorithms.options import resolve_options
from model.classes import Classification
from model.costs import anchored_cost, anchored_costs, anchored_targets, polygon_through
from model.geometry import Ring, Segment, all_segments
from model.segment import assignment, assignment_from_b, cost, targets
from model.symmetry import mirror_index, robots_on_line, rotation_classes
from model.verdicts import Verdict
from proofs.registry import CLAIMS, Claim
from proofs.verdict import ENUMERATION, ClaimResult


def _half_grid_costs(ring: Ring) -> list[tuple[Fraction, int]]:
    """(theta, 2 x cheapest matching cost) for every half-tick rotation theta of the n-gon.

    Computed in doubled integer coordinates (exact, and far cheaper than
    Fractions).  The cost is piecewise linear in theta with breakpoints on
    half ticks, so a flat optimal stretch always contains half-tick rotations.
    The cheapest matching keeps the cyclic order (``model.costs.matching_cost``;
    the tests check it against all n! bijections).
    """
    return [(Fraction(k, 2), c) for k, c in enumerate(_doubled_costs(ring))]


def _doubled_costs(ring: Ring) -> list[int]:
    """``_half_grid_costs``' costs, rotation k / 2 at index k."""
    m, n = ring.ticks, ring.n
    mm, side2 = 2 * m, 2 * m // n
    arc = [d if d <= mm - d else mm - d for d in range(mm)]
    # Robot j matched to vertex j + s of rotation k (vertex i at k + i side2) is t + a_j away, where
    # t = k + s side2 and a_j = j side2 - 2 x_j: as (k, s) runs over every rotation and shift, t runs over
    # every doubled tick once, so all the costs are the sum of n rotated copies of the distance table.
    rows = []
    for j, x in enumerate(ring.positions):
        a = (j * side2 - 2 * x) % mm
        rows.append(arc[a:] + arc[:a])
    total = [sum(col) for col in zip(*rows)]
    return [min(total[k::side2]) for k in range(side2)]


def _optimal_assignments(ring: Ring):
    """(polygon, targets) for every assignment of globally minimal cost onto a half-tick rotation of the n-gon.

    ``targets[j]`` is robot j's vertex.  The optimum is the grid's own (not D*, so that r-2:value's
    failure would not hide assignments).  Half-tick rotations suffice: an optimal polygon between two
    of them lies on a flat stretch whose ends are optimal too, and one end is a non-integer half tick,
    a polygon no robot is on (so no assignment onto it fixes a robot or is anchored).
    """
    for polygon2, targets2 in StartFacts(ring).optimal_assignments:
        yield tuple(Fraction(v, 2) for v in polygon2), tuple(Fraction(t, 2) for t in targets2)


class StartFacts:
    """What several checks of one start share, each computed on its first use and kept for the start's
    other claims (``decide_circles``): the half-tick costs and the optimal assignments.
    Points are in doubled ticks (half ticks are integers there)."""

    def __init__(self, ring: Ring):
        self.ring = ring
        self._costs: list[int] | None = None
        self._assignments: tuple | None = None

    @property
    def costs2(self) -> list[int]:
        if self._costs is None:
            self._costs = _doubled_costs(self.ring)
        return self._costs

    @property
    def best2(self) -> int:
        """2 x the grid's optimum over every rotation of the n-gon and every bijection."""
        return min(self.costs2)

    @property
    def optimal_assignments(self) -> tuple:
        """``_optimal_assignments``' (polygon, targets) in doubled ticks, sorted polygon, in its order.
        Bijections are enumerated depth first, cut off as soon as the partial cost exceeds the optimum."""
        if self._assignments is None:
            self._assignments = tuple(self._assign())
        return self._assignments

    def _assign(self):
        ring = self.ring
        m, n = ring.ticks, ring.n
        mm, side2 = 2 * m, 2 * m // n
        ps = [2 * x for x in ring.positions]
        best2 = self.best2
        for k, cost2 in enumerate(self.costs2):
            if cost2 != best2:
                continue
            vs = [(k + j * side2) % mm for j in range(n)]
            dist = [[min((v - p) % mm, (p - v) % mm) for v in vs] for p in ps]
            floor = [0] * (n + 1)  # a lower bound on the cost of robots j.. (each to its nearest vertex)
            for j in range(n - 1, -1, -1):
                floor[j] = floor[j + 1] + min(dist[j])
            chosen: list[int] = []
            used = [False] * n

            def extend(j, acc):
                if j == n:
                    yield tuple(chosen)
                    return
                for k in range(n):
                    if not used[k] and acc + dist[j][k] + floor[j + 1] <= best2:
                        used[k] = True
                        chosen.append(k)
                        yield from extend(j + 1, acc + dist[j][k])
                        chosen.pop()
                        used[k] = False

            polygon = tuple(sorted(vs))
            for perm in extend(0, 0):
                yield polygon, tuple(vs[k] for k in perm)


def _half(v2: int):
    """A point in doubled ticks as a tick count: an int, or a Fraction on a half tick."""
    return v2 // 2 if v2 % 2 == 0 else Fraction(v2, 2)


def _assignment_witness(ring: Ring, polygon2, targets2, what: str) -> dict:
    pairs = [[x, _half(t)] for x, t in zip(ring.positions, targets2)]
    poly = [_half(v) for v in polygon2]
    return {"text": f"the assignment robot -> vertex {pairs} onto the polygon {poly} has minimal cost and {what}",
            "polygon": poly, "assignment": [[x, t] for x, t in pairs]}


def _facts(c: Classification, s: StartFacts | None) -> StartFacts:
    return StartFacts(c.ring) if s is None else s


def r02_literal(c: Classification, s: StartFacts | None = None):
    """Result r-02 as written: every optimal assignment leaves some robot where it is."""
    ring = c.ring
    ps = [2 * x for x in ring.positions]
    for polygon, targets in _facts(c, s).optimal_assignments:
        if all(x != t for x, t in zip(ps, targets)):
            return _assignment_witness(ring, polygon, targets, "moves every robot")
    return None


def r2_literal(c: Classification, s: StartFacts | None = None):
    """Result r-2 as written: every minimal-cost assignment is one of the n anchored assignments."""
    ring = c.ring
    anchored = {tuple(2 * t for t in anchored_targets(ring, i)) for i in range(ring.n)}
    for polygon, targets in _facts(c, s).optimal_assignments:
        if targets not in anchored:
            return _assignment_witness(ring, polygon, targets, "is none of the n anchored assignments")
    return None


def r02_exists(c: Classification, s: StartFacts | None = None):
    """r-02 (some optimal assignment fixes a robot), i.e. the global optimum equals min_i D_{r_i}."""
    best2 = _facts(c, s).best2
    if best2 < 2 * c.d_star:
        return {"text": f"a polygon off the robots costs {Fraction(best2, 2)} < min D_r = {c.d_star}"}
    return None


# The checks below see only the starts that satisfy the claim's hypothesis (``proofs.registry``).


def l5(c: Classification, s: StartFacts | None = None):
    """Lemma l-5: a robot and its mirror image have the same anchored cost."""
    ring = c.ring
    costs = anchored_costs(ring)
    for i in range(ring.n):
        j = mirror_index(ring, c.reflections[0], i)
        if costs[i] != costs[j]:
            return {"text": f"D at {ring.positions[i]} is {costs[i]} but at its mirror {ring.positions[j]} it is {costs[j]}"}
    return None


def l6(c: Classification, s: StartFacts | None = None):
    """Lemma l-6: one line of symmetry and a unique optimal assignment -> the extremal robot is on the line."""
    if c.extremal[0] not in robots_on_line(c.ring, c.reflections[0]):
        return {"text": f"the only extremal robot, at {c.ring.positions[c.extremal[0]]}, is off the line"}
    return None


def obs_two_on_los(c: Classification, s: StartFacts | None = None):
    """Observation obs-two-on-los: both robots on the line are extremal and lie on the same, unique, optimal n-gon."""
    ring = c.ring
    on = robots_on_line(ring, c.reflections[0])
    if not all(i in c.extremal for i in on):
        return {"text": f"the robots on the line, at {[ring.positions[i] for i in on]}, are not both extremal"}
    if polygon_through(ring, ring.positions[on[0]]) != polygon_through(ring, ring.positions[on[1]]):
        return {"text": "the two robots on the line lie on different polygons"}
    if len(c.optimal_polygons) > 1:
        return {"text": f"both are extremal on one polygon, but there are {len(c.optimal_polygons)} optimal polygons",
                "polygon": list(c.optimal_polygons[0])}
    return None


def obs_multi_los(c: Classification, s: StartFacts | None = None):
    """Observation obs-multi-los as the algorithm uses it: I5 -> the robots are already uniform."""
    if not c.uniform:
        return {"text": "an I5 start that is not a regular n-gon (alg:global-minsum stops here)"}
    return None


def lemma_extremal_rot(c: Classification, s: StartFacts | None = None):
    """Lemma lemma-extremal-rot: in I4 all extremal robots are in one rotational class."""
    classes = [cl for cl in rotation_classes(c.ring) if set(cl) & set(c.extremal)]
    if len(classes) > 1:
        return {"text": f"extremal robots in {len(classes)} rotational classes",
                "classes": [[c.ring.positions[i] for i in cl] for cl in classes]}
    return None


def obs_rot_no_unique(c: Classification, s: StartFacts | None = None):
    """Observation obs-rot-no-unique: in I4 the optimal assignment is not unique."""
    if c.unique_optimum:
        return {"text": "an I4 start with a unique extremal robot"}
    return None


def lemma8(c: Classification, s: StartFacts | None = None):
    """Lemma lemma-8: one line of symmetry through no robot -> no optimal polygon invariant under the symmetries."""
    if c.invariant_optimal_polygons:
        return {"text": "an optimal polygon is invariant under the symmetry: the symmetric-execution argument does not apply",
                "polygon": list(c.invariant_optimal_polygons[0])}
    return None


def no_invariant_optimal_polygon(c: Classification, s: StartFacts | None = None):
    """thm-main:I3:premise, thm-main:I6:premise: the start has no optimal polygon invariant under its symmetries."""
    if c.invariant_optimal_polygons:
        return {"text": f"an {c.cls} start with an optimal polygon invariant under its symmetries",
                "polygon": list(c.invariant_optimal_polygons[0])}
    return None


def invariant_optimal_polygon(c: Classification, s: StartFacts | None = None):
    """thm-main:I1:premise, I2, I4, I5 (premises): some optimal polygon is invariant under the start's symmetries."""
    if not c.invariant_optimal_polygons:
        return {"text": f"an {c.cls} start with no optimal polygon invariant under its symmetries"}
    return None


def l4(c: Classification, s: StartFacts | None = None):
    """Lemma l-4: when a candidate arrives, the assignment anchored at it equals the one anchored at r_e."""
    ring = c.ring
    p = plan(ring, resolve_options())
    if p.anchor is None:
        return None
    for mv in p.moves:
        pos = list(ring.positions)
        pos[mv.robot] = mv.target
        after = Ring(ring.ticks, tuple(sorted(pos)))
        e = after.positions.index(ring.positions[p.anchor])
        j = after.positions.index(mv.target)
        if anchored_targets(after, e) != anchored_targets(after, j) or anchored_cost(after, e) != anchored_cost(after, j):
            return {"text": f"after robot {ring.positions[mv.robot]} arrives at {mv.target}, anchoring at it differs from "
                            f"anchoring at {ring.positions[p.anchor]}"}
    return None


def r1(seg: Segment):
    """Result r-1: the order-preserving assignment to (2i-1)m/(2n) is optimal."""
    best = _cheapest_assignment(seg.positions, targets(seg))
    if best != cost(seg):
        return {"text": f"a bijection costs {best} < {cost(seg)}"}
    return None


def _cheapest_assignment(xs, ts) -> int:
    """The cheapest bijection xs -> ts on a line, by dynamic programming over sets of used targets.

    Exact for every n (2^n n steps), and independent of Result r-1, which says the sorted matching wins.
    """
    n = len(xs)
    inf = float("inf")
    dp = [inf] * (1 << n)
    dp[0] = 0
    for mask in range(1 << n):
        if dp[mask] == inf:
            continue
        j = mask.bit_count()
        if j == n:
            continue
        for k in range(n):
            if not mask & (1 << k):
                c = dp[mask] + abs(xs[j] - ts[k])
                if c < dp[mask | (1 << k)]:
                    dp[mask | (1 << k)] = c
    return dp[-1]


def obs_endpoint(seg: Segment):
    """Observation obs-endpoint-invariant: ordering from a or from b gives the same assignment."""
    if assignment(seg) != assignment_from_b(seg):
        return {"text": "the assignments from the two endpoints differ"}
    return None


CHECKS = {
    "r-02": r02_literal,
    "r-02:exists": r02_exists,
    "r-2": r2_literal,
    "r-2:value": r02_exists,  # the same formula: the grid optimum equals min_i D_r_i
    "l-4": l4,
    "l-5": l5,
    "l-6": l6,
    "obs-two-on-los": obs_two_on_los,
    "obs-multi-los": obs_multi_los,
    "lemma-extremal-rot": lemma_extremal_rot,
    "obs-rot-no-unique": obs_rot_no_unique,
    "lemma-8": lemma8,
    "thm-main:I3:premise": no_invariant_optimal_polygon,
    "thm-main:I6:premise": no_invariant_optimal_polygon,
    "thm-main:I1:premise": invariant_optimal_polygon,
    "thm-main:I2:premise": invariant_optimal_polygon,
    "thm-main:I4:premise": invariant_optimal_polygon,
    "thm-main:I5:premise": invariant_optimal_polygon,
    "r-1": r1,
    "obs-endpoint-invariant": obs_endpoint,
}
missing = [c.id for c in CLAIMS if c.enumeration and c.id not in CHECKS]
assert not missing, f"registered for enumeration without a check: {missing}"


# The reason of a method that an interrupted run stopped before it checked anything the claim is
# about: its verdict is UNKNOWN, and whether the claim is vacuous is not known either.
NOT_REACHED = "not reached"


def not_reached(why: str) -> str:
    return f"{NOT_REACHED}: {why}"


def reached(result: ClaimResult) -> bool:
    # "in" and not "startswith": the ledger puts a part's id in front of its reason (thm-main's parts)
    return f"{NOT_REACHED}:" not in result.reason


def interrupted_reason(checked: int, total: int | None, applies: int, what: str) -> str:
    """The reason of a method that saw ``checked`` of ``total`` starts, ``applies`` of them ``what``."""
    if not checked:
        return not_reached("the run was interrupted before it got to any start")
    after = f"interrupted after {checked}{'' if total is None else f' of {total}'} starts"
    return after if applies else not_reached(f"{after}, none of them {what}")


def decide_circle(claim: Claim, classifications: Mapping, ticks: int, n: int, *, interrupted: bool = False,
                  max_examples: int = 20, total: int | None = None) -> ClaimResult:
    """The enumeration's verdict on a circle claim over the classified starts (positions -> Classification).

    ``interrupted``: ``classifications`` are only some of the starts (``total`` of them, when known),
    so only a counterexample decides.
    """
    return decide_circles([claim], classifications, ticks, n, interrupted=interrupted, max_examples=max_examples,
                          total=total)[0]


def decide_circles(claims, classifications: Mapping, ticks: int, n: int, *, interrupted: bool = False,
                   max_examples: int = 20, total: int | None = None) -> list[ClaimResult]:
    """``decide_circle`` of each claim, in one pass over the starts: the claims of one start share its
    ``StartFacts`` (r-02, r-2 and r-2:value need the same optimal assignments), dropped after the start."""
    checks = [(claim, CHECKS[claim.id]) for claim in claims]
    bad: list[list] = [[] for _ in checks]
    applies = [0] * len(checks)
    for pos, c in classifications.items():
        facts = StartFacts(c.ring)
        for k, (claim, check) in enumerate(checks):
            if claim.hypothesis is not None and not claim.hypothesis(c):
                continue
            applies[k] += 1
            w = check(c, facts)
            if w is not None:
                bad[k].append({"ticks": ticks, "positions": list(pos), "class": c.subclass, **w})
    scope = f"n={n}, every start at {ticks} ticks ({len(classifications)} up to rotation and reflection)"
    out = []
    for (claim, _), bad_k, applies_k in zip(checks, bad, applies):
        if interrupted and not bad_k:
            out.append(_result(claim, n, Verdict.UNKNOWN, scope, bad_k, max_examples,
                               interrupted_reason(len(classifications), total, applies_k, "in the claim's hypothesis"),
                               None if not applies_k else False))
            continue
        vacuous = applies_k == 0
        out.append(_result(claim, n, Verdict.REFUTED if bad_k else Verdict.HOLDS, scope, bad_k, max_examples,
                           "vacuous: no start of the class at this n and tick count" if vacuous else "", vacuous))
    return out


def decide_segment(claim: Claim, segments, length: int, n: int, *, max_examples: int = 20,
                   interrupted: bool = False, total: int | None = None) -> ClaimResult:
    """The enumeration's verdict on a segment claim over the given starts (every start of [0, length] if none).

    ``interrupted``: ``segments`` are the starts the run got to (``total`` of them, when known); it
    checks those and no others, so that an interrupted run ends at once whatever n is.
    """
    check = CHECKS[claim.id]
    segs = list(segments) if interrupted else (list(segments) or list(all_segments(n, length)))
    bad = []
    for seg in segs:
        w = check(seg)
        if w is not None:
            bad.append({"ticks": length, "positions": list(seg.positions), **w})
    scope = f"n={n}, every start on [0,{length}] ({len(segs)} up to mirror)"
    if interrupted and not bad:
        return _result(claim, n, Verdict.UNKNOWN, scope, bad, max_examples,
                       interrupted_reason(len(segs), total, len(segs), "checked"), None if not segs else False)
    return _result(claim, n, Verdict.REFUTED if bad else Verdict.HOLDS, scope, bad, max_examples, "", False)


def _result(claim, n, verdict, scope, bad, max_examples, note, vacuous) -> ClaimResult:
    narrower = claim.narrower_scope(ENUMERATION)
    return ClaimResult(claim.id, ENUMERATION, n, verdict, scope + (f"; narrower: {narrower}" if narrower else ""),
                       note, counterexamples=len(bad), examples=tuple(bad[:max_examples]), vacuous=vacuous,
                       exact=narrower is None)
