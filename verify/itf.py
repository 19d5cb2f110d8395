"""A counterexample trace (``minsum-verify/trace@1``) in Apalache's Informal Trace Format (ITF).

ITF (Apalache ADR-015, ``FORMAT_DESCRIPTION``) is what itf-py, itf-rs, Quint and the ITF Trace Viewer
read.  ``itf_trace`` is the one writer: ``verify explore --itf DIR`` and ``verify replay TRACE --itf
FILE`` both call it on the trace dict (``scheduler_explorer/codecs/trace_schema.json``).

The mapping, for a trace ``t`` (robot i is index i throughout, as in the trace):

==================  =================================================================================
ITF                 from the trace
==================  =================================================================================
``#meta``           ``format`` "ITF", ``format-description``, ``source`` (the trace file, else the
                    trace format's name), ``description`` (property and violation in words), and
                    ``trace``: every field of ``t`` except ``states``, ``steps`` and ``d_star``, as
                    they are (the run's settings, ``initial``, ``polygon``, ``violation``, ``table``...)
``vars``            ``["pos", "target", "step", "d_star"]``
``states[k]``       ``#meta`` ``{"index": k}``, and:
  ``pos``           list: ``pos[i]`` = ``t["states"][k][i]["pos"]``, robot i's tick
  ``target``        ``#map`` robot -> tick, for the robots committed to a destination
                    (``t["states"][k][i]["target"]`` not null); an idle robot is not a key
  ``step``          the step that led to state k, a variant (``{"tag": ..., "value": record}``):
                    ``start`` {} for k = 0; else ``t["steps"][k-1]`` with its ``action`` as the tag
                    and its other fields as the record: ``look`` {robot, target, direction},
                    ``move`` {robot, to}, ``stop`` {robot}; a Look that decides not to move
                    (``target`` null) is ``null_look`` {robot, direction}
  ``d_star``        ``t["d_star"][k]`` as a list of one integer, or the empty list where it is null
                    (two robots on one tick)
``loop``            ``t["loop_start"]``, only for a lasso (the states from it on repeat forever)
==================  =================================================================================

Every integer inside a state is ``{"#bigint": "..."}``, as Quint writes them: ITF allows plain JSON
numbers only in the safe range, and one form for all keeps readers simple.  ``loop`` and
``#meta`` are plain JSON.  Optional values avoid Quint's ``Option`` variant
(``{"tag": "None", "value": {"#tup": []}}``), since itf-py (0.5) cannot read it: a map without the
key, or a list of at most one element, says the same in forms that every ITF reader takes.
"""

from __future__ import annotations

from verify.common import trace_filename

FORMAT_DESCRIPTION = "https://apalache-mc.org/docs/adr/015adr-trace.html"
VARS = ("pos", "target", "step", "d_star")
_PER_STATE = ("states", "steps", "d_star")  # the trace's fields that become the states' variables


def _int(x: int) -> dict:
    return {"#bigint": str(int(x))}


def _step(step: dict | None) -> dict:
    if step is None:
        return {"tag": "start", "value": {}}
    fields = {k: v for k, v in step.items() if k != "action"}
    tag = step["action"]
    if tag == "look" and fields.get("target") is None:
        tag = "null_look"
        del fields["target"]
    return {"tag": tag, "value": {k: _int(v) for k, v in fields.items()}}


def itf_trace(trace: dict, source: str | None = None) -> dict:
    """``trace`` (a valid ``minsum-verify/trace@1`` dict) as an ITF trace object (see the module docstring).

    ``source``: the name of the trace's file, for ``#meta``; it should not be an absolute path, which
    would say where the file happened to be on one machine.
    """
    steps = [None, *trace["steps"]]
    states = []
    for k, robots in enumerate(trace["states"]):
        d = trace["d_star"][k]
        states.append({
            "#meta": {"index": k},
            "pos": [_int(r["pos"]) for r in robots],
            "target": {"#map": [[_int(i), _int(r["target"])] for i, r in enumerate(robots) if r["target"] is not None]},
            "step": _step(steps[k]),
            "d_star": [] if d is None else [_int(d)],
        })
    text = trace["violation"].get("text", "")
    out = {
        "#meta": {
            "format": "ITF",
            "format-description": FORMAT_DESCRIPTION,
            "source": source or trace["format"],
            "description": f"minsum-verify counterexample: {trace['property']} violated: {text}",
            "trace": {k: v for k, v in trace.items() if k not in _PER_STATE},
        },
        "vars": list(VARS),
        "states": states,
    }
    if trace.get("loop_start") is not None:
        out["loop"] = trace["loop_start"]
    return out


def itf_filename(trace: dict) -> str:
    """The trace's file name with ITF's extension ``.itf.json``."""
    return trace_filename(trace).removesuffix(".json") + ".itf.json"
