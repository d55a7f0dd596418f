"""`fsmlang check`: files -> FileResults, with every check the targets call for.

Per file: the front end's diagnostics (errors stop the file); per sequential process the static
checks (fsmlang.analysis.static: nondeterminism, states never reached); per target (the composites,
else LTSA's DEFAULT, or the one named) the explored checks (deadlock, property violation, progress,
LTL assertions). Which rules run and how severe their findings are is the file's Policy
(fsmlang.config): a rule selected off is not even computed where that saves work (progress, LTL,
the static checks).
"""

from __future__ import annotations

import gc
import sys
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

from .analysis.findings import FileResult, Finding, TargetResult, Verdict, VerdictKind
from .analysis.static import nondeterminism_findings, unreachable_findings
from .config import COMMAND_LINE, ConfigFinder, Policy, Selection, inline_suppressions
from .diagnostics import Diagnostic, FsmlangError, Span, StateExplosionError, did_you_mean, error
from .fileio import STDIN
from .loading import SPEC_SUFFIXES, Loaded, load
from .model.lts import LTS


def spec_files(paths: Iterable[str | Path]) -> list[tuple[str, Diagnostic | None]]:
    """The spec files named by `paths` (folders searched recursively for .fsp and .lts; `-` the
    standard input), in order."""
    out: list[tuple[str, Diagnostic | None]] = []
    for p in paths:
        path = Path(p)
        if str(p) == STDIN:
            out.append((STDIN, None))
        elif path.is_dir():
            found = sorted(f for f in path.rglob("*") if f.suffix in SPEC_SUFFIXES and f.is_file())
            if not found:
                out.append((str(path), error("io", "this folder holds no .fsp or .lts files",
                                             Span(0, 0, 0, 0, str(path)))))
            out.extend((str(f), None) for f in found)
        elif path.exists():
            out.append((str(path), None))
        else:
            out.append((str(path), error("io", "no such file or folder", Span(0, 0, 0, 0, str(path)))))
    return out


def _process_result(name: str, loaded: Loaded, lts: LTS, policy: Policy,
                    controllers: bool) -> TargetResult:
    """The static checks of one sequential process, those the policy runs.

    Nondeterminism is a warning (ordinary FSP), an error with --controllers in a process that is not
    a property (a controller must be deterministic); the policy's own severities still win.
    """
    kind = "property" if lts.is_property else "process"
    static: list[Finding] = []
    if policy.runs("nondeterminism"):
        static += nondeterminism_findings(lts, "error" if controllers and not lts.is_property
                                          else "warning")
    if policy.runs("unreachable"):
        static += unreachable_findings(name, loaded.program.unreachable.get(name, []))
    if controllers and policy.runs("releaser_conflict"):
        static += _conflicts(loaded, lts)
    return TargetResult(name, kind, lts.n_states, lts.n_transitions, tuple(static), lts.span,
                        explored=False)


def _asserts(loaded: Loaded) -> list:
    """The file's `assert` definitions (constraints and ltl_property definitions are not checked, nor
    the propositions a controllerSpec names as assumptions or goals: MTSA's reading, not LTL claims)."""
    prog = loaded.program
    goals = {r.name for g in prog.controller_specs.values() for r in (*g.assumptions, *g.liveness)}
    return [a for a in prog.assertions if a.kind == "assert" and a.name not in goals]


def _ltl_findings(loaded: Loaded, lts: LTS) -> list[Finding]:
    """One finding per violated `assert`; each is checked, whether or not ERROR is reachable (the
    LTL search ignores transitions into ERROR: those are the safety check's finding)."""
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
            f = check_ltl(lts, lower.assertion(a.name), flu, a.name)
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


def _subjects(findings: Iterable[Finding]) -> set[tuple[str, str]]:
    """(verdict kind, property name) of each property the findings say is violated."""
    return {(kind, f.details[key]) for f in findings for kind, key in _SUBJECT_KEY.items()
            if key in f.details}


def _verdicts(loaded: Loaded, system, findings: Sequence[Finding],
              not_checked: Mapping[str, str]) -> tuple[Verdict, ...]:
    """A verdict for every declared property of the target, from the findings of its checks;
    `not_checked` maps a kind ("progress", "assert") to why it was not checked."""
    violated = _subjects(findings)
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


