"""`controllerSpec` and `controller ||C = (ENV)~{G}.` lowered to a Goal and solved (the front end's
Program calls `controller_lts` through its `synthesiser` hook, which fsmlang.loading installs, so the
front end never imports the analyses).

The environment is the composition expression's machines (not composed here: the solver composes
them with the goal's properties and fluent observers); safety names property processes, assumption
and liveness name `assert` definitions that are propositions over fluents (MTSA's reading), and
`controllable` must name actions of the environment. Every misuse is a positioned error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...diagnostics import Diagnostic, FspSemanticError, did_you_mean, error
from ...semantics.scope import Scope, set_values
from ...syntax import nodes as A

if TYPE_CHECKING:
    from ...limits import Limits
    from ...model.lts import LTS
    from ...semantics.program import Program
    from .goal import Goal
    from .solve import SynthesisResult

ENGINES = ("explicit", "symbolic")
_OPERATORS = {"Always": "[]", "Eventually": "<>", "Next": "X", "Until": "U", "WeakUntil": "W"}


def environment(program: Program, cdef: A.ControllerDef) -> list[LTS]:
    """The environment's machines, in composition order."""
    return program._comp_machines(cdef.environment, Scope(program.globals))


def lower_goal(program: Program, cdef: A.ControllerDef, env: list[LTS]) -> Goal:
    """The Goal the controller `cdef` names, checked against its environment (all errors at once)."""
    from ...semantics.temporal import Lowering, fluents
    from ..ltl import Fluent
    from .goal import PROPOSITIONAL, Goal, Proposition

    spec = program.controller_specs.get(cdef.goal.name)
    if spec is None:
        raise FspSemanticError([error("undefined", f"the controllerSpec '{cdef.goal.name}' is not "
                                      "defined", cdef.goal.span,
                                      did_you_mean(cdef.goal.name, program.controller_specs))])
    errs: list[Diagnostic] = []
    scope = Scope(program.globals)
    alphabet = {a for m in env for a in m.alphabet if a != "tau"}
    safety = []
    for ref in spec.safety:
        lts = _property(program, ref, errs)
        if lts is not None:
            safety.append(lts)
    lowering = Lowering(program)
    asserts = {a.name: a for a in program.assertions if a.kind == "assert"}
    props: dict[str, list] = {"assumption": [], "liveness": []}
    for key, refs in (("assumption", spec.assumptions), ("liveness", spec.liveness)):
        for ref in refs:
            if ref.name not in asserts:
                errs.append(error("undefined", f"{key} '{ref.name}' of {spec.name} is not an "
                                  "assert definition", ref.span, did_you_mean(ref.name, asserts)))
                continue
            try:
                formula = lowering.assertion(ref.name)
            except FspSemanticError as e:
                errs.extend(e.diagnostics)
                continue
            bad = _temporal(formula, PROPOSITIONAL)
            if bad is not None:
                errs.append(error("temporal_goal", f"{key} {ref.name} of {spec.name} uses the "
                                  f"temporal operator {bad}: MTSA's goals are propositions over "
                                  "fluents (GR(1) reads each as 'infinitely often')", ref.span))
                continue
            props[key].append(Proposition(ref.name, formula, ref.span))  # placed at the goal's line
    controllable = _actions(spec.controllable, scope, alphabet, "controllable", spec, errs)
    marking = _actions(spec.marking, scope, alphabet, "marking", spec, errs)
    if errs:
        raise FspSemanticError(errs)
    flu: dict[str, Fluent] = fluents(program)
    return Goal(spec.name, frozenset(controllable), tuple(safety), tuple(props["assumption"]),
                tuple(props["liveness"]), flu, frozenset(marking), spec.nonblocking, spec.name_span)


def _property(program: Program, ref: A.SpecName, errs: list) -> LTS | None:
    """The property process `ref` names, or None with the error appended."""
    from ...diagnostics import FsmlangError

    known = program.process_names() | set(program.composites)
    if ref.name not in known:
        errs.append(error("undefined", f"the safety property '{ref.name}' is not defined", ref.span,
                          did_you_mean(ref.name, known)))
        return None
    try:
        lts = program.compile(ref.name, span=ref.span)
    except FsmlangError as e:
        errs.extend(e.diagnostics)
        return None
    if not lts.is_property:
        errs.append(error("not_property", f"safety names {ref.name}, which is not a property "
                          f"(write 'property {ref.name} = ...')", ref.span))
        return None
    return lts


def _actions(expr, scope: Scope, alphabet: set[str], key: str, spec: A.ControllerSpecDef,
             errs: list) -> list[str]:
    """The actions of a `controllable` or `marking` clause; each must be the environment's."""
    if expr is None:
        return []
    try:
        names = list(set_values(expr, scope))
    except FspSemanticError as e:
        errs.extend(e.diagnostics)
        return []
    for a in names:
        if a not in alphabet:
            errs.append(error("unknown_action", f"{key} action '{a}' of {spec.name} is not an action "
                              "of the environment", getattr(expr, "span", spec.span),
                              did_you_mean(a, alphabet)))
    return names


def _temporal(formula, propositional) -> str | None:
    """The name of the first temporal operator in a lowered formula, or None."""
    from ...model.formulas import subformulas

    for f in subformulas(formula):
        if not isinstance(f, propositional):
            name = type(f).__name__
            return _OPERATORS.get(name, name)
    return None


def solve(program: Program, name: str, engine: str = "explicit",
          limits: Limits | None = None) -> SynthesisResult:
    """The synthesis result of the controller `name` within `limits` (default: the record in
    force), cached per engine and limits."""
    from ...limits import active
    from .solve import synthesise

    limits = limits or active()
    key = ("synthesis", name, engine, limits.key())
    if key not in program._cache:
        cdef = program.controllers[name]
        program.controllers_first(name)  # (controllers in its environment: built first, no stack)
        env = environment(program, cdef)
        goal = lower_goal(program, cdef, env)
        program._cache[key] = synthesise(env, goal, name=name, engine=engine, limits=limits)
    return program._cache[key]


def controller_lts(program: Program, name: str) -> LTS:
    """The synthesised controller as an LTS; an unrealisable one is an error at its definition."""
    cdef = program.controllers[name]
    result = solve(program, name)
    if not result.realisable:
        span = result.counter.span or cdef.name_span
        raise FspSemanticError([error("unrealisable", f"the controller {name} ({cdef.goal.name}) is "
                                      "unrealisable: " + result.counter.explain(), span)])
    return result.controller
