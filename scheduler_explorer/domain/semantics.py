"""The discretised Look-Compute-Move semantics the explorer enumerates.

State.  One entry per robot, indexed by robot identity: ``(pos, target,
direction, moved)``.  An idle robot has ``target = -1, direction = 0,
moved = 0``.  A committed robot carries the pending move it computed from the
snapshot taken at its Look, and ``moved = min(ticks moved since the Look, δ)``.

ASYNC (default).  From any state the adversary may
  (a) let an idle robot Look and Compute: it commits to what the algorithm
      returns for the configuration as it is now, in a frame orientation the
      adversary picks (both are explored when they give different answers);
      a null move leaves the robot idle (a self-loop, kept for fairness);
  (b) let a committed robot move one tick along its direction; reaching the
      destination makes it idle;
  (c) stop a committed robot that has moved at least δ ticks since its Look
      (non-rigid motion), making it idle; with ``rigid`` there is no stop.
Robots are therefore seen mid-move and act on stale snapshots.

SSYNC / FSYNC.  States are between rounds (every robot idle).  In a round a
non-empty subset (SSYNC) or all (FSYNC) of the robots Look at the same
configuration; each that gets a move travels an adversarial number of ticks
k with min(δ, d) <= k <= d (k = d when rigid), all at the same time.  A round
collides when the arcs two robots sweep (a robot that does not move sweeps
its point) meet: the adversary controls speeds and can make them meet.

Collision (ASYNC).  A move onto a tick held by another robot.  On a ring of
ticks no robot can pass another without stepping onto its tick, so this is
exactly "two robots share a point".  A collision state is recorded and not
expanded (the algorithms are undefined with multiplicities, Lemma lemma1).

Segment.  The same, on [0, m]; destinations lie inside, so no robot leaves it.

Everything is integer ticks; the continuous model is approximated by the
grid (a robot can be stopped only on ticks).
"""

from __future__ import annotations

import functools
import struct
from dataclasses import dataclass
from itertools import combinations, product
from typing import Iterator

from scheduler_explorer.domain import async_rule as rule
from scheduler_explorer.domain.async_rule import IDLE, LOOK, MOVE, SELF, STOP, step_tick
from scheduler_explorer.domain.oracle import DomainSpec

SCHEDULERS = ("async", "ssync", "fsync")


@dataclass(frozen=True)
class Semantics:
    spec: DomainSpec
    scheduler: str = "async"
    rigid: bool = False
    delta: int = 1

    @property
    def ticks(self) -> int:
        return self.spec.ticks

    @property
    def circle(self) -> bool:
        return self.spec.domain == "circle"


@dataclass(frozen=True)
class Step:
    """One atomic step of a trace (the trace format's ``steps`` entries)."""

    action: str  # "look" | "move" | "stop"
    robot: int
    target: int | None = None
    direction: int | None = None
    to: int | None = None

    def as_dict(self) -> dict:
        if self.action == "look":
            return {"action": "look", "robot": self.robot, "target": self.target, "direction": self.direction}
        if self.action == "move":
            return {"action": "move", "robot": self.robot, "to": self.to}
        return {"action": "stop", "robot": self.robot}


@dataclass(frozen=True)
class Transition:
    """A successor of a state, with what happened, as the explorer needs it.

    ``steps`` is one step for ASYNC and a whole round for SSYNC/FSYNC.
    ``moved_ticks`` counts single-tick moves; ``commits`` lists (robot,
    target, polygon) of the Looks that committed; ``collision`` names the two
    robots that met, or is None; ``actors`` are the robots that acted.
    """

    steps: tuple[Step, ...]
    next: tuple
    moved_ticks: int
    commits: tuple
    collision: tuple[int, int] | None
    actors: tuple[int, ...]
    self_loop: bool = False


def initial_state(positions) -> tuple:
    return tuple((p,) + IDLE for p in positions)


def positions_of(state) -> tuple[int, ...]:
    return tuple(r[0] for r in state)


def all_idle(state) -> bool:
    return all(r[1] < 0 for r in state)


