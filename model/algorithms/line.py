"""Reference implementation of 1dMinSumL (Algorithm alg:1dMinSumL) on [0, m].

Robot i (from the frame's endpoint a) is assigned x_i* (Result r-1).  It is a
candidate when the closed segment [r_i, x_i*] holds no other robot (Lemma
l-1's definition; option ``free_path=open`` drops the endpoint).  Among the
candidates, the one of highest order in F moves (option ``segment_tiebreak``).
"""

from __future__ import annotations

from model.algorithms.frame import Decision, SegmentView
from model.geometry import Segment
from model.segment import targets


def candidates(seg: Segment, opt: dict, variant: str | None = None) -> list[int]:
    ts = targets(seg)
    out = []
    for i, (x, t) in enumerate(zip(seg.positions, ts)):
        if x == t:
            continue
        lo, hi = min(x, t), max(x, t)
        closed = opt["free_path"] == "closed"
        blocked = variant != "no_free_path" and any(
            (lo < q < hi) or (closed and q == t) for k, q in enumerate(seg.positions) if k != i)
        if not blocked:
            out.append(i)
    return out


def decide(view_: SegmentView, opt: dict, variant: str | None = None) -> Decision | None:
    seg = Segment(view_.length, view_.positions)
    ts = targets(seg)
    cands = candidates(seg, opt, variant)
    if opt["segment_tiebreak"] == "frame":
        cands = cands[-1:]
    if view_.me not in cands:
        return None
    x, t = seg.positions[view_.me], ts[view_.me]
    return Decision(t, 1 if t > x else -1, ts, "1dMinSumL")
