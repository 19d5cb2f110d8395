"""The joint graph (``joint``): its store, and the graph explored and closed.

One store, ``kernel_structs.JointStore`` (``kernel_stores`` has its operations), for joint graphs of
hundreds of millions of states:

* a state is its 128-bit key (``kernel_hash.k_pack``), two words, decoded when it is expanded; the hash
  table holds only indices (int32, load at most one half) and compares keys in the key array;
* the states are expanded in the order they are stored (breadth first, by ``kernel.k_expand``, the
  expansion of one start's graph too), so the edges of a state are contiguous: an offset per state, and
  per edge its target (int32) and the isometry onto it (int8); no source, no parent, no self-loop sets
  (only counted);
* the reach bits (``kernel_structs.RB_PROP``: a property violated, bit by bit as the judge says; the goal
  offsets) start as each state's own: its edges' violations, a deadlock, its goal offset; once the graph
  is built, the keys and the hash table are freed, the edges reversed (the forward ones freed in turn) and
  the bits closed over them by a worklist (``k_close_reach``: the least fixpoint of reach(u) = own |
  g^-1 reach(g.u) over the edges).  Sweeps over the forward edges instead need no reversed edges, but at
  60 million states each sweep took minutes and a dozen were needed.

About 16 (key) + 8 (hash, load <= 1/2) + 8 (reach) + 8 (edge offset) + 5 per edge (about 5.2 edges
per state on 6 @ 36) = 66 bytes per state while the graph grows; about 8 + 8 + 5 per edge twice,
while the edges are reversed, then 8 + 8 + 5 per edge + 5 (the queue).  At δ = 0
(``joint.stops_anytime``) a state has more edges (9.6 on 6 @ 36): 50,000,000 states peaked at
5,945 MiB resident, about 125 bytes per state.  Arrays are allocated once at the bound and filled as the
graph grows (the operating system backs only the pages written), the edges at ``EDGES_PER_STATE``
per state of the bound (they grow by half only past it: a copy of the largest array, at the worst
moment; where the system refuses that much address space at once, from ``FIRST_EDGES``), except the
hash table, which doubles with a rehash.  ``spill`` (a directory): the forward
edges go to an unlinked file there while they are reversed, read once in order through the page
cache: file pages, which the kernel can drop, so what must stay in memory is the reversed edges and
three words per state (about 72 bytes per state at δ = 0), not both edge lists (about 120).  Six
robots on 36 ticks (bench/bench_636.py): 63,827,752 states, 612,729,817 edges, 7,478 MiB resident
at the peak, the cached file pages included.

A second store, the per-start store of the compiled loop (rows, key-and-index slots, parents, edges
with their source; 240 to 280 bytes per state), built the same states, edges and verdicts and was
removed (issue 27).  tests/test_joint.py checks the verdicts against the plain explorer on every start
of n <= 5 and against SPIN, and pins the graph's size.  The soundness argument is ``joint``'s.
"""

from __future__ import annotations

import numpy as _np

from scheduler_explorer.domain import judge as J
from scheduler_explorer.joint_graphs.joint_verdicts import JointResult, joint_inputs, reached_polygons, verdicts_of
from scheduler_explorer.loops import kernel_structs as KS
from scheduler_explorer.loops.jit import njit
from scheduler_explorer.loops.kernel_stores import k_add, k_rehash_keys
from scheduler_explorer.loops.loop_compiled import drive
from scheduler_explorer.loops.settings import ExploreSettings
from scheduler_explorer.loops.summaries import empty_arrays

EDGES_PER_STATE = 12  # room for edges per state of the bound, backed as written (6 @ 36: 5.2 at δ = 1, 9.6 at δ = 0)
FIRST_EDGES = EDGES_PER_STATE << 20  # the room when the system refuses all of it at once (then grown by half)


@njit
def k_offset_maps(side, m):
    """omap[tr, o]: the goal offset o of a stored state, mapped back by the isometry ``tr`` onto it
    (as ``k_close_reach`` undoes it)."""
    omap = _np.empty((2 * m, side), _np.int64)
    for tr in range(2 * m):
        sg = -1 if tr >= m else 1
        sh = tr - m if tr >= m else tr
        for o in range(side):
            omap[tr, o] = (sg * (o - sh)) % side
    return omap


@njit
def k_reverse(expanded, ns, eptr, edst, etr):
    """The edges reversed (``k_close_reach``'s worklist runs on them): per target state its sources and
    their isometries, as offsets ``rptr`` into ``rsrc`` / ``rtr``."""
    ne = eptr[expanded]
    rptr = _np.zeros(ns + 1, _np.int64)
    for k in range(ne):
        rptr[edst[k] + 1] += 1
    for v in range(ns):
        rptr[v + 1] += rptr[v]
    rsrc = _np.empty(ne, _np.int32)
    rtr = _np.empty(ne, _np.int8)
    fill = rptr[:ns].copy()
    for u in range(expanded):
        for k in range(eptr[u], eptr[u + 1]):
            d = edst[k]
            rsrc[fill[d]] = u
            rtr[fill[d]] = etr[k]
            fill[d] += 1
    return rptr, rsrc, rtr


