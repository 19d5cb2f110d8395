"""Counterexample traces: plain data, built from an exploration, replayable against the model.

Format ``minsum-verify/trace@1`` (JSON), defined once by the JSON Schema
``trace_schema.json`` beside this module: every writer builds a trace with
``trace_dict`` (this module's ``build_trace``, and ``spin`` for SPIN's trails),
and replay validates against the schema before it re-executes.  The violation's
numbers are in the trace's frame (``real_violation``) and replay recomputes them.

Robot identities and positions are real: a trace is rebuilt from the reduced
state graph by re-executing the semantics from the actual start and choosing,
at each step, the first concrete successor in the class the graph recorded.
"""

from __future__ import annotations

import functools
import json
from importlib import resources

from model.algorithms.registry import Algorithm, get_algorithm
from model.algorithms.table import PREFIX as TABLE_PREFIX
from model.algorithms.table import table_from_json
from model.costs import matching_cost
from model.classes import class_of
from model.errors import InputError
from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain import violations as V
from scheduler_explorer.domain.goals import is_goal
from scheduler_explorer.analysis.lifting import follow, lift_cycle, may_look, null_lookers, run_steps
from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.domain.semantics import (  # apply_step: re-exported, the trace format's step rule
    Semantics, Step, Transition, all_idle, apply_step, initial_state, positions_of, successors,
)

FORMAT = "minsum-verify/trace@1"
# Keys of a trace's violation that state no fact about the run (who wrote it), so replay has nothing to
# recompute; every other key is one of the violation's numbers, and replay refuses a key it does not know.
VIOLATION_NOTES = ("found_by",)
# A lasso's states as traces gave them before they counted their own cycle (``violations.fair_cycle``).
LEGACY_CYCLE_STATES = "cycle_states"


def state_dicts(state) -> list[dict]:
    return [{"pos": r[0], "target": None if r[1] < 0 else r[1]} for r in state]


def build_trace(expl, v) -> dict:
    sem = expl.sem
    path = []
    i = v.src
    while i >= 0:
        path.append(i)
        i = expl.parent[i]
    path.reverse()
    c = initial_state(expl.start)
    steps: list[Step] = []
    states = [c]
    for nxt in path[1:]:
        tr = follow(sem, expl.oracle, expl.canonicalizer, c, expl.states[nxt])
        c = run_steps(sem, c, tr, steps, states)
    loop_start = None
    if v.prop == "target_invariance" and v.dst is None:
        # The start names two polygons: show two Looks that disagree.
        seen = {}
        for tr in successors(sem, expl.oracle, c):
            if tr.commits:
                poly = tr.commits[0][2]
                if poly not in seen and len(seen) < 2 and all(tr.actors[0] != t.actors[0] for t in seen.values()):
                    seen[poly] = tr
        for tr in seen.values():
            c = run_steps(sem, c, tr, steps, states)
    elif v.dst is not None:
        # the first concrete step into the recorded class that violates the property, as the judge decides it
        allowed = expl.start_polygons[0] if len(expl.start_polygons) == 1 else None
        chk = J.checks(allowed, sem.ticks, sem.circle)

        def pred(tr, c=c):
            return v.prop in _violated(sem, expl.oracle, c, tr, chk)

        tr = follow(sem, expl.oracle, expl.canonicalizer, c, v.dst, pred)
        c = run_steps(sem, c, tr, steps, states)
    elif v.cycle is not None:
        lifted = lift_cycle(expl.states, v.cycle, expl.canonicalizer, sem, expl.oracle, concrete=c)
        loop_start = len(states) - 1 + lifted["loop_at"]
        steps.extend(lifted["steps"])
        states.extend(lifted["states"][1:])
    polygon = list(expl.start_polygons[0]) if len(expl.start_polygons) == 1 else None
    detail = real_violation(v.prop, sem, expl.oracle, expl.start, states, steps, polygon, loop_start)
    d_star = [expl.oracle.d_star(positions_of(s)) if len(set(positions_of(s))) == len(s) else None for s in states]
    return trace_dict(sem, expl.settings.algorithm, v.prop, expl.start, steps, states, loop_start, polygon, d_star, detail)


