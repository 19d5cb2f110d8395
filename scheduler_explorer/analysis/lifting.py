"""Concrete runs from reduced ones: robot identities and real positions.

The explorer stores one representative per class of states; a path of the
reduced graph is lifted by re-executing the semantics from a real state and
taking, at each step, the first concrete successor whose class the graph
recorded.  Traces (``trace.build_trace``) and the fair-cycle check
(``fairness``) both lift this way.
"""

from __future__ import annotations

from scheduler_explorer.domain.semantics import Step, all_idle, apply_step, positions_of, successors


def follow(sem, oracle, canonicalizer, c, target_canon, pred=None):
    """The first successor of the concrete state ``c`` in the class ``target_canon`` (and satisfying ``pred``)."""
    for tr in successors(sem, oracle, c):
        if tr.self_loop:
            continue
        if canonicalizer.canon(tr.next) == target_canon and (pred is None or pred(tr)):
            return tr
    raise AssertionError("no concrete successor in the recorded class (explorer bug)")


def successor_classes(sem, oracle, canonicalizer, c) -> dict:
    """Reduced class -> the first concrete successor of ``c`` in it: ``follow`` for every class at once."""
    out: dict = {}
    for tr in successors(sem, oracle, c):
        if not tr.self_loop:
            out.setdefault(canonicalizer.canon(tr.next), tr)
    return out


def run_steps(sem, c, tr, steps, states):
    """Append the steps of transition ``tr`` from ``c`` and the states after each; return the last."""
    cur = c
    for st in tr.steps:
        cur = apply_step(sem, cur, st)
        steps.append(st)
        states.append(cur)
    return cur


def null_lookers(oracle, state) -> set[int]:
    """The idle robots of ``state`` that the algorithm leaves where they are (a null Look is an action)."""
    if all(r[1] >= 0 for r in state):
        return set()
    choices = oracle.choices(tuple(sorted(positions_of(state))))
    order = sorted(range(len(state)), key=lambda i: state[i][0])
    return {i for k, i in enumerate(order) if state[i][1] < 0 and None in choices[k]}


def may_look(sem, state) -> bool:
    """Whether a robot may Look in ``state``: always in ASYNC; in SSYNC and FSYNC only between rounds
    (every robot idle), since a robot left out of a round cannot Look while the others move."""
    return sem.scheduler == "async" or all_idle(state)


def null_look(robot: int) -> Step:
    """A null Look (the semantics' self-loop: the robot stays idle)."""
    return Step("look", robot, None, 1)


def with_null_looks(sem, oracle, steps: list[Step], states: list, loop_at: int) -> int:
    """Write a null Look into the cycle ``states[loop_at:]`` for every robot that has no step in it but
    may Look null at one of its states (the first such state); return how many were written.

    The cycle is then fair on its face: every robot acts in its steps.  A null Look leaves the state
    as it is, so it is inserted with a copy of the state it is taken in; in SSYNC and FSYNC it joins
    the Looks of the round that starts there.
    """
    acting = {st.robot for st in steps[loop_at:]}  # steps[k] leads from states[k] to states[k + 1]
    inserts = []
    for k in range(loop_at, len(states) - 1):  # the last state is the first one again
        if len(acting) == len(states[k]):
            break
        if may_look(sem, states[k]):
            for i in sorted(null_lookers(oracle, states[k]) - acting):
                inserts.append((k, i))
                acting.add(i)
    for k, i in reversed(inserts):  # from the back, so the earlier indices stay valid
        steps.insert(k, null_look(i))
        states.insert(k + 1, states[k])
    return len(inserts)


def lift_cycle(states, walk, canon, sem, oracle, concrete=None):
    """Lift a closed walk of reduced states to a concrete cycle; report whether it is fair.

    Following the walk from a concrete state ends in another member of the
    same class, and following it again is a fixed map on that finite class,
    so the walk boundaries eventually repeat -- but not necessarily at the
    first state.  The cycle runs from the first repeated boundary state:
    ``states[loop_at]`` (``loop_at`` > 0 when a prefix leads into it).
    Fair: every robot acts in the cycle, a null Look counting; the null
    Looks that make it fair are written into the cycle's steps
    (``with_null_looks``), so that a trace shows its fairness.
    """
    c = states[walk[0]] if concrete is None else concrete
    steps: list[Step] = []
    seq = [c]
    n = len(c)
    seen = {c: 0}  # boundary state -> its index in seq
    targets = [states[k] for k in walk[1:]]
    while True:
        for nxt in targets:
            tr = follow(sem, oracle, canon, c, nxt)
            c = run_steps(sem, c, tr, steps, seq)
        if c in seen:
            break
        seen[c] = len(seq) - 1
    loop_at = seen[c]  # seq holds one state more than steps, so the cycle's first step is steps[loop_at]
    with_null_looks(sem, oracle, steps, seq, loop_at)
    actors = {st.robot for st in steps[loop_at:]}
    return {"steps": steps, "states": seq, "loop_at": loop_at, "cycle_steps": len(steps) - loop_at,
            "fair": actors == set(range(n))}
