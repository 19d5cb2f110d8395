"""The compiled ASYNC kernel: the compact loop in machine code (numba).

States are rows of robot codes (``kernel_codes.BitCodes``), the visited set an
open-addressing table, and decisions come from the decision table of
configuration classes (canonical bit set -> every robot's decisions and D*,
``loop_compiled.ClassArrays``), mapped back to the configuration by the same
canonical form and transform as ``CachedOracle``.  A robot's Move and Stop are
read from the tables that ``async_rule.robot_tables`` derives from the step
rule.  Neither the algorithm nor D* is computed here: whatever filled the
decision table, the kernel runs it.  When the loop needs a class it has not
got, it stops before touching the state, lists the missing classes (scanning
ahead through the queue), and Python fills them in and resumes.  The same
happens when the arrays are full.  Without numba the same functions run as
plain Python (slowly), and ``settings.choose_loop`` picks the compact Python
loop instead.
"""

from __future__ import annotations

import numpy as _np

try:  # pragma: no cover - depends on the installation
    import numba as _nb
except ImportError:  # pragma: no cover
    _nb = None


def _identity(f):
    return f


_njit = _nb.njit(cache=True, nogil=True) if _nb is not None else _identity

K_DONE, K_NEED_CLASS, K_NEED_SPACE, K_PAUSE = 0, 1, 2, 3
# K_PAUSE: back to Python after this many states however far the run has to go, because Python hears
# Ctrl-C only between calls: at about 460,000 states/s that is a few times a second.
PAUSE_STATES = 1 << 16
# counters
C_NS, C_NE, C_IDX, C_NGOAL, C_DEAD, C_COLL, C_COMPLETE, C_NEED = range(8)
P_COLL, P_MIN, P_TI, P_TERM = 0, 1, 2, 3
# acc: targets committed here, and what the summarised starts reached add ("summaries of explored starts")
A_TLOCAL, A_TLEAF, A_PLEAF, A_FLEAF, A_LEAVES = range(5)
NEED_MAX = 512
T_COLL, T_DEAD = 1, 2  # term: a collision state; a deadlock (marked in full mode only)
E_MIN = 1 << 30  # in an edge's actor field: the move breaks min_sum

@_njit
def k_mask_positions(mask, n, pos):
    k = 0
    x = 0
    while mask:
        if mask & 1:
            pos[k] = x
            k += 1
        mask >>= 1
        x += 1
    return k

@_njit
def k_canon(mask, n, m, circle, pos, gr, canon):
    """``k_canon_pos`` of the configuration with bit set ``mask``."""
    k_mask_positions(mask, n, pos)
    return k_canon_pos(pos, n, m, circle, gr, canon)

@_njit
def k_canon_pos(pos, n, m, circle, gr, canon):
    """Canonical bit set of the configuration ``mask``, the transform onto it (as oracle._canon)
    and the anchor: canonical robot k is robot (anchor + sign * k) mod n of the configuration.

    Circle: the first smallest of the 2n candidate gap sequences (robot i
    clockwise, then counter-clockwise, for i = 0..n-1), read from ``gr`` =
    gaps twice then reversed gaps twice, exactly as ``ring_canonical``.
    """
    if circle:
        n2 = 2 * n
        for i in range(n):
            g = pos[i + 1] - pos[i] if i < n - 1 else pos[0] - pos[n - 1] + m
            gr[i] = g
            gr[i + n] = g
            gr[n2 + n - 1 - i] = g  # reversed gaps: rg[k] = gaps[n-1-k]
            gr[n2 + n2 - 1 - i] = g
        best = 0  # offset of the best candidate in gr
        best_k = 0
        for k in range(1, n2):
            i = k >> 1
            if k & 1:
                off = n2 + (n - i if i else 0)
            else:
                off = i
            for j in range(n):
                a = gr[off + j]
                b = gr[best + j]
                if a != b:
                    if a < b:
                        best = off
                        best_k = k
                    break
        sign = 1 if best_k % 2 == 0 else -1
        anchor = best_k >> 1
        shift = (-sign * pos[anchor]) % m
        c = 0
        cmask = 1
        canon[0] = 0
        for j in range(n - 1):
            c += gr[best + j]
            canon[j + 1] = c
            cmask |= 1 << c
        return cmask, sign, shift, anchor
    less = False
    for j in range(n):
        a = m - pos[n - 1 - j]
        if a != pos[j]:
            less = a < pos[j]
            break
    cmask = 0
    if less:
        for j in range(n):
            canon[j] = m - pos[n - 1 - j]
            cmask |= 1 << canon[j]
        return cmask, -1, m, n - 1
    for j in range(n):
        canon[j] = pos[j]
        cmask |= 1 << canon[j]
    return cmask, 1, 0, 0