def trace_dict(sem, alg, prop, start, steps, states, loop_start, polygon, d_star, detail) -> dict:
    """A trace in the format (``trace_schema.json``); every writer of traces builds it here."""
    return {
        "format": FORMAT,
        "domain": sem.spec.domain,
        "ticks": sem.ticks,
        "n": len(start),
        "scheduler": sem.scheduler,
        "rigid": sem.rigid,
        "delta": sem.delta,
        "algorithm": alg.name,
        "options": dict(alg.options),
        "property": prop,
        "initial": list(start),
        "steps": [s.as_dict() for s in steps],
        "states": [state_dicts(s) for s in states],
        "loop_start": loop_start,
        "polygon": polygon,
        "d_star": d_star,
        "violation": detail,
    } | ({"table": alg.table.to_json()} if alg.table is not None else {})


def _violated(sem, oracle, state, tr, chk) -> set:
    """The properties the judge says the transition ``tr`` from ``state`` violates (D* as the loops take it)."""
    moved = tr.moved_ticks and tr.collision is None
    before = oracle.d_star(positions_of(state)) if moved else J.NO_D
    after = oracle.d_star(positions_of(tr.next)) if moved else J.NO_D
    events = J.transition_events(state, tr, before, after, sem.scheduler != "async")
    return {p for bits, _ in J.judge_events(events, chk) for p in J.names(bits)}


def _last_edge(sem, states, steps):
    """The trace's last edge as a transition (its last step, or its last round) and the state it leaves."""
    sync = sem.scheduler != "async"
    j = _last_round(steps) if sync else len(steps) - 1
    before, final = states[j], states[-1]
    edge = steps[j:]
    if sync:
        moves = {i: [st.to for st in edge if st.action == "move" and st.robot == i] for i in range(len(final))}
        collision = _close_round(sem, before, moves)
    else:
        y = final[edge[-1].robot][0]
        hit = next((k for k, r in enumerate(final) if k != edge[-1].robot and r[0] == y), None)
        collision = None if hit is None or edge[-1].action != "move" else (edge[-1].robot, hit)
    commits = tuple((st.robot, st.target, None) for st in edge if st.action == "look" and st.target is not None)
    actors = tuple(dict.fromkeys(st.robot for st in edge))
    return before, Transition(tuple(edge), final, sum(1 for st in edge if st.action == "move"), commits, collision, actors)


def _judged_violation(prop, sem, oracle, start, states, steps, polygon) -> dict:
    """The detail of a violation of an edge property the judge decides (``judge.EDGE_MESSAGES``), from the run."""
    before, tr = _last_edge(sem, states, steps)
    moved = tr.moved_ticks and tr.collision is None
    events = J.transition_events(before, tr, oracle.d_star(positions_of(before)) if moved else J.NO_D,
                                 oracle.d_star(positions_of(tr.next)) if moved else J.NO_D, sem.scheduler != "async")
    ctx = J.Context(sem.spec, oracle, start, oracle.d_star(start), polygon, lambda k: before)
    for bits, ev in J.judge_events(events, J.checks(polygon, sem.ticks, sem.circle)):
        if J.BIT[prop] & bits:
            return J.edge_violation(prop, 0, None, ev, ctx).detail
    return {}


def _last_round(steps) -> int:
    """Index of the first step of the last synchronous round (its Looks come first)."""
    j = len(steps)
    while j > 0 and steps[j - 1].action != "look":
        j -= 1
    while j > 0 and steps[j - 1].action == "look":
        j -= 1
    return j


def real_violation(prop, sem, oracle, start, states, steps, polygon, loop_start, recorded=None) -> dict:
    """The violation's detail computed from a concrete run (robot identities, real positions), with
    ``violations``' messages.  The explorer recorded it in the frame of a reduced state; a trace states
    it in its own, and replay recomputes it to check the trace's numbers.  Every number comes from the
    run: a cycle's states are the distinct states of the trace's cycle (``violations.lasso``), not the
    explorer's component, which replay could not recount.  ``recorded`` (the explorer's detail) is not
    read; it stays for the callers that pass it."""
    final = states[-1]
    sync = sem.scheduler != "async"
    j = _last_round(steps) if sync else len(steps) - 1
    if prop == "collision_free":
        if sync:
            a, b = _close_round(sem, states[j], {i: [st.to for st in steps[j:] if st.action == "move" and st.robot == i]
                                                  for i in range(len(final))}) or (None, None)
            return V.collision(0, None, a, b, None).detail
        mover = steps[-1].robot
        y = final[mover][0]
        hit = next((k for k, r in enumerate(final) if k != mover and r[0] == y), None)
        return V.collision(0, None, mover, hit, y).detail
    if prop == "min_sum":
        moved = sum(1 for st in steps[j:] if st.action == "move")
        before, after = oracle.d_star(positions_of(states[j])), oracle.d_star(positions_of(final))
        return V.min_sum(0, None, before, after, moved, steps[-1].robot).detail
    if prop == "target_invariance":
        if polygon is None:
            return V.start_polygons(_start_polygons(oracle, start)).detail
        for k in range(j, len(steps)):
            st = steps[k]
            if st.action == "look" and st.target is not None and st.target not in polygon:
                poly = _committed_polygon(oracle, states[k], st)
                return V.off_polygon(0, None, st.robot, st.target, polygon, poly).detail
        return {}
    if prop == "terminates":
        if loop_start is not None:
            return V.lasso(len(steps) - loop_start, len(set(states[loop_start:]))).detail
        pos = positions_of(final)
        return V.deadlock(0, pos, oracle.d_star(pos),
                          class_of(sem.spec.config(pos)) if sem.circle else None).detail
    if prop == "reaches_optimum":
        pos = positions_of(final)
        return V.off_optimum(0, pos, matching_cost(start, pos, sem.ticks), oracle.d_star(start)).detail
    if prop in J.EDGE_MESSAGES:
        return _judged_violation(prop, sem, oracle, start, states, steps, polygon)
    raise InputError(f"unknown property {prop!r}")


