"""The paper's decision (``model.algorithms.circle.plan`` at the default options) over any ordered field.

The model's code runs on int ticks (``Ring`` checks them, ``%``, sets keyed by positions), so a
symbolic number cannot pass through it.  This is the same algorithm written once against a
comparison object ``K`` (``symbolic_paths``): with ``CONCRETE`` and ``Fraction`` positions it is a
plain function of a real configuration, with the path oracle and ``Lin`` positions its paths are the
pieces of the decision.  tests/test_continuous_decision.py checks it, robot by robot and frame by
frame, against ``circle.decide`` on grid configurations (Hypothesis): the model stays the reference.

Units are turns: the circle has length 1 and the side of the n-gon is 1/n.  ``p`` is the observer's
view in its frame: p[0] = 0 < p[1] < ... < p[n-1] < 1 (the order is known, never compared).  Every
``% m`` of the model is ``mod1`` on a value known to lie in (-1, 2): two or three affine cases.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from model.algorithms.options import resolve_options

ONE = Fraction(1)


@dataclass(frozen=True)
class SymMove:
    """The observer's move in its frame: direction (+1 its clockwise), distance, and who decided."""

    direction: int
    distance: object  # Fraction or Lin, in turns
    routine: str
    anchor: int  # the robot of the frame whose polygon it is (index in the view)


def supports(options: dict) -> bool:
    """Whether this rewrite is the model's algorithm under ``options`` (the defaults only)."""
    return dict(options) == resolve_options()


def mod1(K, v):
    if K.lt(v, 0):
        return v + 1
    if K.lt(v, 1):
        return v
    return v - 1


def arc_dist(K, a, b):
    d = mod1(K, b - a)
    o = 1 - d
    return d if K.le(d, o) else o


def lexcmp(K, u, v) -> int:
    for a, b in zip(u, v):
        c = K.cmp(a, b)
        if c:
            return c
    return 0


def argmin(K, items, key):
    best = None
    for i in items:
        if best is None or lexcmp(K, key(i), key(best)) < 0:
            best = i
    return best


class Config:
    """One configuration in the observer's frame, with the model's derived notions on demand."""

    def __init__(self, K, p):
        self.K, self.p, self.n = K, list(p), len(p)
        n = self.n
        self.gap = [p[k + 1] - p[k] for k in range(n - 1)] + [1 - p[n - 1]]
        self._vs = None

    def member(self, y) -> bool:
        return any(self.K.eq(y, z) for z in self.p)

    def is_uniform(self) -> bool:
        side = Fraction(1, self.n)
        return all(self.K.eq(g, side) for g in self.gap)

    def reflections(self) -> list:
        K, p = self.K, self.p
        return [c for c in p if all(self.member(mod1(K, c - x)) for x in p)]

    def rotation_order(self) -> int:
        K, p = self.K, self.p
        return sum(1 for r in p if all(self.member(mod1(K, x + r)) for x in p))

    def targets(self, e: int) -> list:
        n, p = self.n, self.p
        out = [None] * n
        for k in range(n):
            out[(e + k) % n] = mod1(self.K, p[e] + Fraction(k, n))
        return out

    def cost(self, e: int):
        t = self.targets(e)
        return sum((arc_dist(self.K, x, y) for x, y in zip(self.p, t)), Fraction(0))

    def view_plus(self, i: int) -> tuple:
        out, acc = [Fraction(0)], Fraction(0)
        for k in range(self.n - 1):
            acc = acc + self.gap[(i + k) % self.n]
            out.append(acc)
        return tuple(out)

    def view_minus(self, i: int) -> tuple:
        out, acc = [Fraction(0)], Fraction(0)
        for k in range(1, self.n):
            acc = acc + self.gap[(i - k) % self.n]
            out.append(acc)
        return tuple(out)

    def views(self):
        if self._vs is None:
            vs = []
            for i in range(self.n):
                a, b = self.view_plus(i), self.view_minus(i)
                vs.append(a if lexcmp(self.K, a, b) <= 0 else b)
            self._vs = vs
        return self._vs

    def on_line(self, c) -> list:
        K = self.K
        return [i for i, x in enumerate(self.p) if K.eq(2 * x - c, 0) or K.eq(2 * x - c, 1)]


def d_star(K, p):
    c = Config(K, p)
    costs = [c.cost(i) for i in range(c.n)]
    best = costs[0]
    for x in costs[1:]:
        if K.lt(x, best):
            best = x
    return best


def _route(cfg: Config, j: int, target):
    K, p = cfg.K, cfg.p
    x = p[j]
    cw = mod1(K, target - x)
    if K.eq(cw, 0):
        return None
    ccw = 1 - cw
    c = K.cmp(cw, ccw)
    direction, dist = (-1, ccw) if c > 0 else (1, cw)  # a tie is antipodal: the frame's clockwise
    for k, q in enumerate(p):
        if k != j and K.le(mod1(K, direction * (q - x)), dist):
            return None
    return direction, dist


def _my_move(cfg: Config, routine: str, e: int, exclude=()):
    """The observer's (robot 0's) move when the polygon through robot e is fixed, or None."""
    K = cfg.K
    vs = cfg.views()
    t = cfg.targets(e)
    cands = []
    for j in range(cfg.n):
        if j in exclude:
            continue
        r = _route(cfg, j, t[j])
        if r is not None:
            cands.append((j, r[0], r[1]))
    if not cands or cands[0][0] != 0:
        return None
    key = lambda c: (c[2],) + tuple(vs[c[0]])  # noqa: E731  (distance, then view: the model's tuple order)
    best = argmin(K, cands, key)
    if best[0] != 0 and lexcmp(K, key(cands[0]), key(best)) != 0:
        return None
    return SymMove(cands[0][1], cands[0][2], routine, e)


def decide(K, p):
    """The observer's move (``SymMove``) or None, as ``circle.decide`` at the default options."""
    cfg = Config(K, p)
    n = cfg.n
    if cfg.is_uniform():
        return None
    refl = cfg.reflections()
    w = cfg.rotation_order()
    costs = [cfg.cost(i) for i in range(n)]
    best = costs[0]
    for x in costs[1:]:
        if K.lt(x, best):
            best = x
    ext = [i for i, c in enumerate(costs) if K.eq(c, best)]
    vs = cfg.views()
    fv = [cfg.view_plus(i) for i in range(n)]
    by_view = lambda idx: argmin(K, idx, lambda i: tuple(vs[i]) + tuple(fv[i]) + (i,))  # noqa: E731
    if not refl:
        if w == 1:
            if len(ext) == 1:
                return _my_move(cfg, "AsymU1dMinSumC", ext[0])
            return _my_move(cfg, "AsymM1dMinSumC", by_view(ext))
        e = by_view(ext)
        return _my_move(cfg, "RotSymM1dMinSumC", e, exclude=set(ext))
    on = any(i in ext for c in refl for i in cfg.on_line(c))
    if len(refl) == 1 and on:
        on_line = [i for i in cfg.on_line(refl[0]) if i in ext]
        return _my_move(cfg, "SymU1dMinSumC", min(on_line))
    return None  # I3, I6 (option unsolvable = stop) and I5 (option i5 = stop)
