"""The Z3 encoding of the paper's notions over REAL positions, for one fixed n.

Conventions (every claim uses exactly these):

* The circle has circumference 1; a position is a real number read mod 1.
* A configuration is a ``Config``: n position terms ``p_0 .. p_{n-1}`` in
  cyclic (clockwise) order, *unwrapped*: under ``Config.ordered()``,
  ``p_0 < p_1 < ... < p_{n-1} < p_0 + 1``.  The clockwise distance from robot
  i to robot j is then the linear term ``p_j - p_i (+1 if j < i)`` -- no
  ``mod`` and no case split.  A start configuration is normalised by rotation
  only: ``p_0 = 0`` (every configuration has a rotated copy with a robot at 0;
  every notion here is rotation invariant).  Reflection normalisation is not
  used for configurations.  (Claims about assignments over all rotations use
  ``AssignmentStart`` instead: polygon fixed at {s/n}, robots free, see
  there.)  A move along a free path keeps the cyclic order, so a moved
  configuration is again a ``Config`` with the same robot indices (its
  ``ordered()`` is asserted or tested, never assumed).
* d_arc of two points whose difference is d is the distance from d to the
  nearest integer, ``arc(d, lo, hi)``: a chain of ``If`` over the integers
  whose half-open cells meet the known range [lo, hi] of d.
* Anchored cost D_i (Result r-2 / ``model.costs.anchored_cost``): robot i+k
  goes to p_i + k/n, so its signed offset is k/n - cw(i, i+k), in
  (k/n - 1, k/n).  D* = min_i D_i (If chain); extremal(i) := D_i <= D_j for
  all j, i.e. D_i == D*.
* Reflection of combinatorial type k: robot i <-> robot (k - i) mod n.  A
  reflection reverses the cyclic order and is fixed by the image of robot 0,
  so every reflection symmetry has exactly one type k, and it holds iff
  gap_i == gap_{k-1-i} for all i (gap_i = cw(i, i+1)); its axis is then
  x -> p_0 + p_k - x, so distinct k give distinct axes and the number of
  lines of symmetry is exactly the number of k that hold.  Robot i is on the
  axis of type k iff 2i == k (mod n) (a fixed robot of the reflection).
* Rotation by j positions: gap_i == gap_{i+j} for all i.
* Classes I1..I6 exactly as ``model.classes.class_of``.
* Views (``model.views``): V+(i) = (cw(i, i+1), ..., cw(i, i+n-1)), V-(i) the
  same counter-clockwise, V(i) = lexicographic min; lexicographic order of
  real tuples is a nested Or/And.
* A polygon is given by one vertex v (a term); its vertices are v + s/n.
  Cost of robot j to vertex s is ``arc(v + s/n - p_j)``.  The cheapest of
  ALL n! bijections onto a polygon is the cheapest of the n that keep the
  cyclic order (``cyclic_costs``), so "some bijection costs <= c" is a
  disjunction of n sums and "every bijection costs > c" a conjunction of n.
  Where the bijection itself is the unknown (Result r-1 on the segment), it
  is an n x n Boolean permutation matrix, ``Bijection``.
* The reference algorithm (``model.algorithms.circle.plan`` with
  ``resolve_options()`` defaults) for one move, see ``AnchoredRoutes`` and
  ``plan_misses``.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cached_property
from math import ceil, floor

import z3

HALF = Fraction(1, 2)


def num(q) -> z3.ArithRef:
    q = Fraction(q)
    return z3.RealVal(q.numerator) if q.denominator == 1 else z3.RealVal(f"{q.numerator}/{q.denominator}")


def _abs(e, lo: Fraction, hi: Fraction):
    if lo >= 0:
        return e
    if hi <= 0:
        return -e
    return z3.If(e >= 0, e, -e)


def arc(d, lo, hi):
    """d_arc (in turns) of two points whose difference d is known to lie in [lo, hi]."""
    lo, hi = Fraction(lo), Fraction(hi)
    zs = [z for z in range(floor(lo) - 1, ceil(hi) + 2) if z - HALF <= hi and z + HALF >= lo]

    def piece(z):
        return _abs(d - z, max(lo, z - HALF) - z, min(hi, z + HALF) - z)

    expr = piece(zs[-1])
    for z in reversed(zs[:-1]):
        expr = z3.If(d <= z + HALF, piece(z), expr)
    return expr


def past_nearest(d, lo, hi) -> z3.BoolRef:
    """d lies strictly between an integer z and z + 1/2, for d known to lie in [lo, hi].

    Where d is neither an integer nor a half-integer, this is the sign of the
    slope of ``arc(d)``: d_arc grows with d exactly there.
    """
    lo, hi = Fraction(lo), Fraction(hi)
    return z3.Or([z3.And(d > z, d < z + HALF) for z in range(floor(lo) - 1, ceil(hi) + 1) if z < hi and z + HALF > lo])


def in_grid(d, lo, hi, step) -> z3.BoolRef:
    """d is an integer multiple of ``step``, for d known to lie in [lo, hi]."""
    lo, hi, step = Fraction(lo), Fraction(hi), Fraction(step)
    ts = range(ceil(lo / step), floor(hi / step) + 1)
    return z3.Or([d == num(t * step) for t in ts]) if ts else z3.BoolVal(False)


def lex_le(a, b) -> z3.BoolRef:
    res = z3.BoolVal(True)
    for x, y in reversed(list(zip(a, b))):
        res = z3.Or(x < y, z3.And(x == y, res))
    return res


def value(model: z3.ModelRef, e) -> Fraction:
    v = model.eval(e, model_completion=True)
    return Fraction(v.numerator_as_long(), v.denominator_as_long())


def truth(model: z3.ModelRef, b) -> bool:
    return z3.is_true(model.eval(b, model_completion=True))


class Config:
    """n robots in cyclic order; ``lo <= p_i <= hi`` are known bounds used to size ``arc`` chains."""

    def __init__(self, p, lo=0, hi=1):
        self.p = list(p)
        self.n = len(self.p)
        self.lo, self.hi = Fraction(lo), Fraction(hi)

    # --- geometry --------------------------------------------------------------
    def cw(self, i, j):
        n = self.n
        i, j = i % n, j % n
        if i == j:
            return num(0)
        return self.p[j] - self.p[i] + (1 if j < i else 0)

    def gap(self, i):
        return self.cw(i, i + 1)

    def ordered(self) -> z3.BoolRef:
        p, n = self.p, self.n
        return z3.And([p[i] < p[i + 1] for i in range(n - 1)] + [p[n - 1] < p[0] + 1])

    # --- costs (Result r-2) ----------------------------------------------------
    @cached_property
    def D(self) -> list:
        n = self.n
        # only the anchored entries of robot_poly_arcs(i): building the whole matrix was most of a build
        return [z3.Sum([self.robot_poly_arc(i, j, (j - i) % n) for j in range(n) if j != i]) for i in range(n)]

    @cached_property
    def Dstar(self):
        m = self.D[0]
        for d in self.D[1:]:
            m = z3.If(d < m, d, m)
        return m

    def ext(self, i) -> z3.BoolRef:
        return z3.And([self.D[i] <= self.D[j] for j in range(self.n) if j != i])

    def unique_ext(self, i) -> z3.BoolRef:
        return z3.And([self.D[i] < self.D[j] for j in range(self.n) if j != i])

    def several_ext(self) -> z3.BoolRef:
        """|E'| >= 2."""
        n = self.n
        return z3.Or([z3.And(self.ext(a), self.ext(b)) for a in range(n) for b in range(a + 1, n)])

    # --- symmetry --------------------------------------------------------------
    @cached_property
    def _refl(self) -> list:
        n = self.n
        return [z3.And([self.gap(i) == self.gap(k - 1 - i) for i in range(n) if i % n < (k - 1 - i) % n])
                for k in range(n)]

    def refl(self, k) -> z3.BoolRef:
        return self._refl[k % self.n]

    @cached_property
    def _rot(self) -> list:
        n = self.n
        return [z3.BoolVal(True)] + [z3.And([self.gap(i) == self.gap(i + j) for i in range(n)]) for j in range(1, n)]

    def rot(self, j) -> z3.BoolRef:
        return self._rot[j % self.n]

    @cached_property
    def lines(self):
        return z3.Sum([z3.If(self.refl(k), 1, 0) for k in range(self.n)])

    @cached_property
    def any_rot(self) -> z3.BoolRef:
        return z3.Or([self.rot(j) for j in range(1, self.n)])

    @cached_property
    def uniform(self) -> z3.BoolRef:
        return z3.And([self.gap(i) == num(Fraction(1, self.n)) for i in range(self.n)])

    def on_line(self, i, k) -> bool:
        return (2 * i - k) % self.n == 0

    def line_pairs(self):
        """(k, i) with robot i on the axis of reflection type k."""
        return [(k, i) for k in range(self.n) for i in range(self.n) if self.on_line(i, k)]

    @cached_property
    def ext_on_line(self) -> z3.BoolRef:
        return z3.Or([z3.And(self.refl(k), self.ext(i)) for k, i in self.line_pairs()])

    @cached_property
    def classes(self) -> dict:
        L, e = self.lines, self.ext_on_line
        return {
            "I1": z3.And(L == 0, z3.Not(self.any_rot)),
            "I2": z3.And(L == 1, e),
            "I3": z3.And(L == 1, z3.Not(e)),
            "I4": z3.And(L == 0, self.any_rot),
            "I5": z3.And(L >= 2, e),
            "I6": z3.And(L >= 2, z3.Not(e)),
        }

    # --- views -----------------------------------------------------------------
    @cached_property
    def views(self) -> list:
        n, out = self.n, []
        for i in range(n):
            vp = [self.cw(i, i + k) for k in range(1, n)]
            vm = [self.cw(i - k, i) for k in range(1, n)]
            le = lex_le(vp, vm)
            out.append([z3.If(le, a, b) for a, b in zip(vp, vm)])
        return out

    def view_le(self, i, j) -> z3.BoolRef:
        return lex_le(self.views[i], self.views[j])

    def min_view_ext(self, i) -> z3.BoolRef:
        """Robot i is extremal and has the smallest view among the extremal robots."""
        return z3.And(self.ext(i), z3.And([z3.Implies(self.ext(s), self.view_le(i, s))
                                           for s in range(self.n) if s != i]))

    # --- polygons --------------------------------------------------------------
    def poly_arcs(self, v, vlo, vhi) -> list:
        """A[j][s] = d_arc(p_j, v + s/n), for the vertex term v known to lie in [vlo, vhi]."""
        n = self.n
        return [[arc(v + Fraction(s, n) - self.p[j], Fraction(vlo) + Fraction(s, n) - self.hi,
                     Fraction(vhi) + Fraction(s, n) - self.lo) for s in range(n)] for j in range(n)]

    def robot_poly_arcs(self, i) -> list:
        """A[j][s] = d_arc(p_j, p_i + s/n): the n-gon through robot i (``robot_poly_arc``)."""
        return [[self.robot_poly_arc(i, j, s) for s in range(self.n)] for j in range(self.n)]

    def robot_poly_arc(self, i, j, s):
        """d_arc(p_j, p_i + s/n).

        Robot j = i + k gets the offset ((s - k) mod n)/n + (k/n - cw(i, j)),
        equal to p_i + s/n - p_j mod 1, so that the anchored entry (s = k) is
        literally the term of D_i.
        """
        n = self.n
        if j % n == i % n:
            return num(Fraction(min(s, n - s), n))
        k = (j - i) % n
        a = Fraction((s - k) % n + k, n)  # the offset lies in (a - 1, a)
        e = Fraction(k, n) - self.cw(i, j)
        return arc(Fraction((s - k) % n, n) + e, a - 1, a)

    def on_poly(self, j, v, vlo, vhi) -> z3.BoolRef:
        """Robot j sits on a vertex of the n-gon through v."""
        return in_grid(self.p[j] - v, self.lo - Fraction(vhi), self.hi - Fraction(vlo), Fraction(1, self.n))

    def invariant(self, v, vlo, vhi) -> z3.BoolRef:
        """The n-gon through v is invariant under every symmetry of the configuration.

        Reflection of type k is x -> p_0 + p_k - x: it maps the polygon onto
        itself iff 2v - p_0 - p_k is a multiple of 1/n.  Rotation by j
        positions is x -> x + cw(0, j): iff cw(0, j) is a multiple of 1/n.
        """
        n, step = self.n, Fraction(1, self.n)
        parts = []
        for k in range(n):
            d = 2 * v - self.p[0] - self.p[k]
            parts.append(z3.Implies(self.refl(k), in_grid(d, 2 * Fraction(vlo) - 2 * self.hi, 2 * Fraction(vhi) - 2 * self.lo, step)))
        for j in range(1, n):
            parts.append(z3.Implies(self.rot(j), in_grid(self.cw(0, j), 0, 1, step)))
        return z3.And(parts)


