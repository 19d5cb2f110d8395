"""Z3 queries of the segment's claims (Section 3): Result r-1, the order-keeping assignment to the points
(2i-1)/(2n) is optimal, and the endpoint it is read from does not matter; ``proofs.query`` for what a
query is.  ``r1``'s docstring argues why its one query is the whole negation (``proofs.registry``'s scope
of r-1 points here).
"""

from __future__ import annotations

from fractions import Fraction

import z3

import proofs.recheck as rc
from proofs.encoding import Bijection, value
from proofs.query import Query, absolute, encodes, single


# --- the segment (Section 3) -------------------------------------------------------


def _segment_vars(n):
    y = [z3.Real(f"y{j}") for j in range(n)]
    return y, [y[0] >= 0, y[n - 1] <= 1] + [y[j] < y[j + 1] for j in range(n - 1)]


@encodes("r-1")
def r1(n):
    """A bijection (a Boolean matrix) cheaper than the order-keeping one, whose inverted pairs all cost less crossed.

    The last part adds nothing: if some bijection is cheaper than the identity,
    so is a cheapest one with the fewest inversions, and exchanging the
    vertices of an inverted pair of it removes an inversion, so the exchange
    costs strictly more.  It makes the query one search instead of n!/2
    (20,160 at n = 8): a crossed pair cheaper than uncrossed is impossible on
    a line, so every inverted pair is ruled out by itself.
    """
    y, cons = _segment_vars(n)
    t = [Fraction(2 * s + 1, 2 * n) for s in range(n)]
    dist = [[absolute(y[j] - t[s]) for s in range(n)] for j in range(n)]
    B = Bijection(n, "pi")
    crossed = [z3.Implies(z3.And(B.b[j][c], B.b[l][d]), dist[j][c] + dist[l][d] < dist[j][d] + dist[l][c])
               for j in range(n) for l in range(j + 1, n) for c in range(n) for d in range(c)]
    cheaper = B.cost(dist) < z3.Sum([dist[j][j] for j in range(n)])
    return Query([cons + B.constraints() + [cheaper] + crossed], lambda case, m: {"y": [value(m, v) for v in y]},
                 lambda n_, v: rc.check_segment(n_, v, "r-1"))


@encodes("obs-endpoint-invariant")
def obs_endpoint(n):
    # The ranks are counted from the positions, not the labels, so the negation is invariant under relabelling
    # the robots: sorted positions lose nothing, and let the order decide every comparison (unsorted, n = 8 timed out).
    y, cons = _segment_vars(n)
    bad = []
    for j in range(n):
        ra = 1 + z3.Sum([z3.If(y[l] < y[j], 1, 0) for l in range(n) if l != j])
        rb = 1 + z3.Sum([z3.If(y[l] > y[j], 1, 0) for l in range(n) if l != j])
        ta = (2 * z3.ToReal(ra) - 1) / (2 * n)
        tb = 1 - (2 * z3.ToReal(rb) - 1) / (2 * n)
        bad.append(ta != tb)
    extract = lambda m: {"y": [value(m, v) for v in y]}
    return single(cons + [z3.Or(bad)], extract, lambda n_, v: rc.check_segment(n_, v, "endpoint"))