def apply_step(sem: Semantics, state: tuple, step: Step) -> tuple:
    """The state after one step; raises ValueError if the step is not legal."""
    i = step.robot
    if not 0 <= i < len(state):
        raise ValueError(f"there is no robot {i}")
    x, tg = state[i][:2]
    if step.action == "look":
        if tg >= 0:
            raise ValueError(f"robot {i} looks while it still has a pending move")
        if step.target is None:
            return state
        if step.direction not in (1, -1):
            raise ValueError(f"robot {i} commits with direction {step.direction}, not 1 or -1")
        new = rule.look(x, step.target, step.direction)
    elif step.action == "move":
        if tg < 0:
            raise ValueError(f"robot {i} moves without a pending move")
        new = rule.move(state[i], sem.ticks, sem.circle, sem.delta)
        if step.to != new[0]:
            raise ValueError(f"robot {i} moves to {step.to}, but one tick along its direction is {new[0]}")
    elif step.action == "stop":
        if tg < 0:
            raise ValueError(f"robot {i} is stopped without a pending move")
        if not rule.can_stop(state[i], sem.rigid, sem.delta):
            raise ValueError(f"robot {i} is stopped, but moves are rigid" if sem.rigid
                             else f"robot {i} is stopped after less than delta = {sem.delta} tick(s)")
        new = rule.stop(state[i])
    else:
        raise ValueError(f"unknown action '{step.action}'")
    return state[:i] + (new,) + state[i + 1:]


def successors(sem: Semantics, oracle, state) -> Iterator[Transition]:
    if sem.scheduler == "async":
        yield from _async(sem, oracle, state)
    else:
        yield from _rounds(sem, oracle, state)


def _step(sem: Semantics, x: int, d: int) -> int:
    return step_tick(x, d, sem.ticks, sem.circle)


def _async(sem: Semantics, oracle, state) -> Iterator[Transition]:
    """The successors in ``async_rule``'s order, each outcome from ``async_rule``."""
    pos = positions_of(state)
    order = sorted(range(len(state)), key=lambda i: pos[i])
    choices = None
    for i, r in enumerate(state):
        x = r[0]
        if r[1] < 0:
            if choices is None:
                sorted_choices = oracle.choices(tuple(sorted(pos)))
                choices = {order[k]: sorted_choices[k] for k in range(len(order))}
            for c in choices[i]:
                if c is None:
                    yield Transition((Step("look", i, None, 1),), state, 0, (), None, (i,), self_loop=True)
                    continue
                t, d, poly = c
                nxt = state[:i] + (rule.look(x, t, d),) + state[i + 1:]
                yield Transition((Step("look", i, t, d),), nxt, 0, ((i, t, poly),), None, (i,))
        else:
            mover = rule.move(r, sem.ticks, sem.circle, sem.delta)
            y = mover[0]
            hit = next((k for k, o in enumerate(state) if k != i and o[0] == y), None)
            nxt = state[:i] + (mover,) + state[i + 1:]
            yield Transition((Step("move", i, to=y),), nxt, 1, (), None if hit is None else (i, hit), (i,))
            if rule.can_stop(r, sem.rigid, sem.delta):
                nxt = state[:i] + (rule.stop(r),) + state[i + 1:]
                yield Transition((Step("stop", i),), nxt, 0, (), None, (i,))


def _swept(sem: Semantics, x: int, d: int, k: int) -> set[int]:
    return {_step(sem, x, d * j) for j in range(k + 1)}


def _rounds(sem: Semantics, oracle, state) -> Iterator[Transition]:
    pos = positions_of(state)
    n = len(state)
    order = sorted(range(n), key=lambda i: pos[i])
    sorted_choices = oracle.choices(tuple(sorted(pos)))
    choices = {order[k]: tuple(c for c in sorted_choices[k] if c is not None) for k in range(n)}
    movers = [i for i in range(n) if choices[i]]
    if sem.scheduler == "fsync":
        subsets = [tuple(movers)] if movers else []
    else:
        subsets = [s for r in range(1, len(movers) + 1) for s in combinations(movers, r)]
        if len(movers) < n:
            # Activating only robots with a null move changes nothing.
            idle = tuple(i for i in range(n) if not choices[i])
            yield Transition(tuple(Step("look", i, None, 1) for i in idle[:1]), state, 0, (), None, idle, self_loop=True)
    for subset in subsets:
        for picks in product(*(choices[i] for i in subset)):
            amounts = []
            for i, (t, d, _) in zip(subset, picks):
                dist = ((t - pos[i]) * d) % sem.ticks if sem.circle else abs(t - pos[i])
                lo = dist if sem.rigid else min(sem.delta, dist)
                amounts.append(range(lo, dist + 1))
            for ks in product(*amounts):
                yield _round(sem, state, subset, picks, ks)


