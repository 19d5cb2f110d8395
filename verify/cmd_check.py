"""``verify check --n N``: which of the paper's claims hold for n robots, and where the others fail."""

from __future__ import annotations

import argparse
import contextlib
import json
import time

from model.errors import InputError
from scheduler_explorer.explorer import DEFAULT_MAX_STATES
from verify.args import positive_int
from verify.check import default_segment_length, default_ticks, run_check
from verify.common import add_semantics_arguments, load_json, settings_from_args
from verify.jsonout import dumps
from verify.ledger import CLAIM_IDS, HOLDS, REFUTED, UNKNOWN
from verify.report import ledger_text, write_report


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "check", help="the claims ledger for n robots: enumeration, exploration and Z3, with a report",
        description="Checks every claim of the paper for n robots: every start on the circle (and segment) is "
                    "classified and explored under the scheduler, and the Z3 claims are run. Prints the claims "
                    "ledger and writes a report directory.",
        epilog="exit codes: 0 every claim holds (or, with --expect, every verdict is as expected), 1 otherwise, "
               "2 bad usage or input")
    p.add_argument("--n", type=positive_int, required=True, help="number of robots (at least 2)")
    p.add_argument("--ticks", type=positive_int, help="ticks of the circle (default 4n)")
    p.add_argument("--segment-length", type=positive_int, help="length of the segment (default 2n)")
    add_semantics_arguments(p)
    p.add_argument("--no-proofs", action="store_true", help="skip the Z3 claims")
    p.add_argument("--timeout", type=float, default=60.0, help="Z3 timeout per claim in seconds (default 60)")
    p.add_argument("--out", default="verify-report", help="report directory (default ./verify-report)")
    p.add_argument("--jobs", type=positive_int, default=1, help="worker processes for the exploration (default 1)")
    p.add_argument("--backend", choices=("process", "dask"), default="process", help="how --jobs workers run (default process)")
    p.add_argument("--scheduler-address", help="address of a running Dask scheduler (with --backend dask)")
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES, help="state bound per start (default %(default)s); hitting it makes verdicts unknown")
    p.add_argument("--json", action="store_true", help="print report.json's claims to stdout instead of the ledger")
    p.add_argument("--expect", metavar="FILE", help="JSON (or TOML) mapping claim id -> expected verdict; exit 0 exactly when all match")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    return p


def load_expect(path: str) -> dict[str, str]:
    if path.endswith(".toml"):
        import tomllib

        try:
            with open(path, "rb") as f:
                data = tomllib.load(f)
        except OSError as e:
            raise InputError(f"cannot read {path}: {e.strerror}") from None
        except tomllib.TOMLDecodeError as e:
            raise InputError(f"{path} is not TOML: {e}") from None
    else:
        data = load_json(path)
    if isinstance(data, dict) and "claims" in data and isinstance(data["claims"], dict):
        data = data["claims"]
    if not isinstance(data, dict):
        raise InputError(f"{path} must map claim ids to verdicts")
    out = {}
    for k, v in data.items():
        if k not in CLAIM_IDS:
            raise InputError(f"{path}: unknown claim id '{k}'")
        if v not in (HOLDS, REFUTED, UNKNOWN):
            raise InputError(f"{path}: verdict for {k} must be HOLDS, REFUTED or UNKNOWN, got {v!r}")
        out[k] = v
    return out


class Progress:
    """A progress line on stderr: starts done, states explored, rate and time left."""

    def __init__(self, err, enabled: bool):
        self.err, self.enabled = err, enabled
        self.tty = enabled and hasattr(err, "isatty") and err.isatty()
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.states = 0
        self.label = None
        self.t_next = self.t0  # a sweep starts when the previous one ended, not at its first result

    def __call__(self, label, done, total, r):
        if not self.enabled:
            return
        if label != self.label:
            self.label, self.t_label, self.states = label, self.t_next, 0
        self.states += r.states
        now = time.perf_counter()
        if done == total:
            self.t_next = now
        if done != total and now - self.last < (0.2 if self.tty else 5.0):
            return
        self.last = now
        el = now - self.t_label
        rate = self.states / el if el > 0 else 0.0
        left = el / done * (total - done) if done else 0.0
        width = 24
        bar = "#" * int(width * done / total) + "-" * (width - int(width * done / total))
        line = (f"{label:8} [{bar}] {done}/{total} starts, {self.states} states, {rate:,.0f} states/s, "
                f"{left:.0f} s left")
        if self.tty:
            print("\r" + line, end="\n" if done == total else "", file=self.err, flush=True)
        else:
            print(line, file=self.err, flush=True)


def _mapper_factory(args):
    if args.jobs == 1 and args.backend == "process":
        return None
    try:
        from scheduler_explorer.parallel import make_mapper
    except ImportError:
        make_mapper = None
    if make_mapper is not None:
        return lambda: make_mapper(args.jobs, args.backend, args.scheduler_address)
    if args.backend == "dask":
        raise InputError("the dask backend is not available in this installation")

    @contextlib.contextmanager
    def pool():
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(args.jobs) as ex:
            class M:
                @staticmethod
                def map(fn, items):
                    return ex.map(fn, items, chunksize=8)
            yield M()
    return pool


def run(args, out, err) -> int:
    n = args.n
    if n < 2:
        raise InputError("--n must be at least 2")
    ticks = args.ticks or default_ticks(n)
    if ticks % n:
        raise InputError(f"n = {n} does not divide the tick count {ticks}")
    seg = args.segment_length or default_segment_length(n)
    if seg % (2 * n):
        raise InputError(f"the segment length {seg} is not a multiple of 2n = {2 * n}")
    expect = load_expect(args.expect) if args.expect else None
    settings = settings_from_args(args, "circle")
    progress = Progress(err, not args.quiet)
    res = run_check(n, ticks, seg, settings, jobs=args.jobs, proofs=not args.no_proofs, timeout=args.timeout,
                    progress=progress, mapper_factory=_mapper_factory(args))
    resolved = (["check", "--n", str(n), "--ticks", str(ticks), "--segment-length", str(seg), "--scheduler", settings.scheduler,
                 "--delta", str(settings.delta), "--algorithm", settings.algorithm.name]
                + (["--rigid"] if settings.rigid else [])
                + [x for k, v in settings.algorithm.options.items() for x in ("--option", f"{k}={v}")]
                + (["--no-proofs"] if args.no_proofs else ["--timeout", str(args.timeout)])
                + ["--max-states", str(args.max_states), "--out", args.out])
    report = write_report(res, args.out, resolved)
    if args.json:
        print(dumps({"n": n, "ticks": ticks, "complete": not res.interrupted, "claims": report["claims"],
                     "classes": report["classes"], "seconds": res.seconds}), file=out)
    else:
        print(ledger_text(res), file=out)
        print(f"\nreport: {args.out}/report.md (wall time {res.seconds['total']:.1f} s)", file=out)
    if expect is not None:
        diffs = [(c.spec.id, expect[c.spec.id], c.verdict) for c in res.claims if c.spec.id in expect and expect[c.spec.id] != c.verdict]
        missing = [k for k in expect if k not in {c.spec.id for c in res.claims}]
        for cid, want, got in diffs:
            print(f"expectation differs: {cid}: expected {want}, got {got}", file=err)
        for cid in missing:
            print(f"expectation differs: {cid}: expected {expect[cid]}, not checked", file=err)
        return 0 if not diffs and not missing and not res.interrupted else 1
    return 0 if all(c.verdict == HOLDS for c in res.claims) and not res.interrupted else 1