def _ltl_system(result, system, max_states: int | None) -> LTS:
    """The LTS assertions are checked on: LTSA checks them with the target's own top-level hiding
    undone (priority kept), so actions the formula names stay visible."""
    from dataclasses import replace

    from .model.compose import DEFAULT_MAX_STATES, Product, explore, materialise

    if isinstance(system, Product) and system.hidden is not None:
        bare = replace(system, hidden=None, expose=False)
        return materialise(explore(bare, record_edges=True,
                                   max_states=max_states or DEFAULT_MAX_STATES), system.name)
    return result.lts()


def _explored(loaded: Loaded, name: str, kind: str, span, max_states: int | None,
              engine: str, max_nodes: int | None, notes: list, policy: Policy,
              reduction: str = "por") -> TargetResult:
    """Deadlock, safety, progress and LTL on one target (progress and LTL only if the policy runs
    them), with a verdict for each declared property."""
    from .analysis.system import check_system
    from .model.product import DEFAULT_MAX_STATES, Product

    prog = loaded.program
    system = prog.system(name)
    skipped = {k: f"the rule {rule} is not selected" for k, rule in (("progress", "progress"),
                                                                    ("assert", "ltl"))
               if not policy.runs(rule)}
    if engine != "explicit" and isinstance(system, Product):
        asserts = _asserts(loaded) if policy.runs("ltl") else []
        symbolic = _symbolic(system, engine, max_nodes,
                             prog.progress_specs() if policy.runs("progress") else None,
                             *_lowered(loaded, asserts), span)
        if symbolic is not None:
            notes.append(Diagnostic("note", "symbolic", f"{name}: checked with BDDs (deadlock, "
                                    "safety, progress and LTL)", span or Span.unknown(loaded.path)))
            return _symbolic_result(loaded, system, name, kind, span, symbolic, skipped)
        if engine == "symbolic" and system.priority is not None:  # asked for BDDs: say why not
            notes.append(Diagnostic("note", "symbolic", f"{name}: checked with the explicit engine: "
                                    "the BDD engine does not read priority ('<<', '>>')",
                                    span or Span.unknown(loaded.path)))
    line = _progress_line(name)
    try:
        result = check_system(system, progress=prog.progress_specs(),
                              max_states=max_states or DEFAULT_MAX_STATES, on_progress=line,
                              run_progress=policy.runs("progress"), reduction=reduction)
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
                     for f in _ltl_findings(loaded, _ltl_system(result, system, max_states))]
    return TargetResult(name, kind, result.states, result.transitions, tuple(findings), span,
                        properties=_verdicts(loaded, system, findings, skipped))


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


