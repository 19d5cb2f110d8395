"""The exact continuous ASYNC semantics on the real circle: one step rule and its property checks.

Positions are ``Fraction``s of a turn in [0, 1).  A robot is ``(pos, target, direction, moved)``;
an idle robot has ``target = None, direction = 0, moved = 0``, and ``moved`` (the distance since
its Look) is capped at δ, as ``async_rule`` caps it: nothing but "at least δ" depends on it.

Steps (``RealStep``), the continuous counterparts of ``async_rule``'s:
  look   an idle robot commits to one of the decisions the algorithm returns for the configuration
         as it is now (``RealDecisions``: both frame orientations);
  move   a committed robot advances along its direction to any point ``to`` up to its target
         (other robots may Look while it is anywhere on the way); reaching the target makes it idle;
  stop   a committed robot that has moved at least δ since its Look becomes idle where it is.
Interleaving such advances is every continuous execution: a Look sees the positions at one
instant, and splitting every robot's motion at the instants of Looks and stops gives a sequence
of advances.  A collision is a robot reaching or passing another (the advance's closed arc holds
another robot's point); simultaneous motions that meet show as one advance reaching the other.

The checks are those of ``properties``, on real positions: ``check_step`` after each step,
``check_end`` when every robot is idle.  A finding is a ``RealFinding``: its property and numbers
in turns; ``trace``-side messages come from ``violations`` (the simulator's traces recompute them
on their grid, and ``recheck`` states them on the witness's grid).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from model.algorithms.real import ONE, RealDecisions, is_uniform, real_matching_cost

IDLE = (None, 0, Fraction(0))


@dataclass(frozen=True)
class RealStep:
    action: str  # "look" | "move" | "stop"
    robot: int
    target: Fraction | None = None  # look: None for a null move
    direction: int | None = None
    to: Fraction | None = None  # move: the point reached


@dataclass(frozen=True)
class RealFinding:
    """A violated property at a step (or at the end) of a continuous run; numbers in turns."""

    prop: str
    data: tuple = ()


@dataclass(frozen=True)
class Context:
    """What the checks of one start need: its decisions, δ, D* and the polygon fixed at the start."""

    decisions: RealDecisions
    delta: Fraction
    start: tuple[Fraction, ...]
    start_polygons: tuple[tuple[Fraction, ...], ...]
    d_start: Fraction

    @property
    def polygon(self) -> tuple[Fraction, ...] | None:
        return self.start_polygons[0] if len(self.start_polygons) == 1 else None


def make_context(decisions: RealDecisions, start, delta: Fraction) -> Context:
    start = tuple(sorted(Fraction(x) for x in start))
    polys = tuple(sorted({c[2] for cs in decisions.choices(start) for c in cs if c is not None}))
    return Context(decisions, Fraction(delta), start, polys, decisions.d_star(start))


def initial_state(start) -> tuple:
    return tuple((Fraction(x),) + IDLE for x in sorted(start))


def positions_of(state) -> tuple[Fraction, ...]:
    return tuple(r[0] for r in state)


def all_idle(state) -> bool:
    return all(r[1] is None for r in state)


def sorted_index(state, i: int) -> int:
    """Robot i's index among the sorted positions (what ``choices`` answers per)."""
    x = state[i][0]
    return sum(1 for r in state if r[0] < x)


def choices_of(ctx: Context, state, i: int):
    """Robot i's distinct decisions now (the state's positions are distinct)."""
    return ctx.decisions.choices(tuple(sorted(positions_of(state))))[sorted_index(state, i)]


def committed_polygon(ctx: Context, state, i: int, target, direction) -> tuple:
    """The polygon of the decision robot i commits to (the first of its decisions that matches)."""
    for c in choices_of(ctx, state, i):
        if c is not None and c[0] == target and c[1] == direction:
            return c[2]
    return ()


def along(x: Fraction, y: Fraction, d: int) -> Fraction:
    """The distance from x to y travelling along direction d."""
    return ((y - x) * d) % ONE