def _round(sem, state, subset, picks, ks) -> Transition:
    pos = list(positions_of(state))
    steps = [Step("look", i, t, d) for i, (t, d, _) in zip(subset, picks)]
    swept = {}
    new = list(state)
    moved = 0
    for i, (t, d, _), k in zip(subset, picks, ks):
        x = pos[i]
        for j in range(1, k + 1):
            steps.append(Step("move", i, to=_step(sem, x, d * j)))
        y = _step(sem, x, d * k)
        if y != t:
            steps.append(Step("stop", i))
        swept[i] = _swept(sem, x, d, k)
        new[i] = (y,) + IDLE
        moved += k
    collision = None
    n = len(state)
    for a in range(n):
        for b in range(a + 1, n):
            sa = swept.get(a, {pos[a]})
            sb = swept.get(b, {pos[b]})
            if sa & sb:
                collision = (a, b)
                break
        if collision:
            break
    commits = tuple((i, t, poly) for i, (t, d, poly) in zip(subset, picks))
    return Transition(tuple(steps), tuple(new), moved, commits, collision, tuple(subset))


# --- compact ASYNC encoding (same semantics as ``_async``, on packed ints) ----
#
# A robot ``(pos, target, direction, moved)`` is the integer
#     code = ((pos * T + target + 1) * 3 + direction + 1) * (delta + 1) + moved
# (T = number of positions + 1), which orders codes exactly as the tuples are
# ordered.  A state sorted by robot (which is what the reduction stores) is the
# integer with robot 0's code in the most significant W bits, so integers
# compare as the sorted tuples do.  ``AsyncCodec.expand`` yields the successors
# of ``_async`` in the same order, already sorted: a move keeps the cyclic
# order (it cannot pass a robot without colliding), so only a step across
# tick 0 rotates the tuple, and only a collision needs a sort.


@functools.cache
def _code_tables(m: int, circle: bool, delta: int):
    npos = m if circle else m + 1
    T = npos + 1
    D1 = delta + 1
    X, TG, DR, MV = [], [], [], []
    for x in range(npos):
        for t1 in range(T):
            for d1 in range(3):
                for mv in range(D1):
                    X.append(x)
                    TG.append(t1 - 1)
                    DR.append(d1 - 1)
                    MV.append(mv)
    idle = tuple(((x * T) * 3 + 1) * D1 for x in range(npos))
    return (tuple(X), tuple(TG), tuple(DR), tuple(MV), idle, T, D1)


