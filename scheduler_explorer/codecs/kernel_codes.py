"""The compiled kernel's robot codes and the step rule's tables in that encoding.

A code is the bit fields x | target + 1 | direction + 1 | moved, most significant
first: codes order robots as the tuples (and ``AsyncCodec``'s codes) do, and
decode with shifts.
"""

from __future__ import annotations

import functools

import numpy as np

from scheduler_explorer.domain import async_rule as rule
def code_bits(m: int, circle: bool, delta: int) -> int:
    """Bits of one robot code."""
    return BitCodes.get(m, circle, delta).CB


class BitCodes:
    """Field positions of the codes for one grid and δ, and the rule tables of ``rigid`` / not."""

    @classmethod
    def get(cls, m: int, circle: bool, delta: int) -> "BitCodes":
        return _bit_codes(m, circle, delta)

    def __init__(self, m: int, circle: bool, delta: int):
        self.m, self.circle, self.delta = m, circle, delta
        self.npos = npos = m if circle else m + 1
        self.SD = max(1, int(delta).bit_length())
        self.ST = self.SD + 2
        tb = max(1, npos.bit_length())
        self.SX = self.ST + tb
        self.TM = (1 << tb) - 1
        self.CB = self.SX + max(1, (npos - 1).bit_length())  # bits of a code (the kernel's ``Grid`` holds the fields)

    def code(self, r) -> int:
        x, tg, d, mv = r
        return (x << self.SX) | ((tg + 1) << self.ST) | ((d + 1) << self.SD) | mv

    def robot(self, c: int) -> tuple:
        return (c >> self.SX, ((c >> self.ST) & self.TM) - 1, ((c >> self.SD) & 3) - 1, c & ((1 << self.SD) - 1))

    def _valid(self, c: int):
        """The robot of code ``c``, or None where ``c`` is no robot of this grid."""
        x, tg, d, mv = r = self.robot(c)
        if x >= self.npos or tg >= self.npos or d > 1 or mv > self.delta:
            return None
        return r

    @functools.cached_property
    def _robots(self) -> list:
        return [self._valid(c) for c in range(1 << self.CB)]

    @functools.lru_cache(maxsize=2)
    def rule_tables(self, rigid: bool):
        """(after Move, Move's tick, crosses tick 0, after Stop or -1, Look's addition [target, (d + 1) // 2])
        as int64 arrays indexed by code: ``async_rule.robot_tables`` in this encoding."""
        after_move, move_to, wraps, after_stop = rule.robot_tables(
            self._robots, self.code, self.m, self.circle, self.delta, rigid)
        look = np.zeros((self.npos, 2), np.int64)
        for t in range(self.npos):
            for k, d in enumerate((-1, 1)):
                look[t, k] = self.code(rule.look(0, t, d)) - self.code((0,) + rule.IDLE)
        return (np.array(after_move, np.int64), np.array(move_to, np.int64), np.array(wraps, np.int64),
                np.array(after_stop, np.int64), look)


@functools.cache
def _bit_codes(m: int, circle: bool, delta: int) -> BitCodes:
    return BitCodes(m, circle, delta)
