"""Run SPIN on an exported model and read back what it found.

``check_model`` writes the model into a temporary directory, runs
``spin -a``, compiles ``pan.c`` with gcc and runs the exhaustive search with
``-c0`` (do not stop at errors), then parses pan's report: states stored and
matched, transitions, and the errors.  Nothing is installed; a missing
``spin`` or ``gcc`` is an ``InputError``.

pan prints an error only when its message differs from the one before (it
still counts it), so the first error of each kind is always printed, with
its number; a second search with ``-cK`` stops at error K and writes its
trail (the depth-first order is deterministic).  ``spin -t`` replays the
trail; the model prints one ``@@`` line per step, which become the steps of
a ``minsum-verify/trace@1`` trace that ``trace.replay`` checks.  The number
of invalid end states (deadlocks) is counted by one more search with ``-A``
(assertions ignored), where only they are errors.

Compiler flags: ``-DSAFETY`` (safety properties only) and ``-DNOREDUCE``
(there is one process, so partial-order reduction could not remove states
anyway); ``-O0`` by default because these state spaces are small and gcc
takes seconds at ``-O2`` on pan.c.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.spin.promela import DEADLOCK, PromelaModel
from scheduler_explorer.domain.semantics import Semantics, Step, initial_state, positions_of
from scheduler_explorer.codecs.trace import apply_step, real_violation, trace_dict

# pan's messages, by the kind of error they report.
_KINDS = (
    ("collision_free", re.compile(r"assertion violated collision_free\b")),
    ("min_sum", re.compile(r"assertion violated min_sum\b")),
    ("target_invariance", re.compile(r"assertion violated target_invariance\b")),
    ("reaches_optimum", re.compile(r"assertion violated reaches_optimum\b")),
    ("table_complete", re.compile(r"assertion violated table_complete\b")),
    (DEADLOCK, re.compile(r"invalid end state")),
)
_ERROR_LINE = re.compile(r"^pan:(\d+): (.*?) \(at depth -?\d+\)\s*$", re.M)
# Which trace property a model check belongs to.
TRACE_PROPERTY = {"collision_free": "collision_free", "min_sum": "min_sum", "target_invariance": "target_invariance",
                  "reaches_optimum": "reaches_optimum", DEADLOCK: "terminates"}


class SpinError(RuntimeError):
    """SPIN or the compiler failed on a model (a bug in the exporter, not bad input)."""


def require_tools() -> tuple[str, str]:
    """Paths of ``spin`` and ``gcc``; InputError naming what is missing."""
    spin, gcc = shutil.which("spin"), shutil.which("gcc")
    missing = [name for name, path in (("spin", spin), ("gcc", gcc)) if path is None]
    if missing:
        raise InputError(f"{' and '.join(missing)} not found on PATH: the SPIN cross-check needs both "
                         "(Debian/Ubuntu: apt-get install spin gcc)")
    return spin, gcc


@dataclass
class PanReport:
    """What one pan run printed, parsed."""

    stored: int
    matched: int
    transitions: int
    atomic_steps: int
    depth: int
    errors: int
    first_error: dict[str, int]  # kind -> number of its first error (pan:K:)
    complete: bool
    output: str


def parse_pan(output: str) -> PanReport:
    def num(pattern, default=None):
        m = re.search(pattern, output, re.M)
        if m is None:
            if default is None:
                raise SpinError(f"cannot read pan's report ({pattern!r} not found):\n{output[-2000:]}")
            return default
        return int(m.group(1))

    first: dict[str, int] = {}
    for m in _ERROR_LINE.finditer(output):
        k, msg = int(m.group(1)), m.group(2)
        for kind, rx in _KINDS:
            if rx.search(msg):
                first.setdefault(kind, k)
                break
        else:
            first.setdefault("other: " + msg, k)
    complete = ("max search depth too small" not in output and "out of memory" not in output
                and "Search not completed" not in output)
    return PanReport(
        stored=num(r"^\s*(\d+) states, stored"),
        matched=num(r"^\s*(\d+) states, matched"),
        transitions=num(r"^\s*(\d+) transitions \(= stored\+matched\)"),
        atomic_steps=num(r"^\s*(\d+) atomic steps", 0),
        depth=num(r"depth reached (\d+)"),
        errors=num(r"errors: (\d+)"),
        first_error=first,
        complete=complete,
        output=output,
    )


@dataclass
class SpinResult:
    """SPIN's exhaustive search of one exported model."""

    model: PromelaModel
    report: PanReport
    deadlocks: int  # invalid end states (0 when none was reported)
    compile_seconds: float
    search_seconds: float
    workdir: str | None  # kept only when asked
    traces: dict[str, dict] = field(default_factory=dict)  # trace property -> trace (when asked)

    @property
    def states(self) -> int:
        return self.report.stored

    @property
    def transitions(self) -> int:
        return self.report.transitions

    @property
    def complete(self) -> bool:
        return self.report.complete

    def verdicts(self) -> dict[str, Verdict]:
        """The verdict of every check of the model (``deadlock`` included): REFUTED where pan reported
        an error, else HOLDS when the search completed, UNKNOWN when it did not."""
        otherwise = Verdict.HOLDS if self.complete else Verdict.UNKNOWN
        return {c: (Verdict.REFUTED if c in self.report.first_error else otherwise) for c in self.model.checks}

    def problems(self) -> list[str]:
        """Errors that are not property violations: a table miss or an unknown message."""
        return [k for k in self.report.first_error if k == "table_complete" or k.startswith("other")]


