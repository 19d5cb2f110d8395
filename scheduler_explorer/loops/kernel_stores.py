"""The compiled kernel's two state stores behind one set of operations (``st_*``), for ``kernel.k_explore``.

``RunStore``, one start's graph (``loop_compiled``): rows of codes, a hash table whose slots hold the
128-bit key and the index (a probe reads one place), parents, collision marks, null Looks, edges
(source, target, actor), goal states, and per property its count and first violation.  States are
representatives under the start's symmetries (``kernel_canon.k_canon_state``).

``JointStore``, a joint graph (``joint_graphs.joint_compact``): a state is its key alone, the hash table
holds indices, the edges of a state are contiguous (an offset per state; per edge its target and the
isometry onto it), and per state the reach bits (``kernel_structs.RB_PROP``...) start as its own
violations.  States are representatives under every isometry (``k_canon_full``).

Each operation is one function of two implementations (``jit.by_type``), chosen by the store's type at
compile time.  There are four, each called at most once a state: ``st_read`` (a state's codes, or that it
is not expanded), ``st_goal`` and ``st_state`` (a goal; a deadlock's violation), ``st_put`` (a state's
successors, made and judged by the kernel: stored, with their edges and what they violate).

A hash probe is written out in each ``*_put`` rather than called: a call per edge costs the reference
counts of the arrays it takes (``kernel``'s docstring); measured on the start of 6 @ 24 with 1,210,162
states, 7.3 s with the call against 4.0 to 4.7 s written out (4.5 s for the kernel before, which wrote
its three store-and-record steps out).  This settles the two comments that disagreed (a helper cost the
kernel 30%, the joint graph's nothing): it depends on what the helper is given and whether LLVM inlines it.
"""

from __future__ import annotations

import numpy as _np

from scheduler_explorer.domain.async_rule import MOVE, SELF
from scheduler_explorer.domain.judge import EV_ACTOR, EV_HIT, EV_KIND, EV_SIZE, N_PROPS, deadlock_event
from scheduler_explorer.loops.jit import by_type, njit
from scheduler_explorer.loops.kernel_canon import k_canon_full, k_canon_state, k_canon_tied
from scheduler_explorer.loops.kernel_hash import k_pack, k_slot, k_unpack
from scheduler_explorer.loops.kernel_structs import (
    B_CRASH, C_COLL, C_COMPLETE, C_LOOPS, C_NE, C_NGOAL, C_NS, K_DONE, K_GO, K_NEED_SPACE, RB_PROP, T_COLL,
    V_DST, V_EVENT, V_SRC, RunStore, successor_room,
)

k_deadlock_event = njit(deadlock_event)

# --- one start's graph ---------------------------------------------------------------------------


@njit
def k_rehash(S, ns, n, CB, htab):
    size = htab.shape[0]
    for j in range(ns):
        hi, lo = k_pack(S[j], n, CB)
        slot = k_slot(hi, lo, size)
        while htab[slot, 2] >= 0:
            slot = (slot + 1) & (size - 1)
        htab[slot, 0] = hi
        htab[slot, 1] = lo
        htab[slot, 2] = j


def run_read(store, g, idx, codes):
    """The codes of state ``idx``; True if it is not to be expanded (a collision state)."""
    if store.term[idx]:
        return True
    S = store.S
    for q in range(g.n):
        codes[q] = S[idx, q]
    return False


def run_goal(store, g, idx, codes):
    ctr, goals = store.ctr, store.goals
    if ctr[C_NGOAL] + 1 > goals.shape[0]:
        return K_NEED_SPACE
    goals[ctr[C_NGOAL]] = idx
    ctr[C_NGOAL] += 1
    return K_GO


@njit
def run_record(vcount, vfirst, src, dst, bits, ev, k):
    """Each property of ``bits`` violated once more, by the edge src -> dst of event ``ev[k]``."""
    for p in range(N_PROPS):
        if (bits >> p) & 1:
            vcount[p] += 1
            if vfirst[p, V_SRC] < 0:
                vfirst[p, V_SRC] = src
                vfirst[p, V_DST] = dst
                for f in range(EV_SIZE):
                    vfirst[p, V_EVENT + f] = ev[k, f]


