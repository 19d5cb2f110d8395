"""The symbolic search: every ASYNC execution with non-rigid stops at any real point, from a start region.

Variables (``Vars``): the start's gaps a_0..a_{n-1} (kept, never projected, so a violation names the
starts it refutes), the current gaps g_0..g_{n-1} (g_k from robot k to robot k+1 clockwise; robots
never pass each other before a collision, which is a violation), and for each robot the distance
r_k still to go to its target (0 when idle).  A state is a mode (per robot: 0 idle, or the world
direction of its move) and a convex polyhedron over those variables.

Successors, each one polyhedron for all the real points it stands for:
  Look   an idle robot i, frame orientation o, one piece of the decision (``symbolic_paths``) that
         meets the state: the piece's condition, r_i = its distance, mode[i] = o * direction;
  Move   a moving robot advances by any s with 0 < s < r_i (it stays moving), or by 0 < s <= r_i and
         becomes idle (a stop, or the arrival at s = r_i); s is projected out (Fourier-Motzkin).
Stops are allowed at any s > 0, the union over every δ > 0: a HOLDS covers every δ, and a witness
is an execution for every δ up to its shortest stop.  A null Look changes nothing and has no
successor; Looks see positions only, so a robot at rest and a robot moving at the same point give
the same Looks, and stopping at the point it has reached is a stop at the time of its last advance.

Violations (each a polyhedron, its model a concrete execution, ``symbolic_witness``):
  collision_free  an advance whose closed arc holds the next robot: s >= the gap ahead;
  min_sum         an advance with D*(before) - D*(after) != s;
  terminates      (deadlock) all idle, not a regular n-gon, every robot null in some frame.
A state included in the union of the explored polyhedra of its mode is dropped (subsumption): its
successors are among theirs.  No widening.  A fixpoint is the whole reach set; a bound on the states
ends the search as UNKNOWN.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from scheduler_explorer.symbolic import symbolic_decision as sd
import z3

from scheduler_explorer.symbolic.symbolic_linear import Con, Lin, Poly, eq, frac, ge, gt, included, zvar
from scheduler_explorer.symbolic.symbolic_paths import pieces


@dataclass(frozen=True)
class Vars:
    n: int

    def a(self, k: int) -> int:
        return k % self.n

    def g(self, k: int) -> int:
        return self.n + k % self.n

    def r(self, k: int) -> int:
        return 2 * self.n + k % self.n

    @property
    def s(self) -> int:
        return 3 * self.n

    @property
    def old(self) -> int:
        return 3 * self.n + 1

    def all(self) -> range:
        return range(3 * self.n)

    def view(self, i: int, o: int) -> list:
        """Robot i's view in its frame of orientation o, as terms in the gaps."""
        p, acc = [Lin()], Lin()
        for k in range(self.n - 1):
            acc = acc + Lin.var(self.g(i + k) if o == 1 else self.g(i - 1 - k))
            p.append(acc)
        return p

    def gaps(self) -> list:
        return [Lin.var(self.g(k)) for k in range(self.n)]

    def ahead_behind(self, i: int, d: int) -> tuple[int, int]:
        """The gap robot i closes moving in world direction d, and the one it opens."""
        return (self.g(i), self.g(i - 1)) if d == 1 else (self.g(i - 1), self.g(i))


def simplex(v: Vars, which) -> list[Con]:
    xs = [Lin.var(which(k)) for k in range(v.n)]
    return [gt(x, 0) for x in xs] + [eq(sum(xs, Lin()), 1)]


def start_state(v: Vars, region: Poly) -> Poly:
    """The start: region over a, every gap equal to its start gap, every robot idle."""
    cons = simplex(v, v.a) + [eq(Lin.var(v.g(k)), Lin.var(v.a(k))) for k in range(v.n)]
    cons += [eq(Lin.var(v.r(k)), 0) for k in range(v.n)]
    return (region & cons).simplified()


