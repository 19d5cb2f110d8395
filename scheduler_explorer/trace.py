"""Counterexample traces: plain data, built from an exploration, replayable against the model.

Format ``minsum-verify/trace@1`` (JSON): ``format``, ``domain``, ``ticks``,
``n``, ``scheduler``, ``rigid``, ``delta``, ``algorithm``, ``options``,
``property``, ``initial`` (robot i is index i throughout), ``steps`` (look /
move / stop), ``states`` (after each step; ``states[0]`` is the start),
``loop_start`` (index into ``states`` where a lasso's cycle begins, or null),
``polygon`` (the polygon fixed at the start, or null), ``d_star`` (D* of each
state's positions) and ``violation`` (a sentence and its numbers).

Robot identities and positions are real: a trace is rebuilt from the reduced
state graph by re-executing the semantics from the actual start and choosing,
at each step, the first concrete successor in the class the graph recorded.
"""

from __future__ import annotations

from model.algorithms.registry import get_algorithm
from model.costs import matching_cost
from model.errors import InputError
from scheduler_explorer.oracle import DomainSpec, NaiveOracle
from scheduler_explorer.semantics import (
    IDLE, SCHEDULERS, Semantics, Step, all_idle, initial_state, positions_of, successors,
)

FORMAT = "minsum-verify/trace@1"


def apply_step(sem: Semantics, state: tuple, step: Step) -> tuple:
    """The state after one step; raises ValueError if the step is not legal."""
    i = step.robot
    if not 0 <= i < len(state):
        raise ValueError(f"there is no robot {i}")
    x, tg, d, mv = state[i]
    if step.action == "look":
        if tg >= 0:
            raise ValueError(f"robot {i} looks while it still has a pending move")
        if step.target is None:
            return state
        if step.direction not in (1, -1):
            raise ValueError(f"robot {i} commits with direction {step.direction}, not 1 or -1")
        new = (x, step.target, step.direction, 0)
    elif step.action == "move":
        if tg < 0:
            raise ValueError(f"robot {i} moves without a pending move")
        y = (x + d) % sem.ticks if sem.circle else x + d
        if step.to != y:
            raise ValueError(f"robot {i} moves to {step.to}, but one tick along its direction is {y}")
        new = (y,) + IDLE if y == tg else (y, tg, d, min(mv + 1, sem.delta))
    elif step.action == "stop":
        if tg < 0:
            raise ValueError(f"robot {i} is stopped without a pending move")
        if sem.rigid:
            raise ValueError(f"robot {i} is stopped, but moves are rigid")
        if mv < sem.delta:
            raise ValueError(f"robot {i} is stopped after less than delta = {sem.delta} tick(s)")
        new = (x,) + IDLE
    else:
        raise ValueError(f"unknown action '{step.action}'")
    return state[:i] + (new,) + state[i + 1:]


def state_dicts(state) -> list[dict]:
    return [{"pos": r[0], "target": None if r[1] < 0 else r[1]} for r in state]


def _follow(expl, c, target_canon, pred=None):
    for tr in successors(expl.sem, expl.oracle, c):
        if tr.self_loop:
            continue
        if expl.canonicalizer.canon(tr.next) == target_canon and (pred is None or pred(tr)):
            return tr
    raise AssertionError("no concrete successor in the recorded class (explorer bug)")


def _run_steps(sem, c, tr, steps, states):
    cur = c
    for st in tr.steps:
        cur = apply_step(sem, cur, st)
        steps.append(st)
        states.append(cur)
    return cur


