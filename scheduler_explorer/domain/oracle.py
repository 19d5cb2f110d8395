"""Per-configuration facts the explorer asks for: decisions and D*.

An algorithm's decision depends only on the positions (robots are
oblivious), so ``CachedOracle`` computes every robot's decisions once per
configuration class, on a canonical representative found from the gap
sequence (2n candidates, not 2m), and maps the answer back with the
transform.  ``NaiveOracle`` recomputes at every call; it is the baseline of
the benchmark and the reference the cached one is tested against.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.algorithms.registry import Algorithm
from model.costs import d_star
from model.geometry import Ring, Segment, Transform
from scheduler_explorer.domain.off_grid import OffGridLook, off_grid_target, on_grid

# (target, direction, polygon) in world coordinates.
Choice = tuple[int, int, tuple[int, ...]]


@dataclass(frozen=True)
class DomainSpec:
    """Which world the robots live in: a ring of m ticks or the segment [0, m]."""

    domain: str  # "circle" or "segment"
    ticks: int

    def config(self, positions):
        if self.domain == "circle":
            return Ring(self.ticks, tuple(sorted(positions)))
        return Segment(self.ticks, tuple(sorted(positions)))


def _distinct(choices) -> tuple[Choice | None, ...]:
    """Distinct answers over the two orientations; None (a null move) kept as an answer."""
    out = []
    for c in choices:
        if c not in out:
            out.append(c)
    return tuple(out)


def _world_choices(alg: Algorithm, spec: DomainSpec, positions: tuple[int, ...]):
    """For each robot (sorted index) the distinct decisions over both frame orientations, and the Looks
    whose target is not a tick (``off_grid``: listed as a null decision here, and returned apart)."""
    cfg = spec.config(positions)
    out = []
    off = []
    for i in range(cfg.n):
        cs = []
        for o in (1, -1):
            d = alg.look_circle(cfg, i, o) if spec.domain == "circle" else alg.look_segment(cfg, i, o)
            if d is not None and (t := off_grid_target(d.target)) is not None:
                off.append(OffGridLook(positions[i], t))
                d = None
            cs.append(None if d is None else (on_grid(d.target), d.direction, tuple(on_grid(v) for v in d.polygon)))
        out.append(_distinct(cs))
    return tuple(out), tuple(dict.fromkeys(off))


def _dstar(spec: DomainSpec, positions) -> int:
    if spec.domain == "circle":
        return d_star(Ring(spec.ticks, tuple(sorted(positions))))
    from model.segment import cost

    return cost(Segment(spec.ticks, tuple(sorted(positions))))


class NaiveOracle:
    """No cache: every question recomputes the algorithm from the view."""

    def __init__(self, alg: Algorithm, spec: DomainSpec):
        self.alg, self.spec = alg, spec
        self.saw_off_grid = False  # whether some Look so far had a target off the grid

    def choices(self, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
        got, off = _world_choices(self.alg, self.spec, positions)
        self.saw_off_grid |= bool(off)
        return got

    def off_grid_at(self, positions) -> tuple[OffGridLook, ...]:
        """The Looks of the robots at ``positions`` (sorted) whose target is not a tick."""
        return _world_choices(self.alg, self.spec, tuple(positions))[1]

    def d_star(self, positions) -> int:
        return _dstar(self.spec, positions)


def ring_canonical(positions: tuple[int, ...], m: int) -> tuple[tuple[int, ...], Transform]:
    """Canonical sorted positions of a ring configuration and a transform onto it.

    Candidates: the 2n images putting some robot at 0, compared by gap
    sequence (equivalently by position tuple); the first smallest in the
    order (robot 0 clockwise, robot 0 counter-clockwise, robot 1 ...) wins.
    The candidates are slices of the doubled gap sequence and of its reverse,
    so the comparison runs in C.
    """
    n = len(positions)
    gaps = [(positions[(i + 1) % n] - positions[i]) % m for i in range(n)]
    g2 = gaps + gaps
    rg = gaps[::-1]
    r2 = rg + rg
    cands = []
    for i in range(n):
        cands.append(tuple(g2[i:i + n]))
        # Counter-clockwise from robot i: gaps[i-1], gaps[i-2], ... = reversed gaps from n-i.
        j = (n - i) % n
        cands.append(tuple(r2[j:j + n]))
    best = min(cands)
    k = cands.index(best)
    sign, i = (1 if k % 2 == 0 else -1), k // 2
    t = Transform(sign, (-sign * positions[i]) % m)
    canon = [0]
    for g in best[:-1]:
        canon.append(canon[-1] + g)
    return tuple(canon), t


class CachedOracle:
    """Decisions and D* cached per configuration class (see module docstring).

    On top of the class cache, ``exact_choices`` and ``exact_dstar`` cache the
    answers for the exact positions, keyed by their bit set (bit x set when a
    robot is at tick x; ``choices_mask``, ``d_star_mask``): the explorer meets
    the same concrete configuration many times, and the bit set costs no
    canonical form and no mapping back.  Answers are the very tuples
    ``choices`` returns; the per-robot answers are interned, so an entry is
    one tuple of n shared references.  Each exact cache is emptied when it
    reaches ``max_exact`` entries; two robots on one tick have no bit set and
    skip it.
    """

    def __init__(self, alg: Algorithm, spec: DomainSpec, max_exact: int = 4_000_000):
        self.alg, self.spec = alg, spec
        # The class facts (canonical positions -> decisions, D*) are never evicted: a sweep shares them
        # (``install``) and every exact-position entry is derived from them.  Only the exact caches are.
        self._choices: dict = {}
        self._dstar: dict = {}
        self._dstar_by_positions: dict = {}  # sorted positions -> D*, evicted at max_exact
        self._off: dict = {}  # canonical positions -> the class's off-grid Looks (only classes that have some)
        self.hits = 0
        self.misses = 0
        self.max_exact = max_exact
        self.exact_choices: dict = {}  # position bit set -> choices(positions)
        self.exact_dstar: dict = {}  # position bit set -> d_star(positions)
        self._intern: dict = {}
        self.compiled: dict = {}  # n -> the class cache as arrays, for the explorer's compiled kernel

    def class_facts(self, canon: tuple[int, ...]):
        """Decisions, D* and off-grid Looks of a canonical configuration (what the class caches hold),
        computed if new."""
        got = self._choices.get(canon)
        if got is None:
            got = self._compute(canon)
        v = self._dstar.get(canon)
        if v is None:
            v = self._dstar[canon] = _dstar(self.spec, canon)
        return got, v, self._off.get(canon, ())

    def _compute(self, canon: tuple[int, ...]):
        self.misses += 1
        got, off = _world_choices(self.alg, self.spec, canon)
        self._choices[canon] = got
        if off:
            self._off[canon] = off
        return got

    def install(self, facts) -> None:
        """Take class facts computed elsewhere (``{canonical positions: (choices, d_star, off-grid Looks)}``, as
        ``class_facts`` returns them); facts already known are kept."""
        for canon, (choices, dv, *off) in facts.items():
            self._choices.setdefault(canon, choices)
            self._dstar.setdefault(canon, dv)
            if off and off[0]:
                self._off.setdefault(canon, off[0])

    @property
    def saw_off_grid(self) -> bool:
        """Whether some class known to this cache has a Look whose target is not a tick."""
        return bool(self._off)

    def off_grid_at(self, positions) -> tuple[OffGridLook, ...]:
        """The Looks of the robots at ``positions`` (sorted) whose target is not a tick, in world ticks."""
        positions = tuple(positions)
        canon, t = self._canon(positions)
        if canon not in self._choices:
            self._compute(canon)
        off = self._off.get(canon, ())
        if not off or canon == positions:
            return off
        m = self.spec.ticks
        inv = t.inverse(m) if self.spec.domain == "circle" else t
        wrap = (lambda x: x % m) if self.spec.domain == "circle" else (lambda x: x)
        return tuple(OffGridLook(wrap(inv.sign * k.position + inv.shift), wrap(inv.sign * k.target + inv.shift))
                     for k in off)

    def classes(self) -> tuple[tuple[int, ...], ...]:
        """The canonical configurations whose decisions were asked for so far: what an exploration with
        this oracle depended on (synthesis re-explores a start only when a decision among them changed)."""
        return tuple(self._choices)

    def canonical(self, positions) -> tuple[int, ...]:
        """The canonical representative of the class of the sorted ``positions`` (what ``class_facts`` takes)."""
        return self._canon(tuple(positions))[0]

    def _canon(self, positions):
        if self.spec.domain == "circle":
            return ring_canonical(positions, self.spec.ticks)
        m = self.spec.ticks
        mirrored = tuple(sorted(m - x for x in positions))
        if mirrored < positions:
            return mirrored, Transform(-1, m)
        return positions, Transform(1, 0)

    @staticmethod
    def positions_of_mask(mask: int) -> tuple[int, ...]:
        out = []
        x = 0
        while mask:
            if mask & 1:
                out.append(x)
            mask >>= 1
            x += 1
        return tuple(out)

    def choices_mask(self, mask: int):
        """``choices`` of the positions whose bit set is ``mask`` (cached by the exact positions)."""
        got = self.exact_choices.get(mask)
        if got is None:
            got = self._mapped_choices(self.positions_of_mask(mask))
            intern = self._intern
            got = tuple(intern.setdefault(cs, cs) for cs in got)
            if len(self.exact_choices) >= self.max_exact:
                self.exact_choices.clear()
            self.exact_choices[mask] = got
        return got

    def d_star_mask(self, mask: int) -> int:
        got = self.exact_dstar.get(mask)
        if got is None:
            got = self.d_star(self.positions_of_mask(mask))
            if len(self.exact_dstar) >= self.max_exact:
                self.exact_dstar.clear()
            self.exact_dstar[mask] = got
        return got

    def choices(self, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
        """Every robot's distinct decisions (sorted positions), from the exact-position cache when it has them."""
        mask = 0
        for x in positions:
            mask |= 1 << x
        if mask.bit_count() != len(positions):  # two robots on one tick: no bit set says so
            return self._mapped_choices(tuple(positions))
        return self.choices_mask(mask)

    def _mapped_choices(self, positions: tuple[int, ...]) -> tuple[tuple[Choice, ...], ...]:
        """The class's decisions mapped onto ``positions``."""
        canon, t = self._canon(positions)
        got = self._choices.get(canon)
        if got is None:
            got = self._compute(canon)
        else:
            self.hits += 1
        if canon == positions:
            return got
        m = self.spec.ticks
        circle = self.spec.domain == "circle"
        inv = t.inverse(m) if circle else t  # the segment mirror is an involution
        sg, sh = inv.sign, inv.shift
        # canonical index k holds the robot at canon[k]; world robot at inv(canon[k]).
        if circle:
            world_pos = [(sg * c + sh) % m for c in canon]
        else:
            world_pos = [sg * c + sh for c in canon]
        order = sorted(range(len(canon)), key=world_pos.__getitem__)
        out = []
        for k in order:
            cs = []
            for c in got[k]:
                if c is None:
                    cs.append(None)
                    continue
                tg, dr, poly = c
                if circle:
                    cs.append(((sg * tg + sh) % m, sg * dr, tuple(sorted([(sg * v + sh) % m for v in poly]))))
                else:
                    cs.append((sg * tg + sh, sg * dr, tuple(sorted([sg * v + sh for v in poly]))))
            out.append(tuple(cs))
        return tuple(out)

    def d_star(self, positions) -> int:
        key = tuple(sorted(positions))
        v = self._dstar_by_positions.get(key)
        if v is None:
            canon, _ = self._canon(key)
            v = self._dstar.get(canon)
            if v is None:
                v = self._dstar[canon] = _dstar(self.spec, canon)
            if len(self._dstar_by_positions) >= self.max_exact:
                self._dstar_by_positions.clear()
            self._dstar_by_positions[key] = v
        return v
