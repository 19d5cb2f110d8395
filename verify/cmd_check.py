"""``verify check --n N``: which of the paper's claims hold for n robots, and where the others fail."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import time

from model.errors import InputError
from model.verdicts import WORDS, Verdict
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES
from scheduler_explorer.loops.settings import choose_loop
from scheduler_explorer.sweeps.sweep import KernelNote
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from verify.args import algorithm_names, positive_int, positive_seconds, property_list, robot_count
from scheduler_explorer.sweeps.ladder import check_ladder
from verify.check import (
    MAX_STARTS, Count, Z3Progress, default_segment_length, default_ticks, estimate_work, run_check,
    split_jobs,
)
from verify.compare import run_compare
from verify.cli import interrupted
from verify.common import (
    add_semantics_arguments, cannot_write, check_output_dir, check_output_file, load_json, read_text,
    settings_from_args,
)
from verify.jsonout import dumps
from verify.junit import junit_xml
from verify.ledger import ROW_IDS
from verify.report import compare_text, ledger_text, write_compare_report, write_report
from verify.synthesis_files import write_decision


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "check", help="the claims ledger for n robots: enumeration, exploration and Z3, with a report",
        description="Checks every claim of the paper for n robots: every start on the circle (and segment) is "
                    "classified and explored under the scheduler, and the Z3 claims are run. Prints the claims "
                    "ledger and writes a report directory.",
        epilog="exit codes: 0 every claim holds (or, with --expect, every verdict is as expected; with --properties, "
               "every claim whose properties were all asked), 1 otherwise, 2 bad usage or input")
    p.add_argument("--n", type=robot_count, required=True, help="number of robots (at least 2)")
    p.add_argument("--ticks", type=positive_int, help="ticks of the circle (default 4n)")
    p.add_argument("--segment-length", type=positive_int, help="length of the segment (default 2n)")
    add_semantics_arguments(p)
    p.add_argument("--no-proofs", action="store_true", help="skip the Z3 claims")
    p.add_argument("--timeout", type=positive_seconds, default=60.0, help="Z3 timeout per claim in seconds (default 60)")
    p.add_argument("--out", default="verify-report", help="report directory (default ./verify-report)")
    p.add_argument("--jobs", type=positive_int, default=1,
                   help="busy processes in all (default 1): with Z3, half solve and the rest explore; --jobs 1 "
                        "explores, then solves; more than %d per core is refused without --force" % JOBS_PER_CORE)
    p.add_argument("--backend", choices=("process", "dask"), default="process", help="how --jobs workers run (default process)")
    p.add_argument("--scheduler-address", help="address of a running Dask scheduler (with --backend dask)")
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES, help="state bound per start (default %(default)s); hitting it makes verdicts unknown")
    p.add_argument("--json", action="store_true", help="print report.json's claims to stdout instead of the ledger")
    p.add_argument("--junit", metavar="FILE", help="also write the ledger as JUnit XML: one test case per claim, "
                                                  "REFUTED a failure, UNKNOWN skipped")
    p.add_argument("--expect", metavar="FILE", help="JSON (or TOML) mapping claim id -> expected verdict; exit 0 exactly when all match")
    p.add_argument("--solvability", action="store_true",
                   help="also decide every start's solvability by any algorithm (verify synthesize): rows solvable:I1'' "
                        "... solvable:I6, and thm-main's impossibility half; tables and certificates in OUT/synthesis/")
    p.add_argument("--synthesis-timeout", type=positive_seconds, default=120.0, metavar="S",
                   help="with --solvability: seconds per synthesis problem (default 120)")
    p.add_argument("--properties", type=property_list, default=PROPERTY_NAMES, metavar="P,P",
                   help="only these explorer properties decide the explored claims (default all); a claim that "
                        "needs another one is refuted by those asked or UNKNOWN, and leaves the exit code alone")
    p.add_argument("--ladder", type=positive_int, default=1, metavar="K",
                   help="also explore every circle start scaled by k onto k*M ticks, k = 2..K (the refinement ladder, "
                        "docs/real-circle.md): verdicts per rung in report.json, stability in the ledger; default 1, none")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--force", action="store_true",
                   help=f"run even when the estimate says the check is too big (more than {MAX_STARTS:,} starts, "
                        "Z3 queries too large to build, or more memory than the machine has)")
    return p


def load_expect(path: str) -> dict[str, Verdict]:
    if path.endswith(".toml"):
        import tomllib

        try:
            data = tomllib.loads(read_text(path, "TOML"))
        except tomllib.TOMLDecodeError as e:
            raise InputError(f"{path} is not TOML: {e}") from None
        except RecursionError:
            raise InputError(f"{path} is not TOML that can be read: nested too deeply") from None
    else:
        data = load_json(path)
    if isinstance(data, dict) and "claims" in data and isinstance(data["claims"], dict):
        data = data["claims"]
    if not isinstance(data, dict):
        raise InputError(f"{path} must map claim ids to verdicts")
    out = {}
    for k, v in data.items():
        if k not in ROW_IDS:
            raise InputError(f"{path}: unknown claim id '{k}'")
        try:
            out[k] = Verdict.from_word(v)
        except ValueError:
            raise InputError(f"{path}: verdict for {k} must be {', '.join(WORDS[:-1])} or {WORDS[-1]}, got {v!r}") from None
    return out


# The first starts of a sweep are the slow ones: each new class of configurations is decided once and
# cached, and the later starts reuse what the first ones paid for.  An estimate from the first starts was
# 50 times too long (387 s left on an 8 s run, 9,708 s at n = 6).  So there is none before a tenth of the
# starts (and ETA_MIN_STARTS) is done, and then it goes by the rate of the latest half of the finished
# starts, which the cache no longer slows down.
ETA_MIN_FRACTION = 0.1
ETA_MIN_STARTS = 20


class Progress:
    """A progress line on stderr: starts done, states explored, rate and time left; the solver's queries."""

    def __init__(self, err, enabled: bool):
        self.err, self.enabled = err, enabled
        self.tty = enabled and hasattr(err, "isatty") and err.isatty()
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.states = 0
        self.label = None
        self.shown = None  # the label of the last line printed: a new phase shows at once
        self.times: list[float] = []  # when each start of the current sweep finished
        self.t_next = self.t0  # a sweep starts when the previous one ended, not at its first result
        self.open_line = 0  # on a terminal: the length of the line that waits for its newline

    def __call__(self, label, done, total, r):
        if not self.enabled:
            return
        now = time.perf_counter()
        if isinstance(r, KernelNote):  # the kernel runs next: a line to keep when it compiles, none when it loads
            self.warm_kernel(label)
            return
        if isinstance(r, Z3Progress):
            if self._due(label, done, total, now):
                self._line(self._z3_line(label, done, total, r), done == total)
            return
        if label != self.label:
            self.label, self.t_label, self.states, self.times = label, self.t_next, 0, []
        self.states += r.states
        self.times.append(now)
        if done == total:
            self.t_next = now
        if not self._due(label, done, total, now):
            return
        el = now - self.t_label
        rate = self.states / el if el > 0 else 0.0
        left = self.time_left(done, total, now)
        line = (f"{label:8} [{_bar(done, total)}] {done}/{total} starts, {self.states} states, {rate:,.0f} states/s"
                + (f", {el:.0f} s" if done == total else "" if left is None else f", about {left:.0f} s left"))
        self._line(line, done == total)

    def warm_kernel(self, label) -> None:
        """Has the compiled kernel compiled or loaded now, with a line of its own when it compiles."""
        from scheduler_explorer.sweeps.warm_up import COMPILE_NOTICE, warm_up

        def announce():
            if self.enabled:
                self.end()
                self._line(f"{label:8} {COMPILE_NOTICE}", True)

        warm_up(announce)

    def time_left(self, done: int, total: int, now: float) -> float | None:
        """Seconds left in the current sweep, or None while the rate so far says too little (see ETA_MIN_FRACTION)."""
        if done >= total:
            return None
        if done < max(ETA_MIN_STARTS, ETA_MIN_FRACTION * total) or len(self.times) < done:
            return None
        half = done // 2
        since = now - self.times[half - 1]
        return (total - done) * since / (done - half) if since > 0 else None

    @staticmethod
    def _z3_line(label, done, total, r) -> str:
        waiting = ""
        if r.pending:
            more = len(r.pending) - 3
            waiting = "; waiting for " + ", ".join(r.pending[:3]) + (f" and {more} more" if more > 0 else "")
        return f"{label:8} [{_bar(done, total)}] {done}/{total} queries done, {r.seconds:.0f} s{waiting}"

    def _due(self, label, done, total, now) -> bool:
        if done != total and label == self.shown and now - self.last < (0.2 if self.tty else 5.0):
            return False
        self.last, self.shown = now, label
        return True

    def _line(self, line: str, final: bool) -> None:
        if not self.tty:
            print(line, file=self.err, flush=True)
            return
        # padded over what is left of a longer line before it
        print("\r" + line.ljust(self.open_line), end="\n" if final else "", file=self.err, flush=True)
        self.open_line = 0 if final else len(line)

    def end(self) -> None:
        """Ends a terminal's unfinished line, so that what follows starts a line of its own."""
        if self.open_line:
            print(file=self.err, flush=True)
            self.open_line = 0