def _committed_polygon(oracle, state, st):
    """The polygon of the decision a Look committed to (the first of the robot's decisions that matches)."""
    choices = oracle.choices(tuple(sorted(positions_of(state))))
    order = sorted(range(len(state)), key=lambda i: state[i][0])
    for c in choices[order.index(st.robot)]:
        if c is not None and c[0] == st.target and c[1] == st.direction:
            return c[2]
    return ()


# --- replay ------------------------------------------------------------------


class ReplayError(Exception):
    """The trace does not reproduce: an illegal step, a wrong Look, or no violation."""


def _steps_of(trace) -> list[Step]:
    out = []
    for k, s in enumerate(trace["steps"]):
        a = s.get("action")
        if a == "look":
            out.append(Step("look", int(s["robot"]), s.get("target"), s.get("direction")))
        elif a == "move":
            out.append(Step("move", int(s["robot"]), to=int(s["to"])))
        elif a == "stop":
            out.append(Step("stop", int(s["robot"])))
        else:
            raise InputError(f"step {k}: unknown action {a!r}")
    return out


@functools.cache
def trace_schema() -> dict:
    """The trace format as a JSON Schema (``trace_schema.json``, shipped in the package)."""
    schema = json.loads(resources.files("scheduler_explorer.codecs").joinpath("trace_schema.json").read_text(encoding="utf-8"))
    schema["properties"]["property"]["enum"] = list(PROPERTY_NAMES)  # the registry's, as the file says
    return schema


def validate_trace_shape(trace) -> None:
    """InputError unless ``trace`` has the shape the schema gives, naming the first place that does not."""
    import jsonschema

    if not isinstance(trace, dict):
        raise InputError("a trace is a JSON object")
    if trace.get("format") != FORMAT:
        raise InputError(f"not a {FORMAT} trace (format = {trace.get('format')!r})")
    error = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(trace_schema()).iter_errors(trace))
    if error is not None:
        where = "/".join(str(p) for p in error.absolute_path) or "the trace"
        raise InputError(f"{where}: {error.message}")
    if len(trace["states"]) != len(trace["steps"]) + 1:
        raise InputError("a trace has one state more than it has steps")


