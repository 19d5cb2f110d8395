"""JSON writing shared by the commands: exact numbers, stable key order."""

from __future__ import annotations

import json
from fractions import Fraction


def exact(x):
    """Fractions become ints when whole; half ticks become JSON numbers such as 7.5
    (exact in binary); any other fraction becomes a string such as "7/3"."""
    if isinstance(x, Fraction):
        if x.denominator == 1:
            return int(x)
        if x.denominator == 2:
            return x.numerator / 2
        return f"{x.numerator}/{x.denominator}"
    if isinstance(x, dict):
        return {k: exact(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [exact(v) for v in x]
    return x


def dumps(obj, indent: int | None = 2) -> str:
    return json.dumps(exact(obj), indent=indent, sort_keys=False)