class Bijection:
    """A bijection robots -> vertices as a Boolean permutation matrix ``b[j][s]``."""

    def __init__(self, n, name):
        self.n = n
        self.b = [[z3.Bool(f"{name}_{j}_{s}") for s in range(n)] for j in range(n)]

    def constraints(self) -> list:
        n, b = self.n, self.b
        return ([z3.PbEq([(b[j][s], 1) for s in range(n)], 1) for j in range(n)]
                + [z3.PbEq([(b[j][s], 1) for j in range(n)], 1) for s in range(n)])

    def cost(self, A):
        n = self.n
        return z3.Sum([z3.If(self.b[j][s], A[j][s], 0) for j in range(n) for s in range(n)])

    def offset(self, j):
        """s/n for the vertex s robot j goes to."""
        n = self.n
        return z3.Sum([z3.If(self.b[j][s], num(Fraction(s, n)), 0) for s in range(n)])

    def extract(self, model) -> list[int]:
        return [next(s for s in range(self.n) if truth(model, self.b[j][s])) for j in range(self.n)]


def cyclic_costs(A) -> list:
    """Cost of the n bijections that keep the cyclic order (robot j -> vertex (c + j) mod n), for the arc matrix A.

    Their minimum is the cheapest bijection of all n!, the fact
    ``model.costs.matching_cost`` rests on (tests/test_costs_props.py checks it
    against every bijection).  Why: for any bijection, carry each robot along
    an arc to its vertex and let g(x) be the net number of arcs crossing the
    point x clockwise; g(x) - g(0) = F(x) := (robots in [0, x)) - (vertices
    in [0, x)), so the cost is at least the integral of |F + g(0)|.  The
    bijection that keeps the cyclic order shifted by the integer g(0), each
    robot carried the way this net flow goes, crosses every x exactly
    |F(x) + g(0)| times in one direction, so its cost (shorter arcs, hence at
    most that) is at most that integral.
    """
    n = len(A)
    return [z3.Sum([A[j][(c + j) % n] for j in range(n)]) for c in range(n)]


