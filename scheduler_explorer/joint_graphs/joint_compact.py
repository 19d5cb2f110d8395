"""The joint graph (``joint``) in a compact store: the same states, edges and verdicts in about a
quarter of the memory, for joint graphs of hundreds of millions of states.

``joint.explore_joint`` keeps the compiled loop's general store: rows of codes, a hash table whose
slots hold the 128-bit key and the index, parents, self-loop sets, edges with their source, and then
the reversed edges; 240 to 280 bytes per state in all.  A joint graph needs much less:

* a state is its 128-bit key (``kernel.k_pack``), two words, decoded when it is expanded; the hash
  table holds only indices (int32, load at most one half) and compares keys in the key array;
* the states are expanded in the order they are stored (breadth first, as ``k_explore``), so the
  edges of a state are contiguous: an offset per state, and per edge its target (int32) and the
  isometry onto it (int8); no source, no parent, no self-loop sets (only counted);
* the reach bits (``kernel.B_*`` and the goal offsets, as ``k_reach_back``'s) start as each state's
  own: a collision, a deadlock, a move that breaks min_sum, its goal offset; once the graph is
  built, the keys and the hash table are freed, the edges reversed (the forward ones freed in
  turn) and the bits closed over them by ``k_reach_back``'s worklist (the same least fixpoint).
  Sweeps over the forward edges instead need no reversed edges, but at 60 million states each
  sweep took minutes and a dozen were needed.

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
at the peak, the cached file pages included.  The expansion is ``k_explore``'s
with ``full`` (the same helpers of ``kernel``: canonical form, class lookups, the step rule's
tables, in the same order of successors; a Look or a Stop leaves the positions as they are, so
their canonical form is the state's, computed once: ``kernel.k_canon_tied``), so the states, their numbering and the edges are
``explore_joint``'s, which tests/test_joint_compact.py checks, with the verdicts against the plain
explorer on every start of n <= 5 and against SPIN.  The soundness argument is ``joint``'s.
"""

from __future__ import annotations

import numpy as _np

from model.costs import matching_cost
from scheduler_explorer.loops import kernel as K
from scheduler_explorer.joint_graphs.joint import JointResult, _verdicts, joint_inputs, reached_polygons
from scheduler_explorer.loops.loop_compiled import fill_classes
from scheduler_explorer.loops.settings import ExploreSettings

_njit = K._njit
C_LOOPS = 8  # ctr: states with a null Look (a self-loop, one transition each, as ``explore_joint`` counts them)
EDGES_PER_STATE = 12  # room for edges per state of the bound, backed as written (6 @ 36: 5.2 at δ = 1, 9.6 at δ = 0)
FIRST_EDGES = EDGES_PER_STATE << 20  # the room when the system refuses all of it at once (then grown by half)


@_njit
def k_unpack(hi, lo, n, CB, row):
    """The codes of a state from its key (``kernel.k_pack`` undone)."""
    mask = _np.uint64((1 << CB) - 1)
    h = _np.uint64(hi)
    lo_ = _np.uint64(lo)
    sh = _np.uint64(CB)
    back = _np.uint64(64 - CB)
    for q in range(n - 1, -1, -1):
        row[q] = _np.int64(lo_ & mask)
        lo_ = (lo_ >> sh) | (h << back)
        h = h >> sh


@_njit
def k_add(keys, htab, row, n, CB, ctr, reach, max_states):
    """Index of state ``row`` (added if new); -1 if new and the bound is reached.  Second value: added."""
    size = htab.shape[0]
    hi, lo = K.k_pack(row, n, CB)
    slot = K.k_slot(hi, lo, size)
    while True:
        v = htab[slot]
        if v < 0:
            break
        if keys[v, 1] == lo and keys[v, 0] == hi:
            return _np.int64(v), False
        slot = (slot + 1) & (size - 1)
    ns = ctr[K.C_NS]
    if ns >= max_states:
        return _np.int64(-1), False
    keys[ns, 0] = hi
    keys[ns, 1] = lo
    reach[ns] = 0
    htab[slot] = ns
    ctr[K.C_NS] = ns + 1
    return ns, True