@dataclass(frozen=True)
class Step:
    kind: str  # "look" | "advance" | "stop"
    robot: int
    orientation: int = 0  # look: the frame's orientation
    direction: int = 0  # the world direction of the move
    routine: str = ""


@dataclass
class Node:
    mode: tuple
    poly: Poly
    parent: int | None
    step: Step | None


@dataclass(frozen=True)
class Violation:
    prop: str
    node: int  # the state it is found in
    step: Step | None  # the advance (collision_free, min_sum), None for a deadlock
    cond: Poly  # over the state's variables, and s for an advance
    point: dict  # a model of cond


@dataclass
class SearchResult:
    n: int
    region: Poly
    nodes: list
    violations: list
    complete: bool  # a fixpoint was reached (no bound hit)
    stats: dict = field(default_factory=dict)
    edges: list = field(default_factory=list)

    def look_cycle(self) -> bool:
        """Whether a cycle of Look, advance and arrival edges holds a Look (see ``docs/continuous.md``)."""
        import networkx as nx

        g = nx.DiGraph()
        g.add_nodes_from(range(len(self.nodes)))
        g.add_edges_from((a, b, {"kind": k}) for a, b, k in self.edges if k != "stop")
        for comp in nx.strongly_connected_components(g):
            if any(k == "look" and a in comp and b in comp for a, b, k in self.edges):
                return True
        return False


def advance_region(v: Vars, node: Node, i: int) -> tuple[Poly, Poly]:
    """(collision condition, the no-collision advance) for robot i of ``node`` (over the state and s)."""
    d = node.mode[i]
    ahead, _ = v.ahead_behind(i, d)
    s, r = Lin.var(v.s), Lin.var(v.r(i))
    base = node.poly & [gt(s, 0), ge(r, s)]
    return base & [ge(s, Lin.var(ahead))], base & [gt(Lin.var(ahead), s)]


def image(v: Vars, cond: Poly, i: int, d: int, kind: str) -> Poly:
    """The states after robot i advanced by s in direction d from ``cond`` (s and the past forgotten).

    kind: "advance" (0 < s < r_i, still moving), "stop" (0 < s < r_i, idle), "arrive" (s = r_i)."""
    ahead, behind = v.ahead_behind(i, d)
    s, r = Lin.var(v.s), Lin.var(v.r(i))
    cond = cond & ([eq(r, s)] if kind == "arrive" else [gt(r, s)])
    p = cond.subst(ahead, Lin.var(ahead) + s).subst(behind, Lin.var(behind) - s)
    if kind == "advance":
        p = p.subst(v.r(i), Lin.var(v.r(i)) + s)
    else:
        p = p.subst(v.r(i), Lin.var(v.old)) & [eq(Lin.var(v.r(i)), 0)]
        p = p.eliminate(v.old)
    return p.eliminate(v.s).simplified()


def min_sum_check(v: Vars, i: int, d: int):
    """K -> whether the advance by s keeps D* - moved unchanged (False: a min_sum violation)."""
    ahead, behind = v.ahead_behind(i, d)
    s = Lin.var(v.s)
    before = v.view(0, 1)
    after_gaps = {ahead: Lin.var(ahead) - s, behind: Lin.var(behind) + s}
    g = v.gaps()
    ga = [after_gaps.get(v.g(k), g[k]) for k in range(v.n)]
    after = [Lin()]
    for k in range(v.n - 1):
        after.append(after[-1] + ga[k])
    return lambda K: K.eq(sd.d_star(K, before) - sd.d_star(K, after), s)


def deadlock_check(v: Vars):
    """K -> whether the all-idle configuration is a deadlock (not uniform, every robot null in some frame)."""
    def f(K):
        if sd.Config(K, v.view(0, 1)).is_uniform():
            return False
        return all(any(sd.decide(K, v.view(i, o)) is None for o in (1, -1)) for i in range(v.n))
    return f


