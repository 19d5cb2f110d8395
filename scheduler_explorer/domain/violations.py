"""Violation records, each kind's message written once.

Every loop records a violation with the constructors below, in whatever frame
its states are stored (a reduced state is a canonical image of the real one).
A trace rebuilds the run in the real frame and calls the same constructor on
the real numbers (``trace.build_trace``), and ``replay`` recomputes them from the
replayed run and requires the trace to say the same: so a number in a message is
one the user can find in the trace.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Violation:
    prop: str
    src: int  # state index where it shows (the state itself for state properties)
    dst: object = None  # canonical successor for transition properties
    detail: dict = field(default_factory=dict)
    cycle: list | None = None  # reduced state ids of a closed walk, for lassos


def start_polygons(polygons) -> Violation:
    return Violation("target_invariance", 0, None, {
        "text": f"at the start the robots' Looks name {len(polygons)} different polygons, so the algorithm fixes no single one",
        "polygons": [list(p) for p in polygons]})


def off_polygon(src, dst, robot: int, target: int, polygon, its_polygon) -> Violation:
    polygon = sorted(polygon)
    return Violation("target_invariance", src, dst, {
        "text": f"robot {robot} commits to {target}, not a vertex of the polygon {polygon} fixed at the start",
        "robot": robot, "target": target, "polygon": polygon, "its_polygon": list(its_polygon)})


def collision(src, dst, a: int, b: int, tick: int | None) -> Violation:
    """``tick`` None: a synchronous round, whose swept arcs meet."""
    text = (f"robots {a} and {b} meet at tick {tick}" if tick is not None
            else f"robots {a} and {b} sweep overlapping arcs in one round")
    return Violation("collision_free", src, dst, {"text": text, "robots": [a, b]})


def min_sum(src, dst, before: int, after: int, ticks: int, robot: int | None = None) -> Violation:
    detail = {"text": f"a move of {ticks} tick(s) changes D* from {before} to {after}",
              "d_star_before": before, "d_star_after": after, "ticks_moved": ticks}
    if robot is not None:
        detail["robot"] = robot
    return Violation("min_sum", src, dst, detail)


def deadlock(src, positions, d_star: int, cls: str | None) -> Violation:
    positions = sorted(positions)
    detail = {"text": f"deadlock: every robot is idle and none would move, but {positions} is not a regular {len(positions)}-gon",
              "positions": positions, "d_star": d_star}
    if cls is not None:
        detail["class"] = cls
    return Violation("terminates", src, None, detail)


def fair_cycle(walk: list[int], cycle_steps: int, cycle_states: int) -> Violation:
    return Violation("terminates", walk[0], None, {
        "text": f"a fair cycle of {cycle_steps} steps through {cycle_states} states never reaches a regular n-gon",
        "cycle_states": cycle_states}, cycle=walk)


def lasso(cycle_steps: int, distinct_states: int) -> Violation:
    """A fair cycle as a trace states it: both numbers counted on the trace's own cycle, so that replay
    recounts them (``fair_cycle``'s states are the explorer's component, which no trace shows)."""
    return Violation("terminates", 0, None, {
        "text": f"a fair cycle of {cycle_steps} steps through {distinct_states} distinct states never reaches a regular n-gon",
        "cycle_distinct_states": distinct_states})


def off_optimum(src, polygon, cost: int, d_star: int) -> Violation:
    polygon = sorted(polygon)
    return Violation("reaches_optimum", src, None, {
        "text": f"the robots stop on the polygon {polygon}, which costs {cost} from the start, more than D* = {d_star}",
        "polygon": polygon, "cost": cost, "d_star": d_star})


VIA_SUMMARY = "a run reaches an all-idle configuration of a start explored before (smaller D*) whose runs "


def summarised(prop: str) -> Violation:
    return Violation(prop, 0, None, {"text": VIA_SUMMARY + f"violate {prop}", "summary": True})


def summarised_targets(targets, polygon) -> Violation:
    return Violation("target_invariance", 0, None, {
        "text": VIA_SUMMARY + f"commit to {list(targets)}, not vertices of the polygon {sorted(polygon)} fixed at the start",
        "targets": list(targets), "polygon": sorted(polygon), "summary": True})


def summarised_optimum(polygon, cost: int, d_star: int) -> Violation:
    return Violation("reaches_optimum", 0, None, {
        "text": VIA_SUMMARY + f"stop on the polygon {list(polygon)}, which costs {cost} from the start, "
                f"more than D* = {d_star}", "polygon": list(polygon), "summary": True})


class Recorder:
    """The first violation of each property and how many times each was seen, as every loop keeps them."""

    def __init__(self, props):
        self.first: dict[str, Violation] = {}
        self.counts = {p: 0 for p in props}

    def flag(self, v: Violation) -> None:
        self.counts[v.prop] += 1
        self.first.setdefault(v.prop, v)

    def add(self, prop: str, times: int, make) -> None:
        """``times`` sightings of ``prop`` counted at once; ``make()`` builds the first if it is new."""
        if times:
            self.counts[prop] += times
            if prop not in self.first:
                self.first[prop] = make()

    def seen(self, prop: str) -> bool:
        return prop in self.first