# kernel.py's k_explore keeps its store-and-record steps inline (a helper cost it 30%); here one helper
# measured no slower than the three inline copies: the 6 @ 24 joint graph (1,116,297 states) in 9.6 s both.
@_njit
def k_edge(keys, htab, row, n, CB, ctr, reach, max_states, edst, etr, tr, first_edge, idx):
    """``k_add`` of a successor of state ``idx`` and its edge (isometry ``tr``): (index, added).  Index -1:
    the bound is reached: the expansion of ``idx`` is undone (its edges from ``first_edge`` on) and the
    search ends at ``idx``, incomplete."""
    j, added = k_add(keys, htab, row, n, CB, ctr, reach, max_states)
    if j < 0:
        ctr[K.C_NE] = first_edge
        ctr[K.C_COMPLETE] = 0
        ctr[K.C_IDX] = idx
        return j, added
    ne = ctr[K.C_NE]
    edst[ne] = j
    etr[ne] = tr
    ctr[K.C_NE] = ne + 1
    return j, added


@_njit
def k_rehash_keys(keys, ns, htab):
    htab[:] = -1
    size = htab.shape[0]
    for j in range(ns):
        slot = K.k_slot(keys[j, 0], keys[j, 1], size)
        while htab[slot] >= 0:
            slot = (slot + 1) & (size - 1)
        htab[slot] = j


