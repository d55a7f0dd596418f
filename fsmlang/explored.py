"""The explored checks of one target: deadlock, property violation, progress and LTL assertions,
by the explicit engine or with BDDs, and a verdict for each property the target declares.

check.py calls `explored_result` per target with the run's CheckOptions (engine, reduction and
the one limits record, passed unchanged to every search); the findings are answers, placed where
the spec declares what they are about (an assertion's finding at the assertion).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace

from .analysis.findings import Finding, TargetResult, Verdict, VerdictKind
from .config import Policy
from .diagnostics import Diagnostic, FsmlangError, Span
from .limits import Limits
from .loading import Loaded
from .model.lts import LTS


@dataclass(frozen=True)
class CheckOptions:
    """How a run checks its targets: the engine, the reduction, --controllers and the limits."""

    limits: Limits = field(default_factory=Limits)
    engine: str = "explicit"      # "explicit", "symbolic" or "auto"
    reduction: str = "por"        # "por" or "none": where progress does not run
    controllers: bool = False     # processes are controllers (nondeterminism is an error)


def _asserts(loaded: Loaded) -> list:
    """The file's `assert` definitions (constraints and ltl_property definitions are not checked, nor
    the propositions a controllerSpec names as assumptions or goals: MTSA's reading, not LTL claims)."""
    prog = loaded.program
    goals = {r.name for g in prog.controller_specs.values() for r in (*g.assumptions, *g.liveness)}
    return [a for a in prog.assertions if a.kind == "assert" and a.name not in goals]


def ltl_findings(loaded: Loaded, lts: LTS, limits: Limits | None = None) -> list[Finding]:
    """One finding per violated `assert`; each is checked, whether or not ERROR is reachable (the
    LTL search ignores transitions into ERROR: those are the safety check's finding), within
    `limits` (default: the record in force)."""
    from .analysis.ltl import check_ltl
    from .semantics.temporal import Lowering, fluents

    prog = loaded.program
    asserts = _asserts(loaded)
    if not asserts:
        return []
    flu = fluents(prog)
    lower = Lowering(prog)
    out = []
    for a in asserts:
        with placed_at(a.span):
            f = check_ltl(lts, lower.assertion(a.name), flu, a.name, limits=limits)
        if f is not None:
            out.append(Finding(f.check, f.severity, f.message, f.trace, f.cycle, f.state, a.span,
                               {**f.details, "assertion": a.name}))
    return out


@contextmanager
def placed_at(span: Span | None) -> Iterator[None]:
    """Place the diagnostics of an error raised inside that have no place of their own at `span`."""
    try:
        yield
    except FsmlangError as e:
        if span is None:
            raise
        e.diagnostics = tuple(d if d.span.line > 0 else replace(d, span=span) for d in e.diagnostics)
        raise


def _safety_properties(system) -> list[str]:
    """The names of the safety properties composed into a target (the target itself, for one)."""
    from .model.product import Product  # not compose: a lone process needs no numpy

    parts = system.components if isinstance(system, Product) else (system,)
    return list(dict.fromkeys(c.name for c in parts if getattr(c, "is_property", False)))


# A verdict's kind -> the finding detail naming the property a finding violates.
_SUBJECT_KEY = {"safety": "property", "progress": "progress", "assert": "assertion"}


def violated_properties(findings: Iterable[Finding]) -> set[tuple[str, str]]:
    """(verdict kind, property name) of each property the findings say is violated."""
    return {(kind, f.details[key]) for f in findings for kind, key in _SUBJECT_KEY.items()
            if key in f.details}


