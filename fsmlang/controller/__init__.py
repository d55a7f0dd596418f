"""Controllers compiled from deterministic specs: run them, generate code, bind behaviours, monitor them.

    compile_controller(lts)                   # -> Controller: state, enabled(), fire(), step(), reset()
    TeamController(lts, n_robots)             # the same spec on many robots, numpy table look-ups
    generate(lts, "python" | "json" | "c")    # standalone code (`fsmlang compile`)
    bind(controller, behaviours=..., releasers=...)
    Monitor(property_lts).attach(controller)
    releaser_conflicts(lts, sets)             # which releaser wins a simultaneous trigger
"""

from __future__ import annotations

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
    "releaser_conflicts",
    "write_atomically",
]


def compile_controller(lts: LTS) -> Controller:
    """A Controller for a deterministic process's LTS; ControllerSpecError (an FsmlangError) says
    why not. From FSP text or a file: fsmlang.compile_controller (the facade reads it first).

    >>> from fsmlang.model.lts import lts_from_labelled
    >>> compile_controller(lts_from_labelled("P", ["OFF", "ON"], [(0, "on", 1), (1, "off", 0)])).state
    'OFF'
    """
    return Controller(lts)
