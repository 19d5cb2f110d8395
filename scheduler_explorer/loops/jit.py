"""numba for the compiled kernel: its decorator, compile-time dispatch on a store's type, and a cache
that knows the kernel's sources.

``njit`` compiles a function with numba's cache (``cache=True``) and without the GIL; without numba, or
with ``NUMBA_DISABLE_JIT=1``, it returns the function itself, so the kernel runs as plain Python (slowly:
``settings.choose_loop`` picks the compact Python loop where numba is missing, and tests/test_no_jit.py
runs the kernel's tests so).

``by_type`` makes one function of two implementations chosen by the type of the first argument (a
named tuple), in Python by its class and in numba at compile time: how ``kernel.k_explore`` runs on
either store (``kernel_stores``).

numba's cache keeps each function beside a stamp of its own source file, so a compiled function that
inlines or calls one from another file (the judge, the stores, the canonical forms) would be loaded
stale after an edit of that other file.  The kernel's functions are therefore cached with a stamp of
every file in ``KERNEL_SOURCES``: an edit of any of them compiles all of them again.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

try:  # pragma: no cover - depends on the installation
    import numba as _nb
    from numba.extending import overload as _overload
except ImportError:  # pragma: no cover
    _nb = _overload = None

_PACKAGE = Path(__file__).resolve().parents[1]
# every source whose compiled functions call or inline each other
KERNEL_SOURCES = tuple(sorted([*(_PACKAGE / "loops").glob("kernel*.py"), _PACKAGE / "loops" / "jit.py",
                               _PACKAGE / "joint_graphs" / "joint_compact.py", _PACKAGE / "domain" / "judge.py",
                               _PACKAGE / "domain" / "properties.py"]))


def _enabled() -> bool:
    return _nb is not None and not _nb.config.DISABLE_JIT


def njit(fn):
    """``numba.njit(cache=True, nogil=True)``; the function itself without numba.

    Never ``inline='always'`` (numba's inlining of its IR): on the kernel it gave wrong graphs (collision edges
    left unjudged; a graph of two states for 348), and it was not faster (``kernel``'s docstring)."""
    if not _enabled():
        return fn
    return _nb.njit(cache=True, nogil=True)(fn)


def by_type(cls, for_cls, otherwise):
    """One function of ``for_cls`` (a first argument of named-tuple class ``cls``) and ``otherwise`` (any other),
    both taking the same arguments: chosen by the argument's class in Python, at compile time in numba."""
    def op(*args):
        return (for_cls if type(args[0]) is cls else otherwise)(*args)

    if _enabled():
        params = ", ".join(list(for_cls.__code__.co_varnames[:for_cls.__code__.co_argcount]))
        first = params.split(",")[0]
        scope = {"cls": cls, "a": for_cls, "b": otherwise}
        # the typing function must take the implementations' parameters by name (numba refuses *args)
        exec(f"def typer({params}):\n    return a if getattr({first}, 'instance_class', None) is cls else b", scope)
        _overload(op)(scope["typer"])
    op.__name__ = for_cls.__name__.split("_", 1)[-1]
    return op


def kernel_digest() -> str:
    """A digest of ``KERNEL_SOURCES`` as they are now."""
    h = hashlib.sha256()
    for p in KERNEL_SOURCES:
        h.update(p.name.encode())
        h.update(p.read_bytes() if p.exists() else b"")
    return h.hexdigest()


_DIGEST: list = []  # computed once a process: the sources do not change under a running kernel


def _digest() -> str:
    if not _DIGEST:
        _DIGEST.append(kernel_digest())
    return _DIGEST[0]


def _install_locator() -> None:
    """numba's cache locators, each wrapped for the kernel's sources so that its stamp is ``kernel_digest``'s."""
    try:
        from numba.core import caching
        impl = caching.CacheImpl
        base = caching._CacheLocator
        impl._locator_classes  # noqa: B018  (numba's list of locators; absent in another numba: no tracking)
    except (ImportError, AttributeError):  # pragma: no cover - another numba
        return
    files = {str(p) for p in KERNEL_SOURCES}

    class KernelSources(base):
        def __init__(self, inner):
            self._inner = inner

        def ensure_cache_path(self):
            self._inner.ensure_cache_path()

        def get_cache_path(self):
            return self._inner.get_cache_path()

        def get_source_stamp(self):
            return (self._inner.get_source_stamp(), _digest())

        def get_disambiguator(self):
            # the digest in the file's name too: an index written by other sources is never unpickled (it may
            # name a class those sources had and these have not)
            return f"{self._inner.get_disambiguator()}-{_digest()[:12]}"

        @classmethod
        def from_function(cls, py_func, py_file):
            if os.path.realpath(py_file) not in files:
                return None
            for other in impl._locator_classes:
                if other is not cls:
                    inner = other.from_function(py_func, py_file)
                    if inner is not None:
                        return cls(inner)
            return None

    if not any(getattr(c, "__name__", "") == "KernelSources" for c in impl._locator_classes):
        impl._locator_classes.insert(0, KernelSources)


if _enabled():
    _install_locator()
