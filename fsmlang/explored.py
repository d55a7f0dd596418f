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


def ltl_findings(loaded: Loaded, lts, limits: Limits | None = None) -> list[Finding]:
    """One finding per violated `assert`; each is checked, whether or not ERROR is reachable (as in
    LTSA, a safety formula is violated by the first step into ERROR too; fsmlang.analysis.ltl),
    within `limits` (default: the record in force)."""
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


def alphabet_warnings(loaded: Loaded, system, target: str) -> list[Diagnostic]:
    """A warning at each action an `assert` names that the target never does: LTSA composes the
    formula's actions the target lacks freely, so `<> b` holds and `[] !b` fails on a `b` the target
    cannot do. The verdicts stay LTSA's; the warning says why they read oddly."""
    asserts = _asserts(loaded)
    if not asserts:
        return []
    from .diagnostics import did_you_mean, warning
    from .semantics.temporal import Lowering

    alphabet = set(system.actions[1:] if hasattr(system, "components") else system.alphabet)
    lower = Lowering(loaded.program)
    flu = None  # the file's fluents, read at the first fluent an assert names
    out, seen = [], set()
    for a in asserts:
        lower.atoms.clear()
        lower.fluent_atoms.clear()
        with placed_at(a.span):
            lower.assertion(a.name)
        # atom span -> (what it is, its actions the target lacks); an atom of an assert this one
        # refers to is that assert's to warn about
        missing: dict[object, tuple[str, list[str]]] = {}
        for action, span in lower.atoms:
            if action not in alphabet and _within(span, a.span):
                names = missing.setdefault(span, ("", []))[1]
                names += [] if action in names else [action]
        for fluent, span in lower.fluent_atoms:
            if not _within(span, a.span):
                continue
            if flu is None:
                from .semantics.temporal import fluents

                flu = fluents(loaded.program)
            f = flu[fluent]
            lacking = [x for x in sorted(f.initiating | f.terminating) if x not in alphabet]
            if lacking:
                names = missing.setdefault(span, (f"the fluent {fluent}, changed by ", []))[1]
                names += [x for x in lacking if x not in names]
        for span, (what, actions) in missing.items():
            if span in seen:
                continue
            seen.add(span)
            close = did_you_mean(actions[0], alphabet) if len(actions) == 1 and not what else None
            if close and actions[0].endswith(close[len("did you mean '"):-2]):
                close = None  # `1.enter` for `red.1.enter`: a prefix the target is not under
            shown = ", ".join(actions[:4]) + (f" and {len(actions) - 4} more" if len(actions) > 4 else "")
            which = f"which {target} never does" if len(actions) == 1 else \
                f"none of which {target} ever does"
            out.append(warning(
                "ltl_alphabet",
                f"assert {a.name} names {what}{shown}, {which} (not in its "
                "alphabet): LTSA lets such an action happen freely, so the verdict may be vacuous "
                f"or rest on a step {target} cannot take", span,
                close or f"name an action of {target}, or check the assertion with -t on the "
                "composite that does it"))
    return out


def _within(inner: Span, outer: Span | None) -> bool:
    """Whether `inner` lies inside `outer` (an atom of this assert, not of one it refers to)."""
    if outer is None or outer.line <= 0:
        return True
    return (outer.line, outer.column) <= (inner.line, inner.column) and \
        (inner.end_line, inner.end_column) <= (outer.end_line, outer.end_column)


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


def _ltl_system(result, system, limits: Limits):
    """The system assertions are checked on (an LTS, or an explored product's edge arrays: no LTS
    is built): LTSA checks them with the target's own top-level hiding undone (priority kept), so
    actions the formula names stay visible."""
    from dataclasses import replace

    from .analysis.ltl import SystemEdges
    from .model.compose import Product, explore

    if not isinstance(system, Product):
        return result.lts()
    graph = result.search.graph  # None or edge-free after a reduced or edge-free search
    if system.hidden is not None or graph is None or not graph.has_edges or result.search.reduced:
        bare = replace(system, hidden=None, expose=False) if system.hidden is not None else system
        graph = explore(bare, record_edges=True, limits=limits)
    return SystemEdges.of_graph(graph, system.name)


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
    if policy.runs("ltl"):
        notes.extend(alphabet_warnings(loaded, system, name))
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


def _component_span(product, name: str | None, default):
    """Where the component `name` of `product` is written, else `default`."""
    comp = next((c for c in product.components if c.name == name), None)
    return getattr(comp, "span", None) or default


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
    its top-level hiding undone, as the explicit engine checks them. Findings and their steps are
    placed as the explicit engine places them (the trace walked through the components); one with
    no step of known place falls back to the target (`span`), an LTL finding sits at its assertion."""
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

    from .analysis.steps import steps_in_product
    from .analysis.symbolic.reach import state_label

    def shown_one(a: str) -> str:  # a hidden step reads tau, as in the explicit engine's traces
        return a if visible(a) else "tau"

    def shown(trace) -> tuple[str, ...]:
        return tuple(map(shown_one, trace or ()))

    def steps(trace, cycle=()):  # placed as the explicit engine places its steps
        return steps_in_product(product, (*(trace or ()), *(cycle or ())), shown_one,
                                product.long_names)

    def cause(walked, fallback):  # the last step with a place: where the process does it
        return next((st.span for st in reversed(walked) if st.span is not None), None) or fallback

    findings = []
    if r.error:
        where = r.error_component if r.error_is_property else "the system"
        walked = steps(r.error_trace)
        findings.append(Finding("property", "error", f"Trace to property violation in {where}:",
                                shown(r.error_trace), details={"property": r.error_component},
                                span=cause(walked, _component_span(product, r.error_component, span)),
                                steps=walked))
    if r.deadlock:
        walked = steps(r.deadlock_trace)
        findings.append(Finding("deadlock", "error", "Trace to DEADLOCK:", shown(r.deadlock_trace),
                                state=state_label(r.deadlock_state or ()),
                                span=cause(walked, span), steps=walked))
    # a progress finding is placed at its progress property, as the explicit engine places it
    findings += [replace(f, trace=shown(f.trace), cycle=shown(f.cycle), steps=steps(f.trace, f.cycle))
                 for f in r.progress_findings]
    spans = {a.name: a.span for a, _ in ltl}
    findings += [replace(f, span=spans[f.details["assertion"]], steps=steps(f.trace, f.cycle))
                 for f in r.ltl_findings]
    return r.states, r.transitions if r.transitions is not None else -1, findings