@_njit
def k_mix(h):
    # murmur3's finaliser: every input bit reaches the low bits used as the slot
    h ^= h >> _np.uint64(33)
    h *= _np.uint64(0xFF51AFD7ED558CCD)
    h ^= h >> _np.uint64(33)
    h *= _np.uint64(0xC4CEB9FE1A85EC53)
    h ^= h >> _np.uint64(33)
    return h

@_njit
def k_class_lookup(ckeys, cvals, cmask):
    size = ckeys.shape[0]
    h = _np.int64(k_mix(_np.uint64(cmask)) & _np.uint64(size - 1))
    while True:
        k = ckeys[h]
        if k == cmask:
            return cvals[h]
        if k == 0:
            return -1
        h = (h + 1) & (size - 1)

@_njit
def k_class_insert(ckeys, cvals, cmask, e):
    size = ckeys.shape[0]
    h = _np.int64(k_mix(_np.uint64(cmask)) & _np.uint64(size - 1))
    while ckeys[h] != 0 and ckeys[h] != cmask:
        h = (h + 1) & (size - 1)
    ckeys[h] = cmask
    cvals[h] = e

@_njit
def k_world_options(e, sign, shift, anchor, n, m, circle, copt_cnt, copt_t, copt_d, wcnt, wt, wd):
    """The class entry's decisions mapped back onto the robots of the configuration, as CachedOracle.choices."""
    if circle:
        isg, ish = sign, (-sign * shift) % m
    else:
        isg, ish = sign, shift
    for k in range(n):
        j = (anchor + sign * k) % n
        c = copt_cnt[e, k]
        wcnt[j] = c
        for o in range(c):
            t = copt_t[e, k, o]
            if t < 0:
                wt[j, o] = -1
                wd[j, o] = 0
            else:
                v = isg * t + ish
                wt[j, o] = v % m if circle else v
                wd[j, o] = isg * copt_d[e, k, o]

@_njit
def k_hash_row(row, n):
    h = _np.uint64(14695981039346656037)
    for j in range(n):
        h = (h ^ _np.uint64(row[j])) * _np.uint64(1099511628211)
    return k_mix(h)

@_njit
def k_pack(row, n, CB):
    """The codes of a sorted state as a 128-bit key (two int64 bit patterns)."""
    hi = _np.uint64(0)
    lo = _np.uint64(0)
    sh = _np.uint64(CB)
    back = _np.uint64(64 - CB)
    for q in range(n):
        hi = (hi << sh) | (lo >> back)
        lo = (lo << sh) | _np.uint64(row[q])
    return _np.int64(hi), _np.int64(lo)

@_njit
def k_slot(hi, lo, size):
    h = k_mix(k_mix(_np.uint64(lo)) ^ _np.uint64(hi))
    return _np.int64(h & _np.uint64(size - 1))