def _remap(c: Con, sigma: dict) -> Con:
    return Con(Lin(c.lin.const, tuple(sorted((sigma.get(k, k), x) for k, x in c.lin.terms))), c.op)


class LocalPieces:
    """Pieces found by symbolic execution under each state's own polyhedron (few where states are small)."""

    def __init__(self, v: Vars, stats: dict):
        self.v, self.stats = v, stats

    def looks(self, poly: Poly, i: int, o: int):
        return [(pc.cond, pc.result) for pc in pieces(lambda K: sd.decide(K, self.v.view(i, o)), poly, self.stats)
                if pc.result is not None]

    def deadlocks(self, poly: Poly):
        return [(pc.cond, pc.point) for pc in pieces(deadlock_check(self.v), poly, self.stats) if pc.result]

    def min_sum(self, free: Poly, i: int, d: int):
        return [(pc.cond, pc.point) for pc in pieces(min_sum_check(self.v, i, d), free, self.stats,
                                                     variables=[self.v.s]) if not pc.result]


class GlobalPieces:
    """Each function's pieces computed once over the whole simplex of gaps, then met with each state.

    Robot i's pieces are robot 0's with the gaps renamed (g_k -> g_{k+i}); a state's Look successors
    are the pieces whose condition meets its polyhedron (one incremental Z3 check each)."""

    def __init__(self, v: Vars, stats: dict):
        self.v, self.stats = v, stats
        n = v.n
        ctx = Poly(()) & simplex(v, v.g)
        self._look = {o: [(pc.cond, pc.result) for pc in pieces(lambda K: sd.decide(K, v.view(0, o)), ctx, stats)
                          if pc.result is not None] for o in (1, -1)}
        self._dead = [pc.cond for pc in pieces(deadlock_check(v), ctx, stats) if pc.result]
        self._ms = {}
        for i in range(n):
            for d in (1, -1):
                ahead, _ = v.ahead_behind(i, d)
                c2 = ctx & [gt(Lin.var(v.s), 0), gt(Lin.var(ahead), Lin.var(v.s))]
                self._ms[(i, d)] = [pc.cond for pc in pieces(min_sum_check(v, i, d), c2, stats,
                                                             variables=[v.s]) if not pc.result]
        self.n_pieces = {"look": sum(len(x) for x in self._look.values()), "deadlock": len(self._dead),
                         "min_sum": sum(len(x) for x in self._ms.values())}

    def _meet(self, poly: Poly, conds, rare: bool = False):
        """The conditions that meet ``poly``, each with a point; ``rare``: first ask once whether any does."""
        s = z3.Solver()
        s.add(*poly.z3())
        if rare and conds:
            self.stats["checks"] += 1
            if s.check(z3.Or(*[z3.And(*c.z3()) for c in conds])) == z3.unsat:
                return []
        out = []
        for c in conds:
            s.push()
            s.add(*c.z3())
            self.stats["checks"] += 1
            if s.check() == z3.sat:
                m = s.model()
                out.append((c, {k: frac(m.eval(zvar(k), model_completion=True)) for k in list(self.v.all()) + [self.v.s]}))
            s.pop()
        return out

    def looks(self, poly: Poly, i: int, o: int):
        v = self.v
        sigma = {v.g(k): v.g(k + i) for k in range(v.n)}
        table = [(Poly(tuple(_remap(c, sigma) for c in cond.cons)),
                  sd.SymMove(mv.direction, _remap(Con(Lin.of(mv.distance), "=="), sigma).lin, mv.routine, mv.anchor))
                 for cond, mv in self._look[o]]
        met = {id(c): True for c, _ in self._meet(poly, [c for c, _ in table])}
        return [(c, mv) for c, mv in table if id(c) in met]

    def deadlocks(self, poly: Poly):
        return self._meet(poly, self._dead, rare=True)

    def min_sum(self, free: Poly, i: int, d: int):
        return self._meet(free, self._ms[(i, d)], rare=True)