def replay(trace: dict) -> list[dict]:
    """Re-execute ``trace``; return one record per state; raise ReplayError if it does not reproduce.

    Every field the trace carries, and what replay does with it (the schema refuses any other field,
    and InputError is raised for a value that cannot be taken at all):

    - ``format``: must be ``minsum-verify/trace@1``.
    - ``domain``, ``ticks``, ``scheduler``, ``rigid``, ``delta``: the semantics the run is re-executed under.
    - ``algorithm``, ``options``, ``table``: the algorithm asked again at every Look, from scratch (no
      cache).  ``options``: each must be an option of ``model.algorithms.options`` with one of its
      values; one left out takes its default.  ``table`` is required for a ``table:`` algorithm (its
      decisions travel in the trace) and refused for any other; a table takes no options.
    - ``n``: must be the number of initial positions.
    - ``initial``: the start, sorted, distinct and on the grid; robot i starts at ``initial[i]``.
    - ``steps``: each re-executed.  It must be legal under the scheduler (in SSYNC and FSYNC, rounds:
      Looks at a configuration where every robot is idle, then moves and stops; a robot Looks at most
      once in a round; in FSYNC every robot the algorithm would move Looks); a Look must commit to one of
      the algorithm's decisions at that moment, in one of the two frame orientations, and a null Look
      (``target`` null) is allowed only where the algorithm may leave the robot where it is.
    - ``states``: each compared with the replayed state (every robot's position and pending target),
      the start and a collision state included.
    - ``d_star``: recomputed for every state and compared.
    - ``polygon``: recomputed: the polygon the algorithm fixes at the start when its decisions there
      name exactly one, else null.
    - ``property``: which violation ``_confirm`` requires the run to show.
    - ``loop_start``: null but for a ``terminates`` lasso, whose cycle ``states[loop_start:]`` must have a
      step, return to its first state, never pass through the goal and be fair: every robot has a step
      in it.  Cycles carry their null Looks as steps; a trace written before they did may leave them
      out, so a robot that may Look null at a state of the cycle (between rounds in SSYNC and FSYNC)
      counts as acting there too.
    - ``violation``: every key recomputed from the run (``real_violation``, ``text`` included) and
      compared; the notes of ``VIOLATION_NOTES`` (who wrote the trace) state nothing to recompute; any
      other key is refused.  The one number taken as written: ``cycle_states`` of a lasso written
      before lassos counted their own distinct states (``cycle_distinct_states``); it gave the size of
      the explorer's component, which the trace does not hold, and replay still recounts the steps.
    """
    validate_trace_shape(trace)
    alg = _algorithm_of(trace)
    spec = DomainSpec(trace["domain"], int(trace["ticks"]))
    sem = Semantics(spec, trace["scheduler"], bool(trace.get("rigid", False)), int(trace.get("delta", 1)))
    oracle = NaiveOracle(alg, spec)
    start = tuple(int(x) for x in trace["initial"])
    if list(start) != sorted(start):
        raise InputError("initial positions must be sorted (robot i is the i-th from tick 0)")
    if trace["n"] != len(start):
        raise InputError(f"initial has {len(start)} position(s), but n is {trace['n']}")
    spec.config(start)
    _check_fields(trace)
    state = initial_state(start)
    steps = _steps_of(trace)
    records = [{"state": state, "step": None, "d_star": oracle.d_star(positions_of(state))}]
    if _recorded(trace["states"][0]) != state_dicts(state):
        raise ReplayError("the recorded start differs from the robots at 'initial'")
    polygon = trace.get("polygon")
    fixed = _start_polygons(oracle, start)
    if polygon != (list(fixed[0]) if len(fixed) == 1 else None):
        said = "one polygon" if len(fixed) == 1 else f"{len(fixed)} polygons, so the trace's polygon is null"
        raise ReplayError(f"the trace's polygon is {polygon}, but the algorithm's decisions at the start name "
                          f"{said}: {[list(p) for p in fixed]}")
    commits = []
    round_start = None
    looking = False
    round_moves: dict[int, list[int]] = {}
    round_looks: dict[int, bool] = {}  # robot -> whether its Look in this round committed to a move
    last_round_collision = None
    sync = sem.scheduler != "async"
    for k, st in enumerate(steps):
        before = state
        if sync:
            if st.action == "look":
                if not looking:
                    if not all_idle(before):
                        raise ReplayError(f"step {k}: a synchronous round starts while a robot still moves")
                    if round_start is not None:
                        _check_round(sem, oracle, round_start, round_looks, k)
                        last_round_collision = _close_round(sem, round_start, round_moves)
                    round_start, round_moves, round_looks, looking = before, {}, {}, True
                if st.robot in round_looks:
                    raise ReplayError(f"step {k}: robot {st.robot} looks twice in one round")
                round_looks[st.robot] = st.target is not None
            else:
                if round_start is None:
                    raise ReplayError(f"step {k}: a {st.action} outside any round")
                looking = False
                if st.action == "move":
                    round_moves.setdefault(st.robot, []).append(st.to)
        if st.action == "look":
            choices = oracle.choices(tuple(sorted(positions_of(before))))
            order = sorted(range(len(before)), key=lambda i: before[i][0])
            mine = choices[order.index(st.robot)]
            if st.target is None:
                if None not in mine:
                    raise ReplayError(f"step {k}: robot {st.robot} looks and does nothing, but the algorithm moves it")
            else:
                ok = [c for c in mine if c is not None and c[0] == st.target and c[1] == st.direction]
                if not ok:
                    raise ReplayError(f"step {k}: robot {st.robot} commits to {st.target} direction {st.direction}, "
                                      f"but the algorithm returns {[None if c is None else c[:2] for c in mine]}")
                commits.append((k, st.robot, st.target, ok[0][2]))
        try:
            state = apply_step(sem, before, st)
        except ValueError as e:
            raise ReplayError(f"step {k}: {e}") from None
        if not sync and st.action == "move":
            if any(r[0] == state[st.robot][0] for j, r in enumerate(before) if j != st.robot):
                records.append({"state": state, "step": st, "d_star": None, "collision": True})
                if k != len(steps) - 1:
                    raise ReplayError(f"step {k}: robots collide, yet the trace goes on")
                if _recorded(trace["states"][k + 1]) != state_dicts(state):
                    raise ReplayError(f"step {k}: the recorded state differs from the replayed one")
                continue
        dpos = oracle.d_star(positions_of(state)) if len(set(positions_of(state))) == len(state) else None
        records.append({"state": state, "step": st, "d_star": dpos})
        if state_dicts(state) != _recorded(trace["states"][k + 1]):
            raise ReplayError(f"step {k}: the recorded state differs from the replayed one")
    if sync and round_start is not None:
        _check_round(sem, oracle, round_start, round_looks, len(steps))
        last_round_collision = _close_round(sem, round_start, round_moves)
    _confirm(trace, sem, oracle, start, records, polygon, commits, last_round_collision, steps)
    said = trace["violation"] if isinstance(trace["violation"], dict) else {}
    loop = trace.get("loop_start")
    want = real_violation(trace["property"], sem, oracle, start, [r["state"] for r in records], steps, polygon, loop)
    if loop is not None and LEGACY_CYCLE_STATES in said:
        # Written before lassos stated their own states: the explorer's component, which no run shows.
        want = V.fair_cycle([0], len(steps) - loop, said[LEGACY_CYCLE_STATES]).detail
    d_stars = [r["d_star"] for r in records]
    if list(trace["d_star"]) != d_stars:
        k = next(i for i, (a, b) in enumerate(zip(list(trace["d_star"]) + [None] * len(d_stars), d_stars)) if a != b)
        raise ReplayError(f"d_star[{k}] is {trace['d_star'][k] if k < len(trace['d_star']) else 'missing'}, "
                          f"but the replayed state has D* = {d_stars[k]}")
    unknown = sorted(set(said) - set(want) - set(VIOLATION_NOTES))
    if unknown:
        raise InputError(f"violation.{unknown[0]}: not a number of a {trace['property']} violation here, "
                         f"nor a note ({', '.join(VIOLATION_NOTES)}): replay cannot check it")
    wrong = {k: said.get(k) for k in want if said.get(k) != want[k]}
    if wrong:
        raise ReplayError(f"the trace's violation says {wrong!r}, but the replayed run shows "
                          f"{ {k: want[k] for k in wrong}!r}")
    return records


