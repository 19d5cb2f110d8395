"""The simulator's adversaries: who acts next, and where a moving robot is stopped.

Every strategy is a seeded policy over the continuous steps of ``continuous``.  Points the
adversary picks are exact rationals from a bounded family, so that a run fits a finite grid and its
trace (which replay walks one tick at a time) stays short:

* drawn points are multiples of 1/(d*m) of a turn (m the start's grid, d drawn per point from
  ``denominators``);
* solved points (``solve``) are any rational the equations give: a point where the moving robot
  makes the configuration symmetric, or ties two anchored costs at the minimum;
* fraction points are a half, a third or two thirds of the robot's move, exactly or one drawn unit
  past it.
A point is used only while the least common grid of the run stays at most ``cap`` ticks
(``admissible``); a drawn point that would exceed it is redrawn on the run's own grid.

Strategies:
  random    every step a robot drawn uniformly: an idle one Looks (a drawn orientation), a moving one
            advances to a drawn point, is stopped at one (at least δ into its move), or arrives;
  stale     Looks first, then the robot that committed last moves first: the first to Look moves
            last, on the stalest snapshot;
  mirror    two robots activated together: mirror images under a line of symmetry when the
            configuration has one (with mirrored orientations), else any two; both Look at one
            configuration and then advance by equal amounts and are stopped together;
  solve     random activation, but moving robots advance to or stop at solved points;
  fraction  random activation, but moving robots stop at (or just past) a half or a third of
            their move.
"""

from __future__ import annotations

import random
from fractions import Fraction
from math import lcm

from model.algorithms.real import ONE, real_anchored_costs, scaled_ring
from model.symmetry import reflections, rotation_order
from scheduler_explorer.simulation.continuous import Context, RealStep, along, choices_of, positions_of, remaining

STRATEGIES = ("random", "stale", "mirror", "solve", "fraction")
DENOMINATORS = (1, 2, 3, 4, 6, 8)  # drawn points: multiples of 1/(d*m) of a turn
REFINEMENT = 120  # a run's grid stays within REFINEMENT * m ticks (lcm(DENOMINATORS) = 24 divides it)


def grid_of(values) -> int:
    return lcm(*(Fraction(v).denominator for v in values))