@njit
def k_close_reach(expanded, ns, reach, rptr, rsrc, rtr, side, m):
    """Close the own bits over the edges: reach[u] |= g^-1 reach[v] for every edge u -> v (g: its
    isometry), the states from ``expanded`` on left open; a worklist (a state is
    queued again only when its bits grow, at most side + 1 + the number of flags times).  Returns the states dequeued."""
    for v in range(expanded, ns):
        reach[v] |= _np.int64(1) << KS.B_OPEN
    omap = k_offset_maps(side, m)
    flags = _np.int64(KS.REACH_FLAGS)
    queue = _np.empty(max(ns, 1), _np.int32)
    queued = _np.zeros(ns, _np.int8)
    head = 0
    size = 0
    for v in range(ns):
        if reach[v]:
            queue[size] = v
            queued[v] = 1
            size += 1
    popped = 0
    while size:
        v = queue[head]
        head = (head + 1) % ns
        size -= 1
        queued[v] = 0
        popped += 1
        bv = reach[v]
        for r in range(rptr[v], rptr[v + 1]):
            src = rsrc[r]
            tr = rtr[r]
            got = bv
            if tr:
                got = bv & flags
                for o in range(side):
                    if (bv >> o) & 1:
                        got |= _np.int64(1) << omap[tr, o]
            if reach[src] | got != reach[src]:
                reach[src] |= got
                if not queued[src]:
                    queue[(head + size) % ns] = src
                    queued[src] = 1
                    size += 1
    return popped


class CompactStore:
    """The arrays of a joint graph of at most ``bound`` states (``kernel_structs.JointStore``); ``drive`` runs
    the kernel on it, growing the hash table and the edges as it asks."""

    def __init__(self, n: int, bound: int, side: int = 1):
        room = bound + KS.successor_room(n) + 1
        self.n, self.side = n, side
        self.keys = _np.empty((room, 2), _np.int64)
        self.reach = _np.empty(room, _np.int64)
        self.eptr = _np.empty(room + 1, _np.int64)
        self.htab = _np.full(1 << 10, -1, _np.int32)
        try:
            self.edst = _np.empty(max(1024, EDGES_PER_STATE * bound), _np.int32)
            self.etr = _np.empty(len(self.edst), _np.int8)
        except MemoryError:  # more address space than the system grants at once: start small, grow by half
            self.edst = self.etr = None
            self.edst = _np.empty(FIRST_EDGES, _np.int32)
            self.etr = _np.empty(len(self.edst), _np.int8)
        self.ctr = KS.counters()
        self.need = KS.needs()
        self.acc = KS.accumulators()

    def arrays(self) -> KS.JointStore:
        return KS.JointStore(self.keys, self.htab, self.reach, self.eptr, self.edst, self.etr, self.ctr, self.need,
                             self.acc, self.side)

    def add_root(self, row, n, bits, bound) -> int:
        if 2 * (self.ctr[KS.C_NS] + 1) > len(self.htab):
            self._grow_hash()
        j, _ = k_add(self.keys, self.htab, _np.array(row, _np.int64), n, bits.CB, self.ctr, self.reach, bound)
        return int(j)

    def _grow_hash(self):
        size = 2 * len(self.htab)
        self.htab = None  # freed before its successor is made
        self.htab = _np.empty(size, _np.int32)
        k_rehash_keys(self.keys, int(self.ctr[KS.C_NS]), self.htab)

    def _grow_edges(self):
        size = len(self.edst) + len(self.edst) // 2  # by half, not double: the copy holds both
        for name, dt in (("edst", _np.int32), ("etr", _np.int8)):
            old = getattr(self, name)
            new = _np.empty(size, dt)
            new[:len(old)] = old
            setattr(self, name, None)
            setattr(self, name, new)

    def make_room(self, n):
        room = KS.successor_room(n)
        if 2 * (self.ctr[KS.C_NS] + room) > len(self.htab):
            self._grow_hash()
        if self.ctr[KS.C_NE] + room > len(self.edst):
            self._grow_edges()

    def truncate(self, ns, ne, n_goal):
        """Back to its first ``ns`` states and ``ne`` edges, all expanded (a root that outgrew its budget)."""
        c = self.ctr
        c[KS.C_NS], c[KS.C_NE], c[KS.C_NGOAL], c[KS.C_IDX], c[KS.C_COMPLETE] = ns, ne, n_goal, ns, 1
        k_rehash_keys(self.keys, ns, self.htab)

    def spill_edges(self, ne: int, directory: str) -> None:
        """The first ``ne`` forward edges moved to unlinked files in ``directory`` (mapped; the page cache
        holds what it has room for)."""
        import tempfile

        for name in ("edst", "etr"):
            old = getattr(self, name)
            with tempfile.TemporaryFile(dir=directory) as f:
                out = _np.memmap(f, dtype=old.dtype, mode="w+", shape=(max(ne, 1),))
            out[:ne] = old[:ne]
            setattr(self, name, None)
            old = None
            setattr(self, name, _np.asarray(out))

    def nbytes(self) -> int:
        """Bytes of the store as written so far (the untouched tails of the arrays are not backed)."""
        ns, ne = int(self.ctr[KS.C_NS]), int(self.ctr[KS.C_NE])
        return ns * (16 + 8 + 8) + self.htab.nbytes + ne * 5