def _algorithm_of(trace) -> Algorithm:
    """The trace's algorithm; a decision table travels in the trace, so replay needs no file."""
    name = str(trace["algorithm"])
    if name.startswith(TABLE_PREFIX) != (trace.get("table") is not None):
        raise InputError(f"a trace must carry 'table' (the decisions) exactly when its algorithm is {TABLE_PREFIX}FILE; "
                         f"this one's is {name!r}" + ("" if trace.get("table") is None else " and it carries a table"))
    if trace.get("table") is not None:
        if trace.get("options"):
            raise InputError("a decision table has no interpretation options, but the trace lists some")
        return Algorithm(name, (), table_from_json(trace["table"], "the trace's table"))
    return get_algorithm(name, trace.get("options") or {})


def _check_fields(trace) -> None:
    """InputError for a loop_start that the property cannot have; the other ties between fields are
    checked where replay meets them."""
    loop = trace.get("loop_start")
    if loop is not None and trace["property"] != "terminates":
        raise InputError(f"loop_start is {loop}, but only a terminates trace ends in a cycle")
    if loop is not None and not 0 <= loop < len(trace["steps"]):
        raise InputError(f"loop_start is {loop}: a cycle starts at one of states[0..{len(trace['steps']) - 1}] "
                         "and has at least one step")


