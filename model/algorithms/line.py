"""Reference implementation of 1dMinSumL (Algorithm alg:1dMinSumL) on [0, m].

Robot i (from the frame's endpoint a) is assigned x_i* (Result r-1).  It is a
candidate when the closed segment [r_i, x_i*] holds no other robot (Lemma
l-1's definition; option ``free_path=open`` drops the endpoint).  Among the
candidates, the one of highest order in F moves (option ``segment_tiebreak``).
``OneDimMinSumL.free`` is the step the planted bug ``bug-no-free-path`` wraps
(``model.algorithms.bugs``).
"""

from __future__ import annotations

from model.algorithms.frame import Decision, SegmentView
from model.geometry import Segment
from model.segment import targets


class OneDimMinSumL:
    """1dMinSumL for one reading of the options (``opt``: ``resolve_options``' dict)."""

    def __init__(self, opt: dict):
        self.opt = opt

    def free(self, seg: Segment, i: int, t: int) -> bool:
        """Whether robot i's path to ``t`` holds no other robot (option ``free_path``)."""
        x = seg.positions[i]
        lo, hi = min(x, t), max(x, t)
        closed = self.opt["free_path"] == "closed"
        return not any((lo < q < hi) or (closed and q == t) for k, q in enumerate(seg.positions) if k != i)

    def candidates(self, seg: Segment) -> list[int]:
        return [i for i, (x, t) in enumerate(zip(seg.positions, targets(seg))) if x != t and self.free(seg, i, t)]

    def decide(self, view_: SegmentView) -> Decision | None:
        seg = Segment(view_.length, view_.positions)
        ts = targets(seg)
        cands = self.candidates(seg)
        if self.opt["segment_tiebreak"] == "frame":
            cands = cands[-1:]
        if view_.me not in cands:
            return None
        x, t = seg.positions[view_.me], ts[view_.me]
        return Decision(t, 1 if t > x else -1, ts, "1dMinSumL")


def candidates(seg: Segment, opt: dict) -> list[int]:
    return OneDimMinSumL(opt).candidates(seg)


def decide(view_: SegmentView, opt: dict) -> Decision | None:
    return OneDimMinSumL(opt).decide(view_)
