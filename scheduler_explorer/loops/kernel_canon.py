"""The compiled kernel's geometry: canonical forms of configurations and states, and class entries mapped back.

A configuration's canonical form is ``oracle.CachedOracle``'s (the smallest gap sequence, ``k_canon_pos``); a
state's is its smallest image under the start's symmetries (``k_canon_state``, as ``FastCanonicalizer``) or,
in a joint graph, under every isometry of the ring (``k_canon_full``).  ``g`` is the kernel's ``Grid``
(``kernel_structs``): n, m, the domain and the codes' fields.
"""

from __future__ import annotations

from scheduler_explorer.loops.jit import njit


@njit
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


@njit
def k_canon(mask, n, m, circle, pos, gr, canon):
    """``k_canon_pos`` of the configuration with bit set ``mask``."""
    k_mask_positions(mask, n, pos)
    return k_canon_pos(pos, n, m, circle, gr, canon)


@njit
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


@njit
def k_world_options(e, sign, shift, anchor, g, copt_cnt, copt_t, copt_d, wcnt, wt, wd):
    """The class entry's decisions mapped back onto the robots of the configuration, as CachedOracle.choices."""
    n, m, circle = g.n, g.m, g.circle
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


@njit
def k_sort_row(row, n):
    for a in range(1, n):
        v = row[a]
        b = a - 1
        while b >= 0 and row[b] > v:
            row[b + 1] = row[b]
            b -= 1
        row[b + 1] = v


@njit
def k_image(row, g, sg, sh, img):
    """The codes of ``row`` under x -> sg * x + sh, sorted, into ``img``."""
    n, m, circle = g.n, g.m, g.circle
    SX, ST, SD, TM = g.SX, g.ST, g.SD, g.TM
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


@njit
def k_keep_smaller(img, best, n):
    for q in range(n):
        if img[q] != best[q]:
            if img[q] < best[q]:
                for r in range(n):
                    best[r] = img[r]
            break


@njit
def k_canon_state(row, g, garr, img, best):
    """Replace ``row`` (sorted) by its smallest image under the group (FastCanonicalizer.canon).

    ``garr`` holds the (sign, shift) of the start's symmetries other than the identity.
    """
    n = g.n
    ng = garr.shape[0]
    if ng == 0:
        return
    for q in range(n):
        best[q] = row[q]
    for k in range(ng):
        k_image(row, g, garr[k, 0], garr[k, 1], img)
        k_keep_smaller(img, best, n)
    for q in range(n):
        row[q] = best[q]


@njit
def k_canon_full(row, g, pos, gr, canon, img, best):
    """Replace ``row`` (sorted, the circle) by a representative of its class under all 2m isometries;
    returns the isometry applied, as sign < 0 and m + shift, else shift.

    Only the isometries that map the positions onto their canonical form (``k_canon_pos``: the
    first of them, and the others of the configuration's own symmetry, whose gap sequences tie
    with it) can give the smallest image, so the representative is the smallest image under those.
    """
    n, m, SX = g.n, g.m, g.SX
    for q in range(n):
        pos[q] = row[q] >> SX
    cm, sg0, sh0, an0 = k_canon_pos(pos, n, m, True, gr, canon)
    return k_canon_tied(row, g, pos, gr, sg0, sh0, an0, img, best)


@njit
def k_canon_tied(row, g, pos, gr, sg0, sh0, an0, img, best):
    """``k_canon_full``'s second half: ``pos``, ``gr`` and (sg0, sh0, an0) are ``k_canon_pos``'s for the
    positions of ``row``, so a caller with several rows on the same positions computes them once."""
    n, m = g.n, g.m
    n2 = 2 * n
    boff = an0 if sg0 == 1 else n2 + (n - an0 if an0 else 0)
    k_image(row, g, sg0, sh0, best)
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
        k_image(row, g, sg, sh, img)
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


@njit
def k_mask_back(mask, sign, shift, m, circle):
    """A bit set of canonical positions mapped back as ``k_world_options`` maps targets."""
    ish = (-sign * shift) % m if circle else shift
    out = 0
    for t in range(64):
        if (mask >> t) & 1:
            v = sign * t + ish
            out |= 1 << (v % m if circle else v)
    return out


@njit
def k_is_goal(codes, g, goals_mask):
    """Whether every robot is idle on a goal configuration (``goals.goal_masks``' bit sets)."""
    mask = 0
    for q in range(g.n):
        c = codes[q]
        if (c >> g.ST) & g.TM != 0:
            return False
        mask |= 1 << (c >> g.SX)
    for k in range(goals_mask.shape[0]):
        if goals_mask[k] == mask:
            return True
    return False