@_njit
def k_explore_compact(n, m, F, rule_move, rule_to, rule_wrap, rule_stop, rule_look, goals_mask, side, max_states,
                      ckeys, cvals, copt_cnt, copt_t, copt_d, cdstar, keys, htab, reach, eptr, edst, etr, ctr, need):
    """``kernel.k_explore`` with ``full``, on the compact store; the same statuses (``K_DONE``,
    ``K_NEED_CLASS``, ``K_NEED_SPACE``) and the same resumption at ``ctr[C_IDX]``."""
    SX, ST, TM, CB = F[0], F[1], F[3], F[4]
    pos = _np.empty(n, _np.int64)  # the state's positions and their canonical form, kept while it is expanded
    gr = _np.empty(4 * n, _np.int64)
    canon = _np.empty(n, _np.int64)
    posl = _np.empty(n, _np.int64)  # the same for the configurations after a move
    grl = _np.empty(4 * n, _np.int64)
    canonl = _np.empty(n, _np.int64)
    codes = _np.empty(n, _np.int64)
    row = _np.empty(n, _np.int64)
    img = _np.empty(n, _np.int64)
    best = _np.empty(n, _np.int64)
    ment = _np.empty(n, _np.int64)
    wcnt = _np.zeros(n, _np.int64)
    wt = _np.empty((n, 2), _np.int64)
    wd = _np.empty((n, 2), _np.int64)
    cap = min(keys.shape[0], htab.shape[0] // 2)
    ecap = edst.shape[0]
    b_coll = _np.int64(1) << K.B_COLL
    idx = ctr[K.C_IDX]
    while idx < ctr[K.C_NS]:
        eptr[idx] = ctr[K.C_NE]
        if reach[idx] & b_coll:
            idx += 1
            continue
        k_unpack(keys[idx, 0], keys[idx, 1], n, CB, codes)
        mask = 0
        n_idle = 0
        for q in range(n):
            mask |= 1 << (codes[q] >> SX)
            if (codes[q] >> ST) & TM == 0:
                n_idle += 1
        if n_idle == n and K.k_is_goal(codes, n, F, goals_mask):
            reach[idx] |= _np.int64(1) << ((codes[0] >> SX) % side)
            ctr[K.C_NGOAL] += 1
            idx += 1
            continue
        ctr[K.C_NEED] = 0
        for q in range(n):
            pos[q] = codes[q] >> SX
        cm, sg, sh, an = K.k_canon_pos(pos, n, m, True, gr, canon)
        e = K.k_class_lookup(ckeys, cvals, cm)
        if e < 0:
            K.k_need(need, ctr, cm)
        ok = K.k_lookups(codes, n, m, True, F, rule_to, ckeys, cvals, posl, grl, canonl, ment, need, ctr)
        if e < 0 or not ok:
            look = idx + 1  # ask for the classes of the states queued next too, in one go
            while look < ctr[K.C_NS] and ctr[K.C_NEED] < need.shape[0] // 2 and look < idx + 4096:
                if not reach[look] & b_coll:
                    k_unpack(keys[look, 0], keys[look, 1], n, CB, row)
                    amask = 0
                    for q in range(n):
                        amask |= 1 << (row[q] >> SX)
                    if not K.k_is_goal(row, n, F, goals_mask):
                        cm2 = K.k_canon(amask, n, m, True, pos, gr, canon)[0]
                        if K.k_class_lookup(ckeys, cvals, cm2) < 0:
                            K.k_need(need, ctr, cm2)
                        K.k_lookups(row, n, m, True, F, rule_to, ckeys, cvals, pos, gr, canon, img, need, ctr)
                look += 1
            ctr[K.C_IDX] = idx
            return K.K_NEED_CLASS
        if ctr[K.C_NS] + 3 * n + 1 > cap or ctr[K.C_NE] + 3 * n + 1 > ecap:
            ctr[K.C_IDX] = idx
            return K.K_NEED_SPACE
        dpos = 0
        if n_idle:
            K.k_world_options(e, sg, sh, an, n, m, True, copt_cnt, copt_t, copt_d, wcnt, wt, wd)
        if n_idle == n:
            moving = False
            for j in range(n):
                for o in range(wcnt[j]):
                    if wt[j, o] >= 0:
                        moving = True
            if not moving:
                ctr[K.C_DEAD] += 1
                reach[idx] |= _np.int64(1) << K.B_DEAD
                idx += 1
                continue
        else:
            dpos = cdstar[e]
        null_look = False
        for i in range(n):
            c = codes[i]
            if (c >> ST) & TM == 0:  # idle: Look
                for o in range(wcnt[i]):
                    t = wt[i, o]
                    if t < 0:
                        null_look = True
                        continue
                    for q in range(n):
                        row[q] = codes[q]
                    row[i] = c + rule_look[t, (wd[i, o] + 1) >> 1]
                    tr = K.k_canon_tied(row, n, m, F, pos, gr, sg, sh, an, img, best)  # the positions are the state's
                    j, added = k_edge(keys, htab, row, n, CB, ctr, reach, max_states, edst, etr, tr, eptr[idx], idx)
                    if j < 0:
                        return K.K_DONE
                continue
            y = rule_to[c]
            for q in range(n):
                row[q] = codes[q]
            row[i] = rule_move[c]
            hit = (mask >> y) & 1
            if hit or rule_wrap[c]:
                K.k_sort_row(row, n)
            tr = K.k_canon_full(row, n, m, F, posl, grl, canonl, img, best)
            j, added = k_edge(keys, htab, row, n, CB, ctr, reach, max_states, edst, etr, tr, eptr[idx], idx)
            if j < 0:
                return K.K_DONE
            if hit:
                if added:
                    reach[j] |= b_coll
                    ctr[K.C_COLL] += 1
            elif dpos - cdstar[ment[i]] != 1:
                reach[idx] |= _np.int64(1) << K.B_MIN
            if rule_stop[c] >= 0:
                for q in range(n):
                    row[q] = codes[q]
                row[i] = rule_stop[c]
                tr = K.k_canon_tied(row, n, m, F, pos, gr, sg, sh, an, img, best)
                j, added = k_edge(keys, htab, row, n, CB, ctr, reach, max_states, edst, etr, tr, eptr[idx], idx)
                if j < 0:
                    return K.K_DONE
        if null_look:
            ctr[C_LOOPS] += 1
        idx += 1
    ctr[K.C_IDX] = idx
    return K.K_DONE


@_njit
def k_offset_maps(side, m):
    """omap[tr, o]: the goal offset o of a stored state, mapped back by the isometry ``tr`` onto it
    (as ``k_reach_back`` undoes it)."""
    omap = _np.empty((2 * m, side), _np.int64)
    for tr in range(2 * m):
        sg = -1 if tr >= m else 1
        sh = tr - m if tr >= m else tr
        for o in range(side):
            omap[tr, o] = (sg * (o - sh)) % side
    return omap


@_njit
def k_reverse(expanded, ns, eptr, edst, etr):
    """The edges reversed (``k_reach_back``'s worklist runs on them): per target state its sources and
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


@_njit
def k_close_reach(expanded, ns, reach, rptr, rsrc, rtr, side, m):
    """Close the own bits over the edges: reach[u] |= g^-1 reach[v] for every edge u -> v (g: its
    isometry), the states from ``expanded`` on left open; ``k_reach_back``'s worklist (a state is
    queued again only when its bits grow, at most side + 5 times).  Returns the states dequeued."""
    for v in range(expanded, ns):
        reach[v] |= _np.int64(1) << K.B_OPEN
    omap = k_offset_maps(side, m)
    flags = (_np.int64(1) << K.B_COLL) | (_np.int64(1) << K.B_MIN) | (_np.int64(1) << K.B_DEAD) | (_np.int64(1) << K.B_OPEN)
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
    """The arrays of a compact joint graph of at most ``bound`` states; ``run`` fills in classes and
    grows the hash table and the edges as the kernel asks, and goes on where it stopped."""

    def __init__(self, n: int, bound: int):
        room = bound + 3 * n + 2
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
        self.ctr = _np.zeros(9, _np.int64)
        self.ctr[K.C_COMPLETE] = 1
        self.need = _np.zeros(K.NEED_MAX, _np.int64)

    def add_root(self, row, n, bits, bound) -> int:
        if 2 * (self.ctr[K.C_NS] + 1) > len(self.htab):
            self._grow_hash()
        j, _ = k_add(self.keys, self.htab, _np.array(row, _np.int64), n, bits.CB, self.ctr, self.reach, bound)
        return int(j)

    def _grow_hash(self):
        size = 2 * len(self.htab)
        self.htab = None  # freed before its successor is made
        self.htab = _np.empty(size, _np.int32)
        k_rehash_keys(self.keys, int(self.ctr[K.C_NS]), self.htab)

    def _grow_edges(self):
        size = len(self.edst) + len(self.edst) // 2  # by half, not double: the copy holds both
        for name, dt in (("edst", _np.int32), ("etr", _np.int8)):
            old = getattr(self, name)
            new = _np.empty(size, dt)
            new[:len(old)] = old
            setattr(self, name, None)
            setattr(self, name, new)

    def truncate(self, ns, ne, n_goal):
        """Back to its first ``ns`` states and ``ne`` edges, all expanded (a root that outgrew its budget)."""
        c = self.ctr
        c[K.C_NS], c[K.C_NE], c[K.C_NGOAL], c[K.C_IDX], c[K.C_COMPLETE] = ns, ne, n_goal, ns, 1
        k_rehash_keys(self.keys, ns, self.htab)

    def run(self, n, m, bits, rules, goals_mask, side, bound, oracle, tbl):
        n = int(n)
        while True:
            status = k_explore_compact(n, m, bits.F, *rules, goals_mask, side, bound, tbl.ckeys, tbl.cvals,
                                       tbl.copt_cnt, tbl.copt_t, tbl.copt_d, tbl.cdstar, self.keys, self.htab,
                                       self.reach, self.eptr, self.edst, self.etr, self.ctr, self.need)
            if status == K.K_DONE:
                return
            if status == K.K_NEED_CLASS:
                fill_classes(oracle, tbl, self.need[:self.ctr[K.C_NEED]])
                continue
            if 2 * (self.ctr[K.C_NS] + 3 * n + 1) > len(self.htab):
                self._grow_hash()
            if self.ctr[K.C_NE] + 3 * n + 1 > len(self.edst):
                self._grow_edges()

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
        ns, ne = int(self.ctr[K.C_NS]), int(self.ctr[K.C_NE])
        return ns * (16 + 8 + 8) + self.htab.nbytes + ne * 5


def explore_joint_compact(ticks: int, starts, settings: ExploreSettings, oracle=None,
                          root_budget: int | None = None, stats: dict | None = None,
                          spill: str | None = None) -> JointResult:
    """``joint.explore_joint`` on the compact store: the same arguments and result (states,
    transitions, verdicts and polygons alike).  ``stats``, if given, receives the store's bytes at
    its largest (``CompactStore.nbytes``), the states expanded, the states the worklist dequeued and
    ``roots``: per root explored, in order, (start, states of the graph after it, whether it ran to its end;
    a root dropped for its budget leaves the graph as it was).
    ``spill``: a directory for the forward edges while they are reversed (see the module docstring)."""
    starts = [tuple(sorted(p)) for p in starts]
    if not starts:
        return JointResult(0, 0, True, {}, {})
    n, m, spec, oracle, bits, rows, tbl, goals_mask, rules = joint_inputs(ticks, starts, settings, oracle)
    side = m // n if m % n == 0 else 1  # no regular n-gon on the grid: then there are no goal states
    bound = settings.max_states
    store = CompactStore(n, bound)
    ctr = store.ctr
    index: dict[tuple[int, ...], int] = {}
    dropped = n_dropped = 0
    peak_bytes = 0
    roots: list[tuple[tuple[int, ...], int, bool]] = []
    for p in starts:  # one root at a time, each to its end, as explore_joint
        row = rows[p][0]
        if row in index:
            continue
        before = (int(ctr[K.C_NS]), int(ctr[K.C_NE]), int(ctr[K.C_NGOAL]))
        if before[0] + dropped >= bound:
            ctr[K.C_COMPLETE] = 0
            break
        j = store.add_root(row, n, bits, bound)
        if j < before[0]:  # already a state of the graph: a root that is not new adds nothing
            index[row] = j
            continue
        index[row] = j
        left = bound - dropped
        cut = left if root_budget is None else min(left, before[0] + root_budget)
        store.run(n, m, bits, rules, goals_mask, side, cut, oracle, tbl)
        peak_bytes = max(peak_bytes, store.nbytes())
        done = bool(ctr[K.C_COMPLETE])
        if not done and root_budget is not None:
            dropped += int(ctr[K.C_NS]) - before[0]
            store.truncate(*before)
            del index[row]
            n_dropped += 1
        roots.append((p, int(ctr[K.C_NS]), done))
        if not done and root_budget is None:
            break
    complete = bool(ctr[K.C_COMPLETE]) and not n_dropped
    ns, ne = int(ctr[K.C_NS]), int(ctr[K.C_NE])
    expanded = ns if ctr[K.C_COMPLETE] else int(ctr[K.C_IDX])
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
        r = int(store.reach[k]) if k is not None else 1 << K.B_OPEN
        polys = reached_polygons(r, tr, n, m) if m % n == 0 else ()
        d = oracle.d_star(p)
        verdicts[p] = _verdicts(r, any(matching_cost(p, q, m) != d for q in polys), settings.delta)
        polygons[p] = polys
    return JointResult(ns, ne + int(ctr[C_LOOPS]), complete, verdicts, polygons)
