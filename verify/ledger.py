"""The claims ledger: every claim of the paper, how it is decided, and its verdict.

A claim is decided by up to three methods, each with its own scope:
enumeration (every start of the sweep, exact, ``proofs.enumeration``),
exploration (every adversarial execution of every start of the relevant
classes, ``scheduler_explorer``) and Z3 (real positions, fixed n,
``proofs.claims``).  The verdict is REFUTED if any method refutes it,
UNKNOWN if none refutes and some could not decide (a bound was hit, a solver
gave up, the run was interrupted), and HOLDS only when every method that
applies decided it holds.
"""

from __future__ import annotations

from dataclasses import dataclass, field

HOLDS, REFUTED, UNKNOWN = "HOLDS", "REFUTED", "UNKNOWN"
ALL_PROPS = ("collision_free", "min_sum", "terminates", "reaches_optimum")


@dataclass(frozen=True)
class ClaimSpec:
    id: str
    statement: str
    enumeration: str | None = None  # "circle" or "segment" check of proofs.enumeration
    classes: tuple[str, ...] = ()  # start classes the exploration covers
    properties: tuple[str, ...] = ()  # explorer properties that must hold on them
    z3: bool = False


CLAIMS: tuple[ClaimSpec, ...] = (
    ClaimSpec("r-02", "every optimal assignment leaves some robot where it is", "circle", z3=True),
    ClaimSpec("r-02:exists", "some optimal assignment leaves a robot where it is (D* = min_i D_r_i)", "circle", z3=True),
    ClaimSpec("r-2", "every minimal-cost assignment is one of the n anchored assignments", "circle", z3=True),
    ClaimSpec("r-2:value", "the optimum equals the best of the n anchored assignments", "circle", z3=True),
    ClaimSpec("l-5", "a robot and its mirror image have equal anchored cost", "circle", z3=True),
    ClaimSpec("l-6", "one line of symmetry + unique optimum: the extremal robot is on the line", "circle", z3=True),
    ClaimSpec("obs-two-on-los", "I2 with two robots on the line: both extremal, on one polygon", "circle", z3=True),
    ClaimSpec("obs-multi-los", "a start in I5 is already a regular n-gon", "circle", z3=True),
    ClaimSpec("lemma-extremal-rot", "in I4 all extremal robots are in one rotational class", "circle", z3=True),
    ClaimSpec("obs-rot-no-unique", "in I4 the optimal assignment is not unique", "circle", z3=True),
    ClaimSpec("lemma-8", "one line of symmetry through no robot: no optimal polygon is symmetric", "circle", z3=True),
    ClaimSpec("thm-main:I3", "every I3 start is unsolvable (no symmetric optimal polygon)", "circle", z3=True),
    ClaimSpec("thm-main:I6", "every I6 start is unsolvable (no symmetric optimal polygon)", "circle", z3=True),
    ClaimSpec("thm-main:I1", "every I1 start has a symmetric optimal polygon", "circle", z3=True),
    ClaimSpec("thm-main:I2", "every I2 start has a symmetric optimal polygon", "circle", z3=True),
    ClaimSpec("thm-main:I4", "every I4 start has a symmetric optimal polygon", "circle", z3=True),
    ClaimSpec("thm-main:I5", "every I5 start has a symmetric optimal polygon", "circle", z3=True),
    ClaimSpec("l-3", "I1, unique optimum: the fixed polygon stays fixed while the candidate moves",
              classes=("I1'",), properties=("target_invariance",), z3=True),
    ClaimSpec("l-4", "on arrival, anchoring at the arrived robot gives the same assignment", "circle", z3=True),
    ClaimSpec("lem:n-robots", "I2: the fixed polygon stays fixed while a mirror pair moves",
              classes=("I2",), properties=("target_invariance",), z3=True),
    ClaimSpec("l-8", "I1, several optima: the polygon fixed by the minimum view stays fixed",
              classes=("I1''",), properties=("target_invariance",), z3=True),
    ClaimSpec("lem:rot-invariance", "I4: the fixed polygon stays fixed while a rotational class moves",
              classes=("I4",), properties=("target_invariance",), z3=True),
    ClaimSpec("obs-01", "AsymU1dMinSumC: collision-free, optimal, terminating (I1, unique optimum)",
              classes=("I1'",), properties=ALL_PROPS),
    ClaimSpec("obs-02", "AsymM1dMinSumC: collision-free, optimal, terminating (I1, several optima)",
              classes=("I1''",), properties=ALL_PROPS),
    ClaimSpec("lem-correct-symu", "SymU1dMinSumC: collision-free, optimal, terminating on I2",
              classes=("I2",), properties=ALL_PROPS),
    ClaimSpec("l-9", "I4 is solved (by RotSymM1dMinSumC)", classes=("I4",), properties=ALL_PROPS),
    ClaimSpec("lem-correct-rotsym", "RotSymM1dMinSumC: collision-free, optimal, terminating on I4",
              classes=("I4",), properties=ALL_PROPS),
    ClaimSpec("thm-main", "solvable exactly outside I3 and I6 (the algorithm solves I1, I2, I4, I5)",
              classes=("I1'", "I1''", "I2", "I4", "I5"), properties=ALL_PROPS),
    ClaimSpec("r-1", "segment: the order-preserving assignment to (2i-1)m/(2n) is optimal", "segment", z3=True),
    ClaimSpec("obs-endpoint-invariant", "segment: the assignment does not depend on the endpoint", "segment", z3=True),
    ClaimSpec("l-1", "1dMinSumL: collision-free optimal placement on the segment",
              classes=("segment",), properties=("collision_free", "min_sum", "reaches_optimum")),
    ClaimSpec("l-2", "1dMinSumL terminates", classes=("segment",), properties=("terminates",)),
)
CLAIM_IDS = tuple(c.id for c in CLAIMS)
# thm-main also needs the unsolvable classes to be unsolvable.
THM_MAIN_PARTS = ("thm-main:I3", "thm-main:I6")


@dataclass
class MethodResult:
    method: str  # "enumeration" | "exploration" | "z3"
    verdict: str
    scope: str
    counterexamples: int = 0
    examples: list = field(default_factory=list)  # witnesses (dicts) or start positions
    note: str = ""


@dataclass
class ClaimResult:
    spec: ClaimSpec
    methods: list[MethodResult]
    traces: list = field(default_factory=list)  # (positions, property, trace) of counterexample runs

    @property
    def verdict(self) -> str:
        vs = [m.verdict for m in self.methods]
        if not vs:
            return UNKNOWN
        if REFUTED in vs:
            return REFUTED
        if UNKNOWN in vs:
            return UNKNOWN
        return HOLDS

    @property
    def counterexamples(self) -> int:
        return max((m.counterexamples for m in self.methods), default=0)


def combine(verdicts) -> str:
    vs = list(verdicts)
    if REFUTED in vs:
        return REFUTED
    if UNKNOWN in vs or not vs:
        return UNKNOWN
    return HOLDS