def _symbolic(product, engine: str, max_nodes: int | None, progress=None, ltl=(), fluents=None,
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

    r = symbolic_check(product.components, max_nodes=max_nodes, count_transitions=True,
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


def check_file(path: str, *, target: str | None = None, max_states: int | None = None,
               engine: str = "explicit", controllers: bool = False,
               max_nodes: int | None = None, policy: Policy | None = None,
               reduction: str = "por", keep: list[Loaded] | None = None) -> FileResult:
    """Every check of one spec file; errors in the input become diagnostics, not exceptions.

    `policy` (default: every rule at its default severity) chooses the rules that run and their
    severities; `// fsmlang: ignore[...]` comments in the file drop findings on their lines.
    `reduction` ("por" or "none") is used where progress does not run (see check_system).
    With `keep`, the loaded spec is left in it (the one left before is let go first) instead of
    freed on return: a caller about to end its process (the CLI) need not spend the time, a tenth
    of a second for the two million objects of a 2 MB spec.
    """
    if keep:
        keep.clear()
    freeze = gc.get_freeze_count() == 0  # (what a caller froze stays as it is)
    try:
        with _collector_paused():
            loaded = load(path)
            if freeze:
                gc.freeze()  # the text, the AST and the tables: nothing later collects them
    except FsmlangError as e:
        return FileResult(path, e.source, e.diagnostics, ())
    if keep is not None:
        keep.append(loaded)
    try:
        return check_loaded(loaded, target=target, max_states=max_states, engine=engine,
                            controllers=controllers, max_nodes=max_nodes, policy=policy,
                            reduction=reduction)
    finally:
        if freeze:
            gc.unfreeze()


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Python's cycle collector off while a spec is read: a 2 MB spec is about two million AST
    objects, and each collection that meets them walks them all again (elaborating such a spec with
    them young took ten times as long). They are moved out of the collector's view (gc.freeze) once
    read, and back (gc.unfreeze) when the file is checked; the AST holds no cycles, so nothing is lost.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def check_loaded(loaded: Loaded, *, target: str | None = None, max_states: int | None = None,
                 engine: str = "explicit", controllers: bool = False, max_nodes: int | None = None,
                 policy: Policy | None = None, explore: bool = True,
                 reduction: str = "por") -> FileResult:
    """Every check of a loaded spec (an editor's buffer too); `explore=False` keeps the static ones;
    `reduction` as in check_file."""
    policy = policy or Policy()
    path = loaded.path
    prog = loaded.program
    prog.max_states = max_states  # bounds the elaboration of each process as well
    suppressed, problems = inline_suppressions(loaded.text, path)
    diagnostics: list[Diagnostic] = [*loaded.warnings, *problems]
    results: list[TargetResult] = []
    try:
        if target is not None and target not in prog.target_names():
            hint = did_you_mean(target, prog.target_names())
            diagnostics.append(error("unknown_target", f"no process or composite named '{target}'",
                                     Span(0, 0, 0, 0, path),
                                     hint or f"targets: {', '.join(prog.target_names())}"))
            return FileResult(path, loaded.text, tuple(diagnostics), ())
        chosen = prog.targets() if target is None else \
            [next(t for t in _all_targets(prog) if t.name == target)]
        chosen_names = {t.name for t in chosen}
        for name in prog.processes:  # static checks of every sequential process
            if name in chosen_names and explore:
                continue
            result = _tuned(_process_result(name, loaded, prog.compile_process(name), policy,
                                            controllers), policy, suppressed)
            if result.findings:
                results.append(result)
        for t in chosen if explore else ():
            if t.kind == "controller":
                try:
                    results.append(_tuned(_controller_result(prog, t, engine), policy, suppressed))
                except FsmlangError as e:
                    diagnostics.extend(_about_target(d, t) for d in e.diagnostics)
                continue
            try:
                explored = _explored(loaded, t.name, t.kind, t.span, max_states, engine, max_nodes,
                                     diagnostics, policy, reduction)
            except FsmlangError as e:  # one target's failure (e.g. its state space) spares the rest
                diagnostics.extend(_about_target(d, t) for d in e.diagnostics)
                continue
            is_process = t.kind == "process" and t.name in prog.processes
            if is_process:
                static = _process_result(t.name, loaded, prog.compile_process(t.name), policy,
                                         controllers)
                explored = replace(explored, kind=static.kind,
                                   findings=(*static.findings, *explored.findings))
            static_checks = _static_checks(controllers) if is_process else ()
            off = tuple(c for c in (*_EXPLORED_CHECKS, *static_checks) if not policy.runs(c))
            results.append(replace(_tuned(explored, policy, suppressed), not_checked=off))
    except StateExplosionError as e:
        diagnostics.extend(e.diagnostics)
    except FsmlangError as e:
        diagnostics.extend(e.diagnostics)
    for w in prog.warnings:
        if w not in diagnostics:
            diagnostics.append(w)
    kept = [k for k in (policy.diagnostic(d, suppressed) for d in diagnostics) if k is not None]
    return FileResult(path, loaded.text, tuple(kept), tuple(results))


# The tunable checks run on every target, and those run on every sequential process.
_EXPLORED_CHECKS = ("deadlock", "property", "progress", "ltl")


def _static_checks(controllers: bool) -> tuple[str, ...]:
    return ("nondeterminism", "unreachable", *(("releaser_conflict",) if controllers else ()))


def _tuned(t: TargetResult, policy: Policy, suppressed: Mapping[int, frozenset[str] | None]) -> TargetResult:
    """`t` with the policy applied to its findings: those off or suppressed dropped, severities set.

    A property whose finding was dropped stays `violated`, with a note saying so."""
    default_line = t.span.line if t.span else 0
    kept: list[Finding] = []
    dropped: list[Finding] = []
    for f in t.findings:
        line = f.span.line if f.span and f.span.line > 0 else default_line
        tuned = policy.finding(f, line, suppressed)
        (kept if tuned is not None else dropped).append(tuned or f)
    if not dropped:
        return replace(t, findings=tuple(kept))
    hidden = _subjects(dropped) - _subjects(kept)
    verdicts = tuple(replace(v, note="its finding is suppressed") if (v.kind, v.name) in hidden
                     else v for v in t.properties)
    return replace(t, findings=tuple(kept), properties=verdicts)


def _controller_result(prog, t, engine: str) -> TargetResult:
    """A `controller` target: realisable (its controller's size), or the counter-strategy as a finding."""
    from .analysis.synthesis.lowering import solve

    result = solve(prog, t.name, "symbolic" if engine == "symbolic" else "explicit")
    c, counter = result.controller, result.counter
    if c is not None:  # realisable
        return TargetResult(t.name, "controller", c.n_states, c.n_transitions, (), t.span)
    assert counter is not None, "an unrealisable goal comes with its counter-strategy"
    finding = Finding("synthesis", "error",
                      f"the controller {t.name} is unrealisable ({counter.defeated}): the environment "
                      "forces the violation whatever the controller does", counter.trace,
                      counter.cycle, span=counter.span or t.span,
                      details={"goal": prog.controllers[t.name].goal.name,
                               "defeated": counter.defeated})
    return TargetResult(t.name, "controller", result.game_states, -1, (finding,), t.span)


def _about_target(d: Diagnostic, t) -> Diagnostic:
    """A diagnostic raised while checking target `t`, placed at the target and naming it."""
    from dataclasses import replace

    if d.span.line > 0:
        return d  # already placed in the text
    message = d.message if d.message.startswith(f"{t.name}:") else f"{t.name}: {d.message}"
    return replace(d, span=t.span or d.span, message=message)


def _conflicts(loaded: Loaded, lts: LTS) -> list[Finding]:
    from dataclasses import replace

    from .analysis.steps import steps_in_lts
    from .controller.conflicts import releaser_conflicts

    sets = {k: frozenset(v) for k, v in loaded.program.globals.sets.items()}
    return [replace(f, steps=steps_in_lts(lts, f.trace)) for f in releaser_conflicts(lts, sets)]


def _all_targets(prog):
    from .semantics.program import DEFAULT, Target

    out = [Target(n, "process", p.name_span) for n, p in prog.processes.items()]
    out += [Target(n, "controller", c.name_span) for n, c in prog.controllers.items()]
    out += [Target(n, "composite", c.name_span) for n, c in prog.composites.items()]
    if not prog.composites:
        out.append(Target(DEFAULT, "composite", None))
    return out


def check_paths(paths: Iterable[str | Path], *, target: str | None = None, strict: bool = False,
                max_states: int | None = None, engine: str = "explicit",
                controllers: bool = False, max_nodes: int | None = None,
                select: Sequence[str] | None = None, ignore: Sequence[str] = (),
                error: Sequence[str] = (), warning: Sequence[str] = (),
                reduction: str = "por", keep: list[Loaded] | None = None) -> list[FileResult]:
    """Check every spec file named by `paths`; one FileResult per file, in order.

    Each file's rules come from the configuration found upward from it (`fsmlang.toml`, or
    `[tool.fsmlang]` in `pyproject.toml`) with `select`/`ignore`/`error`/`warning` on top; an unknown
    rule name, here or in a configuration file, raises UsageError before any file is checked.
    `keep` as in check_file (the last file's loaded spec is left in it).
    """
    command_line = Selection.of(COMMAND_LINE, select, ignore, error, warning)
    finder = ConfigFinder()
    files = spec_files(paths)
    policies = {path: finder.policy(path, command_line=command_line)
                for path, problem in files if problem is None}
    out = []
    for path, problem in files:
        if problem is not None:
            out.append(FileResult(path, None, (problem,), ()))
            continue
        out.append(check_file(path, target=target, max_states=max_states, engine=engine,
                              controllers=controllers, max_nodes=max_nodes, policy=policies[path],
                              reduction=reduction, keep=keep))
    return out


def exit_code(results: Sequence[FileResult], strict: bool = False) -> int:
    """0 nothing failed; 1 a violation (or, with strict, a warning); 2 a file could not be checked."""
    if any(r.has_errors for r in results):
        return 2
    for r in results:
        for t in r.targets:
            for f in t.findings:
                if f.severity == "error" or (strict and f.severity == "warning"):
                    return 1
        if strict and any(d.severity == "warning" for d in r.diagnostics):
            return 1
    return 0
