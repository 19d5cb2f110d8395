"""Every claim of the paper, once: id, statement, the methods that decide it and what each checks.

Proofs (``claims``, ``runner``), the enumeration and the ledger (``verify.ledger``,
``verify.check``, ``verify.report``) read these records and define no claim of
their own.  IDs are the paper's labels; ``:suffix`` IDs are other readings of
the same text.

A method is *exact* when it checks the claim as written within its own domain
(enumeration: every start of the tick grid; exploration: every execution of
every explored start; Z3: every real configuration of n robots).  A method
listed in ``narrower`` checks less -- a consequence of the claim, or part of
its cases.  Its refutation refutes the claim, but its "holds" never counts as
agreement: the ledger needs an exact method for HOLDS.

Vacuity: ``hypothesis`` is the claim's hypothesis on one circle start (the
enumeration checks the starts satisfying it and is vacuous when there are
none); an exploration is vacuous when none of ``classes`` occurs; Z3 decides
the hypothesis's satisfiability with the query's own ``premise``, the
encoding of this hypothesis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from model.classes import SUBCLASSES, Classification
from model.symmetry import robots_on_line
from proofs.verdict import ENUMERATION, EXPLORATION, SYNTHESIS, Z3
from scheduler_explorer.domain.properties import PROPERTY_NAMES

ALL_PROPS = ("collision_free", "min_sum", "terminates", "reaches_optimum")
assert set(ALL_PROPS) <= set(PROPERTY_NAMES)


@dataclass(frozen=True)
class Z3Query:
    """How Z3 decides a claim: the reading encoded, its scope, and which query decides it.

    ``query`` is the id of the claim whose query is run (``proofs.query.QUERIES``, which
    ``proofs.claims`` fills): the claim's own, or another's when both readings are the same
    formula.  ``rank`` orders the solver tasks of ``verify check``, slowest first (measured at
    n = 5, 6); unranked ones run last.
    """

    reading: str
    scope: str
    query: str | None = None
    rank: int | None = None


@dataclass(frozen=True)
class Claim:
    id: str
    statement: str  # one line, as the ledger prints it
    enumeration: str | None = None  # "circle" or "segment": the check is proofs.enumeration.CHECKS[id]
    hypothesis: Callable[[Classification], bool] | None = None  # circle enumeration; None: every start
    classes: tuple[str, ...] = ()  # start classes the exploration covers ("segment": the segment)
    properties: tuple[str, ...] = ()  # explorer properties that must hold on them
    z3: Z3Query | None = None
    narrower: tuple[tuple[str, str], ...] = ()  # (method, what it checks instead of the claim)
    parts: tuple[str, ...] = ()  # claims whose verdicts also decide this one (thm-main's impossibility half)
    ledger: bool = True  # False: a further reading that only ``verify prove`` decides
    # ``verify synthesize`` decides it (``verify check --solvability``): the starts of these classes are all
    # solvable, or with ``impossible`` all unsolvable, by any algorithm (on the tick grid)
    synthesis: tuple[str, ...] = ()
    impossible: bool = False

    @property
    def methods(self) -> tuple[str, ...]:
        return tuple(m for m, on in ((ENUMERATION, self.enumeration), (EXPLORATION, self.classes), (Z3, self.z3),
                                     (SYNTHESIS, self.synthesis)) if on)

    @property
    def z3_query(self) -> str | None:
        return None if self.z3 is None else (self.z3.query or self.id)

    def narrower_scope(self, method: str) -> str | None:
        """What ``method`` checks instead of the claim as written, or None when it checks the claim."""
        return dict(self.narrower).get(method)


def _one_line(c: Classification) -> bool:
    return c.lines_of_symmetry == 1


def _line_robots(c: Classification) -> tuple[int, ...]:
    return robots_on_line(c.ring, c.reflections[0])


def _in(*classes):
    return lambda c: c.subclass in classes or c.cls in classes


_MOVE_SCOPE = (
    "Anchor normalised to robot 0 at position 0 (rotation). One move of model.algorithms.circle.plan with default "
    "options, encoded exactly: targets anchored at the anchor, shortest arc, antipodal targets along the deciding "
    "robot's frame (free per robot), closed free path, selection by (d_arc, view) lexicographically. Each mover is "
    "selected in its own frame and moves 0 < a <= its d_arc{zero}. Violation: the movers collide/pass each other, or "
    "plan() of the new configuration fixes no polygon (I3/I5/I6 stop) or a polygon other than the start's. In the "
    "new configuration the polygon choice is frame independent (I1: views distinct; I4: equal views only within a "
    "rotational class; I2: the on-line extremal robots are antipodal). Simplifications: a single move from the "
    "start, with no stale snapshots other than the pending variants; only the named movers move (not, say, two "
    "different robots that are each selected in a different frame).")

_SOLV_SCOPE = ("The negation 'no n-gon is both invariant and optimal' is instantiated at finitely many n-gons: for "
               "I2/I5, for every reflection type k present, the two n-gons with a vertex at (p_0+p_k)/2 + t/(2n), "
               "t = 0, 1 -- the only ones invariant under it, so this is exact; for I1/I4 (no reflection) the n-gons "
               "through robots -- a relaxation, sound for PROVED. Not optimal = the 2n bijections that keep or reverse "
               "the cyclic order all cost > D* (weaker than all n! bijections, so sound for PROVED); a model of "
               "that query is re-checked in model/ and, if it is no counterexample, all n! bijections decide.")

# The explorer's target_invariance sees the destinations robots commit to, not the polygon the algorithm
# fixes: two distinct regular n-gons share no vertex, so a changed polygon shows as soon as a robot acts
# on it, but a change no robot acts on goes unseen.
_TARGETS_ONLY = ((EXPLORATION, "target_invariance only: every committed destination is a vertex of the start "
                               "polygon, a consequence of the claim; a polygon change that no robot acts on is not seen"),)


def _unsolvable(cls: str) -> Claim:
    return Claim(f"thm-main:{cls}:premise", f"premise of the {cls} impossibility: no {cls} start has a symmetric optimal polygon", "circle",
                 _in(cls), z3=Z3Query(
                     f"Every {cls} start has no optimal n-gon invariant under its symmetry group (so Lemma "
                     f"lemma-8's argument makes it unsolvable).", "theta free real; optimal = some bijection costs <= D*.",
                     rank={"I3": 3, "I6": 14}[cls]))


def _solvable(cls: str) -> Claim:
    return Claim(f"thm-main:{cls}:premise", f"premise: every {cls} start has a symmetric optimal polygon", "circle", _in(cls),
                 z3=Z3Query(f"Every {cls} start has an optimal n-gon invariant under its symmetry group.", _SOLV_SCOPE,
                            rank={"I1": 8, "I2": 5, "I4": 11, "I5": 7}[cls]))


def _solvability(cls: str) -> Claim:
    if cls in ("I3", "I6"):
        return Claim(f"solvable:{cls}", f"every {cls} start is unsolvable: no algorithm solves it (on the tick grid)",
                     hypothesis=_in(cls), synthesis=(cls,), impossible=True)
    return Claim(f"solvable:{cls}", f"every {cls} start is solvable by some algorithm (on the tick grid)",
                 hypothesis=_in(cls), synthesis=(cls,))


CLAIMS: tuple[Claim, ...] = (
    Claim("r-02", "every optimal assignment leaves some robot where it is", "circle", z3=Z3Query(
        "Every assignment of cost D* (the global optimum) fixes at least one robot.",
        "Literal reading. Rotation and bijection free (one case per bijection). 'Optimal' is encoded as cost <= "
        "min_i D_i, the global optimum by r-2:value (proved separately for the same n); so such an assignment that "
        "fixes no robot is one where the cost is stationary as the polygon turns (none for odd n), and the query "
        "adds that and r-2:value's own cases (proofs.claims_assignment says why this is the same negation); "
        "witnesses are re-checked against D* and a tick-grid brute force in model/.", rank=2)),
    Claim("r-02:exists", "some optimal assignment leaves a robot where it is (D* = min_i D_r_i)", "circle", z3=Z3Query(
        "Some optimal assignment fixes a robot, read (as the brief does) as: the optimum over all rotations and all "
        "bijections equals min_i D_i.",
        "Exact for that reading: rotation and bijection free. It implies the weaker 'optimum = best assignment onto "
        "an n-gon through a robot'. Same query as r-2:value.", query="r-2:value")),
    Claim("r-2", "every minimal-cost assignment is one of the n anchored assignments", "circle", z3=Z3Query(
        "Every minimal-cost assignment is one of the n anchored assignments of Result r-2.",
        "Literal reading. Rotation and bijection free; 'minimal' is cost <= min_i D_i, the global optimum by "
        "r-2:value (proved separately for the same n). With robot 0 sent to vertex 0 the only anchored candidate "
        "bijection is the identity (anchored assignments are cyclic shifts), and it is anchored at i iff robot i sits "
        "on its vertex.", rank=9)),
    Claim("r-2:value", "the optimum equals the best of the n anchored assignments", "circle", z3=Z3Query(
        "The global optimum (all rotations, all bijections) equals D* = min_i D_i.",
        "Exact: rotation and bijection free. Decided by 2^ceil(n/2) + 2^floor(n/2) - 1 cases, one per set of "
        "vertices carried once around the circle: a robot at 0 on its vertex (a rotation argument) and the matching "
        "unwrapped to the line (proofs.claims_assignment gives the argument that this is the same negation).",
        rank=1)),
    Claim("l-5", "a robot and its mirror image have equal anchored cost", "circle", _one_line, z3=Z3Query(
        "With a single line of symmetry, D_{r_i} = D_{mu_L(r_i)} for every robot.", "Exact.")),
    Claim("l-6", "one line of symmetry + unique optimum: the extremal robot is on the line", "circle",
          lambda c: _one_line(c) and c.unique_optimum, z3=Z3Query(
              "With a single line of symmetry and a unique extremal robot, that robot is on the line.",
              "'Unique optimal assignment' read as |E'| = 1.")),
    Claim("obs-two-on-los", "I2 with two robots on the line: both extremal, on one polygon", "circle",
          lambda c: c.cls == "I2" and len(_line_robots(c)) == 2, z3=Z3Query(
              "In I2, if the single line meets two robots, both are extremal and lie on the same, unique, optimal "
              "n-gon.", "'Unique' read as: every extremal robot lies on that n-gon (the optimal polygon is unique).")),
    Claim("obs-two-on-los:weak", "I2 with two robots on the line: both extremal, on one n-gon (not unique)",
          z3=Z3Query("In I2, if the single line meets two robots, both are extremal and on one n-gon.",
                     "Without the uniqueness of the optimal polygon."), ledger=False),
    Claim("obs-multi-los", "a start in I5 is already a regular n-gon", "circle", _in("I5"), z3=Z3Query(
        "Every configuration of I5 is already uniform.", "Exact.")),
    Claim("lemma-extremal-rot", "in I4 all extremal robots are in one rotational class", "circle", _in("I4"),
          z3=Z3Query("In I4 all extremal robots lie in one rotational equivalence class.", "Exact.")),
    Claim("obs-rot-no-unique", "in I4 the optimal assignment is not unique", "circle", _in("I4"), z3=Z3Query(
        "In I4 the optimal assignment is not unique.",
        "The paper's own definition (Section 4.2): 'multiple optimal assignments' means |E'| > 1. (Extremal robots "
        "of one rotational class give the same polygon and the same bijection.)")),
    Claim("lemma-8", "one line of symmetry through no robot: no optimal polygon is symmetric", "circle",
          lambda c: _one_line(c) and not _line_robots(c), z3=Z3Query(
              "Exactly one line of symmetry, through no robot: no optimal n-gon is invariant under the symmetry "
              "group (so the symmetric execution of the proof leaves no way out).",
              "Optimal = some bijection costs <= D* = min_i D_i; theta free real.", rank=6)),
    _unsolvable("I3"),
    _unsolvable("I6"),
    _solvable("I1"),
    _solvable("I2"),
    _solvable("I4"),
    _solvable("I5"),
    # the impossibility itself, next to its premise rows; in the ledger with --solvability only
    *(_solvability(c) for c in SUBCLASSES),
    Claim("l-3", "I1, unique optimum: the fixed polygon stays fixed while the candidate moves",
          classes=("I1'",), properties=("target_invariance",), narrower=_TARGETS_ONLY, z3=Z3Query(
              "I1 with |E'| = 1 (AsymU1dMinSumC): after the selected candidate moves any 0 < a <= d toward its "
              "target, the algorithm applied to the new configuration still fixes the start polygon P (so P stays "
              "optimal).", _MOVE_SCOPE.format(zero=""), rank=10)),
    Claim("l-4", "on arrival, anchoring at the arrived robot gives the same assignment", "circle", _in("I1'"),
          z3=Z3Query("I1 with |E'| = 1: when the candidate arrives, the assignment anchored at it equals the one "
                     "anchored at r_e (mod 1, robot by robot), with the same cost.",
                     _MOVE_SCOPE.format(zero="; here a = d (arrival)"), rank=13)),
    Claim("lem:n-robots", "I2: the fixed polygon stays fixed while a mirror pair moves",
          classes=("I2",), properties=("target_invariance",), narrower=_TARGETS_ONLY, z3=Z3Query(
              "I2 (SymU1dMinSumC): after the selected mirror pair moves by independent amounts, the algorithm still "
              "fixes the start polygon.", _MOVE_SCOPE.format(zero="; both robots of the pair move"), rank=12)),
    Claim("lem:n-robots:pending", "I2: as lem:n-robots, with only one robot of the pair moved", z3=Z3Query(
        "As lem:n-robots, but only one robot of the pair may have moved (a pending move).",
        _MOVE_SCOPE.format(zero="; a non-empty subset of the pair moves")), ledger=False),
    Claim("l-8", "I1, several optima: the polygon fixed by the minimum view stays fixed",
          classes=("I1''",), properties=("target_invariance",), narrower=_TARGETS_ONLY, z3=Z3Query(
              "I1 with |E'| > 1 (AsymM1dMinSumC, min-view extremal): after the selected candidate moves any "
              "0 < a <= d, the algorithm still fixes the start polygon.", _MOVE_SCOPE.format(zero=""), rank=4)),
    Claim("lem:rot-invariance", "I4: the fixed polygon stays fixed while a rotational class moves",
          classes=("I4",), properties=("target_invariance",), narrower=_TARGETS_ONLY, z3=Z3Query(
              "I4 (RotSymM1dMinSumC): after the selected rotational class moves by independent amounts, the "
              "algorithm still fixes the start polygon.", _MOVE_SCOPE.format(zero="; the whole class moves"))),
    Claim("lem:rot-invariance:pending", "I4: as lem:rot-invariance, with part of the class moved", z3=Z3Query(
        "As lem:rot-invariance, but only part of the class may have moved.",
        _MOVE_SCOPE.format(zero="; a non-empty subset of the class moves")), ledger=False),
    Claim("obs-01", "AsymU1dMinSumC: collision-free, optimal, terminating (I1, unique optimum)",
          classes=("I1'",), properties=ALL_PROPS),
    Claim("obs-02", "AsymM1dMinSumC: collision-free, optimal, terminating (I1, several optima)",
          classes=("I1''",), properties=ALL_PROPS),
    Claim("lem-correct-symu", "SymU1dMinSumC: collision-free, optimal, terminating on I2",
          classes=("I2",), properties=ALL_PROPS),
    Claim("l-9", "I4 is solved (by RotSymM1dMinSumC)", classes=("I4",), properties=ALL_PROPS),
    Claim("lem-correct-rotsym", "RotSymM1dMinSumC: collision-free, optimal, terminating on I4",
          classes=("I4",), properties=ALL_PROPS),
    # thm-main also needs the unsolvable classes to be unsolvable: its parts solvable:I3 and solvable:I6, which
    # synthesis decides (a premise row says only whether the paper's argument applies).
    Claim("thm-main", "solvable exactly outside I3 and I6 (the algorithm solves I1, I2, I4, I5)",
          classes=("I1'", "I1''", "I2", "I4", "I5"), properties=ALL_PROPS, parts=("solvable:I3", "solvable:I6")),
    Claim("r-1", "segment: the order-preserving assignment to (2i-1)m/(2n) is optimal", "segment", z3=Z3Query(
        "On [0, 1] the order-preserving assignment to (2i-1)/(2n) is optimal among all bijections.",
        "Distinct positions; all bijections at once (a Boolean matrix), restricted without loss to one with the "
        "fewest inversions among the cheapest (proofs.claims_segment says why).", rank=15)),
    Claim("obs-endpoint-invariant", "segment: the assignment does not depend on the endpoint", "segment", z3=Z3Query(
        "Ordering the robots from endpoint a or from endpoint b gives the same assignment.",
        "Positions are distinct reals, sorted without loss (ranks depend on positions, not labels); ranks are "
        "counted from each end.")),
    Claim("l-1", "1dMinSumL: collision-free optimal placement on the segment",
          classes=("segment",), properties=("collision_free", "min_sum", "reaches_optimum")),
    Claim("l-2", "1dMinSumL terminates", classes=("segment",), properties=("terminates",)),
)

BY_ID: dict[str, Claim] = {c.id: c for c in CLAIMS}
assert len(BY_ID) == len(CLAIMS), "a claim id is registered twice"
# ``verify check``'s rows; with --solvability also the rows synthesis decides (in registry order)
LEDGER: tuple[Claim, ...] = tuple(c for c in CLAIMS if c.ledger and not c.synthesis)
LEDGER_IDS = tuple(c.id for c in LEDGER)
SOLVABILITY_LEDGER: tuple[Claim, ...] = tuple(c for c in CLAIMS if c.ledger)
Z3_IDS = tuple(c.id for c in CLAIMS if c.z3 is not None)
