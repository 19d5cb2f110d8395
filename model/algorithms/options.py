"""Named readings of the paper's ambiguous pseudo-code.

Each option is one place where the text admits more than one reading.  The
default follows the text as closely as we can; the alternatives are other
readings a careful reader could take.  None of them is a "fix": a corrected
algorithm is a separate entry of ``model.algorithms.registry``.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from model.errors import InputError


@dataclass(frozen=True)
class Option:
    name: str
    values: tuple[str, ...]
    default: str
    doc: str


OPTIONS: Mapping[str, Option] = MappingProxyType({o.name: o for o in (
    Option(
        "tiebreak", ("lexicographic", "conjunctive"), "lexicographic",
        "Which candidate moves (AsymU1dMinSumC line 'd_i is free, minimal, and r_i has the minimum view', "
        "SymU1dMinSumC, AsymM1dMinSumC). lexicographic: smallest distance d_i among candidates, then smallest "
        "view (the overview of AsymM1dMinSumC: 'minimum order ... in case of ties'). conjunctive: a candidate "
        "moves only if it has both the smallest d_i and the smallest view among candidates (the pseudo-code's "
        "'and' read literally); when no candidate has both, nobody moves."),
    Option(
        "free_path", ("closed", "open"), "closed",
        "What a 'free path' is. closed: no other robot on the arc from r_i to its destination, the "
        "destination included (Lemma l-1's [r_i, x_i*] intersected with R = {r_i}). open: no other robot "
        "strictly between, the destination itself may be occupied."),
    Option(
        "path", ("shortest", "either"), "shortest",
        "Which arc a robot travels. shortest: only the shorter arc to the destination counts, d_i = d_arc "
        "(SymU1dMinSumC's 'minimum arc path', AsymM1dMinSumC's 'corresponds to the minimum arc length'). "
        "either: a robot whose shorter arc is blocked is still a candidate along the longer arc if that one "
        "is free (AsymU1dMinSumC's overview only says 'its arc path toward its destination is unobstructed'); "
        "d_i is then the length of the arc it would travel."),
    Option(
        "antipodal", ("frame", "wait"), "frame",
        "Direction when the destination is exactly half a turn away, so both arcs are shortest. frame: the "
        "robot's own clockwise, which the adversary chooses (robots are disoriented). wait: such a robot is "
        "not a candidate."),
    Option(
        "extremal_choice", ("min_view", "min_free_distance"), "min_view",
        "Which extremal robot fixes the polygon in AsymM1dMinSumC (|E'| > 1, asymmetric). min_view: the "
        "extremal robot with the smallest view (pseudo-code line 3 and the overview). min_free_distance: the "
        "extremal robot whose polygon offers the smallest free-path distance d_i to some other robot, ties by "
        "view (the selection of the pair (r_m, r_c) in the proof of Lemma l-8)."),
    Option(
        "rotsym_movers", ("min_class", "all_free"), "min_class",
        "Who moves in RotSymM1dMinSumC. min_class: among non-extremal candidates, the rotational class with "
        "the smallest distance, then the smallest view (the overview's 'ties can be broken using views' and "
        "Lemma l-9's single candidate class). all_free: every non-extremal robot with a free path moves at "
        "once (the pseudo-code's 'for all robots in parallel')."),
    Option(
        "unsolvable", ("stop", "proceed"), "stop",
        "What a robot does when the configuration it sees is in I3 or I6, at the start or in the middle of a "
        "run (it is oblivious and cannot tell which). stop: nothing (Algorithm alg:global-minsum, 'Stop: "
        "configuration is unsolvable'). proceed: act as AsymM1dMinSumC would, fixing the extremal robot of "
        "smallest view, ties between mirror images broken by the view in the robot's own frame; this is the "
        "symmetric execution of Lemma lemma-8 made concrete."),
    Option(
        "i5", ("stop", "proceed"), "stop",
        "What a robot does in I5. stop: nothing (alg:global-minsum, 'already in uniform circle formation', "
        "relying on Observation obs-multi-los). proceed: when the robots are not uniform, act as "
        "SymU1dMinSumC with the extremal robot on a line of smallest view, ties broken in the robot's frame."),
    Option(
        "segment_tiebreak", ("frame", "all"), "frame",
        "Which candidate moves in 1dMinSumL. frame: the candidate of highest order in F, the order from "
        "endpoint a, where a is the end the robot's own frame calls a (disoriented robots do not agree on "
        "it, so the adversary picks). all: every candidate moves."),
)})


def resolve_options(given: Mapping[str, str] | None = None) -> dict[str, str]:
    """Every option with its value in force: defaults overridden by ``given``."""
    out = {name: o.default for name, o in OPTIONS.items()}
    for name, value in (given or {}).items():
        if name not in OPTIONS:
            raise InputError(f"unknown option '{name}' (known: {', '.join(OPTIONS)})")
        if value not in OPTIONS[name].values:
            raise InputError(f"option {name} must be one of {', '.join(OPTIONS[name].values)}, got '{value}'")
        out[name] = value
    return out


def parse_option_args(items) -> dict[str, str]:
    """Parse ``NAME=VALUE`` strings from the command line."""
    out = {}
    for item in items or ():
        if "=" not in item:
            raise InputError(f"--option takes NAME=VALUE, got '{item}'")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return resolve_options(out)
