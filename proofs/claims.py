"""The paper's claims as Z3 queries: each builds the NEGATION of the claim for one n.

unsat -> PROVED; sat -> a counterexample, re-checked in model/ (recheck.py).
The claims themselves (ids, statements, the readings encoded here and their
scopes) are ``proofs.registry``'s; their queries are ``QUERIES[id]`` and the
joint queries ``JOINTS[id]`` (``proofs.query``), built by the modules loaded
here, one per part of the paper:

* ``proofs.claims_assignment``: Results r-02 and r-2 (assignments on the circle), the joint r-02+r-2:value;
* ``proofs.claims_symmetry``: the static symmetry lemmas and the main theorem's premises per class;
* ``proofs.claims_segment``: the segment (Section 3);
* ``proofs.claims_move``: one move of the reference algorithm.

The encoding is ``proofs.encoding`` (see its docstring for the conventions).
Importing this module registers every query and checks that each claim the
registry gives Z3 has one.
"""

from __future__ import annotations

# each registers its queries; in the paper's order, which is the order of QUERIES
import proofs.claims_assignment  # noqa: F401
import proofs.claims_symmetry  # noqa: F401
import proofs.claims_segment  # noqa: F401
import proofs.claims_move  # noqa: F401
from proofs.query import JOINTS, QUERIES, Joint, Query
from proofs.registry import BY_ID, Z3_IDS

__all__ = ["QUERIES", "JOINTS", "Query", "Joint"]

missing = [cid for cid in Z3_IDS if BY_ID[cid].z3_query not in QUERIES]
assert not missing, f"registered for Z3 without a query: {missing}"
