"""Argument helpers shared by the commands."""

from __future__ import annotations

import argparse

from model.errors import InputError
from model.geometry import parse_numbers, ring_from_numbers, segment_from_numbers


def _at_least(lowest: int):
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
        if v < lowest:
            raise argparse.ArgumentTypeError(f"must be at least {lowest}, got {v}")
        return v
    return parse


positive_int = _at_least(1)
# The paper's claims need two robots; every --n says so in the same words, whatever it got.
robot_count = _at_least(2)


def positive_seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    # float() accepts nan and inf; neither is a time limit a solver can use.
    if not 0 < v < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return v


def add_start_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("positions", nargs="+", help="robot positions, comma separated: ticks with --ticks, else fractions of a turn (0,1/4,13/25)")
    p.add_argument("--ticks", type=positive_int, help="ticks of the circle (or length of the segment); positions are then ticks")
    p.add_argument("--segment", action="store_true", help="the robots are on the segment [0, ticks] instead of a circle")


def start_from_args(args):
    """The Ring or Segment the positional arguments describe (InputError if bad)."""
    values = parse_numbers(args.positions)
    if args.segment:
        return segment_from_numbers(values, args.ticks)
    return ring_from_numbers(values, args.ticks)


ALGORITHM_HELP = ("{builtins}; table:FILE, a decision table (model/algorithms/table.py gives the format); MODULE:NAME, "
                  "your own algorithm by import path, MODULE found as Python finds it or in the current folder "
                  "(docs/your-algorithm.md); or the name of an entry point of minsum_verify.algorithms; default paper")


def add_algorithm_argument(p: argparse.ArgumentParser, help: str | None = None) -> None:
    """``--algorithm`` and ``--option``, as every command that runs an algorithm takes them."""
    from model.algorithms.registry import ALGORITHMS

    p.add_argument("--algorithm", default="paper", metavar="NAME",
                   help=help or "algorithm to check: " + ALGORITHM_HELP.format(builtins=", ".join(sorted(ALGORITHMS))))
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                   help="interpretation option of the paper's pseudo-code (repeatable; see README)")


def algorithm_from_args(args, name: str | None = None):
    """The ``model.algorithms.registry.Algorithm`` of ``--algorithm`` (or ``name``) and ``--option``: a name
    the user typed, so a ``MODULE:NAME`` may be a file of the current folder (InputError, one line, if bad)."""
    from model.algorithms.options import parse_option_args
    from model.algorithms.registry import get_algorithm

    return get_algorithm(args.algorithm if name is None else name, parse_option_args(args.option), search_cwd=True)


def algorithm_names(text: str) -> list[str]:
    """``--algorithm`` as a list: ``paper,repaired`` names two algorithms to check side by side.

    A decision table's file name may hold a comma, so ``table:FILE`` is only ever the last name.
    """
    names, rest = [], text.strip()
    while rest:
        rest = rest.lstrip()
        if rest.startswith("table:"):
            names.append(rest)
            break
        head, sep, rest = rest.partition(",")
        names.append(head.strip())
        if sep and not rest:
            names.append("")
    if any(not n for n in names) or not names:
        raise InputError(f"--algorithm takes NAME or NAME,NAME,... with no empty name, got '{text}'")
    if len(set(names)) != len(names):
        raise InputError(f"--algorithm names an algorithm twice: '{text}'")
    return names


def option_defaults(p: argparse.ArgumentParser, *keep: str) -> dict[str, object]:
    """Every option of ``p`` (dest -> default) except --help and ``keep``: what ``refuse_given`` compares."""
    return {a.dest: a.default for a in p._actions if a.option_strings and a.dest not in ("help", *keep)}


def refuse_given(args, defaults: dict[str, object], reason: str) -> None:
    """InputError naming the options of ``defaults`` that were given (differ from their default): ``reason``
    says why they would be ignored, so that an ignored argument is refused rather than dropped silently."""
    given = [f"--{d.replace('_', '-')}" for d, v in defaults.items() if getattr(args, d, v) != v]
    if given:
        raise InputError(f"{', '.join(given)}: {reason}, so {'it' if len(given) == 1 else 'they'} would be ignored")


def property_list(text: str) -> tuple[str, ...]:
    """``--properties a,b,...``: property names of ``scheduler_explorer.domain.properties``, each once, in its order."""
    from scheduler_explorer.domain.properties import PROPERTY_NAMES

    names = [x.strip() for x in text.split(",")]
    bad = [x for x in names if x not in PROPERTY_NAMES]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"unknown property {', '.join(map(repr, bad))} (known: {', '.join(PROPERTY_NAMES)})")
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"a property is named twice: '{text}'")
    return tuple(p for p in PROPERTY_NAMES if p in names)