def _bar(done: int, total: int, width: int = 24) -> str:
    full = int(width * done / total) if total else width
    return "#" * full + "-" * (width - full)


# --jobs above this many processes per core only adds switching and memory: refused without --force
JOBS_PER_CORE = 4


def _mapper_factory(args):
    # --jobs is the total: the process pool explores with its share (``split_jobs``), a Dask cluster with all
    jobs = args.jobs if args.backend == "dask" else split_jobs(args.jobs, not args.no_proofs)[0]
    if jobs == 1 and args.backend == "process":
        return None
    try:
        from scheduler_explorer.sweeps.parallel import make_mapper
    except ImportError:
        make_mapper = None
    if make_mapper is not None:
        return lambda: make_mapper(jobs, args.backend, args.scheduler_address)
    if args.backend == "dask":
        raise InputError("the dask backend is not available in this installation")

    @contextlib.contextmanager
    def pool():
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(jobs) as ex:
            class M:
                @staticmethod
                def map(fn, items):
                    return ex.map(fn, items, chunksize=8)
            yield M()
    return pool


def _count(c: Count, unit: str = "") -> str:
    return c.text(unit)


def _gib(c: Count) -> str:
    if c.exact is not None and c.exact < 10 ** 15:
        return f"{c.exact / 2 ** 30:.1f} GiB"
    return _count(Count(None, c.log10 - 30 * math.log10(2)), " GiB")