def _verdicts(loaded: Loaded, system, findings: Sequence[Finding],
              not_checked: Mapping[str, str]) -> tuple[Verdict, ...]:
    """A verdict for every declared property of the target, from the findings of its checks;
    `not_checked` maps a kind ("progress", "assert") to why it was not checked."""
    violated = violated_properties(findings)
    defined = loaded.program.processes
    declared: list[tuple[VerdictKind, str, Span | None]] = [
        ("safety", n, getattr(defined.get(n), "name_span", None)) for n in _safety_properties(system)]
    declared += [("progress", p.name, p.span) for p in loaded.program.progress_specs()]
    declared += [("assert", a.name, a.span) for a in _asserts(loaded)]
    out = []
    for kind, name, span in declared:
        if kind in not_checked:
            out.append(Verdict(name, kind, "not_checked", span, not_checked[kind]))
        else:
            out.append(Verdict(name, kind, "violated" if (kind, name) in violated else "holds", span))
    return tuple(out)


class _ProgressLine:
    """Shows a long search's progress on a terminal (stderr); `shown` once it has written a line."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.start = time.monotonic()
        self.shown = False

    def __call__(self, states: int, transitions: int, depth: int) -> None:
        if time.monotonic() - self.start < 1.0:  # quiet for searches that finish quickly
            return
        self.shown = True
        sys.stderr.write(f"\r  {self.name}: {states:,} states, {transitions:,} transitions, depth {depth}")
        sys.stderr.flush()


def _progress_line(name: str) -> _ProgressLine | None:
    """A progress line for a long search when stderr is a terminal, else None."""
    return _ProgressLine(name) if sys.stderr.isatty() else None


def _ltl_system(result, system, limits: Limits) -> LTS:
    """The LTS assertions are checked on: LTSA checks them with the target's own top-level hiding
    undone (priority kept), so actions the formula names stay visible."""
    from dataclasses import replace

    from .model.compose import Product, explore, materialise

    if isinstance(system, Product) and system.hidden is not None:
        bare = replace(system, hidden=None, expose=False)
        return materialise(explore(bare, record_edges=True, limits=limits), system.name)
    return result.lts()


def explored_result(loaded: Loaded, target, options: CheckOptions,
                    policy: Policy) -> tuple[TargetResult, list[Diagnostic]]:
    """Deadlock, safety, progress and LTL on one target (a semantics.program.Target; progress and
    LTL only if the policy runs them), with a verdict for each declared property; and the notes
    about how it was checked."""
    from .analysis.system import check_system
    from .model.product import Product

    name, kind, span = target.name, target.kind, target.span
    engine, limits = options.engine, options.limits
    notes: list[Diagnostic] = []
    prog = loaded.program
    system = prog.system(name)
    skipped = {k: f"the rule {rule} is not selected" for k, rule in (("progress", "progress"),
                                                                    ("assert", "ltl"))
               if not policy.runs(rule)}
    if engine != "explicit" and isinstance(system, Product):
        asserts = _asserts(loaded) if policy.runs("ltl") else []
        symbolic = _symbolic(system, engine, limits,
                             prog.progress_specs() if policy.runs("progress") else None,
                             *_lowered(loaded, asserts), span)
        if symbolic is not None:
            notes.append(Diagnostic("note", "symbolic", f"{name}: checked with BDDs (deadlock, "
                                    "safety, progress and LTL)", span or Span.unknown(loaded.path)))
            return _symbolic_result(loaded, system, name, kind, span, symbolic, skipped), notes
        if engine == "symbolic" and system.priority is not None:  # asked for BDDs: say why not
            notes.append(Diagnostic("note", "symbolic", f"{name}: checked with the explicit engine: "
                                    "the BDD engine does not read priority ('<<', '>>')",
                                    span or Span.unknown(loaded.path)))
    line = _progress_line(name)
    try:
        result = check_system(system, progress=prog.progress_specs(), limits=limits,
                              on_progress=line, run_progress=policy.runs("progress"),
                              reduction=options.reduction)
    finally:
        if line is not None and line.shown:
            sys.stderr.write("\n")
    if result.search.reduced:
        how = "the whole reduced graph" if result.search.complete else "up to the first deadlock"
        notes.append(Diagnostic("note", "reduction", f"{name}: deadlock and safety checked with "
                                f"partial-order reduction ({how}); its counts are not LTSA's",
                                span or Span.unknown(loaded.path)))
    findings = list(result.findings)
    if _asserts(loaded) and policy.runs("ltl"):
        from .analysis.steps import steps_in_lts, steps_of_actions

        graph = result.search.graph  # None where the lone-process or depth-first search answered
        findings += [replace(f, steps=steps_of_actions(graph, f.trace, f.cycle) if graph is not None
                             else steps_in_lts(system, f.trace) if isinstance(system, LTS) else ())
                     for f in ltl_findings(loaded, _ltl_system(result, system, limits), limits)]
    return TargetResult(name, kind, result.states, result.transitions, tuple(findings), span,
                        properties=_verdicts(loaded, system, findings, skipped)), notes


def _symbolic_result(loaded: Loaded, system, name: str, kind: str, span, symbolic,
                     skipped: Mapping[str, str]) -> TargetResult:
    """The target's result from the BDD engine's answer: past a first property violation the other
    safety properties are not checked."""
    states, transitions, found = symbolic
    verdicts = _verdicts(loaded, system, found, skipped)
    if any(f.check == "property" for f in found):  # the BDD search stops at the first
        first_only = "checked with BDDs, which report the first property violated only"
        verdicts = tuple(replace(v, verdict="not_checked", note=first_only)
                         if v.kind == "safety" and v.verdict == "holds" else v for v in verdicts)
    return TargetResult(name, kind, states, transitions, tuple(found), span, properties=verdicts)


def _lowered(loaded: Loaded, asserts) -> tuple[list[tuple[object, object]], dict]:
    """(assert definition, its lowered formula) for each of `asserts`, and the file's fluents."""
    if not asserts:
        return [], {}
    from .semantics.temporal import Lowering, fluents

    lower = Lowering(loaded.program)
    return [(a, lower.assertion(a.name)) for a in asserts], fluents(loaded.program)