def lift_cycle(states, walk, canon, sem, oracle, start, index, concrete=None):
    """Lift a closed walk of reduced states to a concrete cycle; report whether it is fair.

    Following the walk from a concrete state ends in another member of the
    same class, and following it again is a fixed map on that finite class,
    so the walk boundaries eventually repeat -- but not necessarily at the
    first state.  The cycle runs from the first repeated boundary state:
    ``states[loop_at]`` (``loop_at`` > 0 when a prefix leads into it).
    """

    class _E:  # the parts of an Exploration _follow needs
        pass

    e = _E()
    e.sem, e.oracle, e.canonicalizer = sem, oracle, canon
    c = states[walk[0]] if concrete is None else concrete
    steps: list[Step] = []
    seq = [c]
    n = len(c)
    seen = {c: (0, 0)}  # boundary state -> (index in seq, index in steps)
    while True:
        for nxt in walk[1:]:
            tr = _follow(e, c, states[nxt])
            c = _run_steps(sem, c, tr, steps, seq)
        if c in seen:
            break
        seen[c] = (len(seq) - 1, len(steps))
    loop_at, first_step = seen[c]
    actors = {st.robot for st in steps[first_step:]}
    for s in seq[loop_at:]:
        if all(r[1] >= 0 for r in s):
            continue
        choices = oracle.choices(tuple(sorted(positions_of(s))))
        order = sorted(range(n), key=lambda i: s[i][0])
        for k, i in enumerate(order):
            if s[i][1] < 0 and None in choices[k]:
                actors.add(i)
    return {"steps": steps, "states": seq, "loop_at": loop_at, "cycle_steps": len(steps) - first_step,
            "fair": actors == set(range(n))}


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
        tr = _follow(expl, c, expl.states[nxt])
        c = _run_steps(sem, c, tr, steps, states)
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
            c = _run_steps(sem, c, tr, steps, states)
    elif v.dst is not None:
        pred = {
            "collision_free": lambda tr: tr.collision is not None,
            "target_invariance": lambda tr: any(tg not in set(v.detail["polygon"]) for (_, tg, _) in tr.commits),
            "min_sum": lambda tr: tr.moved_ticks > 0 and (
                expl.oracle.d_star(positions_of(c)) - expl.oracle.d_star(positions_of(tr.next)) != tr.moved_ticks),
        }[v.prop]
        tr = _follow(expl, c, v.dst, pred)
        c = _run_steps(sem, c, tr, steps, states)
        if v.prop == "collision_free" and tr.collision is not None:
            v.detail = dict(v.detail, robots=list(tr.collision),
                            text=(f"robots {tr.collision[0]} and {tr.collision[1]} meet at tick {tr.next[tr.collision[0]][0]}"
                                  if sem.scheduler == "async" else
                                  f"robots {tr.collision[0]} and {tr.collision[1]} sweep overlapping arcs in one round"))
        if v.prop == "min_sum":
            v.detail = dict(v.detail, robot=tr.steps[-1].robot)
    elif v.cycle is not None:
        lifted = lift_cycle(expl.states, v.cycle, expl.canonicalizer, sem, expl.oracle, expl.start, None, concrete=c)
        loop_start = len(states) - 1 + lifted["loop_at"]
        steps.extend(lifted["steps"])
        states.extend(lifted["states"][1:])
    alg = expl.settings.algorithm
    return {
        "format": FORMAT,
        "domain": sem.spec.domain,
        "ticks": sem.ticks,
        "n": len(expl.start),
        "scheduler": sem.scheduler,
        "rigid": sem.rigid,
        "delta": sem.delta,
        "algorithm": alg.name,
        "options": dict(alg.options),
        "property": v.prop,
        "initial": list(expl.start),
        "steps": [s.as_dict() for s in steps],
        "states": [state_dicts(s) for s in states],
        "loop_start": loop_start,
        "polygon": list(expl.start_polygons[0]) if len(expl.start_polygons) == 1 else None,
        "d_star": [expl.oracle.d_star(positions_of(s)) if len(set(positions_of(s))) == len(s) else None for s in states],
        "violation": dict(v.detail),
    }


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


