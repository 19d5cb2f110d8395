"""Pinned Z3 verdicts at n = 8 of the claims whose queries or witness search were made cheaper for n = 7, 8.

Each refutation is re-checked in model/ by test_proofs.recheck, and its witness must be on a small grid
(the implicant search of proofs.runner; before it the one-move witnesses at n = 8 had up to 10^80 ticks).
"""

from __future__ import annotations

import pytest

from model.verdicts import Verdict
from test_proofs import recheck, result  # tests/ is on the path (no package), as for brute.py

P, R = Verdict.HOLDS, Verdict.REFUTED

N8 = {
    "lemma-8": R, "thm-main:I3:premise": R, "thm-main:I6:premise": R,
    "thm-main:I1:premise": P, "thm-main:I2:premise": P, "thm-main:I4:premise": P, "thm-main:I5:premise": P,
    "r-2": R,
    "lem:n-robots": R, "lem:n-robots:pending": R, "l-8": R, "lem:rot-invariance": R, "lem:rot-invariance:pending": R,
}
# generous: every witness found so far had at most 192 ticks
MAX_TICKS = 1000


@pytest.mark.slow
@pytest.mark.parametrize("cid", list(N8))
def test_pinned_verdict_at_n8(cid):
    r = result(8, cid)
    assert r.verdict is N8[cid], r.reason
    assert r.seconds < 60
    if r.verdict is R:
        recheck(cid, r.witness)
        assert r.witness["ticks"] <= MAX_TICKS, r.witness["ticks"]
    else:
        assert r.witness is None


@pytest.mark.parametrize("cid", ["thm-main:I3:premise", "lemma-8"])
def test_the_split_premise_is_decided_at_n7(cid):
    """Both hold at n = 7 only vacuously (every line of an odd n passes through a robot, and I3 needs none on it);
    the vacuity check splits the premise as the cases are split, which took most of I3's time unsplit."""
    r = result(7, cid)
    assert r.verdict is P and r.statistics["vacuous"] is True, r.reason
