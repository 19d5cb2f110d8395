"""The one verdict vocabulary of proofs, explorations and the claims ledger.

Every layer decides the same three things about a claim or a property: it
holds, it is refuted (a counterexample was found), or it was not decided.
Each output names them in its own words, and those words are pinned by files
(expectations, golden ledgers, exploration JSON), so they are rendered here,
once:

=========  ===========  ===========================  =============  ==============
member     ``value``    ``word`` (ledger, --expect)  ``proof_word``  ``symbol``
=========  ===========  ===========================  =============  ==============
HOLDS      holds        HOLDS                        PROVED         ok
REFUTED    violated     REFUTED                      REFUTED        FAIL
UNKNOWN    unknown      UNKNOWN                      UNKNOWN        ?
=========  ===========  ===========================  =============  ==============

``value`` is the explorer's per-property word (exploration JSON, traces,
report.json's per-start verdicts).  It is the value, not one rendering among
others, so that the explorer can use the members where it now uses those
strings without a file changing: a ``StrEnum`` member equals, prints and
serialises as its value.  ``proof_word`` is what ``verify prove`` prints and
writes, ``word`` what the ledger prints and an expectation file holds,
``symbol`` the ledger's "decided by" column.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from typing import NamedTuple


class Verdict(enum.StrEnum):
    HOLDS = "holds"
    REFUTED = "violated"
    UNKNOWN = "unknown"  # a bound was hit, a solver gave up, a witness failed its re-check, or the run stopped

    @property
    def word(self) -> str:
        return _WORDS[self].word

    @property
    def proof_word(self) -> str:
        return _WORDS[self].proof_word

    @property
    def symbol(self) -> str:
        return _WORDS[self].symbol

    @classmethod
    def from_word(cls, word: str) -> "Verdict":
        """The verdict a ledger word (``word``) names; ValueError for anything else."""
        for v, w in _WORDS.items():
            if w.word == word:
                return v
        raise ValueError(f"a verdict is one of {', '.join(WORDS)}, got {word!r}")


class _Rendering(NamedTuple):
    word: str
    proof_word: str
    symbol: str


_WORDS = {
    Verdict.HOLDS: _Rendering("HOLDS", "PROVED", "ok"),
    Verdict.REFUTED: _Rendering("REFUTED", "REFUTED", "FAIL"),
    Verdict.UNKNOWN: _Rendering("UNKNOWN", "UNKNOWN", "?"),
}
WORDS = tuple(r.word for r in _WORDS.values())


class Solvability(enum.StrEnum):
    """What ``verify synthesize`` decides about a set of starts: some algorithm solves them all
    (SOLVABLE, with the algorithm), none does (UNSOLVABLE, with a certificate), or a budget ran out."""

    SOLVABLE = "SOLVABLE"
    UNSOLVABLE = "UNSOLVABLE"
    UNKNOWN = "UNKNOWN"


def combine(verdicts: Iterable[Verdict]) -> Verdict:
    """REFUTED if any is, else UNKNOWN if any is or there are none, else HOLDS."""
    vs = list(verdicts)
    if Verdict.REFUTED in vs:
        return Verdict.REFUTED
    if not vs or Verdict.UNKNOWN in vs:
        return Verdict.UNKNOWN
    return Verdict.HOLDS
