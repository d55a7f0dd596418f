"""One entry per target: explore once, then the safety and progress checks LTSA runs, with its verdicts."""

from __future__ import annotations

import gc
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ..limits import Limits, active
from ..model.lts import LTS
from ..model.product import Product
from .findings import Finding
from .progress import ProgressSpec, progress_findings
from .search import SearchResult, search
from .sequential import MAX_TRANSITIONS, explore_sequential, progress_sequential

__all__ = ["SystemResult", "check_system"]


@dataclass
class SystemResult:
    """The checks of one system: LTSA's counts, the findings, LTSA's verdicts, and the explored graph.

    `safety` is "OK", "DEADLOCK" or "PROPERTY_VIOLATION" (what LTSA's safety check prints first);
    `progress` is "OK" or "VIOLATION" (ERROR reachable counts as a violation, as in LTSA).
    """

    name: str
    states: int
    transitions: int
    findings: list[Finding]
    safety: str
    progress: str
    search: SearchResult = field(repr=False)
    _system: LTS | Product = field(repr=False, default=None)
    _lts: LTS | None = field(repr=False, default=None)

    @property
    def safety_text(self) -> str:
        """LTSA's heading for the safety answer."""
        from .safety import NO_ERRORS

        first = next((f for f in self.findings if f.check in ("deadlock", "property")), None)
        return first.message if first else NO_ERRORS

    def lts(self) -> LTS:
        """The system as an LTS (a composition materialised with LTSA's numbering), for export."""
        if self._lts is None:
            if isinstance(self._system, LTS):
                self._lts = self._system
            else:
                from ..model.compose import explore, materialise

                graph = self.search.graph
                if graph is None or not graph.has_edges:  # a reduced or edge-free search
                    graph = explore(self._system, record_edges=True)
                self._lts = materialise(graph, self.name)
        return self._lts


def check_system(
    system: LTS | Product,
    *,
    progress: Sequence[ProgressSpec] = (),
    max_states: int | None = None,
    limits: Limits | None = None,
    on_progress: Callable[[int, int, int], None] | None = None,
    run_progress: bool = True,
    reduction: str = "por",
) -> SystemResult:
    """Explore `system` once and run LTSA's checks on it: deadlock, property violation, progress.

    With no `progress` specs LTSA's default progress check applies (every visible action occurs in
    every terminal set); `run_progress=False` skips it, and then the search keeps no edges and, with
    `reduction="por"`, follows stubborn sets (analysis/por.py: same deadlock and safety verdicts,
    counts of the reduced graph). Raises StateExplosionError past the limits (`limits`, default the
    record in force, with `max_states` if given). A lone process of
    modest size is checked without numpy (analysis.sequential answers as the numpy engine does).
    """
    # (past max_states the numpy engine raises its StateExplosionError, with its counts)
    # It decides alone only where nothing is found: a finding names its steps' places in the spec,
    # which the numpy engine's graph gives.
    limits = (limits or active()).with_states(max_states)
    findings = prog = None
    if isinstance(system, LTS) and system.n_transitions <= MAX_TRANSITIONS and \
            system.n_states <= limits.max_states:
        result, clean = _sequential(system, progress, run_progress, limits)
        if clean:
            findings, prog = [], []
    if findings is None:
        from .safety import safety_findings

        result = search(system, record_edges=run_progress, limits=limits,
                        on_progress=on_progress, reduction=reduction)
        findings = safety_findings(result)
        prog = progress_findings(result.graph, progress) if run_progress else []
    findings.extend(prog)
    return SystemResult(
        name=result.name, states=result.states, transitions=result.transitions, findings=findings,
        safety=result.verdict, progress="VIOLATION" if prog else "OK", search=result, _system=system,
    )


def _sequential(lts: LTS, progress: Sequence[ProgressSpec], run_progress: bool,
                limits: Limits) -> tuple[SearchResult, bool]:
    """The lone-process search of `lts`, and whether it found nothing (safety, and progress if run).

    The cycle collector is paused meanwhile: the graph's lists hold no cycles and stay reachable
    until the answer is made, so collecting while they grow finds nothing to free."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        graph, result = explore_sequential(lts, limits)
        return result, result.verdict == "OK" and not (run_progress and
                                                       progress_sequential(graph, progress))
    finally:
        if collecting:
            gc.enable()
