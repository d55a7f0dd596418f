"""`fsmlang check`: files -> FileResults, with every check the targets call for.

Per file: the front end's diagnostics (errors stop the file); per sequential process the static
checks (fsmlang.analysis.static: nondeterminism, states never reached); per target (the composites,
else LTSA's DEFAULT, or the one named) the explored checks (fsmlang.explored: deadlock, property
violation, progress, LTL assertions). Which rules run and how severe their findings are is the
file's Policy (fsmlang.config): a rule selected off is not even computed where that saves work
(progress, LTL, the static checks).
"""

from __future__ import annotations

import gc
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

from .analysis.findings import FileResult, Finding, TargetResult
from .analysis.static import nondeterminism_findings, unreachable_findings
from .config import COMMAND_LINE, ConfigFinder, Policy, Selection, inline_suppressions
from .diagnostics import Diagnostic, FsmlangError, Span, StateExplosionError, did_you_mean, error
from .explored import CheckOptions, explored_result, violated_properties
from .fileio import STDIN
from .limits import Limits, active, within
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


def check_options(*, max_states: int | None = None, engine: str = "explicit",
                  controllers: bool = False, max_nodes: int | None = None, reduction: str = "por",
                  limits: Limits | None = None) -> CheckOptions:
    """The run's options, made once at the API's edge: `limits` (default: the record in force, the
    CLI's --max-memory and --time-limit) with `max_states` and `max_nodes` on top where given."""
    limits = (limits or active()).with_states(max_states)
    if max_nodes is not None:
        limits = replace(limits, max_nodes=max_nodes)
    return CheckOptions(limits, engine, reduction, controllers)


def check_file(path: str, *, target: str | None = None, max_states: int | None = None,
               engine: str = "explicit", controllers: bool = False,
               max_nodes: int | None = None, policy: Policy | None = None,
               reduction: str = "por", keep: list[Loaded] | None = None,
               options: CheckOptions | None = None) -> FileResult:
    """Every check of one spec file; errors in the input become diagnostics, not exceptions.

    `policy` (default: every rule at its default severity) chooses the rules that run and their
    severities; `// fsmlang: ignore[...]` comments in the file drop findings on their lines.
    `reduction` ("por" or "none") is used where progress does not run (see check_system).
    With `keep`, the loaded spec is left in it (the one left before is let go first) instead of
    freed on return: a caller about to end its process (the CLI) need not spend the time, a tenth
    of a second for the two million objects of a 2 MB spec. `options` (made by check_options from
    the other keywords when not given) holds the engine and the limits, passed down unchanged.
    """
    if options is None:
        options = check_options(max_states=max_states, engine=engine, controllers=controllers,
                                max_nodes=max_nodes, reduction=reduction)
    if keep:
        keep.clear()
    freeze = gc.get_freeze_count() == 0  # (what a caller froze stays as it is)
    try:
        with _collector_paused(), within(options.limits):
            loaded = load(path)
            if freeze:
                gc.freeze()  # the text, the AST and the tables: nothing later collects them
    except FsmlangError as e:
        return FileResult(path, e.source, e.diagnostics, ())
    if keep is not None:
        keep.append(loaded)
    try:
        return check_loaded(loaded, target=target, policy=policy, options=options)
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
                 reduction: str = "por", options: CheckOptions | None = None) -> FileResult:
    """Every check of a loaded spec (an editor's buffer too); `explore=False` keeps the static ones;
    `reduction` and `options` as in check_file. The limits are in force while it runs, so the
    elaboration of each process is bounded by them too."""
    if options is None:
        options = check_options(max_states=max_states, engine=engine, controllers=controllers,
                                max_nodes=max_nodes, reduction=reduction)
    with within(options.limits):
        return _check_loaded(loaded, target, policy or Policy(), explore, options)


def _check_loaded(loaded: Loaded, target: str | None, policy: Policy, explore: bool,
                  options: CheckOptions) -> FileResult:
    """check_loaded's body, with the options' limits in force."""
    controllers = options.controllers
    path = loaded.path
    prog = loaded.program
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
                    results.append(_tuned(_controller_result(prog, t, options), policy, suppressed))
                except FsmlangError as e:
                    diagnostics.extend(_about_target(d, t) for d in e.diagnostics)
                continue
            try:
                explored, notes = explored_result(loaded, t, options, policy)
                diagnostics.extend(notes)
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
    hidden = violated_properties(dropped) - violated_properties(kept)
    verdicts = tuple(replace(v, note="its finding is suppressed") if (v.kind, v.name) in hidden
                     else v for v in t.properties)
    return replace(t, findings=tuple(kept), properties=verdicts)


def _controller_result(prog, t, options: CheckOptions) -> TargetResult:
    """A `controller` target: realisable (its controller's size), or the counter-strategy as a finding."""
    from .analysis.synthesis.lowering import solve

    result = solve(prog, t.name, "symbolic" if options.engine == "symbolic" else "explicit",
                   options.limits)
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
                reduction: str = "por", keep: list[Loaded] | None = None,
                limits: Limits | None = None) -> list[FileResult]:
    """Check every spec file named by `paths`; one FileResult per file, in order.

    Each file's rules come from the configuration found upward from it (`fsmlang.toml`, or
    `[tool.fsmlang]` in `pyproject.toml`) with `select`/`ignore`/`error`/`warning` on top; an unknown
    rule name, here or in a configuration file, raises UsageError before any file is checked.
    `keep` as in check_file (the last file's loaded spec is left in it). The options and the limits
    (`limits`, default the record in force, with `max_states` and `max_nodes` on top) are made
    once here and passed unchanged to every file's checks.
    """
    options = check_options(max_states=max_states, engine=engine, controllers=controllers,
                            max_nodes=max_nodes, reduction=reduction, limits=limits)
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
        out.append(check_file(path, target=target, policy=policies[path], keep=keep,
                              options=options))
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