def optimal(c: Config, v, vlo, vhi) -> z3.BoolRef:
    """Some bijection onto the n-gon through v costs <= D* (the paper's optimal polygon); see ``cyclic_costs``."""
    return z3.Or([k <= c.Dstar for k in cyclic_costs(c.poly_arcs(v, vlo, vhi))])


def not_optimal(c: Config, v, vlo, vhi) -> z3.BoolRef:
    """Every bijection onto the n-gon through v costs more than D* (``optimal``'s negation)."""
    return z3.Not(optimal(c, v, vlo, vhi))


# --- the reference algorithm, one move ----------------------------------------


class AnchoredRoutes:
    """Routes of ``model.algorithms.circle`` (default options) to the targets anchored at robot ``e``.

    Encoded exactly as ``_route``/``_free``/``_candidates``/``_select``:

    * target of robot r: p_e + ((r - e) mod n)/n; cwd = clockwise distance to it
      in [0, 1); d_arc = min(cwd, 1 - cwd).  cwd == 0: at its target, no move.
    * path=shortest: the robot goes clockwise if cwd < 1/2, counter-clockwise
      if cwd > 1/2; antipodal=frame: at exactly 1/2 it goes along its frame's
      clockwise, i.e. world direction ``o`` (a Bool, True = world clockwise),
      the frame the adversary gave the deciding robot.
    * free_path=closed: the next robot in that direction is farther than d_arc.
    * tiebreak=lexicographic: robot r is selected (in the frame o of the
      deciding robot) iff it is a candidate and (d_arc, view) of r is <= that of
      every other candidate; all robots with the minimal key are selected.
    * ``exclude_ext`` drops extremal robots from the candidates (RotSymM1dMinSumC).
    """

    def __init__(self, c: Config, e: int = 0, exclude_ext: bool = False):
        self.c, self.e, self.exclude_ext = c, e, exclude_ext
        n = c.n
        self.cwd, self.dist = [], []
        for r in range(n):
            if r == e:
                self.cwd.append(num(0))
                self.dist.append(num(0))
                continue
            k = (r - e) % n
            delta = Fraction(k, n) - c.cw(e, r)  # in (k/n - 1, k/n)
            cwd = z3.If(delta >= 0, delta, delta + 1)
            self.cwd.append(cwd)
            self.dist.append(z3.If(cwd <= HALF, cwd, 1 - cwd))

    def target(self, r):
        return self.c.p[self.e] + Fraction((r - self.e) % self.c.n, self.c.n)

    def plus(self, r, o) -> z3.BoolRef:
        """The robot's route goes clockwise (in the world)."""
        return z3.Or(self.cwd[r] < HALF, z3.And(self.cwd[r] == HALF, o))

    def candidate(self, r, o) -> z3.BoolRef:
        c, d = self.c, self.dist[r]
        free = z3.If(self.plus(r, o), c.gap(r) > d, c.gap(r - 1) > d)
        parts = [self.cwd[r] != 0, free]
        if self.exclude_ext:
            parts.append(z3.Not(c.ext(r)))
        return z3.And(parts)

    def key_le(self, r, q) -> z3.BoolRef:
        return z3.Or(self.dist[r] < self.dist[q], z3.And(self.dist[r] == self.dist[q], self.c.view_le(r, q)))

    def selected(self, r, o) -> z3.BoolRef:
        return z3.And(self.candidate(r, o),
                      z3.And([z3.Implies(self.candidate(q, o), self.key_le(r, q)) for q in range(self.c.n) if q != r]))


