"""When the simulator's compiled loops (fsmlang.sim.densejit) are loaded, and the loaded module.

One switch below every module that has a compiled path (fields, schemas, dense, the tasks): each asks
`compiled_kernels()` and, while it is None, runs its numpy code of the same bits. A process loads the
loops after COMPILE_AFTER simulator steps, when numba's import has paid for itself.
"""

from __future__ import annotations

from types import ModuleType

COMPILE_AFTER = 1000  # steps a process runs before the compiled loops are loaded: numba's import
#                       (~0.5 s) then pays for itself (~250 us a step saved at 10 robots)
_calls = 0  # simulator steps run by this process so far (until the compiled loops are loaded)
_compiled: ModuleType | None = None  # the densejit module once loaded


def step_taken() -> None:
    """Count a simulator step; past COMPILE_AFTER of them, load the compiled loops (same bits)."""
    global _calls
    if _compiled is None:
        _calls += 1
        if _calls > COMPILE_AFTER:
            _load()


def _load() -> ModuleType:
    """The densejit module, imported (and its loops compiled or read from numba's cache) once."""
    global _compiled
    if _compiled is None:
        from . import densejit  # numba: imported only when the loops are worth it

        _compiled = densejit
    return _compiled


def set_compiled(on: bool) -> None:
    """Load the compiled loops now (True), or run numpy alone until this is called again (False):
    for benchmarks that time both paths."""
    global _calls, _compiled
    if on:
        _load()
    else:
        _compiled = None
        _calls = -(1 << 62)  # no automatic load


def kernel_for(compiled: bool | None) -> ModuleType | None:
    """The compiled loops: never (False), always (True), or (None) once the process loaded them."""
    if compiled is None:
        return _compiled
    return _load() if compiled else None


def compiled_kernels() -> ModuleType | None:
    """The compiled small-team module (fsmlang.sim.densejit) when this process has loaded it, else
    None: a caller with a numpy path of the same bits uses it only once it is there."""
    return _compiled