def refuse_if_too_big(n: int, ticks: int, seg: int, max_states: int, proofs: bool) -> None:
    """InputError with the estimate when the check would take too long or too much memory to be meant."""
    w = estimate_work(n, ticks, seg, max_states, proofs)
    over = w.over()
    if not over:
        return
    z3 = f"; Z3 queries of {_count(w.z3_cases)} cases" if w.z3_cases is not None else ""
    raise InputError(
        f"n = {n} at {ticks} ticks is too big to check: {_count(w.circle_starts)} circle and {_count(w.segment_starts)} "
        f"segment starts, up to {_count(w.states_at_most)} states (at most {max_states:,} a start), "
        f"{_gib(w.table_bytes)} of memory for the starts and up to {w.bound_bytes / 2 ** 30:.1f} GiB a worker at the "
        f"state bound{z3}; that is {' and '.join(over)} (--force runs it anyway)")


def _resolved(args, n: int, ticks: int, seg: int, settings, algorithm: str) -> list[str]:
    """The command line that reruns a comparison with every default spelled out (run.txt)."""
    return (["check", "--n", str(n), "--ticks", str(ticks), "--segment-length", str(seg), "--scheduler", settings.scheduler,
             "--delta", str(settings.delta), "--algorithm", algorithm]
            + (["--rigid"] if settings.rigid else [])
            + [x for k, v in settings.algorithm.options.items() for x in ("--option", f"{k}={v}")]
            + (["--no-proofs"] if args.no_proofs else ["--timeout", str(args.timeout)])
            + ["--max-states", str(args.max_states), "--out", args.out])