class Move:
    """Movers (Bools), their frames, and amounts; the configuration after they all stop.

    Each mover r: selected by ``routes`` in its own frame o_r, moves along its
    route by 0 < a_r <= d_arc (``arrive``: a_r = d_arc).  Non-movers stay.
    Amounts of different movers are independent.  Which robots move (one, a
    mirror pair, a rotational class, or part of one) is the caller's ``movers``.
    """

    def __init__(self, routes: AnchoredRoutes, movers, name="mv", arrive=False):
        c, n = routes.c, routes.c.n
        self.routes, self.movers = routes, list(movers)
        self.frame = [z3.Bool(f"{name}_o{r}") for r in range(n)]
        self.amount = [z3.Real(f"{name}_a{r}") for r in range(n)]
        self.dir_plus = [routes.plus(r, self.frame[r]) for r in range(n)]
        self.constraints = []
        for r in range(n):
            a, d = self.amount[r], routes.dist[r]
            self.constraints.append(z3.Implies(self.movers[r], z3.And(
                routes.selected(r, self.frame[r]), a > 0, (a == d) if arrive else (a <= d))))
        new = [c.p[r] + z3.If(self.movers[r], z3.If(self.dir_plus[r], self.amount[r], -self.amount[r]), 0)
               for r in range(n)]
        self.after = Config(new, c.lo - HALF, c.hi + HALF)

    def extract(self, model) -> list[dict]:
        r_ = self.routes
        out = []
        for r in range(self.routes.c.n):
            if truth(model, self.movers[r]):
                out.append({"robot": r, "frame": 1 if truth(model, self.frame[r]) else -1,
                            "direction": 1 if truth(model, self.dir_plus[r]) else -1,
                            "amount": value(model, self.amount[r]), "target": value(model, r_.target(r)),
                            "distance": value(model, r_.dist[r])})
        return out


