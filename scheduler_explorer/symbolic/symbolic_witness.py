"""A symbolic violation as a concrete rational execution, re-executed exactly with the model's decisions.

Every stored state is the exact image of its parent (no widening), so a point of a violation has a
predecessor point in each state of its path: walking back, Z3 solves the parent's polyhedron with the
step's relation for the parent's numbers and the stop distance s.  Walking forward from the start
(robot 0 at 0 of the turn, robot k at a_0 + ... + a_{k-1}) gives ``continuous.RealStep``s, which
``continuous.apply`` re-executes with ``RealDecisions``, the model's own ``look_circle`` on the least
grid of each configuration: a Look the model does not return is refused there.  The replay's verdict,
not the search's, is what a refutation reports.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import z3

from model.algorithms.real import ONE, RealDecisions
from scheduler_explorer.simulation.continuous import (RealStep, all_idle, apply, check_step, initial_state, make_context,
                                           positions_of)
from scheduler_explorer.symbolic.symbolic_linear import frac, zvar
from scheduler_explorer.symbolic.symbolic_search import SearchResult, Vars, Violation


@dataclass(frozen=True)
class Witness:
    prop: str
    start: tuple[Fraction, ...]  # fractions of a turn
    steps: tuple[RealStep, ...]
    delta: Fraction  # the execution is legal for every δ up to this
    replayed: str | None  # the property the exact re-execution finds violated (None: none)

    @property
    def confirmed(self) -> bool:
        return self.replayed == self.prop


def _solve(cons, variables) -> dict:
    s = z3.Solver()
    s.add(*cons)
    if s.check() != z3.sat:
        raise AssertionError("a state of the path has no predecessor point: the search's images are not exact")
    m = s.model()
    return {k: frac(m.eval(zvar(k), model_completion=True)) for k in variables}


def back_path(res: SearchResult, viol: Violation) -> list:
    """[(step, the point of the state before it, s or None)] from the start to the violation."""
    v = Vars(res.n)
    names = list(v.all())
    chain = []
    k = viol.node
    while k is not None:
        chain.append(k)
        k = res.nodes[k].parent
    chain.reverse()
    point = {x: viol.point[x] for x in names}
    out = []
    if viol.step is not None:
        out.append((viol.step, point, viol.point[v.s]))
    for child, parent in zip(reversed(chain[1:]), reversed(chain[:-1])):
        step = res.nodes[child].step
        pp = res.nodes[parent].poly
        i = step.robot
        if step.kind == "look":
            prev = dict(point)
            prev[v.r(i)] = Fraction(0)
            if not pp.holds(prev):
                raise AssertionError("a Look's parent point is outside its state")
            out.append((step, prev, point[v.r(i)]))
            point = prev
            continue
        ahead, behind = v.ahead_behind(i, step.direction)
        s = zvar(v.s)
        cons = pp.z3() + [s > 0]
        for x in names:
            if x == ahead:
                cons.append(zvar(x) == z3.Q(*_nd(point[x])) + s)
            elif x == behind:
                cons.append(zvar(x) == z3.Q(*_nd(point[x])) - s)
            elif x == v.r(i):
                cons.append(zvar(x) == z3.Q(*_nd(point[x])) + s if step.kind == "advance"
                            else zvar(x) == s if step.kind == "arrive" else zvar(x) > s)
            else:
                cons.append(zvar(x) == z3.Q(*_nd(point[x])))
        cons.append(zvar(ahead) > s)
        got = _solve(cons, names + [v.s])
        out.append((step, {x: got[x] for x in names}, got[v.s]))
        point = {x: got[x] for x in names}
    out.reverse()
    return out


def _nd(x: Fraction):
    return x.numerator, x.denominator


def witness(res: SearchResult, viol: Violation, alg) -> Witness:
    """The concrete execution of ``viol`` and the property its exact re-execution violates."""
    v = Vars(res.n)
    path = back_path(res, viol)
    first = path[0][1] if path else viol.point
    a = [first[v.a(k)] for k in range(res.n)]
    start = [Fraction(0)]
    for k in range(res.n - 1):
        start.append(start[-1] + a[k])
    x = list(start)
    steps = []
    rem = [Fraction(0)] * res.n
    moved = []
    for step, _, val in path:
        i, d = step.robot, step.direction
        if step.kind == "look":
            steps.append(RealStep("look", i, (x[i] + d * val) % ONE, d))
            rem[i] = val
            continue
        x[i] = (x[i] + d * val) % ONE
        moved.append(val)
        steps.append(RealStep("move", i, to=x[i]))
        rem[i] -= val
        if step.kind == "stop":
            steps.append(RealStep("stop", i))
    delta = min(moved) if moved else Fraction(1)
    return Witness(viol.prop, tuple(start), tuple(steps), delta, replay(alg, start, steps, delta, viol.prop))


def replay(alg, start, steps, delta, prop) -> str | None:
    """``prop`` if the exact continuous re-execution violates it, else the property it violates first (None:
    none; ValueError: an illegal step).

    A safety violation on the way does not end a deadlock's replay: the path to a deadlock may break
    min_sum first (0,3,6,10 @ 16 does) and is still an execution ending in the deadlock; a collision does
    end it (the positions after it are no execution)."""
    ctx = make_context(RealDecisions(alg), start, delta)
    state = initial_state(ctx.start)
    first = None
    for st in steps:
        after, hit, moved = apply(ctx, state, st)
        finding = check_step(ctx, state, st, after, hit, moved)
        state = after
        if finding is not None and finding.prop != "target_invariance":
            if finding.prop == prop or finding.prop == "collision_free":
                return finding.prop
            first = first or finding.prop
    if prop == "terminates":
        pos = tuple(sorted(positions_of(state)))
        n = len(pos)
        uniform = all((pos[(k + 1) % n] - pos[k]) % ONE == Fraction(1, n) for k in range(n))
        # a robot still under way is no deadlock: it may arrive at a configuration with a move
        if all_idle(state) and not uniform and all(None in cs for cs in ctx.decisions.choices(pos)):
            return "terminates"
    return first