@_njit
def k_find_or_add(S, htab, row, n, CB, ctr, parent, src, max_states):
    """Index of state ``row`` (added if new); -1 if new and the bound is reached. Second value: added.

    A slot holds the state's 128-bit key and its index, so a probe reads one place.
    """
    size = htab.shape[0]
    hi, lo = k_pack(row, n, CB)
    slot = k_slot(hi, lo, size)
    while True:
        v = htab[slot, 2]
        if v < 0:
            break
        if htab[slot, 1] == lo and htab[slot, 0] == hi:
            return v, False
        slot = (slot + 1) & (size - 1)
    ns = ctr[C_NS]
    if ns >= max_states:
        return -1, False
    for q in range(n):
        S[ns, q] = row[q]
    htab[slot, 0] = hi
    htab[slot, 1] = lo
    htab[slot, 2] = ns
    parent[ns] = src
    ctr[C_NS] = ns + 1
    return ns, True

@_njit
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

@_njit
def k_sort_row(row, n):
    for a in range(1, n):
        v = row[a]
        b = a - 1
        while b >= 0 and row[b] > v:
            row[b + 1] = row[b]
            b -= 1
        row[b + 1] = v

@_njit
def k_image(row, n, m, circle, F, sg, sh, img):
    """The codes of ``row`` under x -> sg * x + sh, sorted, into ``img``."""
    SX, ST, SD, TM = F[0], F[1], F[2], F[3]
    for q in range(n):
        c = row[q]
        x = c >> SX
        tg1 = (c >> ST) & TM
        d1 = (c >> SD) & 3
        mv = c & ((1 << SD) - 1)
        x2 = sg * x + sh
        if circle:
            x2 %= m
        t2 = 0
        if tg1:
            t2 = sg * (tg1 - 1) + sh
            if circle:
                t2 %= m
            t2 += 1
        img[q] = (x2 << SX) | (t2 << ST) | (((d1 - 1) * sg + 1) << SD) | mv
    k_sort_row(img, n)

@_njit
def k_keep_smaller(img, best, n):
    for q in range(n):
        if img[q] != best[q]:
            if img[q] < best[q]:
                for r in range(n):
                    best[r] = img[r]
            break

@_njit
def k_canon_state(row, n, m, circle, F, garr, img, best):
    """Replace ``row`` (sorted) by its smallest image under the group (FastCanonicalizer.canon).

    ``garr`` holds the (sign, shift) of the start's symmetries other than the identity;
    ``F`` = (shift of x, shift of target + 1, shift of direction + 1, target mask).
    """
    ng = garr.shape[0]
    if ng == 0:
        return
    for q in range(n):
        best[q] = row[q]
    for g in range(ng):
        k_image(row, n, m, circle, F, garr[g, 0], garr[g, 1], img)
        k_keep_smaller(img, best, n)
    for q in range(n):
        row[q] = best[q]

@_njit
def k_canon_full(row, n, m, F, pos, gr, canon, img, best):
    """Replace ``row`` (sorted, the circle) by a representative of its class under all 2m isometries;
    returns the isometry applied, as sign < 0 and m + shift, else shift.

    Only the isometries that map the positions onto their canonical form (``k_canon_pos``: the
    first of them, and the others of the configuration's own symmetry, whose gap sequences tie
    with it) can give the smallest image, so the representative is the smallest image under those.
    """
    SX = F[0]
    for q in range(n):
        pos[q] = row[q] >> SX
    cm, sg0, sh0, an0 = k_canon_pos(pos, n, m, True, gr, canon)
    return k_canon_tied(row, n, m, F, pos, gr, sg0, sh0, an0, img, best)