def _run_compare(args, out, err, n: int, ticks: int, seg: int, names: list[str]) -> int:
    """``--algorithm A,B``: every algorithm on the same starts, one ledger with a column each."""
    for flag, given in (("--expect", args.expect), ("--junit", args.junit)):
        if given is not None:
            raise InputError(f"{flag} takes the ledger of one algorithm, not of {len(names)} side by side")
    settings = [settings_from_args(argparse.Namespace(**{**vars(args), "algorithm": name}), "circle", ticks=ticks)
                for name in names]
    check_output_dir(args.out, "--out")
    if not args.force:
        refuse_if_too_big(n, ticks, seg, args.max_states, not args.no_proofs)
    progress = Progress(err, not args.quiet)
    mappers = _mapper_factory(args)
    if mappers is not None and any(choose_loop(s, n, ticks) == "numba" for s in settings):
        progress.warm_kernel("circle")  # as run does: once here, not in every worker
    cmp = run_compare(n, ticks, seg, settings, jobs=args.jobs, proofs=not args.no_proofs, timeout=args.timeout,
                      progress=progress, mapper_factory=mappers, properties=args.properties)
    progress.end()
    # The options are the first algorithm's; the repaired one takes none, so the others' are the defaults.
    resolved = _resolved(args, n, ticks, seg, settings[0], ",".join(names))
    try:
        report = write_compare_report(cmp, args.out, resolved)
    except OSError as e:
        raise cannot_write(e.filename or args.out, e) from None
    if args.json:
        print(dumps({k: report[k] for k in ("n", "ticks", "algorithms", "complete", "claims", "solved", "seconds")}), file=out)
    else:
        print(compare_text(cmp), file=out)
        total = sum(r.seconds.get("total", 0.0) for r in cmp.results)
        print(f"\nreport: {args.out}/report.md (wall time {total:.1f} s)", file=out)
    if cmp.interrupted:
        print(interrupted("check"), file=err)
        return 130
    return 0 if all(c.verdict is Verdict.HOLDS for r in cmp.results for c in r.claims) else 1


