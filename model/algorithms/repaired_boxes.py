"""Symmetric points of a box of partial progress, exactly (``repaired_real``'s rule 5).

Robots r_1..r_q that set out at once towards their targets can be stopped anywhere: robot r_l at
progress k_l in [0, dist_l].  Their paths are free and they do not meet, so the cyclic order of the
robots never changes, and a symmetry of the configuration at k maps robot i to robot j0 + o·i (o = 1 a
rotation, o = -1 a reflection) for some j0.  With u_i(k) = p_i + e_i k_i (unwrapped), that symmetry
exists at k iff every u_i + u_{π(i)} - (u_0 + u_{j0}) (reflection) or u_{π(i)} - u_i - (u_{j0} - u_0)
(rotation) is an integer: linear equations in k, each with finitely many integer values over the box.
Each choice of integers gives an affine subspace; its part in the box is a polytope, and the symmetry
fixes the polygon at k iff an affine function f(k) is an integer.  On a polytope f is either constant
(then one vertex decides) or takes a whole interval of values (then some point moves the polygon), so
the vertices decide.
"""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import combinations, product


def _solve(rows: list[list[Fraction]], rhs: list[Fraction]):
    """(a particular solution, a basis of the null space) of rows · x = rhs, or None if inconsistent."""
    q = len(rows[0]) if rows else 0
    a = [list(r) + [b] for r, b in zip(rows, rhs)]
    piv = []
    row = 0
    for col in range(q):
        p = next((i for i in range(row, len(a)) if a[i][col] != 0), None)
        if p is None:
            continue
        a[row], a[p] = a[p], a[row]
        inv = 1 / a[row][col]
        a[row] = [x * inv for x in a[row]]
        for i in range(len(a)):
            if i != row and a[i][col] != 0:
                f = a[i][col]
                a[i] = [x - f * y for x, y in zip(a[i], a[row])]
        piv.append(col)
        row += 1
    if any(all(x == 0 for x in r[:q]) and r[q] != 0 for r in a):
        return None
    x0 = [Fraction(0)] * q
    for i, col in enumerate(piv):
        x0[col] = a[i][q]
    basis = []
    for free in (c for c in range(q) if c not in piv):
        v = [Fraction(0)] * q
        v[free] = Fraction(1)
        for i, col in enumerate(piv):
            v[col] = -a[i][free]
        basis.append(v)
    return x0, basis


def _vertices(x0, basis, dist):
    """The vertices of {x0 + N λ} ∩ [0, dist]: points where enough box constraints are tight."""
    q = len(x0)
    dim = len(basis)
    if dim == 0:
        return [tuple(x0)] if all(0 <= x0[l] <= dist[l] for l in range(q)) else []
    cons = [(l, b) for l in range(q) for b in (Fraction(0), dist[l])]
    out = set()
    for pick in combinations(cons, dim):
        rows = [[basis[b][l] for b in range(dim)] for l, _ in pick]
        rhs = [bound - x0[l] for l, bound in pick]
        sol = _solve(rows, rhs)
        if sol is None or sol[1]:
            continue
        lam = sol[0]
        x = tuple(x0[l] + sum(lam[b] * basis[b][l] for b in range(dim)) for l in range(q))
        if all(0 <= x[l] <= dist[l] for l in range(q)):
            out.add(x)
    return sorted(out)


def symmetric_box_moves_polygon(pos, moves, theta: Fraction) -> bool:
    """Whether some point of the box of partial progress of ``moves`` (robot, direction, distance) has a
    symmetry that does not map the polygon ``theta`` onto itself (module docstring)."""
    n = len(pos)
    q = len(moves)
    var = {mv.robot: (l, mv.direction) for l, mv in enumerate(moves)}
    dist = [mv.distance for mv in moves]

    def u(i):
        coef = [Fraction(0)] * q
        if i in var:
            coef[var[i][0]] = Fraction(var[i][1])
        return pos[i], coef

    def comb(a, b, sb):
        return a[0] + sb * b[0], [x + sb * y for x, y in zip(a[1], b[1])]

    for o in (1, -1):
        for j0 in range(n):
            if o == 1 and j0 == 0:
                continue
            base = comb(u(0), u(j0), 1) if o == -1 else comb(u(j0), u(0), -1)
            eqs = []
            for i in range(1, n):
                e = comb(u(i), u((j0 + o * i) % n), 1) if o == -1 else comb(u((j0 + o * i) % n), u(i), -1)
                eqs.append(comb(e, base, -1))
            choices = []
            for const, coef in eqs:
                lo = const + sum(min(0, a * dist[l]) for l, a in enumerate(coef))
                hi = const + sum(max(0, a * dist[l]) for l, a in enumerate(coef))
                choices.append(range(math.ceil(lo), math.floor(hi) + 1))
            if any(len(c) == 0 for c in choices):
                continue
            fc, fcoef = (base[0] - 2 * theta, base[1]) if o == -1 else base
            for ws in product(*choices):
                sol = _solve([coef for _, coef in eqs], [w - const for w, (const, _) in zip(ws, eqs)])
                if sol is None:
                    continue
                vals = {n * (fc + sum(a * x for a, x in zip(fcoef, v))) for v in _vertices(*sol, dist)}
                if len(vals) > 1 or any(v.denominator != 1 for v in vals):
                    return True
    return False