def run_state(store, idx, bits):
    """State ``idx`` violates ``bits`` (a deadlock): recorded with the deadlock's event."""
    ev = _np.empty((1, EV_SIZE), _np.int64)
    dead = k_deadlock_event()
    for f in range(EV_SIZE):
        ev[0, f] = dead[f]
    run_record(store.vcount, store.vfirst, idx, -1, bits, ev, 0)


def run_put(store, g, group, max_states, idx, count, succ, ev, bits, row, img, best, pos, gr, posl, grl, canonl,
            sg, sh, an):
    """The ``count`` successors of state ``idx`` (rows ``succ``, events ``ev``, the judge's ``bits``) stored:
    each a representative under the start's symmetries ``group``, its edge, its collision mark, what it
    violates; null Looks as they come.  ``K_NEED_SPACE`` (nothing stored) if the arrays may not hold them,
    ``K_DONE`` if the state bound is hit (the edges made so far stay, as the Python loops keep them)."""
    S, htab, parent, term, loops, E, ctr, vcount, vfirst = (store.S, store.htab, store.parent, store.term,
                                                           store.loops, store.E, store.ctr, store.vcount, store.vfirst)
    n, CB = g.n, g.CB
    room = successor_room(n)
    if ctr[C_NS] + room > S.shape[0] or ctr[C_NE] + room > E.shape[0]:
        return K_NEED_SPACE
    for k in range(count):
        actor = ev[k, EV_ACTOR]
        if ev[k, EV_KIND] == SELF:
            loops[idx] |= 1 << actor
            continue
        for q in range(n):
            row[q] = succ[k, q]
        if group.shape[0]:
            k_canon_state(row, g, group, img, best)
        # k_find_or_add, written out: a call per edge costs the reference counts of its arrays
        size = htab.shape[0]
        hi, lo = k_pack(row, n, CB)
        slot = k_slot(hi, lo, size)
        j = -1
        while True:
            v = htab[slot, 2]
            if v < 0:
                break
            if htab[slot, 1] == lo and htab[slot, 0] == hi:
                j = v
                break
            slot = (slot + 1) & (size - 1)
        added = j < 0
        if added:
            j = ctr[C_NS]
            if j >= max_states:
                ctr[C_COMPLETE] = 0
                return K_DONE
            for q in range(n):
                S[j, q] = row[q]
            htab[slot, 0] = hi
            htab[slot, 1] = lo
            htab[slot, 2] = j
            parent[j] = idx
            ctr[C_NS] = j + 1
        ne = ctr[C_NE]
        E[ne, 0] = idx
        E[ne, 1] = j
        E[ne, 2] = actor
        ctr[C_NE] = ne + 1
        if ev[k, EV_HIT] >= 0 and added:  # a collision state, not expanded
            term[j] = T_COLL
            ctr[C_COLL] += 1
        if bits[k]:
            run_record(vcount, vfirst, idx, j, bits[k], ev, k)
    return K_GO


# --- a joint graph ---------------------------------------------------------------------------------


@njit
def k_add(keys, htab, row, n, CB, ctr, reach, max_states):
    """Index of state ``row`` (added if new); -1 if new and the bound is reached.  Second value: added."""
    size = htab.shape[0]
    hi, lo = k_pack(row, n, CB)
    slot = k_slot(hi, lo, size)
    while True:
        v = htab[slot]
        if v < 0:
            break
        if keys[v, 1] == lo and keys[v, 0] == hi:
            return _np.int64(v), False
        slot = (slot + 1) & (size - 1)
    ns = ctr[C_NS]
    if ns >= max_states:
        return _np.int64(-1), False
    keys[ns, 0] = hi
    keys[ns, 1] = lo
    reach[ns] = 0
    htab[slot] = ns
    ctr[C_NS] = ns + 1
    return ns, True


