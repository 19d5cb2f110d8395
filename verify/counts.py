"""How many starts and Z3 cases a ``verify check`` has, computed before it runs (in microseconds)."""

from __future__ import annotations

import math
from dataclasses import dataclass


def _log10_comb(a: int, b: int) -> float:
    if not 0 <= b <= a:
        return float("-inf")
    return (math.lgamma(a + 1) - math.lgamma(b + 1) - math.lgamma(a - b + 1)) / math.log(10)


@dataclass(frozen=True)
class Count:
    """A count that may be too large to compute exactly: ``exact`` is None when only ``log10`` is known."""

    exact: int | None
    log10: float

    @classmethod
    def of(cls, value: int) -> "Count":
        return cls(value, math.log10(value) if value > 0 else float("-inf"))

    def __gt__(self, limit: int) -> bool:
        return self.exact > limit if self.exact is not None else self.log10 > math.log10(limit)

    def times(self, k: int) -> "Count":
        return Count(None if self.exact is None else self.exact * k, self.log10 + math.log10(k))

    def text(self, unit: str = "") -> str:
        """For people: 406, 21,287, or about 1.0e29 when the digits would be too many to read."""
        if self.exact is not None and self.exact < 10 ** 15:
            return f"{self.exact:,}{unit}"
        exp = math.floor(self.log10)
        mantissa = round(10 ** (self.log10 - exp), 1)
        if mantissa >= 10:
            mantissa, exp = mantissa / 10, exp + 1
        return f"about {mantissa:.1f}e{exp}{unit}"


# Beyond about 10^30 the exact counts are not worth the big-integer work (comb(10^9, 5 * 10^8) alone
# would hold the interpreter, and Ctrl-C with it, for minutes); the logarithm says enough.
_EXACT_UP_TO_LOG10 = 30
_EXACT_TICKS = 10 ** 12  # Burnside's sum runs over the divisors of gcd(m, n), found by trial division


def _divisors(k: int) -> list[int]:
    small = [d for d in range(1, math.isqrt(k) + 1) if k % d == 0]
    return sorted(set(small + [k // d for d in small]))


def circle_start_count(n: int, m: int) -> Count:
    """How many starts ``all_rings(n, m)`` has: n of m ticks up to rotation and reflection (Burnside)."""
    approx = _log10_comb(m, n) - math.log10(2 * m)
    if approx > _EXACT_UP_TO_LOG10 or m > _EXACT_TICKS:
        return Count(None, max(approx, 0.0))
    rotations = sum(_phi(d) * math.comb(m // d, n // d) for d in _divisors(math.gcd(m, n)))
    if m % 2:  # every axis passes through one tick
        reflections = m * math.comb((m - 1) // 2, n // 2)
    else:  # m/2 axes through two ticks, m/2 through none
        h = m // 2
        through_two = (math.comb(h - 1, n // 2) + math.comb(h - 1, n // 2 - 1)) if n % 2 == 0 else 2 * math.comb(h - 1, (n - 1) // 2)
        through_none = math.comb(h, n // 2) if n % 2 == 0 else 0
        reflections = h * (through_two + through_none)
    return Count.of((rotations + reflections) // (2 * m))


def segment_start_count(n: int, length: int) -> Count:
    """How many starts ``all_segments(n, length)`` has: n of the length+1 points up to the mirror."""
    approx = _log10_comb(length + 1, n) - math.log10(2)
    if approx > _EXACT_UP_TO_LOG10:
        return Count(None, approx)
    # length is even (a multiple of 2n): a mirror-image start is a choice of pairs, with or without the middle.
    symmetric = math.comb(length // 2, n // 2)
    return Count.of((math.comb(length + 1, n) + symmetric) // 2)


def _phi(d: int) -> int:
    out, k, p = d, d, 2
    while p * p <= k:
        if k % p == 0:
            while k % p == 0:
                k //= p
            out -= out // p
        p += 1
    if k > 1:
        out -= out // k
    return out


def z3_case_count(n: int) -> Count:
    """About how many cases the largest Z3 queries have: (n-1)!/2 bijections up to mirror."""
    if n <= 12:
        return Count.of(max(1, math.factorial(n - 1) // 2))
    return Count(None, math.lgamma(n) / math.log(10) - math.log10(2))