def _check_round(sem, oracle, round_start, round_looks, k) -> None:
    """In FSYNC every robot the algorithm moves at the round's configuration Looks and moves."""
    if sem.scheduler != "fsync":
        return
    choices = oracle.choices(tuple(sorted(positions_of(round_start))))
    order = sorted(range(len(round_start)), key=lambda i: round_start[i][0])
    movers = {i for j, i in enumerate(order) if any(c is not None for c in choices[j])}
    left = sorted(i for i in movers if not round_looks.get(i))
    if left:
        raise ReplayError(f"step {k}: an FSYNC round ends, but robots {left} that the algorithm moves did not move")


def _recorded(robots) -> list[dict]:
    return [{"pos": r.get("pos"), "target": r.get("target")} for r in robots]


def _close_round(sem, round_start, round_moves):
    """The pair of robots whose swept arcs meet in the round just finished, or None."""
    swept = {}
    for i, r in enumerate(round_start):
        swept[i] = {r[0]} | set(round_moves.get(i, []))
    n = len(round_start)
    for a in range(n):
        for b in range(a + 1, n):
            if swept[a] & swept[b]:
                return (a, b)
    return None


def _confirm(trace, sem, oracle, start, records, polygon, commits, round_collision, steps):
    prop = trace["property"]
    final = records[-1]["state"]
    n = len(final)
    if prop == "collision_free":
        if sem.scheduler == "async":
            if not records[-1].get("collision"):
                raise ReplayError("the trace ends without a collision")
        elif round_collision is None:
            raise ReplayError("no round of the trace sweeps two robots into each other")
    elif prop == "min_sum":
        # Find the last move (async) or round (sync) and check D* does not drop by the ticks moved.
        k = len(records) - 1
        if steps[-1].action not in ("move", "stop"):
            raise ReplayError("a min_sum trace ends with a move")
        j = _last_round(steps) if sem.scheduler != "async" else k - 1
        moved = sum(1 for s in steps[j:] if s.action == "move")
        before, after = records[j]["d_star"], records[k]["d_star"]
        if before is None or after is None or before - after == moved:
            raise ReplayError(f"the last move changes D* from {before} to {after} over {moved} tick(s): no violation")
    elif prop == "target_invariance":
        if polygon is not None:
            if not commits or commits[-1][2] in set(polygon):  # replay has checked the polygon is the start's
                raise ReplayError("the last Look commits to a vertex of the fixed polygon")
        else:
            if len({c[3] for c in commits}) < 2:
                raise ReplayError("the trace does not show Looks naming two polygons")
    elif prop == "terminates":
        loop = trace.get("loop_start")
        if loop is None:
            if not all_idle(final):
                raise ReplayError("the final state is not a deadlock: some robot still moves")
            if _goal(sem, positions_of(final)):
                raise ReplayError("the final state is the goal, not a deadlock")
            choices = oracle.choices(tuple(sorted(positions_of(final))))
            if any(c is not None for cs in choices for c in cs):
                raise ReplayError("the final state is not a deadlock: the algorithm still moves a robot")
        else:
            if records[loop]["state"] != final:
                raise ReplayError("the lasso's cycle does not return to its first state")
            acting = {s.robot for s in steps[loop:]}
            for rec in records[loop:]:  # a trace written before null Looks were written into cycles
                if may_look(sem, rec["state"]):
                    acting |= null_lookers(oracle, rec["state"])
            if acting != set(range(n)):
                raise ReplayError(f"the cycle is not fair: robots {sorted(set(range(n)) - acting)} never act in it")
            if any(_goal(sem, positions_of(r["state"])) and all_idle(r["state"]) for r in records[loop:]):
                raise ReplayError("the cycle passes through the goal")
    elif prop == "reaches_optimum":
        if not all_idle(final) or not _goal(sem, positions_of(final)):
            raise ReplayError("the trace does not end on a regular n-gon")
        d0 = oracle.d_star(start)
        if matching_cost(start, positions_of(final), sem.ticks) == d0:
            raise ReplayError("the final polygon is optimal for the start")
    elif prop in J.EDGE_MESSAGES:  # any other property of an edge: as the judge decides it
        states = [r["state"] for r in records]
        before, tr = _last_edge(sem, states, steps)
        if not steps or prop not in _violated(sem, oracle, before, tr, J.checks(polygon, sem.ticks, sem.circle)):
            raise ReplayError(f"the trace's last step does not violate {prop}")
    else:
        raise InputError(f"unknown property {prop!r}")


def _start_polygons(oracle, start):
    return sorted({c[2] for cs in oracle.choices(start) for c in cs if c is not None})


def _goal(sem, pos) -> bool:
    return is_goal(sem.spec, pos)