@_njit
def k_canon_tied(row, n, m, F, pos, gr, sg0, sh0, an0, img, best):
    """``k_canon_full``'s second half: ``pos``, ``gr`` and (sg0, sh0, an0) are ``k_canon_pos``'s for the
    positions of ``row``, so a caller with several rows on the same positions computes them once."""
    n2 = 2 * n
    boff = an0 if sg0 == 1 else n2 + (n - an0 if an0 else 0)
    k_image(row, n, m, True, F, sg0, sh0, best)
    tr = sh0 if sg0 == 1 else m + sh0
    for k in range(n2):
        i = k >> 1
        off = n2 + (n - i if i else 0) if k & 1 else i
        if off == boff:
            continue
        tie = True
        for j in range(n):
            if gr[off + j] != gr[boff + j]:
                tie = False
                break
        if not tie:
            continue
        sg = -1 if k & 1 else 1
        sh = (-sg * pos[i]) % m
        k_image(row, n, m, True, F, sg, sh, img)
        for q in range(n):
            if img[q] != best[q]:
                if img[q] < best[q]:
                    for r in range(n):
                        best[r] = img[r]
                    tr = sh if sg == 1 else m + sh
                break
    for q in range(n):
        row[q] = best[q]
    return tr

@_njit
def k_need(need, ctr, cmask):
    c = ctr[C_NEED]
    for q in range(c):
        if need[q] == cmask:
            return
    if c < need.shape[0]:
        need[c] = cmask
        ctr[C_NEED] = c + 1

@_njit
def k_lookups(codes, n, m, circle, F, rule_to, ckeys, cvals, pos, gr, canon, ment, need, ctr):
    """Class entries a state needs: ``ment[n]`` its own, ``ment[q]`` after robot q's move (-1: none needed).

    Missing classes go to ``need``; returns False if any is missing.
    """
    SX, ST, TM = F[0], F[1], F[3]
    mask = 0
    for q in range(n):
        mask |= 1 << (codes[q] >> SX)
    ok = True
    for q in range(n):
        ment[q] = -1
        c = codes[q]
        if (c >> ST) & TM == 0:
            continue
        y = rule_to[c]
        if mask & (1 << y):
            continue  # a collision: no D* needed
        for r in range(n):
            pos[r] = codes[r] >> SX
        pos[q] = y
        k_sort_row(pos, n)
        cm, sg, sh, an = k_canon_pos(pos, n, m, circle, gr, canon)
        e = k_class_lookup(ckeys, cvals, cm)
        ment[q] = e
        if e < 0:
            k_need(need, ctr, cm)
            ok = False
    return ok

@_njit
def k_mask_back(mask, sign, shift, m, circle):
    """A bit set of canonical positions mapped back as ``k_world_options`` maps targets."""
    ish = (-sign * shift) % m if circle else shift
    out = 0
    for t in range(64):
        if (mask >> t) & 1:
            v = sign * t + ish
            out |= 1 << (v % m if circle else v)
    return out

@_njit
def k_is_goal(codes, n, F, goals_mask):
    mask = 0
    for q in range(n):
        c = codes[q]
        if (c >> F[1]) & F[3] != 0:
            return False
        mask |= 1 << (c >> F[0])
    for g in range(goals_mask.shape[0]):
        if goals_mask[g] == mask:
            return True
    return False

def grown(keys, vals):
    """An open-addressing table (``k_class_insert``'s) of twice the size with the same entries."""
    k2 = _np.zeros(2 * len(keys), _np.int64)
    v2 = _np.full(2 * len(keys), -1, _np.int64)
    for h in _np.flatnonzero(keys).tolist():
        k_class_insert(k2, v2, keys[h], vals[h])
    return k2, v2