@njit
def k_rehash_keys(keys, ns, htab):
    htab[:] = -1
    size = htab.shape[0]
    for j in range(ns):
        slot = k_slot(keys[j, 0], keys[j, 1], size)
        while htab[slot] >= 0:
            slot = (slot + 1) & (size - 1)
        htab[slot] = j


def joint_read(store, g, idx, codes):
    store.eptr[idx] = store.ctr[C_NE]  # every state has its edge offset, expanded or not
    if (store.reach[idx] >> B_CRASH) & 1:
        return True
    k_unpack(store.keys[idx, 0], store.keys[idx, 1], g.n, g.CB, codes)
    return False


def joint_goal(store, g, idx, codes):
    store.reach[idx] |= _np.int64(1) << ((codes[0] >> g.SX) % store.side)
    store.ctr[C_NGOAL] += 1
    return K_GO


def joint_state(store, idx, bits):
    store.reach[idx] |= _np.int64(bits) << RB_PROP


def joint_put(store, g, group, max_states, idx, count, succ, ev, bits, row, img, best, pos, gr, posl, grl, canonl,
              sg, sh, an):
    """The ``count`` successors of state ``idx`` stored: each a representative under every isometry (a Look
    or a Stop leaves the positions as they are: their canonical form is the state's, ``pos``, ``gr`` and
    (sg, sh, an), computed once), its edge with the isometry onto it, its collision mark, the bits the judge
    gave it in the state's reach.  ``K_NEED_SPACE`` (nothing stored) if the arrays may not hold them,
    ``K_DONE`` if the state bound is hit: the expansion of ``idx`` is undone."""
    keys, htab, reach, edst, etr, ctr = store.keys, store.htab, store.reach, store.edst, store.etr, store.ctr
    n, CB = g.n, g.CB
    room = successor_room(n)
    if ctr[C_NS] + room > min(keys.shape[0], htab.shape[0] // 2) or ctr[C_NE] + room > edst.shape[0]:
        return K_NEED_SPACE
    null = False
    for k in range(count):
        kind = ev[k, EV_KIND]
        if kind == SELF:
            null = True
            continue
        for q in range(n):
            row[q] = succ[k, q]
        if kind == MOVE:
            tr = k_canon_full(row, g, posl, grl, canonl, img, best)
        else:
            tr = k_canon_tied(row, g, pos, gr, sg, sh, an, img, best)
        # k_add, written out (as run_put's probe)
        size = htab.shape[0]
        hi, lo = k_pack(row, n, CB)
        slot = k_slot(hi, lo, size)
        j = -1
        while True:
            v = htab[slot]
            if v < 0:
                break
            if keys[v, 1] == lo and keys[v, 0] == hi:
                j = v
                break
            slot = (slot + 1) & (size - 1)
        added = j < 0
        if added:
            j = ctr[C_NS]
            if j >= max_states:
                ctr[C_NE] = store.eptr[idx]  # the expansion of idx undone: it stays unexpanded
                ctr[C_COMPLETE] = 0
                return K_DONE
            keys[j, 0] = hi
            keys[j, 1] = lo
            reach[j] = 0
            htab[slot] = j
            ctr[C_NS] = j + 1
        ne = ctr[C_NE]
        edst[ne] = j
        etr[ne] = tr
        ctr[C_NE] = ne + 1
        if ev[k, EV_HIT] >= 0 and added:
            reach[j] |= _np.int64(1) << B_CRASH
            ctr[C_COLL] += 1
        reach[idx] |= bits[k] << RB_PROP
    if null:
        ctr[C_LOOPS] += 1  # a self-loop, one transition a state
    return K_GO


st_read = by_type(RunStore, run_read, joint_read)
st_goal = by_type(RunStore, run_goal, joint_goal)
st_state = by_type(RunStore, run_state, joint_state)
st_put = by_type(RunStore, run_put, joint_put)
