"""Z3 proofs of the paper's claims for each fixed n (issue 4).

``run_claims(n, claim_ids=None, timeout=60, smt2_dir=None)`` is the library
entry point: pure, no printing.  The claims are ``proofs.registry``'s, their
queries ``proofs.claims``', the encoding ``proofs.encoding``'s, the model/
re-check of witnesses ``proofs.recheck``'s.  Verdicts are
``model.verdicts.Verdict`` (re-exported here), results ``ClaimResult``.

Importing the package (as every ``proofs.X`` import does) loads neither Z3 nor
``proofs.runner``: ``run_claims`` and ``run_claim`` are imported on first use
(``__getattr__``), so that the enumeration, the registry and the result type
serve ``verify explore`` and the reports where Z3 is not installed.
"""

from model.verdicts import Verdict
from proofs.verdict import ClaimResult

__all__ = ["run_claims", "run_claim", "ClaimResult", "Verdict", "claim_ids"]

_FROM_RUNNER = ("run_claims", "run_claim")


def __getattr__(name: str):
    if name in _FROM_RUNNER:
        from proofs import runner  # loads z3

        value = getattr(runner, name)
        globals()[name] = value  # found directly from now on
        return value
    raise AttributeError(f"module 'proofs' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_FROM_RUNNER))


def claim_ids() -> tuple[str, ...]:
    """The claims Z3 decides, in registry order."""
    from proofs.registry import Z3_IDS
    return Z3_IDS
