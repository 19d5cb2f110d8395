"""Options shared by explore, check and export-promela, and turning them into settings."""

from __future__ import annotations

import json
import os

from model.algorithms.options import parse_option_args
from model.algorithms.registry import ALGORITHMS, get_algorithm
from model.errors import InputError
from scheduler_explorer.explorer import DEFAULT_MAX_STATES, ExploreSettings
from scheduler_explorer.semantics import SCHEDULERS
from verify.args import positive_int


def add_semantics_arguments(p) -> None:
    p.add_argument("--scheduler", choices=SCHEDULERS, default="async", help="adversarial scheduler (default async)")
    p.add_argument("--rigid", action="store_true", help="moves are rigid: no robot is stopped before its destination")
    p.add_argument("--delta", type=positive_int, default=1, help="rigidity δ in ticks: a stopped robot has moved at least this far (default 1)")
    p.add_argument("--algorithm", default="paper", choices=sorted(ALGORITHMS), help="algorithm to check (default paper)")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE", help="interpretation option of the paper's pseudo-code (repeatable; see README)")


def settings_from_args(args, domain: str, reduction: str = "fast") -> ExploreSettings:
    alg = get_algorithm(args.algorithm, parse_option_args(args.option))
    return ExploreSettings(alg, domain, args.scheduler, args.rigid, args.delta, reduction,
                           cache=True, max_states=getattr(args, "max_states", DEFAULT_MAX_STATES))


def trace_filename(trace: dict) -> str:
    pos = "_".join(str(x) for x in trace["initial"])
    return f"{trace['domain']}-m{trace['ticks']}-{pos}-{trace['property']}.json"


def write_json(path: str, obj) -> None:
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")


def load_json(path: str):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path} is not JSON: {e.msg} at line {e.lineno}") from None