def search(n: int, region: Poly, max_states: int = 5_000, stop_at_first: bool = False,
           deadline: float | None = None, table=None, stop_on: tuple = (), stop_all: tuple = ()) -> SearchResult:
    """The reach set from ``region`` (a polyhedron over the start gaps a_k) and the violations in it.

    ``table``: "global" (``GlobalPieces``, or a ``GlobalPieces`` already built), or None for
    ``LocalPieces``.  ``stop_at_first`` / ``stop_on`` (property names) end the search, incomplete, at the
    first violation (of those properties); ``stop_all`` once each of its properties has a violation (so that
    one run yields a witness of each)."""
    v = Vars(n)
    stats = {"checks": 0, "runs": 0, "look_pieces": 0, "subsumed": 0}
    pc_src = GlobalPieces(v, stats) if table == "global" else table if table is not None else LocalPieces(v, stats)
    pc_src.stats = stats
    if isinstance(pc_src, GlobalPieces):
        stats["table_pieces"] = pc_src.n_pieces
    t0 = time.perf_counter()
    nodes = [Node((0,) * n, start_state(v, region), None, None)]
    by_mode: dict = {nodes[0].mode: [0]}  # mode -> indices of its stored states
    edges: list = []  # (from, to, step kind), subsumed successors pointing at the states covering them
    violations: list[Violation] = []
    work = [0]
    complete = True

    def add(mode, poly, parent, step):
        if not poly.feasible():
            return
        known = by_mode.setdefault(mode, [])
        if known and included(poly, [nodes[j].poly for j in known]):
            stats["subsumed"] += 1
            # the successors of these points are those of the stored states they meet
            for j in known:
                if (poly & nodes[j].poly).feasible():
                    edges.append((parent, j, step.kind))
            return
        known.append(len(nodes))
        edges.append((parent, len(nodes), step.kind))
        nodes.append(Node(mode, poly, parent, step))
        work.append(len(nodes) - 1)

    while work:
        if len(nodes) > max_states or (deadline is not None and time.perf_counter() > deadline):
            complete = False
            break
        found = {x.prop for x in violations}
        if (stop_at_first and violations) or found & set(stop_on) or (stop_all and found >= set(stop_all)):
            complete = False
            break
        k = work.pop(0)
        node = nodes[k]
        if all(d == 0 for d in node.mode):
            for cond, point in pc_src.deadlocks(node.poly):
                violations.append(Violation("terminates", k, None, node.poly & cond, point))
        for i, d in enumerate(node.mode):
            if d == 0:
                for o in (1, -1):
                    for cond, mv in pc_src.looks(node.poly, i, o):
                        stats["look_pieces"] += 1
                        mode = node.mode[:i] + (o * mv.direction,) + node.mode[i + 1:]
                        free_r = (node.poly & cond).subst(v.r(i), Lin.var(v.old)).eliminate(v.old)
                        poly = (free_r & [eq(Lin.var(v.r(i)), mv.distance)]).simplified()
                        add(mode, poly, k, Step("look", i, o, o * mv.direction, mv.routine))
                continue
            hit, free = advance_region(v, node, i)
            if hit.feasible():
                violations.append(Violation("collision_free", k, Step("advance", i, 0, d), hit,
                                            hit.model(list(v.all()) + [v.s])))
            if not free.feasible():
                continue
            for cond, point in pc_src.min_sum(free, i, d):
                violations.append(Violation("min_sum", k, Step("advance", i, 0, d), free & cond, point))
            idle = node.mode[:i] + (0,) + node.mode[i + 1:]
            add(node.mode, image(v, free, i, d, "advance"), k, Step("advance", i, 0, d))
            add(idle, image(v, free, i, d, "stop"), k, Step("stop", i, 0, d))
            add(idle, image(v, free, i, d, "arrive"), k, Step("arrive", i, 0, d))
    stats["states"] = len(nodes)
    stats["seconds"] = time.perf_counter() - t0
    return SearchResult(n, region, nodes, violations, complete and not work, stats, edges)
