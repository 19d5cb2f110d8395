"""Z3 proofs of the paper's claims for each fixed n (issue 4).

``run_claims(n, claim_ids=None, timeout=60, smt2_dir=None)`` is the library
entry point: pure, no printing.  Claims live in ``proofs.claims``, the
encoding in ``proofs.encoding``, the model/ re-check of witnesses in
``proofs.recheck``.
"""

from proofs.runner import run_claim, run_claims
from proofs.verdict import ClaimResult, Verdict

__all__ = ["run_claims", "run_claim", "ClaimResult", "Verdict", "claim_ids"]


def claim_ids() -> tuple[str, ...]:
    from proofs.claims import CLAIM_IDS
    return CLAIM_IDS