def explore_joint_compact(ticks: int, starts, settings: ExploreSettings, oracle=None,
                          root_budget: int | None = None, stats: dict | None = None,
                          spill: str | None = None) -> JointResult:
    """The joint graph of ``starts`` (circle, ASYNC, the class cache; ``settings.max_states`` bounds the
    whole graph) and the verdicts of ``JOINT_PROPERTIES`` for each start (``joint``).

    The roots are explored one after the other, in the order given.  ``root_budget``: a root whose
    new states outgrow it is dropped again, its states and edges removed, and left unknown, so that one
    huge root does not use up the bound of the ones after it; the states it had made count against
    ``settings.max_states`` all the same, which so bounds the work.  ``stats``, if given, receives the
    store's bytes at its largest (``CompactStore.nbytes``), the states expanded, the states the worklist
    dequeued and ``roots``: per root explored, in order, (start, states of the graph after it, whether it
    ran to its end; a root dropped for its budget leaves the graph as it was).  ``spill``: a directory for
    the forward edges while they are reversed (see the module docstring)."""
    starts = [tuple(sorted(p)) for p in starts]
    if not starts:
        return JointResult(0, 0, True, {}, {})
    n, m, spec, oracle, bits, rows, tbl, goals_mask, rules = joint_inputs(ticks, starts, settings, oracle)
    side = m // n if m % n == 0 else 1  # no regular n-gon on the grid: then there are no goal states
    bound = settings.max_states
    store = CompactStore(n, bound, side)
    ctr = store.ctr
    grid = KS.grid_of(bits, n)
    sums = KS.summaries_of(*empty_arrays(), -1)
    chk = J.checks(None, m, True)  # target_invariance is not a joint property
    index: dict[tuple[int, ...], int] = {}
    dropped = n_dropped = 0
    peak_bytes = 0
    roots: list[tuple[tuple[int, ...], int, bool]] = []
    for p in starts:  # one root at a time, each to its end: so the bound cuts the last ones only
        row = rows[p][0]
        if row in index:
            continue
        before = (int(ctr[KS.C_NS]), int(ctr[KS.C_NE]), int(ctr[KS.C_NGOAL]))
        if before[0] + dropped >= bound:
            ctr[KS.C_COMPLETE] = 0
            break
        j = store.add_root(row, n, bits, bound)
        if j < before[0]:  # already a state of the graph: a root that is not new adds nothing
            index[row] = j
            continue
        index[row] = j
        left = bound - dropped  # states stored and states dropped again count alike
        cut = left if root_budget is None else min(left, before[0] + root_budget)
        drive(store, grid, rules, tbl, sums, KS.start_of(_np.zeros((0, 2)), chk, goals_mask, cut), oracle)
        peak_bytes = max(peak_bytes, store.nbytes())
        done = bool(ctr[KS.C_COMPLETE])
        if not done and root_budget is not None:
            dropped += int(ctr[KS.C_NS]) - before[0]
            store.truncate(*before)  # this root stays unknown; the next ones may fit
            del index[row]
            n_dropped += 1
        roots.append((p, int(ctr[KS.C_NS]), done))
        if not done and root_budget is None:
            break
    complete = bool(ctr[KS.C_COMPLETE]) and not n_dropped
    ns, ne = int(ctr[KS.C_NS]), int(ctr[KS.C_NE])
    expanded = ns if ctr[KS.C_COMPLETE] else int(ctr[KS.C_IDX])
    store.eptr[expanded] = ne
    store.keys = store.htab = None  # not needed any more: room for the reversed edges
    if spill is not None:
        store.spill_edges(ne, spill)
    rptr, rsrc, rtr = k_reverse(expanded, ns, store.eptr, store.edst, store.etr)
    store.eptr = store.edst = store.etr = None
    popped = k_close_reach(expanded, ns, store.reach, rptr, rsrc, rtr, side, m)
    rptr = rsrc = rtr = None
    if stats is not None:
        stats.update(bytes=peak_bytes, popped=int(popped), expanded=expanded, roots=roots)
    verdicts, polygons = {}, {}
    for p in starts:
        row, tr = rows[p]
        k = index.get(row)
        r = int(store.reach[k]) if k is not None else 1 << KS.B_OPEN  # a root the bound left out
        polys = reached_polygons(r, tr, n, m) if m % n == 0 else ()
        verdicts[p] = verdicts_of(r, p, polys, m, oracle.d_star(p), settings.delta)
        polygons[p] = polys
    return JointResult(ns, ne + int(ctr[KS.C_LOOPS]), complete, verdicts, polygons)