def validate_trace_shape(trace) -> None:
    """InputError unless ``trace`` has the keys and types of the format."""
    if not isinstance(trace, dict):
        raise InputError("a trace is a JSON object")
    if trace.get("format") != FORMAT:
        raise InputError(f"not a {FORMAT} trace (format = {trace.get('format')!r})")
    for key in ("domain", "ticks", "n", "scheduler", "algorithm", "options", "property", "initial", "steps", "states", "violation"):
        if key not in trace:
            raise InputError(f"the trace has no '{key}'")
    if trace["domain"] not in ("circle", "segment"):
        raise InputError(f"unknown domain {trace['domain']!r}")
    if trace["scheduler"] not in SCHEDULERS:
        raise InputError(f"unknown scheduler {trace['scheduler']!r}")
    if len(trace["states"]) != len(trace["steps"]) + 1:
        raise InputError("a trace has one state more than it has steps")


def replay(trace: dict) -> list[dict]:
    """Re-execute ``trace``; return one record per state; raise ReplayError if it does not reproduce.

    Checks: every step is legal under the trace's scheduler; every Look
    commits to what the named algorithm returns for the configuration at that
    moment in one of the two frame orientations (recomputed from scratch, no
    cache); every recorded state matches; and the violation is there.
    """
    validate_trace_shape(trace)
    alg = get_algorithm(trace["algorithm"], trace.get("options") or {})
    spec = DomainSpec(trace["domain"], int(trace["ticks"]))
    sem = Semantics(spec, trace["scheduler"], bool(trace.get("rigid", False)), int(trace.get("delta", 1)))
    oracle = NaiveOracle(alg, spec)
    start = tuple(int(x) for x in trace["initial"])
    if list(start) != sorted(start):
        raise InputError("initial positions must be sorted (robot i is the i-th from tick 0)")
    spec.config(start)
    state = initial_state(start)
    steps = _steps_of(trace)
    records = [{"state": state, "step": None, "d_star": oracle.d_star(positions_of(state))}]
    polygon = trace.get("polygon")
    commits = []
    round_start = None
    looking = False
    round_moves: dict[int, list[int]] = {}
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
                        last_round_collision = _close_round(sem, round_start, round_moves)
                    round_start, round_moves, looking = before, {}, True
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
                continue
        dpos = oracle.d_star(positions_of(state)) if len(set(positions_of(state))) == len(state) else None
        records.append({"state": state, "step": st, "d_star": dpos})
        recorded = trace["states"][k + 1]
        if state_dicts(state) != [{"pos": r.get("pos"), "target": r.get("target")} for r in recorded]:
            raise ReplayError(f"step {k}: the recorded state differs from the replayed one")
    if sync and round_start is not None:
        last_round_collision = _close_round(sem, round_start, round_moves)
    _confirm(trace, sem, oracle, start, records, polygon, commits, last_round_collision, steps)
    return records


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
        j = k - 1
        if sem.scheduler != "async":
            while j > 0 and steps[j - 1].action != "look":
                j -= 1
            while j > 0 and steps[j - 1].action == "look":
                j -= 1
        moved = sum(1 for s in steps[j:] if s.action == "move")
        before, after = records[j]["d_star"], records[k]["d_star"]
        if before is None or after is None or before - after == moved:
            raise ReplayError(f"the last move changes D* from {before} to {after} over {moved} tick(s): no violation")
    elif prop == "target_invariance":
        if polygon is not None:
            if not commits or commits[-1][2] in set(polygon):
                raise ReplayError("the last Look commits to a vertex of the fixed polygon")
            start_polys = _start_polygons(oracle, start)
            if start_polys != [tuple(polygon)]:
                raise ReplayError(f"the trace's polygon {polygon} is not the one the algorithm fixes at the start {start_polys}")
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
            for rec in records[loop:]:
                s = rec["state"]
                choices = oracle.choices(tuple(sorted(positions_of(s))))
                order = sorted(range(n), key=lambda i: s[i][0])
                for kk, i in enumerate(order):
                    if s[i][1] < 0 and None in choices[kk]:
                        acting.add(i)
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
    else:
        raise InputError(f"unknown property {prop!r}")


def _start_polygons(oracle, start):
    return sorted({c[2] for cs in oracle.choices(start) for c in cs if c is not None})


def _goal(sem, pos) -> bool:
    from scheduler_explorer.explorer import _is_goal

    return _is_goal(sem.spec, pos)