class _Workdir:
    def __init__(self, keep: str | None):
        self.keep = keep
        if keep:
            os.makedirs(keep, exist_ok=True)
            self.path = keep
        else:
            self._tmp = tempfile.TemporaryDirectory(prefix="minsum-spin-")
            self.path = self._tmp.name

    def close(self):
        if not self.keep:
            self._tmp.cleanup()


def _run(cmd, cwd, timeout=None) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise SpinError(f"{' '.join(cmd)} timed out after {timeout} s") from None


def _hash_bits(expected: int) -> int:
    bits = 16
    while (1 << bits) < 2 * expected and bits < 28:
        bits += 1
    return bits


class Compiled:
    """A model compiled to ./pan in a working directory; searches can be repeated."""

    def __init__(self, model: PromelaModel, keep: str | None = None, optimize: str = "-O0", timeout: float | None = None):
        spin, gcc = require_tools()
        self.model = model
        self.timeout = timeout
        self.pml = "model.pml"
        self.dir = None
        try:
            self.dir = _Workdir(keep)
            with open(os.path.join(self.dir.path, self.pml), "w", encoding="utf-8") as f:
                f.write(model.text)
        except OSError as e:  # a --keep folder that cannot hold files (a pseudo file system, a full disk)
            self.close()
            raise InputError(f"cannot write the model into {keep or 'a temporary folder'}: {e.strerror or e}") from None
        t0 = time.perf_counter()
        r = _run([spin, "-a", self.pml], self.dir.path, timeout)
        if r.returncode != 0 or not os.path.exists(os.path.join(self.dir.path, "pan.c")):
            self.close()
            raise SpinError(f"spin -a failed:\n{r.stdout}{r.stderr}")
        r = _run([gcc, optimize, "-DSAFETY", "-DNOREDUCE", "-w", "-o", "pan", "pan.c"], self.dir.path, timeout)
        if r.returncode != 0:
            self.close()
            raise SpinError(f"gcc failed on pan.c:\n{r.stderr[-3000:]}")
        self.compile_seconds = time.perf_counter() - t0
        expected = model.exploration.n_states if model.exploration is not None else 1 << 20
        self.hash = f"-w{_hash_bits(expected)}"
        self.depth = max(10_000, 20 * expected)
        self.spin = spin

    def pan(self, *flags: str) -> str:
        r = _run(["./pan", f"-m{self.depth}", self.hash, "-n", *flags], self.dir.path, self.timeout)
        if r.returncode not in (0, 1) or "states, stored" not in r.stdout:
            raise SpinError(f"pan failed (exit {r.returncode}):\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
        return r.stdout

    def search(self) -> tuple[PanReport, int, float]:
        t0 = time.perf_counter()
        rep = parse_pan(self.pan("-c0"))
        if not rep.complete and "max search depth too small" in rep.output:
            self.depth *= 20
            rep = parse_pan(self.pan("-c0"))
        deadlocks = 0
        if DEADLOCK in rep.first_error:
            deadlocks = parse_pan(self.pan("-c0", "-A")).errors
        return rep, deadlocks, time.perf_counter() - t0

    def trail_steps(self, error_number: int) -> list[Step]:
        """The steps of the trail of pan's error number ``error_number``."""
        trail = os.path.join(self.dir.path, self.pml + ".trail")
        if os.path.exists(trail):
            os.remove(trail)
        self.pan(f"-c{error_number}")
        if not os.path.exists(trail):
            raise SpinError(f"pan wrote no trail for error {error_number}")
        r = _run([self.spin, "-t", "-B", self.pml], self.dir.path, self.timeout)
        return parse_steps(r.stdout)

    def close(self):
        if self.dir is not None:
            self.dir.close()


_STEP = re.compile(r"@@ (look|move|stop) (-?\d+)(?: (-?\d+))?(?: (-?\d+))?")


def parse_steps(sim_output: str) -> list[Step]:
    """The ``@@`` lines of a ``spin -t`` replay, as steps."""
    steps = []
    for line in sim_output.splitlines():
        m = _STEP.search(line)
        if m is None:
            continue
        action, a, b, c = m.group(1), m.group(2), m.group(3), m.group(4)
        if action == "look":
            steps.append(Step("look", int(a), int(b), int(c)))
        elif action == "move":
            steps.append(Step("move", int(a), to=int(b)))
        else:
            steps.append(Step("stop", int(a)))
    return steps


def check_model(model: PromelaModel, keep: str | None = None, traces: bool = False,
                optimize: str = "-O0", timeout: float | None = None) -> SpinResult:
    """Compile and search ``model`` exhaustively; with ``traces``, translate one trail per violated property."""
    comp = Compiled(model, keep=keep, optimize=optimize, timeout=timeout)
    try:
        rep, deadlocks, secs = comp.search()
        result = SpinResult(model, rep, deadlocks, comp.compile_seconds, secs, keep)
        if traces:
            for kind, k in rep.first_error.items():
                if kind in TRACE_PROPERTY:
                    result.traces[TRACE_PROPERTY[kind]] = steps_to_trace(model, comp.trail_steps(k), kind)
        return result
    finally:
        comp.close()


# --- trails to traces --------------------------------------------------------


def _rounds(steps: list[Step]) -> list[tuple[int, int]]:
    """[start, end) of each synchronous round (its Looks, then its moves and stops)."""
    out = []
    k = 0
    while k < len(steps):
        j = k
        while j < len(steps) and steps[j].action == "look":
            j += 1
        while j < len(steps) and steps[j].action != "look":
            j += 1
        out.append((k, j))
        k = j
    return out


def steps_to_trace(model: PromelaModel, steps: list[Step], kind: str) -> dict:
    """A ``minsum-verify/trace@1`` trace of a SPIN trail (``kind``: the model check that failed)."""
    s = model.settings
    e = model.exploration
    oracle = e.oracle
    sem = Semantics(oracle.spec, s.scheduler, s.rigid, s.delta)
    prop = TRACE_PROPERTY[kind]
    steps = list(steps)
    if prop == "target_invariance" and sem.scheduler != "async" and model.polygon is not None:
        # All Looks of a round see the same configuration, so their order is free: put an offending one last.
        a, b = _rounds(steps)[-1]
        looks = [st for st in steps[a:b] if st.action == "look"]
        bad = [st for st in looks if st.target not in set(model.polygon)]
        if bad:
            rest = [st for st in looks if st is not bad[0]] + [bad[0]]
            steps[a:a + len(looks)] = rest
    state = initial_state(model.start)
    states = [state]
    for st in steps:
        try:
            state = apply_step(sem, state, st)
        except ValueError as err:
            raise SpinError(f"the SPIN trail does not follow the semantics: {err}") from None
        states.append(state)
    dstars = [oracle.d_star(positions_of(x)) if len(set(positions_of(x))) == len(x) else None for x in states]
    polygon = list(model.polygon) if model.polygon is not None else None
    detail = dict(real_violation(prop, sem, oracle, model.start, states, steps, polygon, None, {}), found_by="spin")
    return trace_dict(sem, s.algorithm, prop, model.start, steps, states, None, polygon, dstars, detail)


# --- the cross-check ---------------------------------------------------------


@dataclass
class CrossCheck:
    """SPIN against the explorer (no symmetry reduction) on one start."""

    model: PromelaModel
    spin: SpinResult
    expected_transitions: int
    rows: list[tuple[str, Verdict, Verdict]]  # (check, SPIN verdict, explorer verdict)
    replays: dict[str, str]  # trace property -> "ok" or the ReplayError message
    mismatches: list[str]

    @property
    def agree(self) -> bool:
        return not self.mismatches


def explorer_verdicts(model: PromelaModel) -> dict[str, Verdict]:
    """The explorer's verdicts on the model's checks; ``deadlock`` is the deadlock part of terminates."""
    e = model.exploration
    v = e.verdicts()
    v[DEADLOCK] = Verdict.REFUTED if e.deadlocks else (Verdict.HOLDS if e.complete else Verdict.UNKNOWN)
    return {c: v[c] for c in model.checks}


def crosscheck(model: PromelaModel, keep: str | None = None, trails: bool = True,
               optimize: str = "-O0", timeout: float | None = None) -> CrossCheck:
    """Run SPIN on ``model`` and compare states, transitions and verdicts with the explorer's."""
    from scheduler_explorer.codecs.trace import ReplayError, replay

    e = model.exploration
    res = check_model(model, keep=keep, traces=trails, optimize=optimize, timeout=timeout)
    exp_trans = model.expected_transitions
    mism = []
    if not res.complete:
        mism.append("SPIN's search did not complete")
    if res.states != e.n_states:
        mism.append(f"states: SPIN stored {res.states}, the explorer has {e.n_states} "
                    f"(a recount from the semantics gives {model.expected_states})")
    if res.transitions != exp_trans:
        mism.append(f"transitions: SPIN {res.transitions}, expected {exp_trans} from the semantics")
    if res.deadlocks != e.deadlocks:
        mism.append(f"deadlock states: SPIN {res.deadlocks} invalid end states, the explorer {e.deadlocks} deadlocks")
    for p in res.problems():
        mism.append(f"SPIN reports {p!r}: the model's tables miss a configuration or pan said something unexpected")
    sv, ev = res.verdicts(), explorer_verdicts(model)
    rows = [(c, sv[c], ev[c]) for c in model.checks]
    for c, a, b in rows:
        if a != b:
            mism.append(f"{c}: SPIN {a}, explorer {b}")
    replays = {}
    for prop, tr in res.traces.items():
        try:
            replay(tr)
            replays[prop] = "ok"
        except (ReplayError, InputError) as err:
            replays[prop] = str(err)
            mism.append(f"SPIN's {prop} trail does not replay: {err}")
    return CrossCheck(model, res, exp_trans, rows, replays, mism)
