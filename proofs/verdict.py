"""The one result type: a claim decided by one method for one n.

Z3 (``proofs.runner``), the enumeration (``proofs.enumeration``) and the
ledger's exploration rows (``verify.check``) all return it; the ledger
combines several into a row (``verify.ledger.LedgerRow``).  The verdict is
``model.verdicts.Verdict``.  It lives in ``proofs``, the lowest layer that
builds one (the explorer reports per-property verdicts, not claims).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from model.verdicts import Verdict

ENUMERATION, EXPLORATION, Z3, SYNTHESIS = "enumeration", "exploration", "z3", "synthesis"
METHODS = (ENUMERATION, EXPLORATION, Z3, SYNTHESIS)
# the methods whose ``examples`` are counterexample starts (positions), not witnesses to draw
STARTS_AS_EXAMPLES = (EXPLORATION, SYNTHESIS)


@dataclass(frozen=True)
class ClaimResult:
    """``examples``: Z3's witness (at most one: {"ticks", "positions", "fractions", "moves", "detail"}), or the
    enumeration's witnesses, or the explored counterexample starts; the first ``verify.check.MAX_EXAMPLES``.

    ``exact`` is False when the method checks less than the claim as written (the registry's
    ``narrower``): its REFUTED refutes the claim, its HOLDS is no evidence that the claim holds.
    """

    id: str
    method: str  # one of METHODS
    n: int
    verdict: Verdict
    scope: str = ""
    reason: str = ""  # why this verdict; the ledger's "note"
    seconds: float = 0.0
    counterexamples: int = 0
    examples: tuple = ()
    vacuous: bool | None = False  # None: could not be decided
    exact: bool = True
    statistics: dict[str, Any] = field(default_factory=dict)

    @property
    def witness(self) -> dict | None:
        return self.examples[0] if self.method == Z3 and self.examples else None

    def to_json(self) -> dict:
        """The object ``verify prove --json`` prints."""
        return {"id": self.id, "n": self.n, "verdict": self.verdict.word, "seconds": round(self.seconds, 3),
                "witness": self.witness, "reason": self.reason}