# The store-and-record steps below are written out three times on purpose: a helper returning
# (index, added) made the loop 30% slower (6 @ 24's largest start: 8.2 s against 6.5 s), inlined or not.
@_njit
def k_explore(n, m, circle, F, rule_move, rule_to, rule_wrap, rule_stop, rule_look, garr, full, allowed, has_allowed,
              goals_mask, max_states,
               ckeys, cvals, copt_cnt, copt_t, copt_d, cdstar, skeys, svals, sT, sP, sF, dstart,
               S, htab, parent, term, loops, E, goals, ctr, vcount, vfirst, need, acc):
    SX, ST, TM, CB = F[0], F[1], F[3], F[4]
    pos = _np.empty(n, _np.int64)
    gr = _np.empty(4 * n, _np.int64)
    canon = _np.empty(n, _np.int64)
    codes = _np.empty(n, _np.int64)
    row = _np.empty(n, _np.int64)
    img = _np.empty(n, _np.int64)
    best = _np.empty(n, _np.int64)
    ment = _np.empty(n, _np.int64)
    wcnt = _np.zeros(n, _np.int64)
    wt = _np.empty((n, 2), _np.int64)
    wd = _np.empty((n, 2), _np.int64)
    cap = S.shape[0]
    ecap = E.shape[0]
    gcap = goals.shape[0]
    idx = ctr[C_IDX]
    resume = idx
    while idx < ctr[C_NS]:
        if idx - resume >= PAUSE_STATES:
            ctr[C_IDX] = idx
            return K_PAUSE
        if term[idx]:
            idx += 1
            continue
        mask = 0
        n_idle = 0
        for q in range(n):
            c = S[idx, q]
            codes[q] = c
            mask |= 1 << (c >> SX)
            if (c >> ST) & TM == 0:
                n_idle += 1
        if n_idle == n and k_is_goal(codes, n, F, goals_mask):
            if ctr[C_NGOAL] + 1 > gcap:
                ctr[C_IDX] = idx
                return K_NEED_SPACE
            goals[ctr[C_NGOAL]] = idx
            ctr[C_NGOAL] += 1
            idx += 1
            continue
        # Everything this state needs, before it is touched.
        ctr[C_NEED] = 0
        for q in range(n):
            pos[q] = codes[q] >> SX
        cm, sg, sh, an = k_canon_pos(pos, n, m, circle, gr, canon)
        e = k_class_lookup(ckeys, cvals, cm)
        if e < 0:
            k_need(need, ctr, cm)
        ok = k_lookups(codes, n, m, circle, F, rule_to, ckeys, cvals, pos, gr, canon, ment, need, ctr)
        if e < 0 or not ok:
            look = idx + 1
            while look < ctr[C_NS] and ctr[C_NEED] < need.shape[0] // 2 and look < idx + 4096:
                if not term[look]:
                    amask = 0
                    for q in range(n):
                        row[q] = S[look, q]
                        amask |= 1 << (row[q] >> SX)
                    if not k_is_goal(row, n, F, goals_mask):
                        cm2, sg2, sh2, an2 = k_canon(amask, n, m, circle, pos, gr, canon)
                        if k_class_lookup(ckeys, cvals, cm2) < 0:
                            k_need(need, ctr, cm2)
                        k_lookups(row, n, m, circle, F, rule_to, ckeys, cvals, pos, gr, canon, img, need, ctr)
                look += 1
            ctr[C_IDX] = idx
            return K_NEED_CLASS
        se = k_class_lookup(skeys, svals, cm) if dstart >= 0 and n_idle == n and idx != 0 else -1
        if se >= 0 and cdstar[e] < dstart:
            # the configuration of a start explored before, of smaller D*: take over its summary
            acc[A_TLEAF] |= k_mask_back(sT[se], sg, sh, m, circle)
            acc[A_PLEAF] |= k_mask_back(sP[se], sg, sh, m, circle)
            acc[A_FLEAF] |= sF[se]
            acc[A_LEAVES] += 1
            idx += 1
            continue
        if ctr[C_NS] + 3 * n + 1 > cap or ctr[C_NE] + 3 * n + 1 > ecap:
            ctr[C_IDX] = idx
            return K_NEED_SPACE
        dpos = 0
        if n_idle:
            k_world_options(e, sg, sh, an, n, m, circle, copt_cnt, copt_t, copt_d, wcnt, wt, wd)
        if n_idle == n:
            moving = False
            for j in range(n):
                for o in range(wcnt[j]):
                    if wt[j, o] >= 0:
                        moving = True
            if not moving:
                ctr[C_DEAD] += 1
                if full:
                    term[idx] = T_DEAD  # for the joint graph's reach bits; the loop has passed idx
                vcount[P_TERM] += 1
                if vfirst[P_TERM, 0] < 0:
                    vfirst[P_TERM, 0] = idx
                idx += 1
                continue
        else:
            dpos = cdstar[e]
        for i in range(n):
            c = codes[i]
            tg1 = (c >> ST) & TM
            if tg1 == 0:  # idle: Look
                for o in range(wcnt[i]):
                    t = wt[i, o]
                    if t < 0:
                        loops[idx] |= 1 << i
                        continue
                    d = wd[i, o]
                    for q in range(n):
                        row[q] = codes[q]
                    row[i] = c + rule_look[t, (d + 1) >> 1]
                    acc[A_TLOCAL] |= 1 << t
                    tr = 0
                    if full:
                        tr = k_canon_full(row, n, m, F, pos, gr, canon, img, best)
                    else:
                        k_canon_state(row, n, m, circle, F, garr, img, best)
                    j, added = k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
                    if j < 0:
                        ctr[C_COMPLETE] = 0
                        ctr[C_IDX] = idx
                        return K_DONE
                    ne = ctr[C_NE]
                    E[ne, 0] = idx
                    E[ne, 1] = j
                    E[ne, 2] = i | (tr << 8)  # the isometry onto the stored state (full: joint graphs)
                    ctr[C_NE] = ne + 1
                    if has_allowed and not (allowed >> t) & 1:
                        vcount[P_TI] += 1
                        if vfirst[P_TI, 0] < 0:
                            vfirst[P_TI, 0] = idx
                            vfirst[P_TI, 1] = j
                            vfirst[P_TI, 2] = i
                            vfirst[P_TI, 3] = t
                            vfirst[P_TI, 4] = o
                continue
            nc = rule_move[c]
            y = rule_to[c]
            for q in range(n):
                row[q] = codes[q]
            row[i] = nc
            hit = -1
            if mask & (1 << y):
                for q in range(n):
                    if q != i and codes[q] >> SX == y:
                        hit = q
                        break
                k_sort_row(row, n)
            elif rule_wrap[c]:
                k_sort_row(row, n)
            tr = 0
            if full:
                tr = k_canon_full(row, n, m, F, pos, gr, canon, img, best)
            else:
                k_canon_state(row, n, m, circle, F, garr, img, best)
            j, added = k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
            if j < 0:
                ctr[C_COMPLETE] = 0
                ctr[C_IDX] = idx
                return K_DONE
            ne = ctr[C_NE]
            E[ne, 0] = idx
            E[ne, 1] = j
            E[ne, 2] = i | (tr << 8)  # the isometry onto the stored state (full: joint graphs)
            ctr[C_NE] = ne + 1
            if added and hit >= 0:
                term[j] = T_COLL
                ctr[C_COLL] += 1
            if hit >= 0:
                vcount[P_COLL] += 1
                if vfirst[P_COLL, 0] < 0:
                    vfirst[P_COLL, 0] = idx
                    vfirst[P_COLL, 1] = j
                    vfirst[P_COLL, 2] = i
                    vfirst[P_COLL, 3] = hit
                    vfirst[P_COLL, 4] = y
            else:
                after = cdstar[ment[i]]
                if dpos - after != 1:
                    if full:
                        E[ne, 2] |= E_MIN  # for the joint graph's reach bits
                    vcount[P_MIN] += 1
                    if vfirst[P_MIN, 0] < 0:
                        vfirst[P_MIN, 0] = idx
                        vfirst[P_MIN, 1] = j
                        vfirst[P_MIN, 2] = dpos
                        vfirst[P_MIN, 3] = after
            if rule_stop[c] >= 0:
                for q in range(n):
                    row[q] = codes[q]
                row[i] = rule_stop[c]
                tr = 0
                if full:
                    tr = k_canon_full(row, n, m, F, pos, gr, canon, img, best)
                else:
                    k_canon_state(row, n, m, circle, F, garr, img, best)
                j, added = k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
                if j < 0:
                    ctr[C_COMPLETE] = 0
                    ctr[C_IDX] = idx
                    return K_DONE
                ne = ctr[C_NE]
                E[ne, 0] = idx
                E[ne, 1] = j
                E[ne, 2] = i | (tr << 8)  # the isometry onto the stored state (full: joint graphs)
                ctr[C_NE] = ne + 1
        idx += 1
    ctr[C_IDX] = idx
    return K_DONE