def remaining(robot) -> Fraction:
    x, t, d, _ = robot
    return along(x, t, d)


def apply(ctx: Context, state: tuple, step: RealStep):
    """(next state, robot met or None, distance moved); ValueError if the step is not legal."""
    i = step.robot
    if not 0 <= i < len(state):
        raise ValueError(f"there is no robot {i}")
    x, t, d, mv = state[i]
    if step.action == "look":
        if t is not None:
            raise ValueError(f"robot {i} looks while it still has a pending move")
        if step.target is None:
            if None not in choices_of(ctx, state, i):
                raise ValueError(f"robot {i} looks and does nothing, but the algorithm moves it")
            return state, None, Fraction(0)
        if not any(c is not None and c[0] == step.target and c[1] == step.direction for c in choices_of(ctx, state, i)):
            raise ValueError(f"robot {i} commits to {step.target} direction {step.direction}, "
                             f"which the algorithm does not return")
        return state[:i] + ((x, step.target, step.direction, Fraction(0)),) + state[i + 1:], None, Fraction(0)
    if t is None:
        raise ValueError(f"robot {i} is {'moved' if step.action == 'move' else 'stopped'} without a pending move")
    if step.action == "stop":
        if mv < ctx.delta:
            raise ValueError(f"robot {i} is stopped after {mv} of a turn, less than delta = {ctx.delta}")
        return state[:i] + ((x,) + IDLE,) + state[i + 1:], None, Fraction(0)
    if step.action != "move":
        raise ValueError(f"unknown action '{step.action}'")
    s = along(x, step.to % ONE, d)
    rem = along(x, t, d)
    if s == 0 or s > rem:
        raise ValueError(f"robot {i} moves to {step.to}, not a point on its way from {x} to {t}")
    hit, reach = None, s
    for k, r in enumerate(state):
        if k != i:
            off = along(x, r[0], d)
            if off <= reach:  # off > 0: positions are distinct
                hit, reach = k, off
    y = (x + d * reach) % ONE
    if reach == rem:  # arriving makes a robot idle, whether or not another sits there (async_rule.move)
        new = (y,) + IDLE
    else:
        new = (y, t, d, min(mv + reach, ctx.delta))
    return state[:i] + (new,) + state[i + 1:], hit, reach


def check_step(ctx: Context, before, step: RealStep, after, hit, moved) -> RealFinding | None:
    """The property a step violates (collision_free, target_invariance, min_sum), or None."""
    if step.action == "move":
        if hit is not None:
            return RealFinding("collision_free", (step.robot, hit, after[step.robot][0]))
        d0 = ctx.decisions.d_star(tuple(sorted(positions_of(before))))
        d1 = ctx.decisions.d_star(tuple(sorted(positions_of(after))))
        if d0 - d1 != moved:
            return RealFinding("min_sum", (step.robot, d0, d1, moved))
    elif step.action == "look" and step.target is not None:
        poly = ctx.polygon
        if poly is not None and step.target not in poly:
            its = committed_polygon(ctx, before, step.robot, step.target, step.direction)
            return RealFinding("target_invariance", (step.robot, step.target, its))
    return None


def check_end(ctx: Context, state) -> tuple[bool, RealFinding | None]:
    """For an all-idle state: (whether a run ends here, the property it violates or None).

    A run ends on a regular n-gon (reaches_optimum asks that it be optimal from the start) and in a
    deadlock (every decision null, not a regular n-gon: terminates is violated)."""
    pos = tuple(sorted(positions_of(state)))
    if is_uniform(pos):
        cost = real_matching_cost(ctx.start, pos)
        return True, (None if cost == ctx.d_start else RealFinding("reaches_optimum", (pos, cost)))
    if all(c is None for cs in ctx.decisions.choices(pos) for c in cs):
        return True, RealFinding("terminates", (pos,))
    return False, None
