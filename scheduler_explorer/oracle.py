"""Per-configuration facts the explorer asks for: decisions and D*.

An algorithm's decision depends only on the positions (robots are
oblivious), so ``CachedOracle`` computes every robot's decisions once per
configuration class, on a canonical representative found from the gap
sequence (2n candidates, not 2m), and maps the answer back with the
transform.  ``NaiveOracle`` recomputes at every call; it is the baseline of
the benchmark and the reference the cached one is tested against.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.algorithms.registry import Algorithm
from model.costs import d_star
from model.geometry import Ring, Segment, Transform

# (target, direction, polygon) in world coordinates.
Choice = tuple[int, int, tuple[int, ...]]


@dataclass(frozen=True)
class DomainSpec:
    """Which world the robots live in: a ring of m ticks or the segment [0, m]."""

    domain: str  # "circle" or "segment"
    ticks: int

    def config(self, positions):
        if self.domain == "circle":
            return Ring(self.ticks, tuple(sorted(positions)))
        return Segment(self.ticks, tuple(sorted(positions)))


def _distinct(choices) -> tuple[Choice | None, ...]:
    """Distinct answers over the two orientations; None (a null move) kept as an answer."""
    out = []
    for c in choices:
        if c not in out:
            out.append(c)
    return tuple(out)


def _world_choices(alg: Algorithm, spec: DomainSpec, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
    """For each robot (sorted index) the distinct decisions over both frame orientations."""
    cfg = spec.config(positions)
    out = []
    for i in range(cfg.n):
        cs = []
        for o in (1, -1):
            d = alg.look_circle(cfg, i, o) if spec.domain == "circle" else alg.look_segment(cfg, i, o)
            cs.append(None if d is None else (d.target, d.direction, d.polygon))
        out.append(_distinct(cs))
    return tuple(out)


def _dstar(spec: DomainSpec, positions) -> int:
    if spec.domain == "circle":
        return d_star(Ring(spec.ticks, tuple(sorted(positions))))
    from model.segment import cost

    return cost(Segment(spec.ticks, tuple(sorted(positions))))


class NaiveOracle:
    """No cache: every question recomputes the algorithm from the view."""

    def __init__(self, alg: Algorithm, spec: DomainSpec):
        self.alg, self.spec = alg, spec

    def choices(self, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
        return _world_choices(self.alg, self.spec, positions)

    def d_star(self, positions) -> int:
        return _dstar(self.spec, positions)


def ring_canonical(positions: tuple[int, ...], m: int) -> tuple[tuple[int, ...], Transform]:
    """Canonical sorted positions of a ring configuration and a transform onto it.

    Candidates: the 2n images putting some robot at 0, compared by gap
    sequence (equivalently by position tuple).
    """
    n = len(positions)
    gaps = [(positions[(i + 1) % n] - positions[i]) % m for i in range(n)]
    best = None
    best_key = None
    for i in range(n):
        g = tuple(gaps[i:] + gaps[:i])
        if best is None or g < best:
            best, best_key = g, (1, i)
        # Counter-clockwise from robot i: gaps[i-1], gaps[i-2], ...
        r = tuple(gaps[(i - 1 - k) % n] for k in range(n))
        if r < best:
            best, best_key = r, (-1, i)
    sign, i = best_key
    t = Transform(sign, (-sign * positions[i]) % m)
    canon = [0]
    for g in best[:-1]:
        canon.append(canon[-1] + g)
    return tuple(canon), t


class CachedOracle:
    """Decisions and D* cached per configuration class (see module docstring)."""

    def __init__(self, alg: Algorithm, spec: DomainSpec):
        self.alg, self.spec = alg, spec
        self._choices: dict = {}
        self._dstar: dict = {}
        self.hits = 0
        self.misses = 0

    def _canon(self, positions):
        if self.spec.domain == "circle":
            return ring_canonical(positions, self.spec.ticks)
        m = self.spec.ticks
        mirrored = tuple(sorted(m - x for x in positions))
        if mirrored < positions:
            return mirrored, Transform(-1, m)
        return positions, Transform(1, 0)

    def choices(self, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
        canon, t = self._canon(positions)
        got = self._choices.get(canon)
        if got is None:
            self.misses += 1
            got = _world_choices(self.alg, self.spec, canon)
            self._choices[canon] = got
        else:
            self.hits += 1
        if canon == positions:
            return got
        m = self.spec.ticks
        inv = t.inverse(m) if self.spec.domain == "circle" else t  # the segment mirror is an involution
        mod = m if self.spec.domain == "circle" else None
        # canonical index k holds the robot at canon[k]; world robot at inv(canon[k]).
        world_pos = [inv.sign * c + inv.shift for c in canon]
        if mod:
            world_pos = [x % mod for x in world_pos]
        order = sorted(range(len(canon)), key=lambda k: world_pos[k])
        out = []
        for k in order:
            cs = []
            for c in got[k]:
                if c is None:
                    cs.append(None)
                    continue
                tg, dr, poly = c
                wt = inv.sign * tg + inv.shift
                wp = [inv.sign * v + inv.shift for v in poly]
                if mod:
                    wt %= mod
                    wp = [v % mod for v in wp]
                cs.append((wt, inv.sign * dr, tuple(sorted(wp))))
            out.append(tuple(cs))
        return tuple(out)

    def d_star(self, positions) -> int:
        key = tuple(sorted(positions))
        v = self._dstar.get(key)
        if v is None:
            canon, _ = self._canon(key)
            v = self._dstar.get(canon)
            if v is None:
                v = _dstar(self.spec, canon)
                self._dstar[canon] = v
            self._dstar[key] = v
        return v