def _symbolic(product, engine: str, limits: Limits, progress=None, ltl=(), fluents=None,
              span=None):
    """(states, transitions, findings) from the BDD engine, or None where the explicit engine answers:
    priority (`<<`, `>>`) needs the explicit engine, and `auto` chooses it for small products.

    `ltl` holds (assert definition, formula) pairs, checked with `fluents` on the composition with
    its top-level hiding undone, as the explicit engine checks them; a finding without a place of
    its own is placed at the target (`span`), an LTL finding at its assertion."""
    from dataclasses import replace

    from .analysis.symbolic import choose_engine, symbolic_check
    from .model.ops import covered_by

    if product.priority is not None:
        return None
    if engine == "auto" and choose_engine(product.components) == "explicit":
        return None

    def visible(label: str) -> bool:  # hiding renames, it never changes the state space
        return product.hidden is None or covered_by(label, product.hidden) == product.expose

    r = symbolic_check(product.components, limits=limits, count_transitions=True,
                       progress=progress, visible=visible,
                       ltl=[(a.name, formula, a.span) for a, formula in ltl], fluents=fluents,
                       long_names=product.long_names)

    def shown(trace) -> tuple[str, ...]:  # hidden steps read tau, as in the explicit engine's traces
        return tuple(a if visible(a) else "tau" for a in (trace or ()))

    from .analysis.symbolic.reach import state_label

    findings = []
    if r.error:
        where = r.error_component if r.error_is_property else "the system"
        findings.append(Finding("property", "error", f"Trace to property violation in {where}:",
                                shown(r.error_trace), details={"property": r.error_component},
                                span=span))
    if r.deadlock:
        findings.append(Finding("deadlock", "error", "Trace to DEADLOCK:", shown(r.deadlock_trace),
                                state=state_label(r.deadlock_state or ()), span=span))
    findings += [replace(f, trace=shown(f.trace), cycle=shown(f.cycle), span=f.span or span)
                 for f in r.progress_findings]
    spans = {a.name: a.span for a, _ in ltl}
    findings += [replace(f, span=spans[f.details["assertion"]]) for f in r.ltl_findings]
    return r.states, r.transitions if r.transitions is not None else -1, findings