# reach bits of a joint graph: a collision, a min_sum break, a deadlock, a state not expanded (the
# bound) are reachable; bits 0 .. m/n - 1: the regular n-gon of that offset is
B_COLL, B_MIN, B_DEAD, B_OPEN = 62, 61, 60, 59


@_njit
def k_reach_back(ns, E, ne, term, goals, n_goal, S, SX, side, m, expanded):
    """For every state of a joint graph (``k_explore`` with ``full``) the bits of what its runs reach
    (``B_*``, and the goal polygons by offset x mod side, in the state's own coordinates); the states
    from ``expanded`` on were not expanded.

    The least fixpoint of reach[src] |= own | g^-1 reach[dst] over the edges (g: the isometry onto the
    stored dst), by a worklist over the reversed edges; a state's bits only grow, so it is queued at
    most side + 5 times.
    """
    reach = _np.zeros(ns, _np.int64)
    rptr = _np.zeros(ns + 1, _np.int64)
    for k in range(ne):
        rptr[E[k, 1] + 1] += 1
    for v in range(ns):
        rptr[v + 1] += rptr[v]
    redge = _np.empty(ne, _np.int64)
    fill = rptr[:ns].copy()
    for k in range(ne):
        d = E[k, 1]
        redge[fill[d]] = k
        fill[d] += 1
    fill = _np.empty(0, _np.int64)
    for v in range(ns):
        if v >= expanded:
            reach[v] = _np.int64(1) << B_OPEN
        elif term[v] == T_COLL:
            reach[v] = _np.int64(1) << B_COLL
        elif term[v] == T_DEAD:
            reach[v] = _np.int64(1) << B_DEAD
    for k in range(ne):
        if E[k, 2] & E_MIN:
            reach[E[k, 0]] |= _np.int64(1) << B_MIN
    for q in range(n_goal):
        v = goals[q]
        reach[v] |= _np.int64(1) << ((S[v, 0] >> SX) % side)
    queue = _np.empty(ns, _np.int64)
    queued = _np.zeros(ns, _np.int8)
    head = 0
    size = 0
    for v in range(ns):
        if reach[v]:
            queue[size] = v
            queued[v] = 1
            size += 1
    flags = (_np.int64(1) << B_COLL) | (_np.int64(1) << B_MIN) | (_np.int64(1) << B_DEAD) | (_np.int64(1) << B_OPEN)
    while size:
        v = queue[head]
        head = (head + 1) % ns
        size -= 1
        queued[v] = 0
        bv = reach[v]
        for r in range(rptr[v], rptr[v + 1]):
            k = redge[r]
            src = E[k, 0]
            tr = (E[k, 2] & (E_MIN - 1)) >> 8
            got = bv
            if tr:
                # the isometry x -> sg * x + sh mapped dst's concrete state onto the stored one: undo it
                sg = -1 if tr >= m else 1
                sh = tr - m if tr >= m else tr
                got = bv & flags
                for o in range(side):
                    if (bv >> o) & 1:
                        got |= _np.int64(1) << ((sg * (o - sh)) % side)
            if reach[src] | got != reach[src]:
                reach[src] |= got
                if not queued[src]:
                    queue[(head + size) % ns] = src
                    queued[src] = 1
                    size += 1
    return reach
