"""Continuous runs as ``trace@1`` traces, and grid traces re-checked on the real circle.

``trace_of``: a simulated violation on the least common grid M of the run (every position, target
and δ a tick of it), each advance spelled out as its one-tick moves, built with ``semantics``'
step rule and stated with ``trace.real_violation``, so that ``verify replay`` re-executes it like
an explorer trace.  Replay walks one tick per step, which is why the adversary keeps M bounded
(``adversary``).  A min_sum trace ends at the first tick whose D* does not drop by one tick.

``recheck_witness``: the other way round.  A grid trace (an explorer witness) is re-executed in
the exact continuous semantics (positions are fractions of a turn, decisions come from
``RealDecisions``, not from the grid) and its violation must show there with the trace's numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from math import lcm

from model.algorithms.real import RealDecisions, is_uniform, scaled_ring
from model.algorithms.registry import get_algorithm
from model.classes import class_of
from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.domain import violations as V
from scheduler_explorer.simulation.continuous import (
    RealFinding, RealStep, all_idle, apply, check_end, check_step, choices_of, committed_polygon, initial_state,
    make_context, positions_of,
)
from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle
from scheduler_explorer.domain.semantics import Semantics, Step, apply_step
from scheduler_explorer.domain.semantics import initial_state as tick_state
from scheduler_explorer.domain.semantics import positions_of as tick_positions
from scheduler_explorer.codecs.trace import ReplayError, real_violation, trace_dict, validate_trace_shape


def _states(ctx, steps):
    state = initial_state(ctx.start)
    out = [state]
    for st in steps:
        state = apply(ctx, state, st)[0]
        out.append(state)
    return out


def run_grid(ctx, steps) -> int:
    """The least grid of a run: n, δ and every position and target on it are ticks of it."""
    g = lcm(len(ctx.start), ctx.delta.denominator)
    for s in _states(ctx, steps):
        for r in s:
            g = lcm(g, r[0].denominator, 1 if r[1] is None else r[1].denominator)
    return g


def trace_of(alg, ctx, violation, notes: dict | None = None) -> dict:
    """The ``trace@1`` trace of a ``simulator.SimViolation`` (``ctx`` its start's ``Context``)."""
    steps_real = violation.steps
    grid = run_grid(ctx, steps_real)
    spec = DomainSpec("circle", grid)
    sem = Semantics(spec, "async", False, int(ctx.delta * grid))
    oracle = NaiveOracle(alg, spec)
    start = tuple(int(x * grid) for x in ctx.start)
    state = tick_state(start)
    steps: list[Step] = []
    states = [state]
    dstar = [oracle.d_star(start)]
    real = initial_state(ctx.start)
    prop = violation.prop
    done = False
    for st in steps_real:
        if st.action == "look":
            tick = [Step("look", st.robot, None if st.target is None else int(st.target * grid),
                         1 if st.direction is None else st.direction)]
        elif st.action == "stop":
            tick = [Step("stop", st.robot)]
        else:
            nxt, _, moved = apply(ctx, real, st)
            tick = []
            x, d = state[st.robot][0], real[st.robot][2]
            for k in range(1, int(moved * grid) + 1):
                tick.append(Step("move", st.robot, to=(x + d * k) % grid))
        real = apply(ctx, real, st)[0]
        for t in tick:
            state = apply_step(sem, state, t)
            steps.append(t)
            states.append(state)
            pos = tick_positions(state)
            distinct = len(set(pos)) == len(pos)
            dstar.append(oracle.d_star(pos) if distinct else None)
            if prop == "min_sum" and t.action == "move" and distinct and dstar[-2] - dstar[-1] != 1:
                done = True
                break
        if done:
            break
    polygon = None if ctx.polygon is None else [int(v * grid) for v in ctx.polygon]
    detail = real_violation(prop, sem, oracle, start, states, steps, polygon, None, {})
    detail = detail | (notes or {})
    return trace_dict(sem, alg, prop, start, steps, states, None, polygon, dstar, detail)


# --- re-checking a grid witness on the real circle ---------------------------------------------


@dataclass(frozen=True)
class RealRecheck:
    """A grid trace re-executed on the real circle: its violation is there (``verdict`` REFUTED for
    ``prop``), stated with ``violations``' message on the trace's grid."""

    prop: str
    verdict: Verdict
    text: str
    steps: int


class RecheckError(ReplayError):
    """The grid trace does not show its violation in the continuous semantics."""


def _t(x: Fraction, m: int):
    v = x * m
    return int(v) if v.denominator == 1 else v


def _detail(finding, ctx, m, state, loop_steps=None, recorded=None) -> dict:
    prop, data = finding.prop, finding.data
    if prop == "collision_free":
        a, b, y = data
        return V.collision(0, None, a, b, _t(y, m)).detail
    if prop == "min_sum":
        robot, d0, d1, moved = data
        return V.min_sum(0, None, _t(d0, m), _t(d1, m), _t(moved, m), robot).detail
    if prop == "target_invariance":
        if data == ("polygons",):
            return V.start_polygons([[_t(v, m) for v in p] for p in ctx.start_polygons]).detail
        robot, target, its = data
        return V.off_polygon(0, None, robot, _t(target, m), [_t(v, m) for v in ctx.polygon],
                             [_t(v, m) for v in its]).detail
    if prop == "terminates":
        if loop_steps is not None:
            return V.fair_cycle([0], loop_steps, (recorded or {}).get("cycle_states")).detail
        (pos,) = data
        return V.deadlock(0, [_t(x, m) for x in pos], _t(ctx.decisions.d_star(pos), m),
                          class_of(scaled_ring(pos))).detail
    pos, cost = data
    return V.off_optimum(0, [_t(x, m) for x in pos], _t(cost, m), _t(ctx.d_start, m)).detail


def recheck_witness(trace: dict) -> RealRecheck:
    """Re-execute a grid trace (``trace@1``, ASYNC on the circle) in the exact continuous semantics.

    Positions become fractions of a turn (tick / ticks), δ becomes delta / ticks of a turn, every
    Look must commit to a decision ``RealDecisions`` returns for the real positions, every move is an
    advance to the trace's point, and the trace's violation must show with the trace's numbers.
    Raises RecheckError when it does not, InputError for a trace it cannot take."""
    validate_trace_shape(trace)
    if trace["domain"] != "circle" or trace["scheduler"] != "async" or trace.get("rigid"):
        raise InputError("the simulator re-checks non-rigid ASYNC traces on the circle")
    if trace.get("table") is not None:
        raise InputError("a decision table belongs to its grid: it has no decision on real positions")
    alg = get_algorithm(trace["algorithm"], trace.get("options") or {})
    m = int(trace["ticks"])
    ctx = make_context(RealDecisions(alg), [Fraction(int(x), m) for x in trace["initial"]],
                       Fraction(int(trace["delta"]), m))
    prop = trace["property"]
    state = initial_state(ctx.start)
    states = [state]
    found = None
    looks = []
    for k, s in enumerate(trace["steps"]):
        a = s["action"]
        if a == "look":
            st = RealStep("look", s["robot"], None if s["target"] is None else Fraction(s["target"], m), s["direction"])
        elif a == "move":
            st = RealStep("move", s["robot"], to=Fraction(s["to"], m))
        else:
            st = RealStep("stop", s["robot"])
        try:
            after, hit, moved = apply(ctx, state, st)
        except ValueError as e:
            raise RecheckError(f"step {k}: {e}") from None
        if a == "look" and st.target is not None:
            looks.append(_its_polygon(ctx, state, st))
        f = check_step(ctx, state, st, after, hit, moved)
        state = after
        states.append(state)
        last = k == len(trace["steps"]) - 1
        if f is not None and f.prop == prop and last:
            found = f
        if hit is not None and not last:
            raise RecheckError(f"step {k}: robots meet on the real circle, yet the trace goes on")
    loop = trace.get("loop_start")
    recorded = trace["violation"] if isinstance(trace["violation"], dict) else {}
    loop_steps = None
    if prop == "target_invariance" and ctx.polygon is None:
        if len(set(looks)) >= 2:
            found = RealFinding(prop, ("polygons",))
    elif prop == "terminates" and loop is not None:
        _confirm_lasso(ctx, states, trace["steps"], loop)
        found, loop_steps = RealFinding(prop, ()), len(trace["steps"]) - loop
    elif prop in ("terminates", "reaches_optimum"):
        f = check_end(ctx, state)[1] if all_idle(state) else None
        found = f if f is not None and f.prop == prop else None
    if found is None:
        raise RecheckError(f"the run does not violate {prop} on the real circle")
    want = _detail(found, ctx, m, state, loop_steps, recorded)
    wrong = {k: recorded.get(k) for k in want if recorded.get(k) != want[k]}
    if wrong:
        raise RecheckError(f"the trace's violation says {wrong!r}, but the real circle shows "
                           f"{ {k: want[k] for k in wrong}!r}")
    return RealRecheck(prop, Verdict.REFUTED, want["text"], len(trace["steps"]))


def _its_polygon(ctx, state, st):
    return committed_polygon(ctx, state, st.robot, st.target, st.direction)


def _confirm_lasso(ctx, states, steps, loop: int) -> None:
    """A fair cycle on the real circle: it returns to its first state, every robot acts or has a null
    Look in it, and it never rests on a regular n-gon."""
    if states[loop] != states[-1]:
        raise RecheckError("the lasso's cycle does not return to its first state on the real circle")
    acting = {s["robot"] for s in steps[loop:]}
    for s in states[loop:]:
        acting |= {i for i, r in enumerate(s) if r[1] is None and None in choices_of(ctx, s, i)}
        if all_idle(s) and is_uniform(tuple(sorted(positions_of(s)))):
            raise RecheckError("the cycle passes through a regular n-gon")
    if acting != set(range(len(states[0]))):
        raise RecheckError(f"the cycle is not fair on the real circle: robots "
                           f"{sorted(set(range(len(states[0]))) - acting)} never act in it")
