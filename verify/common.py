"""Options shared by explore, check and export-promela, and turning them into settings."""

from __future__ import annotations

import fnmatch
import json
import os
import tempfile

from model.errors import InputError
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES, ExploreSettings
from scheduler_explorer.domain.semantics import SCHEDULERS
from verify.args import add_algorithm_argument, algorithm_from_args, positive_int


def add_semantics_arguments(p) -> None:
    p.add_argument("--scheduler", choices=SCHEDULERS, default="async", help="adversarial scheduler (default async)")
    p.add_argument("--rigid", action="store_true", help="moves are rigid: no robot is stopped before its destination")
    p.add_argument("--delta", type=positive_int, default=1, help="rigidity δ in ticks: a stopped robot has moved at least this far (default 1)")
    add_algorithm_argument(p)


def settings_from_args(args, domain: str, reduction: str = "fast", ticks: int | None = None) -> ExploreSettings:
    """The settings of the semantics options; ``ticks`` (the circle's, or the segment's length): also
    refuse a δ no move can reach."""
    if ticks is not None:
        check_delta(args.delta, ticks)
    alg = algorithm_from_args(args)
    if domain == "segment" and alg.circle_only:
        raise InputError(f"--segment: {alg.circle_only}")
    return ExploreSettings(alg, domain, args.scheduler, args.rigid, args.delta, reduction,
                           cache=True, max_states=getattr(args, "max_states", DEFAULT_MAX_STATES))


def check_delta(delta: int, ticks: int) -> None:
    """InputError for a δ of ``ticks`` or more: no move is that long, so every stop would be refused
    and the run would silently be rigid."""
    if delta >= ticks:
        raise InputError(f"--delta {delta} is not less than the {ticks} ticks: no move is that long "
                         "(for moves that are never stopped early, use --rigid)")


def run_folder(domain: str, ticks: int, positions, settings: ExploreSettings, ladder: int = 1) -> str:
    """The folder name of one explore run inside --out: the start and everything that changes its answer
    (scheduler, δ or rigid, algorithm, the options that differ from their defaults, no reduction, the ladder),
    so that two runs into one --out never mix their traces or their report.html."""
    from model.algorithms.options import OPTIONS

    alg = settings.algorithm
    name = alg.name[len("table:"):].rsplit("/", 1)[-1].removesuffix(".json") if alg.name.startswith("table:") else alg.name
    parts = [domain, f"m{ticks}", "_".join(map(str, positions)), settings.scheduler,
             "rigid" if settings.rigid else f"delta{settings.delta}", ("table-" if alg.name.startswith("table:") else "") + name]
    parts += [f"{k}={v}" for k, v in sorted(alg.options.items()) if k in OPTIONS and OPTIONS[k].default != v]
    if settings.reduction == "none":
        parts.append("no-reduction")
    if ladder > 1:
        parts.append(f"ladder{ladder}")
    return "".join(ch if ch.isalnum() or ch in "-_=." else "_" for ch in "-".join(parts))


def _trace_name(domain: str, ticks, start: str, prop: str) -> str:
    return f"{domain}-m{ticks}-{start}-{prop}.json"


def trace_filename(trace: dict) -> str:
    """The file name of a ``trace@1`` trace: domain, ticks, start and property (circle-m16-0_1_3_5-min_sum.json).
    The one place that forms it; ``trace_file_patterns`` matches it."""
    return _trace_name(trace["domain"], trace["ticks"], "_".join(str(x) for x in trace["initial"]), trace["property"])


def trace_file_patterns() -> tuple[str, ...]:
    """Shell patterns (``glob``, ``fnmatch``) that together match every name ``trace_filename`` gives: what
    an earlier run's traces are found by before a new run replaces them."""
    return tuple(_trace_name(domain, "*", "*", "*") for domain in ("circle", "segment"))


def is_trace_filename(name: str) -> bool:
    """Whether ``name`` (a file name, no folder) is one ``trace_filename`` can give."""
    return any(fnmatch.fnmatchcase(name, p) for p in trace_file_patterns())


def write_json(path: str, obj) -> None:
    try:
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(obj, f, indent=1)
            f.write("\n")
    except OSError as e:
        raise cannot_write(path, e) from None


def cannot_write(path: str, e: OSError) -> InputError:
    """What a write that failed after the checks (a full disk, a folder removed meanwhile) says."""
    return InputError(f"cannot write {path}: {e.strerror or e}")


def _require_name(path: str, what: str) -> str:
    """``path`` normalised; InputError if it is empty or no file system would take it (a NUL byte)."""
    if not path:
        raise InputError(f"{what} is empty: give a name")
    if "\0" in path:
        raise InputError(f"{what} {path!r} is not a file name: it contains a NUL character")
    return os.path.normpath(path)


def _nearest_existing(path: str) -> str:
    """``path`` or the closest of its ancestors that exists (as the user wrote it, never made absolute)."""
    probe = path
    while not os.path.lexists(probe):
        parent = os.path.dirname(probe)
        if parent in ("", probe):
            return parent or "."
        probe = parent
    return probe


def _require_writable_folder(probe: str, path: str, option: str) -> None:
    if not os.path.isdir(probe):
        where = f"{option} {path} is" if probe == path else f"{option} {path}: {probe} is"
        raise InputError(f"{where} a file, not a folder")
    where = 'the current folder' if probe == '.' else probe
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in {where} (permission denied)")
    # os.access answers from the mode bits: root passes it everywhere, and a folder such as /proc refuses
    # writes whatever its bits say.  Making (and removing) an empty folder there is the honest test.
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".verify-probe-", dir=probe))
    except OSError as e:
        raise InputError(f"{option} {path}: cannot write in {where} ({e.strerror or e})") from None


def check_output_dir(path: str, option: str) -> None:
    """InputError unless ``path`` is a folder this process can write into, or can be made one.

    Called before a run, so that a bad --out fails in a second, not after the run; it creates
    nothing (a run that finds nothing to write leaves no empty folder behind).
    """
    path = _require_name(path, option)
    _require_writable_folder(_nearest_existing(path), path, option)


def check_output_file(path: str, option: str) -> None:
    """InputError unless a file can be written at ``path`` (see ``check_output_dir``)."""
    path = _require_name(path, option)
    if os.path.isdir(path):
        raise InputError(f"{option} {path} is a folder, not a file")
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise InputError(f"{option} {path}: cannot write it (permission denied)")
    _require_writable_folder(_nearest_existing(os.path.dirname(path) or "."), path, option)


def read_text(path: str, fmt: str) -> str:
    """The text of the file ``path`` (UTF-8); InputError naming ``fmt`` (JSON, TOML) if it is not text."""
    _require_name(path, "the file name")
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(f"{path} is not {fmt}: byte {e.start} is not UTF-8 text") from None


def load_json(path: str):
    text = read_text(path, "JSON")
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{path} is not JSON: {e.msg} at line {e.lineno}") from None
    except (ValueError, RecursionError) as e:
        # json's other refusals: a number of more digits than int() takes, nesting deeper than the stack.
        raise InputError(f"{path} is not JSON that can be read: {str(e).splitlines()[0] if str(e) else type(e).__name__}") from None