class Adversary:
    """One run's adversary: ``next(state)`` gives the steps it takes next (one, or a pair's two)."""

    def __init__(self, strategy: str, ctx: Context, rng: random.Random, m: int,
                 denominators=DENOMINATORS, cap: int | None = None):
        if strategy not in STRATEGIES:
            raise ValueError(strategy)
        self.strategy, self.ctx, self.rng, self.m = strategy, ctx, rng, m
        self.denominators = tuple(denominators)
        self.cap = REFINEMENT * m if cap is None else cap
        self.grid = lcm(m, len(ctx.start), ctx.delta.denominator, grid_of(ctx.start))
        self.origin: dict[int, Fraction] = {}  # where each moving robot Looked
        self.committed: list[int] = []  # moving robots, in the order they committed
        self.pair: tuple[int, int] | None = None

    # --- the grid of the run ---------------------------------------------------------------

    def admissible(self, y: Fraction) -> bool:
        return lcm(self.grid, y.denominator) <= self.cap

    def note(self, state, step: RealStep) -> None:
        """Follow the run: the grid its points need, and who moves since when."""
        i = step.robot
        r = state[i]
        self.grid = lcm(self.grid, r[0].denominator, 1 if r[1] is None else r[1].denominator)
        if step.action == "look" and r[1] is not None:
            self.origin[i] = r[0]
            self.committed.append(i)
        elif r[1] is None and i in self.origin:
            del self.origin[i]
            self.committed.remove(i)

    # --- points ----------------------------------------------------------------------------

    def _unit(self) -> Fraction:
        d = self.rng.choice(self.denominators)
        u = Fraction(1, d * self.m)
        return u if lcm(self.grid, u.denominator) <= self.cap else Fraction(1, self.grid)

    def drawn(self, robot, lo: Fraction, hi: Fraction, strict_lo: bool, strict_hi: bool) -> Fraction | None:
        """A drawn distance s along the robot's way, lo <= s <= hi (strict where said), its point on a
        drawn grid; None if that grid has no point there."""
        x, _, d, _ = robot
        u = self._unit()
        # the first point of u's grid at distance >= lo along d (u divides a turn: the grid is the
        # same after reduction mod 1)
        if d == 1:
            s0 = (-((-(x + lo)) // u)) * u - x
        else:
            s0 = x - ((x - lo) // u) * u
        if strict_lo and s0 == lo:
            s0 += u
        top = (hi - s0) // u
        if strict_hi and s0 + top * u == hi:
            top -= 1
        if top < 0:
            return None
        return s0 + self.rng.randint(0, int(top)) * u

    def point(self, robot, s: Fraction) -> Fraction:
        x, _, d, _ = robot
        return (x + d * s) % ONE

    # --- one robot's action ----------------------------------------------------------------

    def look(self, state, i: int) -> list[RealStep]:
        cs = [c for c in choices_of(self.ctx, state, i) if c is not None]
        c = self.rng.choice(cs)
        return [RealStep("look", i, c[0], c[1])]

    def stop_range(self, robot) -> tuple[Fraction, Fraction]:
        return max(self.ctx.delta - robot[3], Fraction(0)), remaining(robot)

    def act(self, state, i: int, points=None) -> list[RealStep]:
        """Steps for moving robot i: ``points`` (distances along its way) are tried first when given."""
        r = state[i]
        rem = remaining(r)
        lo, hi = self.stop_range(r)
        rng = self.rng
        if points:
            s = rng.choice(points)
            y = self.point(r, s)
            steps = [RealStep("move", i, to=y)]
            if s >= lo and s < rem and rng.random() < 0.7:
                steps.append(RealStep("stop", i))
            return steps
        u = rng.random()
        if u < 0.35:
            s = self.drawn(r, Fraction(0), rem, True, True)
            if s is not None:
                return [RealStep("move", i, to=self.point(r, s))]
        elif u < 0.7:
            if lo == 0 and rng.random() < 0.3:
                return [RealStep("stop", i)]
            s = self.drawn(r, lo, rem, lo == 0, True)
            if s is not None:
                return [RealStep("move", i, to=self.point(r, s)), RealStep("stop", i)]
        return [RealStep("move", i, to=r[1])]

    def enabled(self, state) -> list[int]:
        return [i for i, r in enumerate(state)
                if r[1] is not None or any(c is not None for c in choices_of(self.ctx, state, i))]

    def random_step(self, state, enabled) -> list[RealStep]:
        i = self.rng.choice(enabled)
        return self.look(state, i) if state[i][1] is None else self.act(state, i)

    # --- strategies --------------------------------------------------------------------------

    def next(self, state) -> list[RealStep]:
        """The adversary's next steps (non-empty); the caller has checked that some robot is enabled."""
        enabled = self.enabled(state)
        return getattr(self, "_" + self.strategy)(state, enabled)

    def _random(self, state, enabled):
        return self.random_step(state, enabled)

    def _stale(self, state, enabled):
        if self.rng.random() < 0.15:
            return self.random_step(state, enabled)
        lookers = [i for i in enabled if state[i][1] is None]
        if lookers:
            return self.look(state, self.rng.choice(lookers))
        return self.act(state, self.committed[-1])

    def _solve(self, state, enabled):
        i = self.rng.choice(enabled)
        if state[i][1] is None:
            return self.look(state, i)
        points = solved(self.ctx, state, i) if self.rng.random() < 0.6 else []
        return self.act(state, i, [s for s in points if self.admissible(self.point(state[i], s))])

    def _fraction(self, state, enabled):
        i = self.rng.choice(enabled)
        r = state[i]
        if r[1] is None:
            return self.look(state, i)
        if self.rng.random() < 0.6:
            x0 = self.origin[i]
            done = along(x0, r[0], r[2])
            total = done + remaining(r)
            lo, hi = self.stop_range(r)
            past = self._unit() if self.rng.random() < 0.5 else Fraction(0)
            pts = [total * f + past - done for f in (Fraction(1, 2), Fraction(1, 3), Fraction(2, 3))]
            pts = [s for s in pts if lo <= s < hi and s > 0 and self.admissible(self.point(r, s))]
            if pts:
                s = self.rng.choice(pts)
                return [RealStep("move", i, to=self.point(r, s)), RealStep("stop", i)]
        return self.act(state, i)

    def _mirror(self, state, enabled):
        rng = self.rng
        if self.pair is not None:
            a, b = self.pair
            ra, rb = state[a], state[b]
            if ra[1] is None and rb[1] is None:
                self.pair = None
            elif ra[1] is None or rb[1] is None:
                return self.act(state, b if ra[1] is None else a)
            else:
                lo = max(self.stop_range(ra)[0], self.stop_range(rb)[0])
                if lo == 0 and rng.random() < 0.3:
                    return [RealStep("stop", a), RealStep("stop", b)]
                rem = min(remaining(ra), remaining(rb))
                s = self.drawn(ra, Fraction(0), rem, True, False)
                if s is None or not self.admissible(self.point(rb, s)):
                    s = rem
                return [RealStep("move", a, to=self.point(ra, s)), RealStep("move", b, to=self.point(rb, s))]
        lookers = [i for i in enabled if state[i][1] is None]
        if len(lookers) < 2 or rng.random() < 0.2:
            return self.random_step(state, enabled)
        pairs = mirror_pairs(state, lookers)
        a, b, c = rng.choice(pairs) if pairs else (*rng.sample(lookers, 2), None)
        self.pair = (a, b)
        first = self.look(state, a)[0]
        second = self.look(state, b)[0]
        if c is not None:  # b's mirrored orientation: the mirror image of a's decision
            want = ((c - first.target) % ONE, -first.direction)
            if any(ch is not None and (ch[0], ch[1]) == want for ch in choices_of(self.ctx, state, b)):
                second = RealStep("look", b, *want)
        return [first, second]


def mirror_pairs(state, candidates) -> list[tuple[int, int, Fraction]]:
    """(a, b, c): robots a < b among ``candidates`` that the reflection x -> c - x swaps."""
    pos = positions_of(state)
    ring = scaled_ring(pos)
    g = ring.ticks
    index = {x: i for i, x in enumerate(pos)}
    out = []
    for ct in reflections(ring):
        c = Fraction(ct, g)
        for a in candidates:
            b = index.get((c - pos[a]) % ONE)
            if b is not None and a < b and b in candidates:
                out.append((a, b, c))
    return out


def solved(ctx: Context, state, i: int) -> list[Fraction]:
    """Distances s along moving robot i's way (0 < s <= its remaining move, before any robot it would
    meet) where the configuration becomes symmetric or two anchored costs tie at the minimum."""
    r = state[i]
    x, _, d, _ = r
    n = len(state)
    others = [state[k][0] for k in range(n) if k != i]
    limit = min([remaining(r)] + [along(x, q, d) for q in others])
    out = set()
    # symmetric points: an axis c = p + q of the others, i completing it; or a rotation by j/w
    cands = set()
    for a in others:
        for b in others:
            c = a + b
            cands.update(((c - q) % ONE for q in others))
            cands.update(((c / 2) % ONE, (c / 2 + Fraction(1, 2)) % ONE))
    for w in range(2, n + 1):
        if n % w == 0:
            cands.update(((q + Fraction(j, w)) % ONE for q in others for j in range(1, w)))
    for y in cands - set(others):
        s = along(x, y, d)
        if 0 < s < limit or s == limit == remaining(r):
            ring = scaled_ring(sorted(others + [y]))
            if reflections(ring) or rotation_order(ring) > 1:
                out.add(s)
    # ties: the anchored costs are linear in s between the kinks q + k/(2n)
    kinks = sorted({along(x, (q + Fraction(k, 2 * n)) % ONE, d) for q in others for k in range(2 * n)})
    ends = [Fraction(0)] + [s for s in kinks if 0 < s < limit] + [limit]

    def costs(s):
        pos = list(positions_of(state))
        pos[i] = (x + d * s) % ONE
        order = sorted(range(n), key=pos.__getitem__)
        sc = real_anchored_costs(sorted(pos))
        per = [Fraction(0)] * n
        for k, who in enumerate(order):
            per[who] = sc[k]
        return per

    prev = costs(ends[0])
    for s0, s1 in zip(ends, ends[1:]):
        cur = costs(s1) if s1 < limit else _limit_costs(costs, s0, s1)
        for a in range(n):
            for b in range(a + 1, n):
                f0, f1 = prev[a] - prev[b], cur[a] - cur[b]
                if f0 != f1 and (f0 == 0 or (f0 < 0) != (f1 < 0) or f1 == 0):
                    root = s0 + (s1 - s0) * f0 / (f0 - f1)
                    if 0 < root < limit or root == limit == remaining(r):
                        ca = prev[a] + (cur[a] - prev[a]) * (root - s0) / (s1 - s0)
                        low = min(p + (c - p) * (root - s0) / (s1 - s0) for p, c in zip(prev, cur))
                        if ca == low:
                            out.add(root)
        prev = cur
    return sorted(out)


def _limit_costs(costs, s0, s1):
    """The costs' linear piece on [s0, s1] extended to s1 (where robot i may meet another): taken from
    the midpoint, which lies inside the piece."""
    mid = (s0 + s1) / 2
    c0, cm = costs(s0), costs(mid)
    return [a + 2 * (b - a) for a, b in zip(c0, cm)]
