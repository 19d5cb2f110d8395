"""Exact geometry of robots on a discretised circle and segment.

A circle is a ring of ``m`` ticks; a position is an integer in ``[0, m)`` and
"clockwise" is the direction of increasing ticks (the robots themselves do not
agree on it; see ``model.algorithms.frame``).  A segment is ``[0, m]`` with
integer positions.  Nothing here uses floating point: fractions of a turn are
converted exactly with ``fractions.Fraction``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import lcm
from typing import Iterable, Sequence

from model.errors import InputError


def cw_dist(a: int, b: int, m: int) -> int:
    """Clockwise (increasing-tick) distance from ``a`` to ``b`` on a ring of ``m``."""
    return (b - a) % m


def arc_dist(a, b, m):
    """The paper's d_arc: length of the shorter arc between ``a`` and ``b``.

    Works for ints and for ``Fraction`` positions alike.
    """
    d = (b - a) % m
    return min(d, m - d)


@dataclass(frozen=True)
class Transform:
    """The isometry ``x -> sign * x + shift (mod m)`` of the ring.

    ``sign = -1`` is a reflection (its axis passes through ``shift / 2`` and
    ``shift / 2 + m / 2``); ``sign = +1`` is a rotation by ``shift``.
    """

    sign: int
    shift: int

    def apply(self, x, m):
        return (self.sign * x + self.shift) % m

    def compose(self, other: "Transform", m: int) -> "Transform":
        """``self`` after ``other``."""
        return Transform(self.sign * other.sign, (self.sign * other.shift + self.shift) % m)

    def inverse(self, m: int) -> "Transform":
        # x = s*y + t  =>  y = s*(x - t)
        return Transform(self.sign, (-self.sign * self.shift) % m)


IDENTITY = Transform(1, 0)


@dataclass(frozen=True)
class Ring:
    """n robots at distinct ticks of a circle of ``ticks`` ticks.

    ``positions`` is kept sorted, so robot ``i`` is the i-th robot clockwise
    from tick 0; that is the cyclic order Result r-2 refers to.
    """

    ticks: int
    positions: tuple[int, ...]

    def __post_init__(self):
        m, pos = self.ticks, self.positions
        if not isinstance(m, int) or m < 1:
            raise InputError(f"the tick count must be a positive integer, got {m!r}")
        if len(pos) < 2:
            raise InputError(f"need at least 2 robots, got {len(pos)}")
        for p in pos:
            if not isinstance(p, int) or not 0 <= p < m:
                raise InputError(f"position {p} is outside the ring [0, {m})")
        if len(set(pos)) != len(pos):
            dup = sorted({p for p in pos if pos.count(p) > 1})
            raise InputError(f"duplicate position(s) {', '.join(map(str, dup))}: robots start at distinct points")
        if m % len(pos) != 0:
            raise InputError(f"n = {len(pos)} does not divide the tick count {m}, so the regular n-gon has no vertices on ticks")
        if tuple(sorted(pos)) != pos:
            object.__setattr__(self, "positions", tuple(sorted(pos)))

    @property
    def n(self) -> int:
        return len(self.positions)

    @property
    def side(self) -> int:
        """Arc length between consecutive vertices of a regular n-gon, m / n."""
        return self.ticks // self.n

    def gaps(self) -> tuple[int, ...]:
        """Clockwise gap from robot i to robot i+1, for every i."""
        p, m, n = self.positions, self.ticks, self.n
        return tuple((p[(i + 1) % n] - p[i]) % m for i in range(n))

    def transform(self, t: Transform) -> "Ring":
        return Ring(self.ticks, tuple(sorted(t.apply(x, self.ticks) for x in self.positions)))

    def rotate(self, r: int) -> "Ring":
        return self.transform(Transform(1, r % self.ticks))

    def reflect(self, c: int = 0) -> "Ring":
        """Mirror image under ``x -> c - x``."""
        return self.transform(Transform(-1, c % self.ticks))

    def canonical(self) -> "Ring":
        """Representative of the class under rotation and reflection.

        The lexicographically smallest position tuple over the 2n images that
        put some robot at tick 0; every image of the class has such a robot, so
        this is a true canonical form.
        """
        return self.transform(canonical_transform(self))

    def is_uniform(self) -> bool:
        """True when the robots already sit on a regular n-gon."""
        s = self.side
        return all(g == s for g in self.gaps())


def canonical_transform(ring: Ring) -> Transform:
    """A transform taking ``ring`` to its canonical form (see Ring.canonical)."""
    m = ring.ticks
    best = None
    best_t = IDENTITY
    for p in ring.positions:
        for sign in (1, -1):
            t = Transform(sign, (-sign * p) % m)
            img = tuple(sorted(t.apply(x, m) for x in ring.positions))
            if best is None or img < best:
                best, best_t = img, t
    return best_t


@dataclass(frozen=True)
class Segment:
    """n robots at distinct integer points of the segment ``[0, length]``.

    ``length`` is a multiple of 2n, so that the paper's targets
    ``(2i-1) * length / (2n)`` (Result r-1) are integer points.
    """

    length: int
    positions: tuple[int, ...]

    def __post_init__(self):
        m, pos = self.length, self.positions
        if not isinstance(m, int) or m < 1:
            raise InputError(f"the segment length must be a positive integer, got {m!r}")
        if len(pos) < 2:
            raise InputError(f"need at least 2 robots, got {len(pos)}")
        for p in pos:
            if not isinstance(p, int) or not 0 <= p <= m:
                raise InputError(f"position {p} is outside the segment [0, {m}]")
        if len(set(pos)) != len(pos):
            dup = sorted({p for p in pos if pos.count(p) > 1})
            raise InputError(f"duplicate position(s) {', '.join(map(str, dup))}: robots start at distinct points")
        if m % (2 * len(pos)) != 0:
            raise InputError(f"the segment length {m} is not a multiple of 2n = {2 * len(pos)}, so the targets are not integer points")
        if tuple(sorted(pos)) != pos:
            object.__setattr__(self, "positions", tuple(sorted(pos)))

    @property
    def n(self) -> int:
        return len(self.positions)

    def mirror(self) -> "Segment":
        return Segment(self.length, tuple(sorted(self.length - x for x in self.positions)))

    def canonical(self) -> "Segment":
        return min(self, self.mirror(), key=lambda s: s.positions)


# --- parsing ---------------------------------------------------------------


def _parse_number(token: str) -> Fraction:
    tok = token.strip()
    if not tok:
        raise InputError("empty position in the list (two commas in a row?)")
    try:
        if "/" in tok:
            a, b = tok.split("/", 1)
            num, den = int(a), int(b)
        else:
            return Fraction(tok)
    except (ValueError, ZeroDivisionError):
        raise InputError(f"'{tok}' is not a number") from None
    # Outside the try: InputError is a ValueError and would be swallowed above.
    if den == 0:
        raise InputError(f"'{tok}' divides by zero")
    return Fraction(num, den)


def parse_numbers(text: str | Sequence[str]) -> list[Fraction]:
    """Parse ``"0,1/4,13/25"`` (or a list of such tokens) into exact fractions."""
    if isinstance(text, str):
        tokens = text.split(",")
    else:
        tokens = [t for part in text for t in str(part).split(",")]
    return [_parse_number(t) for t in tokens]


def _reject_duplicate_fractions(vals: list[Fraction]) -> None:
    """Report duplicates as the user wrote them (fractions), not as the ticks they become."""
    dup = sorted({v for v in vals if vals.count(v) > 1})
    if dup:
        raise InputError(f"duplicate position(s) {', '.join(map(str, dup))}: robots start at distinct points")


def ring_from_numbers(values: Iterable[Fraction], ticks: int | None = None) -> Ring:
    """Build a Ring from tick positions (``ticks`` given) or fractions of a turn.

    Without ``ticks`` the values are fractions of a turn in ``[0, 1)`` and the
    tick count is the smallest one that makes every position and every vertex
    of every n-gon anchored at a robot a tick: ``lcm(n, denominators)``.
    """
    vals = list(values)
    if ticks is not None:
        out = []
        for v in vals:
            if v.denominator != 1:
                raise InputError(f"position {v} is not a whole tick (with --ticks, give positions in ticks)")
            out.append(int(v))
        return Ring(ticks, tuple(out))
    if len(vals) < 2:
        raise InputError(f"need at least 2 robots, got {len(vals)}")
    for v in vals:
        if not 0 <= v < 1:
            raise InputError(f"position {v} is not a fraction of a turn in [0, 1) (give --ticks for tick positions)")
    _reject_duplicate_fractions(vals)
    m = lcm(len(vals), *(v.denominator for v in vals))
    return Ring(m, tuple(int(v * m) for v in vals))


def segment_from_numbers(values: Iterable[Fraction], length: int | None = None) -> Segment:
    """Build a Segment from integer points (``length`` given) or fractions of it.

    Without ``length`` the values are fractions of the segment in ``[0, 1]`` and
    the length is ``lcm(2n, denominators)``, the smallest that puts every
    position and every target on an integer point.
    """
    vals = list(values)
    if length is not None:
        out = []
        for v in vals:
            if v.denominator != 1:
                raise InputError(f"position {v} is not a whole tick (with --ticks, give positions in ticks)")
            out.append(int(v))
        return Segment(length, tuple(out))
    if len(vals) < 2:
        raise InputError(f"need at least 2 robots, got {len(vals)}")
    for v in vals:
        if not 0 <= v <= 1:
            raise InputError(f"position {v} is not a fraction of the segment in [0, 1]")
    _reject_duplicate_fractions(vals)
    m = lcm(2 * len(vals), *(v.denominator for v in vals))
    return Segment(m, tuple(int(v * m) for v in vals))


def all_rings(n: int, m: int) -> list[Ring]:
    """Every configuration of n robots on m ticks, one per rotation/reflection class.

    Sorted by canonical position tuple, so sweeps are deterministic.

    The canonical form (``Ring.canonical``) is the configuration with a robot
    at 0 whose gap sequence is the smallest of the 2n rotations and reversed
    rotations (comparing positions from 0 is comparing gaps), so the classes
    are the gap sequences (compositions of m into n parts) that are the
    smallest of their rotations and reversals.  Such a sequence starts with
    its smallest gap, which prunes the enumeration; generating the gaps in
    lexicographic order yields the classes already sorted.
    """
    if m % n:
        raise InputError(f"n = {n} does not divide the tick count {m}")
    if n < 2:
        return [Ring(m, tuple(range(n)))] if n == 1 else []
    out = []
    gaps = [0] * n

    def minimal() -> bool:
        g = tuple(gaps)
        g2 = g + g
        r = g[::-1]
        r2 = r + r
        for i in range(n):
            if g2[i:i + n] < g or r2[i:i + n] < g:
                return False
        return True

    def rec(k: int, rest: int, lo: int) -> None:
        left = n - k  # parts still to choose, each >= lo
        if left == 1:
            gaps[k] = rest
            if minimal():
                pos = [0]
                for d in gaps[:-1]:
                    pos.append(pos[-1] + d)
                out.append(Ring(m, tuple(pos)))
            return
        for g in range(lo, rest - lo * (left - 1) + 1):
            gaps[k] = g
            rec(k + 1, rest - g, lo)

    for g0 in range(1, m // n + 1):
        gaps[0] = g0
        rec(1, m - g0, g0)
    return out


def all_segments(n: int, m: int) -> list[Segment]:
    """Every configuration of n robots on [0, m], one per mirror class, sorted."""
    from itertools import combinations

    seen = set()
    out = []
    for pos in combinations(range(m + 1), n):
        s = Segment(m, pos).canonical()
        if s.positions not in seen:
            seen.add(s.positions)
            out.append(s)
    out.sort(key=lambda s: s.positions)
    return out
