"""The one verdict vocabulary of proofs, explorations and the claims ledger.

Every layer decides the same three things about a claim or a property: it
holds, it is refuted (a counterexample was found), or it was not decided.
Every output (text, JSON, HTML, the ledger, ``verify prove``, expectation
files) names them by one word, ``word``, rendered here once:

=========  ===========  ===================  ==========
member     ``value``    ``word`` (outputs)   ``symbol``
=========  ===========  ===================  ==========
HOLDS      holds        HOLDS                ok
REFUTED    violated     REFUTED              FAIL
UNKNOWN    unknown      UNKNOWN              ?
=========  ===========  ===================  ==========

Code compares members (``v is Verdict.REFUTED``), never strings, and each
member has one name: there is no alias.  ``value`` is the str a member is
(``Verdict`` is a ``StrEnum``); it is not the output word: ``verify.jsonout``
writes a member as its ``word``, and the commands print ``word``.  Where a
bare member is formatted (``str(v)``, an f-string) it is its value, which is
why the values stay as they are: ``verify continuous`` and ``verify
crosscheck`` still print them, and ``verify continuous --json`` writes them.
``symbol`` is the ledger's "decided by" column.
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
    symbol: str


_WORDS = {
    Verdict.HOLDS: _Rendering("HOLDS", "ok"),
    Verdict.REFUTED: _Rendering("REFUTED", "FAIL"),
    Verdict.UNKNOWN: _Rendering("UNKNOWN", "?"),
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
