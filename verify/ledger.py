"""The claims ledger: one row per claim of ``proofs.registry``, its methods' results and the combined verdict.

A claim is decided by up to three methods, each with its own scope:
enumeration (every start of the sweep, exact, ``proofs.enumeration``),
exploration (every adversarial execution of every start of the relevant
classes, ``scheduler_explorer``) and Z3 (real positions, fixed n,
``proofs.claims``).  Each gives a ``proofs.verdict.ClaimResult``.  The verdict
is REFUTED if any method refutes the claim, UNKNOWN if none refutes and an
exact method could not decide (a bound was hit, a solver gave up, the run was
interrupted) or no exact method ran, and HOLDS only when every exact method
that applies decided it holds.  A narrower method (``ClaimResult.exact`` is
False) can refute but never confirms: it checked less than the claim.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.verdicts import Verdict, combine
from proofs.registry import LEDGER, LEDGER_IDS, SOLVABILITY_LEDGER, Claim
from proofs.verdict import ClaimResult

CLAIMS: tuple[Claim, ...] = LEDGER
CLAIM_IDS = LEDGER_IDS
WITH_SOLVABILITY: tuple[Claim, ...] = SOLVABILITY_LEDGER  # the rows of ``verify check --solvability``
ROW_IDS = tuple(c.id for c in WITH_SOLVABILITY)  # every id a ledger row can have


@dataclass(frozen=True)
class LedgerRow:
    spec: Claim
    methods: tuple[ClaimResult, ...]
    traces: tuple = ()  # (positions, property, trace) of counterexample runs (the start's coarse positions)
    # What the exploration's verdict covers on the real circle (``model.scope``); None for a row explored on the
    # segment or not explored at all
    real_circle: str | None = None
    asked: bool = True  # False: ``--properties`` left out a property the claim needs, so its verdict is no answer

    @property
    def verdict(self) -> Verdict:
        return row_verdict(self.methods)

    @property
    def counterexamples(self) -> int:
        return max((m.counterexamples for m in self.methods), default=0)


def row_verdict(results) -> Verdict:
    """The combined verdict of one claim's method results (see the module docstring)."""
    rs = list(results)
    if any(r.verdict is Verdict.REFUTED for r in rs):
        return Verdict.REFUTED
    return combine(r.verdict for r in rs if r.exact)