class AsyncCodec:
    """Packed encoding of ASYNC states of ``n`` robots (see the comment above)."""

    @classmethod
    def get(cls, sem: Semantics, n: int) -> "AsyncCodec":
        return _codec(sem.ticks, sem.circle, sem.delta, sem.rigid, n)

    def __init__(self, sem: Semantics, n: int):
        m, circle, delta = sem.ticks, sem.circle, sem.delta
        self.m, self.circle, self.delta, self.rigid, self.n = m, circle, delta, sem.rigid, n
        self.X, self.TG, self.DR, self.MV, self.IDLE, T, D1 = _code_tables(m, circle, delta)
        self.T, self.D1 = T, D1
        self.K3 = 3 * D1  # one target step
        self.XS = T * self.K3  # one position step
        # 16 (or 32) bits a robot, so that packing is one struct call.
        wide = len(self.X) > 1 << 16
        self.W = W = 32 if wide else 16
        self.FIELD = (1 << W) - 1
        self.SH = tuple(W * (n - 1 - k) for k in range(n))
        self.NBYTES = n * W // 8
        st = struct.Struct(">" + ("I" if wide else "H") * n)
        self._pack, self._unpack = st.pack, st.unpack
        self.BIT = tuple(1 << x for x in self.X)
        self.IS_IDLE = tuple(1 if t < 0 else 0 for t in self.TG)
        # The rule's outcomes per code (``async_rule.robot_tables``).
        robots = [self.robot(c) for c in range(len(self.X))]
        self.AFTER_MOVE, self.MOVE_TO, self.WRAPS, self.AFTER_STOP = (
            tuple(t) for t in rule.robot_tables(robots, self.code, m, circle, delta, sem.rigid))
        # A Look adds to an idle code what depends on (target, direction) alone in this encoding.
        self.LOOK_ADD = {(t, d): self.code(rule.look(0, t, d)) - self.IDLE[0]
                         for t in range(len(self.IDLE)) for d in (1, -1)}
        assert all(self.code(rule.look(x, t, d)) - self.IDLE[x] == add
                   for (t, d), add in self.LOOK_ADD.items() for x in (0, len(self.IDLE) - 1))
        self._transforms: dict = {}

    def code(self, r) -> int:
        x, tg, d, mv = r
        return ((x * self.T + tg + 1) * 3 + d + 1) * self.D1 + mv

    def robot(self, c: int) -> tuple:
        return (self.X[c], self.TG[c], self.DR[c], self.MV[c])

    def pack_codes(self, codes) -> int:
        return int.from_bytes(self._pack(*codes), "big")

    def pack(self, state) -> int:
        """A state sorted by robot (a canonical state) as an integer."""
        return self.pack_codes(sorted(self.code(r) for r in state))

    def codes(self, s: int) -> tuple[int, ...]:
        return self._unpack(s.to_bytes(self.NBYTES, "big"))

    def unpack(self, s: int) -> tuple:
        X, TG, DR, MV = self.X, self.TG, self.DR, self.MV
        return tuple((X[c], TG[c], DR[c], MV[c]) for c in self.codes(s))

    def transform_table(self, sign: int, shift: int) -> tuple[int, ...]:
        """code -> code of the robot's image under x -> sign * x + shift."""
        key = (sign, shift)
        tbl = self._transforms.get(key)
        if tbl is None:
            m, circle = self.m, self.circle
            out = []
            for c in range(len(self.X)):
                x, tg, d, mv = self.X[c], self.TG[c], self.DR[c], self.MV[c]
                if circle:
                    x2 = (sign * x + shift) % m
                    tg2 = -1 if tg < 0 else (sign * tg + shift) % m
                else:
                    x2 = sign * x + shift
                    tg2 = -1 if tg < 0 else sign * tg + shift
                if 0 <= x2 < len(self.IDLE) and -1 <= tg2 < self.T - 1:
                    out.append(((x2 * self.T + tg2 + 1) * 3 + d * sign + 1) * self.D1 + mv)
                else:
                    out.append(-1)  # not a code of a state of this domain
            tbl = self._transforms[key] = tuple(out)
        return tbl

    def expand(self, s: int, codes, mask: int, choices) -> list[tuple]:
        """Successors of the sorted state ``s`` in ``_async``'s order, as tuples:

        ``(SELF, i)`` a null Look; ``(LOOK, i, next, target, polygon)``;
        ``(MOVE, i, next, to, hit, next_mask)`` with ``hit`` the robot met or -1;
        ``(STOP, i, next)``.  ``next`` is sorted; ``choices`` are the oracle's
        (per sorted robot) for the positions of ``s``, whose bit set is ``mask``.
        """
        TG, SH, X = self.TG, self.SH, self.X
        AFTER_MOVE, MOVE_TO, WRAPS, AFTER_STOP, LOOK_ADD = self.AFTER_MOVE, self.MOVE_TO, self.WRAPS, self.AFTER_STOP, self.LOOK_ADD
        out = []
        append = out.append
        for i, c in enumerate(codes):
            if TG[c] < 0:
                for ch in choices[i]:
                    if ch is None:
                        append((SELF, i))
                    else:
                        t, d, poly = ch
                        append((LOOK, i, s + (LOOK_ADD[t, d] << SH[i]), t, poly))
                continue
            nc = AFTER_MOVE[c]
            y = MOVE_TO[c]
            ybit = 1 << y
            if mask & ybit:
                hit = next(k for k, ck in enumerate(codes) if k != i and X[ck] == y)
                lst = list(codes)
                lst[i] = nc
                lst.sort()
                nxt = self.pack_codes(lst)
            else:
                hit = -1
                if not WRAPS[c]:
                    nxt = s + ((nc - c) << SH[i])
                elif y == 0:  # the last robot steps from m-1 to 0: it becomes the first
                    nxt = (nc << SH[0]) | (s >> self.W)
                else:  # the first robot steps from 0 to m-1: it becomes the last
                    nxt = ((s & ((1 << SH[0]) - 1)) << self.W) | nc
            append((MOVE, i, nxt, y, hit, mask ^ (1 << X[c]) ^ ybit))
            sc = AFTER_STOP[c]
            if sc >= 0:
                append((STOP, i, s + ((sc - c) << SH[i])))
        return out


@functools.cache
def _codec(m: int, circle: bool, delta: int, rigid: bool, n: int) -> AsyncCodec:
    return AsyncCodec(Semantics(DomainSpec("circle" if circle else "segment", m), "async", rigid, delta), n)
