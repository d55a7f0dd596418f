"""The fast parser's hot modules, compiled (setup.py) when built from today's sources.

setup.py compiles the driver _cparse.pyx (fastparse.parse_with in C) and a copy of build.py into
_cbuild, which holds the text of the file it copied (SOURCE). `hot_modules` returns the compiled
pair only while that text is build.py's, so an edited builder never runs as its stale compiled copy;
otherwise (no compiler at install, or an edit since) it returns the pure modules, which give the
same AST (tests/syntax/test_fastparse.py compares them, and fails where the compiled pair is absent).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from types import ModuleType

_HERE = Path(__file__).resolve().parent


def _fresh(module: ModuleType, source: str) -> bool:
    """Whether `module` was compiled from the present text of `source` (a file beside this one)."""
    return getattr(module, "SOURCE", None) == (_HERE / source).read_bytes().decode("utf-8")


@lru_cache(maxsize=1)
def hot_modules() -> tuple[ModuleType, ModuleType]:
    """(the driver, the builder): the compiled pair when it is built and fresh, else fastparse and build."""
    try:
        from . import _cbuild, _cparse  # type: ignore[attr-defined]
    except (ImportError, ValueError):  # not built; or (ValueError) _cnew rebuilt since _cparse was
        _cbuild = _cparse = None
    if _cparse is not None and _cbuild is not None and _fresh(_cbuild, "build.py"):
        return _cparse, _cbuild
    from . import build, fastparse

    return fastparse, build


def is_compiled() -> bool:
    """Whether the fast parser runs compiled."""
    return hot_modules()[0].__name__.endswith("_cparse")