def plan_misses(c: Config, v, vlo, vhi) -> z3.BoolRef:
    """``plan(c).polygon`` is not the n-gon through v (c assumed ``ordered()``).

    Mirrors ``model.algorithms.circle.plan`` with default options:
    uniform -> done, polygon = the robots (missed iff robot 0 is off it);
    I3, I5, I6 (not uniform) -> stop, no polygon (always missed);
    I1 and I4 -> the extremal robot of smallest view (in I1 views are
    distinct; in I4 equal views only occur inside a rotational class, whose
    robots lie on one n-gon) -- missed iff that robot is off the n-gon;
    I2 -> an extremal robot on the line (two such are antipodal with n even,
    hence on one n-gon) -- missed iff it is off the n-gon.
    """
    n, cl = c.n, c.classes
    off = [z3.Not(c.on_poly(r, v, vlo, vhi)) for r in range(n)]
    by_view = z3.Or([z3.And(c.min_view_ext(r), off[r]) for r in range(n)])
    on_line = z3.Or([z3.And(c.refl(k), c.ext(i), off[i]) for k, i in c.line_pairs()])
    return z3.If(c.uniform, off[0], z3.Or(cl["I3"], cl["I5"], cl["I6"],
                                          z3.And(z3.Or(cl["I1"], cl["I4"]), by_view),
                                          z3.And(cl["I2"], on_line)))


