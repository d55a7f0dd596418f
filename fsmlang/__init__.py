"""fsmlang: FSP specifications of robot behaviour assemblages, verified and compiled.

The pipeline, one direction::

    text --parse--> AST --elaborate--> LTS --compose--> composite LTS --analyse--> findings
                                         \\--compile--> Controller --bind--> simulator

>>> import fsmlang
>>> lts = fsmlang.compile_lts("P = (on -> Q), Q = (off -> P).")
>>> lts.state_names, lts.alphabet
(('P', 'Q'), ('on', 'off'))
"""

from __future__ import annotations

import sys

from ._version import __version__

__all__ = ["load", "compile_lts", "compile_controller", "check_paths", "synthesize", "TeamController",
           "bind", "Monitor", "__version__"]

# Names resolved on first use, so that `import fsmlang` stays cheap (numpy only when needed).
_LAZY = {"TeamController": "fsmlang.controller", "bind": "fsmlang.controller",
         "Monitor": "fsmlang.controller", "Controller": "fsmlang.controller",
         "TransitionError": "fsmlang.controller", "run_simulation": "fsmlang.sim"}


def __getattr__(name: str):
    """Lazily imported parts of the public API."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'fsmlang' has no attribute '{name}'")


def load(source):
    """Parse and index a spec (a path or FSP text): a `Loaded` with `.program`, `.text`, `.path`."""
    from .loading import load as _load

    return _load(source)


def compile_lts(source, target: str | None = None):
    """The LTS of a process or composite of a spec, compiled exactly as LTSA compiles it."""
    from .loading import compile_target
    from .loading import load as _load

    return compile_target(_load(source), target)


def compile_controller(source, target: str | None = None):
    """A runtime `Controller` for a deterministic process of a spec (FSP text, a path or an LTS)."""
    from .controller import Controller
    from .model.lts import LTS

    return Controller(source if isinstance(source, LTS) else compile_lts(source, target))


def synthesize(source, target: str | None = None, engine: str = "explicit"):
    """The synthesis result of a `controller` of a spec (path or FSP text): `.realisable`, then
    `.controller` (an LTS) or `.counter` (the environment's counter-strategy); see docs/synthesis.md."""
    from .analysis.synthesis.lowering import ENGINES, solve
    from .diagnostics import UsageError
    from .loading import load as _load

    prog = _load(source).program
    if engine not in ENGINES:
        raise UsageError(f"engine must be one of {', '.join(ENGINES)}, not {engine!r}")
    if not prog.controllers:
        raise UsageError("the spec defines no controller (controller ||C = (ENV)~{G}.)")
    name = target or next(iter(prog.controllers))
    if name not in prog.controllers:
        raise UsageError(f"no controller named {name!r} (controllers: {', '.join(prog.controllers)})")
    return solve(prog, name, engine)


def check_paths(paths, *, target=None, strict=False, max_states=None, engine="explicit",
                select=None, ignore=(), error=(), warning=()):
    """Check spec files and folders; returns one `FileResult` per file (see fsmlang.check).

    `select`/`ignore`/`error`/`warning` name rules (docs/rules.md), applied after the configuration
    found above each file, as `fsmlang check`'s options of those names are."""
    from .check import check_paths as _cp

    return _cp(paths, target=target, strict=strict, max_states=max_states, engine=engine,
               select=select, ignore=ignore, error=error, warning=warning)


def _show_lts_pictures_in_ipython() -> None:
    """Inside an IPython shell (a Jupyter kernel), display every LTS as its picture (report/ draws it:
    the model does not import report/, so the display is registered here, at the edge)."""
    ipython = sys.modules.get("IPython")  # only a shell already running: never imported here
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is not None:
        from .report.notebook import register

        register(shell)


_show_lts_pictures_in_ipython()
