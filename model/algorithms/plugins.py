"""A user's algorithms: loaded by import path (``MODULE:NAME``) or by an entry point (docs/your-algorithm.md).

``MODULE:NAME`` imports MODULE as Python does and takes its attribute NAME (``NAME`` may be dotted:
``rules:Mine.instance``).  With ``search_cwd`` (a name the user typed, as ``--algorithm`` does) the
current folder is searched too, after every other place, so that ``verify check --algorithm
myrule:rule`` finds ``./myrule.py`` and a file of the same name as an installed module does not hide
it.  A name read from a file (a trace's algorithm) never makes the current folder importable: a trace
cannot make ``verify replay`` run a file that merely lies next to it.

An entry point of the group ``minsum_verify.algorithms`` names an algorithm of an installed
distribution: in its pyproject.toml::

    [project.entry-points."minsum_verify.algorithms"]
    mine = "mypackage.rules:mine"

and then ``--algorithm mine``.  Built-in names come first: an entry point named like one is not used.

Either way the object is checked against ``model.algorithms.protocol`` (``as_algorithm``); every fault
is an ``InputError`` of one line.  Worker processes receive the name, never the object, and load it
again (a forked or spawned worker inherits the search path).
"""

from __future__ import annotations

import importlib
import os
import sys
import traceback

from model.algorithms.protocol import as_algorithm
from model.errors import InputError

GROUP = "minsum_verify.algorithms"


def is_import_path(name: str) -> bool:
    return ":" in name


def _split(name: str) -> tuple[str, list[str]]:
    module, _, attr = name.partition(":")
    parts = attr.split(".")
    if not module or not all(p.isidentifier() for p in module.split(".")) or not all(p.isidentifier() for p in parts):
        raise InputError(f"'{name}' is not an import path MODULE:NAME (for example myrule:rule, with myrule.py "
                         "in the current folder)")
    return module, parts


def _where(e: BaseException) -> str:
    """`` (file, line N)`` of the innermost frame of ``e``'s traceback, if it has one."""
    tb = traceback.extract_tb(e.__traceback__)
    return f" ({tb[-1].filename}, line {tb[-1].lineno})" if tb else ""


def _import(module: str, name: str, search_cwd: bool):
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        top = module.split(".")[0]
        if e.name is not None and module.startswith(e.name) and module[len(e.name):][:1] in ("", "."):
            here = os.getcwd()
            if search_cwd and e.name == top and here not in sys.path and "" not in sys.path:
                sys.path.append(here)  # searched last; kept, so that the workers of a pool find it too
                importlib.invalidate_caches()
                return _import(module, name, search_cwd)
            raise InputError(f"{name}: no module named '{e.name}'{'' if search_cwd else _not_searched(top)}") from None
        raise InputError(f"{name}: importing {module} failed: {type(e).__name__}: {e}{_where(e)}") from None
    except SyntaxError as e:
        raise InputError(f"{name}: {module} is not valid Python: {e.msg} ({e.filename}, line {e.lineno})") from None
    except Exception as e:  # the module's own code failed: say where, in one line
        raise InputError(f"{name}: importing {module} failed: {type(e).__name__}: {e}{_where(e)}") from None


def _not_searched(top: str) -> str:
    """Why a name read from a file did not find a module of the current folder, and how to trust it."""
    here = os.path.exists(f"{top}.py") or os.path.exists(os.path.join(top, "__init__.py"))
    what = f"./{top}.py" if os.path.exists(f"{top}.py") else f"./{top}/"
    if here:
        return (f" ({what} is not imported for a name read from a file; to trust it, run the command with "
                f"PYTHONPATH=. in front)")
    return " (install it, or put its folder on PYTHONPATH)"


def _shadowed(mod, module: str) -> str:
    """A hint when a file ``module``.py in the current folder is hidden by an installed module of that name."""
    path = os.path.join(os.getcwd(), module.replace(".", os.sep) + ".py")
    origin = getattr(mod, "__file__", None)
    if os.path.exists(path) and origin and os.path.abspath(origin) != os.path.abspath(path):
        return f" ({module} is {origin}, which comes before ./{module}.py: rename your file)"
    return ""


def load_import_path(name: str, search_cwd: bool = False):
    """The algorithm ``MODULE:NAME`` names, checked against the protocol (``protocol.as_algorithm``)."""
    module, parts = _split(name)
    obj = mod = _import(module, name, search_cwd)
    for k, part in enumerate(parts):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            owner = module if k == 0 else f"{module}:{'.'.join(parts[:k])}"
            raise InputError(f"{name}: {owner} has no attribute '{part}'{_shadowed(mod, module) if k == 0 else ''}") from None
        except Exception as e:
            raise InputError(f"{name}: reading {part} failed: {type(e).__name__}: {e}{_where(e)}") from None
    return as_algorithm(obj, name)


def entry_points() -> dict[str, list]:
    """The entry points of ``GROUP`` by name (a name two distributions register has two)."""
    from importlib.metadata import entry_points as eps

    out: dict[str, list] = {}
    for ep in eps(group=GROUP):
        if all(ep.value != e.value for e in out.get(ep.name, ())):  # one distribution found twice is one
            out.setdefault(ep.name, []).append(ep)
    return out


def _dist(ep) -> str:
    d = getattr(ep, "dist", None)
    return f" of {d.name}" if d is not None and getattr(d, "name", None) else ""


def load_entry_point(name: str, found: list):
    """The algorithm of the entry point ``name`` (``found``: its entry points, as ``entry_points`` lists them)."""
    if len(found) > 1:
        raise InputError(f"the algorithm name '{name}' is registered twice in {GROUP}: "
                         + ", ".join(f"{ep.value}{_dist(ep)}" for ep in found))
    ep = found[0]
    where = f"'{name}' (entry point {ep.value}{_dist(ep)})"
    try:
        obj = ep.load()
    except ModuleNotFoundError as e:
        raise InputError(f"{where}: no module named '{e.name}'") from None
    except AttributeError as e:
        raise InputError(f"{where}: {e}") from None
    except SyntaxError as e:
        raise InputError(f"{where}: not valid Python: {e.msg} ({e.filename}, line {e.lineno})") from None
    except Exception as e:
        raise InputError(f"{where}: loading it failed: {type(e).__name__}: {e}{_where(e)}") from None
    return as_algorithm(obj, name)