class AssignmentStart:
    """Normalisation for claims about assignments over ALL rotations and bijections.

    Relabel cyclically so that robot 0 is one of the robots closest to its
    target, then rotate so that this target is 0 and the polygon is {s/n}:
    p_0 in [-1/2, 1/2), p_0 < ... < p_{n-1} < p_0 + 1, |p_0| <= every robot's
    distance to its target.  The bijection is a Python tuple ``perm``
    (perm[0] == 0): the caller enumerates all (n-1)! of them with ``case``,
    over one configuration and one table of robot-vertex terms (built once:
    building them per bijection was most of the time at n = 8).
    """

    def __init__(self, n: int, name: str = "x"):
        self.n = n
        xs = [z3.Real(f"{name}{i}") for i in range(n)]
        self.config = Config(xs, -HALF, Fraction(3, 2))
        self.constraints = ([xs[0] >= -HALF, xs[0] < HALF] + [xs[i] < xs[i + 1] for i in range(n - 1)]
                            + [xs[n - 1] < xs[0] + 1])
        self._terms: dict = {}

    def _term(self, j, s):
        """(d_arc, on its vertex, antipodal to it, d_arc grows as the polygon turns) for robot j -> vertex s."""
        if (j, s) not in self._terms:
            n = self.n
            d = Fraction(s, n) - self.config.p[j]
            lo, hi = (-HALF, HALF) if j == 0 else (Fraction(s, n) - Fraction(3, 2), Fraction(s, n) + HALF)
            self._terms[j, s] = (arc(d, lo, hi), in_grid(d, lo, hi, 1), in_grid(d - HALF, lo - HALF, hi - HALF, 1),
                                 past_nearest(d, lo, hi))
        return self._terms[j, s]

    def case(self, perm):
        """(constraints, cost, fixed, flat) of the bijection ``perm``.

        fixed[j] says robot j already sits on its vertex; flat says that, with
        no robot on its vertex, the cost is stationary as the polygon turns: no
        robot is antipodal to its vertex (a concave kink of its d_arc) and as
        many robots' distances grow as shrink (each d_arc has slope +-1).
        """
        n = self.n
        cost, fixed, antipodal, rising = zip(*(self._term(j, s) for j, s in enumerate(perm)))
        # Robot 0 is (WLOG, by the choice of labels) one that is closest to its target.
        cons = self.constraints + [cost[0] <= k for k in cost[1:]]
        flat = z3.And([z3.Not(a) for a in antipodal] + [z3.PbEq([(r, 1) for r in rising], n // 2)]) if n % 2 == 0 \
            else z3.BoolVal(False)
        return cons, z3.Sum(cost), list(fixed), flat


def start(n: int, name: str = "x") -> tuple[Config, list]:
    """A start configuration: p_0 = 0 < x_1 < ... < x_{n-1} < 1 (rotation normalisation)."""
    xs = [num(0)] + [z3.Real(f"{name}{i}") for i in range(1, n)]
    cons = [xs[i] < xs[i + 1] for i in range(n - 1)] + [xs[n - 1] < 1]
    return Config(xs, 0, 1), cons
