"""JSON writing shared by the commands: exact numbers, one verdict word, stable key order.

A rational is written in one form everywhere: a JSON integer when it is whole, else the
string "p/q" in lowest terms (so 5/2 is "5/2", never 2.5).  A verdict is written as its
``Verdict.word`` (HOLDS / REFUTED / UNKNOWN), the word every output uses.
"""

from __future__ import annotations

import json
from fractions import Fraction

from model.verdicts import Verdict


def rational(x: Fraction | int) -> int | str:
    """The one JSON form of an exact rational: an int when whole, else "p/q"."""
    x = Fraction(x)
    return int(x) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def exact(x):
    """``x`` with every Fraction as ``rational`` and every Verdict as its word (dicts, lists, tuples walked)."""
    if isinstance(x, Verdict):
        return x.word
    if isinstance(x, Fraction):
        return rational(x)
    if isinstance(x, dict):
        return {k: exact(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [exact(v) for v in x]
    return x


def dumps(obj, indent: int | None = 2) -> str:
    return json.dumps(exact(obj), indent=indent, sort_keys=False)