def run(args, out, err) -> int:
    if args.scheduler_address is not None and args.backend != "dask":
        raise InputError("--scheduler-address names a Dask scheduler: it is used only with --backend dask")
    cores = os.cpu_count() or 1
    if args.backend == "process" and args.jobs > JOBS_PER_CORE * cores and not args.force:
        raise InputError(f"--jobs {args.jobs} is more than {JOBS_PER_CORE} processes per core on {cores} core(s): "
                         f"give at most {JOBS_PER_CORE * cores}, or --force")
    n = args.n
    ticks = args.ticks or default_ticks(n)
    if ticks % n:
        raise InputError(f"n = {n} does not divide the tick count {ticks}")
    seg = args.segment_length or default_segment_length(n)
    if seg % (2 * n):
        raise InputError(f"the segment length {seg} is not a multiple of 2n = {2 * n}")
    names = algorithm_names(args.algorithm)
    if len(names) > 1:
        if args.solvability:  # it does not depend on the algorithm: one run says it for all of them
            raise InputError("--solvability decides what any algorithm can do: run it without a list of algorithms")
        if args.ladder > 1:
            raise InputError("--ladder takes one algorithm, not a list")
        return _run_compare(args, out, err, n, ticks, seg, names)
    expect = load_expect(args.expect) if args.expect else None
    settings = settings_from_args(args, "circle", ticks=ticks)
    check_ladder(args.ladder, settings)
    check_output_dir(args.out, "--out")
    if args.junit is not None:  # an empty name is refused, not ignored
        check_output_file(args.junit, "--junit")
    if not args.force:
        refuse_if_too_big(n, ticks, seg, args.max_states, not args.no_proofs)
    progress = Progress(err, not args.quiet)
    mappers = _mapper_factory(args)
    if mappers is not None and choose_loop(settings, n, args.ladder * ticks) == "numba":
        progress.warm_kernel("circle")  # here, once: else every worker compiles it, unannounced
    note = None if args.quiet else (lambda text: print(f"synthesis: {text}", file=err, flush=True))
    res = run_check(n, ticks, seg, settings, jobs=args.jobs, proofs=not args.no_proofs, timeout=args.timeout,
                    progress=progress, mapper_factory=mappers,
                    solvability=args.synthesis_timeout if args.solvability else None, synthesis_progress=note,
                    ladder=args.ladder, properties=args.properties)
    progress.end()
    resolved = (["check", "--n", str(n), "--ticks", str(ticks), "--segment-length", str(seg), "--scheduler", settings.scheduler,
                 "--delta", str(settings.delta), "--algorithm", settings.algorithm.name]
                + (["--rigid"] if settings.rigid else [])
                + [x for k, v in settings.algorithm.options.items() for x in ("--option", f"{k}={v}")]
                + (["--no-proofs"] if args.no_proofs else ["--timeout", str(args.timeout)])
                + ["--max-states", str(args.max_states), "--out", args.out])
    if args.solvability:
        resolved += ["--solvability", "--synthesis-timeout", str(args.synthesis_timeout)]
    if args.ladder > 1:
        resolved += ["--ladder", str(args.ladder)]
    if args.properties != PROPERTY_NAMES:
        resolved += ["--properties", ",".join(args.properties)]
    try:
        if res.solvability is not None:
            write_decision(res.solvability, os.path.join(args.out, "synthesis"))
        report = write_report(res, args.out, resolved)
    except OSError as e:
        raise cannot_write(e.filename or args.out, e) from None
    if args.junit is not None:
        try:
            os.makedirs(os.path.dirname(args.junit) or ".", exist_ok=True)
            with open(args.junit, "w", encoding="utf-8") as f:
                f.write(junit_xml(res))
        except OSError as e:
            raise cannot_write(args.junit, e) from None
    if args.json:
        print(dumps({"n": n, "ticks": ticks, "complete": not res.interrupted, "claims": report["claims"],
                     "classes": report["classes"], "seconds": res.seconds}), file=out)
    else:
        print(ledger_text(res), file=out)
        print(f"\nreport: {args.out}/report.md (wall time {res.seconds['total']:.1f} s)", file=out)
    if res.interrupted:  # Ctrl-C: what finished is reported above, and the exit code says it stopped early
        print(interrupted("check"), file=err)
        return 130
    if expect is not None:
        diffs = [(c.spec.id, expect[c.spec.id], c.verdict) for c in res.claims if c.spec.id in expect and expect[c.spec.id] is not c.verdict]
        missing = [k for k in expect if k not in {c.spec.id for c in res.claims}]
        for cid, want, got in diffs:
            print(f"expectation differs: {cid}: expected {want.word}, got {got.word}", file=err)
        for cid in missing:
            print(f"expectation differs: {cid}: expected {expect[cid].word}, not checked", file=err)
        return 0 if not diffs and not missing and not res.interrupted else 1
    return 0 if all(c.verdict is Verdict.HOLDS for c in res.claims if c.asked) and not res.interrupted else 1
