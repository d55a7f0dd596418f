"""Controllers compiled from deterministic specs: run them, generate code, bind behaviours, monitor them.

    compile_controller("specs/hom_for.fsp")   # -> Controller: state, enabled(), fire(), step(), reset()
    TeamController(lts, n_robots)             # the same spec on many robots, numpy table look-ups
    generate(lts, "python" | "json" | "c")    # standalone code (`fsmlang compile`)
    bind(controller, behaviours=..., releasers=...)
    Monitor(property_lts).attach(controller)
    releaser_conflicts(lts, sets)             # which releaser wins a simultaneous trigger
"""

from __future__ import annotations

import os

from ..fileio import write_atomically
from ..model.lts import LTS
from .binding import Binding, BindingError, ReleaserPolicy, SchemaBlend, bind
from .codegen import FORMATS, SpecOrigin, generate
from .conflicts import EXCLUSIVE_PREFIX, exclusive_pairs, releaser_conflicts
from .monitor import Monitor, MonitorViolation, SafetyViolation, TeamMonitor
from .runtime import Controller, TeamController, TransitionError
from .table import ControllerSpecError, ControllerTable, controller_table

__all__ = [
    "EXCLUSIVE_PREFIX",
    "FORMATS",
    "Binding",
    "BindingError",
    "Controller",
    "ControllerSpecError",
    "ControllerTable",
    "Monitor",
    "MonitorViolation",
    "SafetyViolation",
    "SchemaBlend",
    "SpecOrigin",
    "TeamController",
    "TeamMonitor",
    "TransitionError",
    "ReleaserPolicy",
    "bind",
    "compile_controller",
    "controller_table",
    "exclusive_pairs",
    "generate",
    "load_lts",
    "releaser_conflicts",
    "write_atomically",
]


def load_lts(source_or_path_or_lts: str | os.PathLike | LTS, target: str | None = None) -> LTS:
    """The LTS itself, or the one `fsmlang.compile_lts` builds for `target` of an FSP source or file."""
    if isinstance(source_or_path_or_lts, LTS):
        return source_or_path_or_lts
    import fsmlang  # lazily: the front end imports far more than a controller needs

    compile_lts = getattr(fsmlang, "compile_lts", None)
    if compile_lts is None:
        from ..diagnostics import UsageError

        raise UsageError("this fsmlang build cannot compile FSP text (fsmlang.compile_lts is "
                         "missing); pass an LTS instead")
    return compile_lts(source_or_path_or_lts, target)


def compile_controller(source_or_path_or_lts: str | os.PathLike | LTS,
                       target: str | None = None) -> Controller:
    """A Controller for a deterministic process; ControllerSpecError (an FsmlangError) says why not.

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> compile_controller(lts_from_labelled("P", ["OFF", "ON"], [(0, "on", 1), (1, "off", 0)])).state
    'OFF'
    """
    return Controller(load_lts(source_or_path_or_lts, target))
