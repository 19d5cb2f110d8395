"""The compiled kernel's hashing: the open-addressing tables of classes and summaries (bit set -> entry),
and a state's 128-bit key (its sorted robot codes, ``kernel_codes.BitCodes``) with its slot."""

from __future__ import annotations

import numpy as _np

from scheduler_explorer.loops.jit import njit


@njit
def k_mix(h):
    # murmur3's finaliser: every input bit reaches the low bits used as the slot
    h ^= h >> _np.uint64(33)
    h *= _np.uint64(0xFF51AFD7ED558CCD)
    h ^= h >> _np.uint64(33)
    h *= _np.uint64(0xC4CEB9FE1A85EC53)
    h ^= h >> _np.uint64(33)
    return h


@njit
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


@njit
def k_class_insert(ckeys, cvals, cmask, e):
    size = ckeys.shape[0]
    h = _np.int64(k_mix(_np.uint64(cmask)) & _np.uint64(size - 1))
    while ckeys[h] != 0 and ckeys[h] != cmask:
        h = (h + 1) & (size - 1)
    ckeys[h] = cmask
    cvals[h] = e


def grown(keys, vals):
    """An open-addressing table (``k_class_insert``'s) of twice the size with the same entries."""
    k2 = _np.zeros(2 * len(keys), _np.int64)
    v2 = _np.full(2 * len(keys), -1, _np.int64)
    for h in _np.flatnonzero(keys).tolist():
        k_class_insert(k2, v2, keys[h], vals[h])
    return k2, v2


@njit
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


@njit
def k_unpack(hi, lo, n, CB, row):
    """The codes of a state from its key (``k_pack`` undone)."""
    mask = _np.uint64((1 << CB) - 1)
    h = _np.uint64(hi)
    lo_ = _np.uint64(lo)
    sh = _np.uint64(CB)
    back = _np.uint64(64 - CB)
    for q in range(n - 1, -1, -1):
        row[q] = _np.int64(lo_ & mask)
        lo_ = (lo_ >> sh) | (h << back)
        h = h >> sh


@njit
def k_slot(hi, lo, size):
    h = k_mix(k_mix(_np.uint64(lo)) ^ _np.uint64(hi))
    return _np.int64(h & _np.uint64(size - 1))
