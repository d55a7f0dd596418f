"""A checked FSP file: its symbol tables, and the compilation of any process or composite in it."""

from __future__ import annotations

import gc
from collections.abc import Callable, Iterable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from itertools import islice

from ..diagnostics import (
    Diagnostic,
    FspSemanticError,
    Span,
    StateExplosionError,
    did_you_mean,
    error,
)
from ..limits import Limits, active, within
from ..model.lts import LTS
from ..nesting import MAX_NESTING, too_deep
from ..syntax import nodes as A
from .elaborate import SequentialCompiler, instance_name, parameter_values
from .scope import (
    Globals,
    Scope,
    Value,
    as_int,
    bounded,
    capped,
    evaluate,
    expand_labels,
    fail,
    index_bindings,
    label_names,
    range_values,
    refuse_past_cap,
    set_values,
)

DEFAULT = "DEFAULT"
# process instances compiled inside one another on Python's stack; deeper ones wait on the work
# list of the outermost compile_process (_Postponed), so instance nesting costs no stack past this
_DIRECT_INSTANCES = 8
MAX_COMPONENTS = 100_000  # parts one composition expression evaluates (nested forall multiply them)


def _process_key(name: str, args) -> tuple:
    """The cache and in-progress key of a process instance: made within the limits in force, so a
    result made under one bound is not reused under another (the last two items: name, args)."""
    return ("process", active().key(), name, args)


class _Postponed(Exception):
    """An instance to build before the one being built: raised past _DIRECT_INSTANCES nested
    builds, it unwinds them to compile_process's work list; `requests` holds (name, args, span) of
    the instance needed and of each build it unwound, innermost first."""

    def __init__(self, request: tuple) -> None:
        super().__init__(request[0])
        self.requests = [request]


@dataclass(frozen=True)
class Target:
    """Something `check` can verify: a process, a composite, or LTSA's DEFAULT composition."""

    name: str
    kind: str  # "process" | "composite" | "property" | "controller"
    span: Span | None


@dataclass
class Program:
    """Definitions by name (duplicates refused, all errors collected), and compilation with a cache."""

    spec: A.Spec
    globals: Globals = field(default_factory=Globals)
    processes: dict[str, A.ProcessDef] = field(default_factory=dict)
    composites: dict[str, A.CompositeDef] = field(default_factory=dict)
    imports: dict[str, A.ImportDef] = field(default_factory=dict)
    # `constraint` and `ltl_property` definitions: processes built from LTL formulas
    constraints: dict[str, A.AssertDef] = field(default_factory=dict)
    # instances that sequential composition compiled (`P(2)` in `C = P(2);C`), LTSA's compiled table
    seq_instances: dict[str, LTS] = field(default_factory=dict)
    progress: list[A.ProgressDef] = field(default_factory=list)
    fluents: list[A.FluentDef] = field(default_factory=list)
    assertions: list[A.AssertDef] = field(default_factory=list)
    menus: list[A.MenuDef] = field(default_factory=list)
    animations: list[A.AnimationDef] = field(default_factory=list)
    # controller synthesis: `controllerSpec` goals and the `controller ||C = (ENV)~{G}.` they serve
    controller_specs: dict[str, A.ControllerSpecDef] = field(default_factory=dict)
    controllers: dict[str, A.ControllerDef] = field(default_factory=dict)
    # (program, controller name) -> its LTS: the synthesis the loader installs (the front end does not
    # import the analyses; fsmlang.analysis.synthesis.lowering.controller_lts)
    synthesiser: Callable[[Program, str], LTS] | None = None
    warnings: list[Diagnostic] = field(default_factory=list)
    unreachable: dict[str, list[tuple[str, Span | None]]] = field(default_factory=dict)
    _cache: dict = field(default_factory=dict)
    _in_progress: dict = field(default_factory=dict)  # an ordered set: the instances being built
    # compile_process's work list while it runs (None otherwise): (name, args, span) of instances
    # whose build waits on the next one's, the last built first; with _in_progress, the nesting
    _waiting: list | None = None
    _direct_limit: int = _DIRECT_INSTANCES  # len(_in_progress) past which a build is postponed
    # the language server's processes compiled for earlier versions of the text (lsp.compiled):
    # lookup(program, pdef, key) -> (LTS, unreachable) | None, and keep(...) after a clean compile
    reuse: object | None = None

    # ---- building ---------------------------------------------------------------------------------
    @staticmethod
    def of(spec: A.Spec) -> Program:
        """Index the definitions and evaluate the declarations; semantic errors are collected."""
        prog = Program(spec)
        errors: list[Diagnostic] = []
        seen: dict[str, Span] = {}
        for d in spec.definitions:
            try:
                prog._declare(d, seen)
            except FspSemanticError as e:
                errors.extend(e.diagnostics)
        errors.extend(prog._static_checks())
        if errors:
            raise FspSemanticError(errors)
        return prog

    def _declare(self, d, seen: dict[str, Span]) -> None:
        """Enter one top-level definition in its table, its name first claimed in its namespace."""
        name = getattr(d, "name", None)
        self._claim_name(d, name, seen)
        if isinstance(d, (A.ConstDef, A.RangeDef, A.SetDef)):
            self._evaluate_declaration(d, name)
        else:
            self._index_definition(d, name)

    @staticmethod
    def _claim_name(d, name: str | None, seen: dict[str, Span]) -> None:
        """Record `d`'s name in `seen` (namespace, name) -> span; a second definition is refused."""
        space = _NAMESPACE.get(type(d))
        if isinstance(d, A.AssertDef):
            # a constraint is referenced as a process; assertions have their own table
            space = "assert" if d.kind == "assert" else "process"
        if space is not None:
            # LTSA keeps processes and composites in separate tables: `L = (a->L). ||L = L.`
            key = (space, name)
            if key in seen:
                first = seen[key]
                fail(f"'{name}' is defined twice (first at line {first.line})", d.span,
                     code="duplicate")
            seen[key] = getattr(d, "name_span", None) or d.span

    def _evaluate_declaration(self, d, name: str) -> None:
        """A `const`, `range` or `set`, evaluated now (over the declarations before it) into globals."""
        g = self.globals
        scope = Scope(g)
        if isinstance(d, A.ConstDef):
            g.consts[name] = evaluate(d.expr, scope)
        elif isinstance(d, A.RangeDef):
            r = range_values(d.lo, d.hi, scope, d.span)
            g.ranges[name] = (r.start, r.stop - 1)
        else:
            g.sets[name] = set_values(d.set, scope)

    def _index_definition(self, d, name: str | None) -> None:
        """Any other definition, kept by name (or in order) for compiling and checking later."""
        if isinstance(d, A.ProcessDef):
            self.processes[name] = d
        elif isinstance(d, A.CompositeDef):
            self.composites[name] = d
        elif isinstance(d, A.ProgressDef):
            self.progress.append(d)
        elif isinstance(d, A.FluentDef):
            self.fluents.append(d)
        elif isinstance(d, A.AssertDef):
            if name in self.processes or name in self.composites:  # LTSA looks only backwards
                fail(f"'{name}' is already defined as a process (LTSA: name already defined)",
                     d.name_span or d.span, code="duplicate")
            self.assertions.append(d)
            if d.kind != "assert":
                self.constraints[name] = d
        elif isinstance(d, A.ImportDef):
            self.imports[name] = d
        elif isinstance(d, A.MenuDef):
            self.menus.append(d)
        elif isinstance(d, A.AnimationDef):
            self.animations.append(d)
        elif isinstance(d, A.ControllerSpecDef):
            self.controller_specs[name] = d
        elif isinstance(d, A.ControllerDef):
            self.controllers[name] = d

    def _static_checks(self) -> list[Diagnostic]:
        """Duplicate local definitions and undefined names in compositions, all at once.

        A name a sequential process does not define locally is LTSA's warning (the reference is
        taken to be ERROR), given when the process is compiled.
        """
        errs: list[Diagnostic] = []
        top = self.process_names() | set(self.composites)
        for p in self.processes.values():
            seen_locals: dict[str, Span] = {}
            for loc in p.locals:
                name = loc.name
                if name not in seen_locals and name != p.name:  # (the common case: nothing to say)
                    seen_locals[name] = loc.span
                    continue
                if name == p.name and not loc.indices:
                    errs.append(error("duplicate", f"the local process {name} has the name of "
                                                   "its process", loc.span))
                if name in seen_locals and not loc.indices:
                    errs.append(error("duplicate", f"{name} is defined twice in {p.name}",
                                      loc.span))
                seen_locals.setdefault(name, loc.span)
        for c in self.composites.values():
            for ref in _refs_of_comp(c.body):
                if ref.name not in top:
                    errs.append(error("undefined", f"the process '{ref.name}' is not defined",
                                      ref.span, did_you_mean(ref.name, top)))
        for k in self.controllers.values():
            for ref in _refs_of_comp(k.environment):
                if ref.name not in top:
                    errs.append(error("undefined", f"the process '{ref.name}' is not defined",
                                      ref.span, did_you_mean(ref.name, top)))
            if k.goal.name not in self.controller_specs:
                errs.append(error("undefined", f"the controllerSpec '{k.goal.name}' is not defined",
                                  k.goal.span, did_you_mean(k.goal.name, self.controller_specs)))
        return errs

    # ---- compiling --------------------------------------------------------------------------------
    def process_names(self) -> set[str]:
        """Every name a composition resolves to a machine before composites (LTSA's order:
        processes, imported processes, constraints); a synthesised controller is one too."""
        return set(self.processes) | set(self.imports) | set(self.constraints) | set(self.controllers)

    def compile_sequential(self, name: str, args: tuple[Value, ...] | None, span: Span) -> LTS:
        """A top-level sequential process (for `A;B`): composites are refused, as in LTSA.

        The instance is remembered: LTSA's DEFAULT composes every machine it compiled, so
        `C = P(2);C` makes DEFAULT compose P(2) too.
        """
        if name not in self.processes and name not in self.imports:
            if name in self.composites:
                fail(f"'{name}' is a composite; only sequential processes can be composed with ';'",
                     span)
            fail(f"the process '{name}' is not defined", span,
                 did_you_mean(name, self.processes), code="undefined")
        lts = self.compile_process(name, args, span)
        if args is not None:
            self.seq_instances.setdefault(instance_name(name, args), lts)
        return lts

    def compile_process(self, name: str, args: tuple[Value, ...] | None = None,
                        span: Span | None = None) -> LTS:
        """The LTS of a sequential process definition, with its suffix operators and modifiers
        (an imported process, or a constraint / ltl_property built from its formula, too)."""
        key = _process_key(name, args)
        if key in self._cache:
            return self._cache[key]
        if name not in self.processes:
            lts = self._compile_other(name, args, span)
            self._cache[key] = lts
            return lts
        pdef = self.processes[name]
        if self.reuse is not None and args is None and not self._in_progress:
            found = self.reuse.lookup(self, pdef, key)  # type: ignore[attr-defined]
            if found is not None:
                self._cache[key], self.unreachable[name] = found
                return found[0]
        if key in self._in_progress or self._waiting and any(
                _process_key(*w[:2]) == key for w in self._waiting):
            fail(f"{name} uses itself in a sequential composition: it would never be finished",
                 span or pdef.span, code="recursion")
        self._check_instance_depth(name, args, span or pdef.span)
        if self._waiting is None:
            return self._work_list(name, args, span)
        if len(self._in_progress) >= self._direct_limit:
            raise _Postponed((name, args, span))
        try:
            return self._build_process(key, pdef, name, args, span)
        except _Postponed as p:
            p.requests.append((name, args, span))
            raise

    def _work_list(self, name: str, args: tuple[Value, ...] | None, span: Span | None) -> LTS:
        """compile_process's outermost call: builds the instance, and each instance it postponed
        (nested past _DIRECT_INSTANCES) before the one that needs it, so that `P(I) = (a -> P(I+1))`
        100 deep needs no more stack than 8 deep. A postponed build is started again once what it
        needed is cached (at most once per instance it postponed: each is built once)."""
        waiting = self._waiting = [(name, args, span)]
        self._direct_limit = len(self._in_progress) + _DIRECT_INSTANCES  # (composites may be open)
        try:
            while waiting:
                n, a, s = waiting[-1]
                key = _process_key(n, a)
                if key not in self._cache:
                    try:
                        self._build_process(key, self.processes[n], n, a, s)
                    except _Postponed as p:
                        waiting.extend(reversed(p.requests))
                        continue
                waiting.pop()
        finally:
            self._waiting = None
        return self._cache[_process_key(name, args)]

    def _build_process(self, key: tuple, pdef: A.ProcessDef, name: str,
                       args: tuple[Value, ...] | None, span: Span | None) -> LTS:
        """The LTS of one instance of a sequential process definition, cached under `key`."""
        self._in_progress[key] = None
        # the cycle collector paused while the machine is built: its lists, tuples and dicts hold no
        # cycles and stay reachable until the LTS is made, so a collection while they grow finds
        # nothing to free (and cost a tenth of elaborating a 2 MB spec); no frame is added for it,
        # as nested instances (P(N) -> P(N+1)) spend the stack
        collecting = gc.isenabled()
        gc.disable()
        try:
            params = parameter_values(pdef, args, Scope(self.globals), span or pdef.span)
            comp = SequentialCompiler(self, pdef, params, instance_name(name, args))
            lts, warns, unreachable = comp.compile()
            self._note(warns)
            if args is None:
                self.unreachable[name] = unreachable
            lts = self._suffix(lts, pdef, Scope(self.globals, params, {}))
            lts = self._process_modifiers(lts, pdef.modifiers)
        finally:
            self._in_progress.pop(key, None)
            if collecting:
                gc.enable()
        self._cache[key] = lts
        if self.reuse is not None and args is None and not self._in_progress and not warns:
            # (a top-level instance compiled cleanly; a warning's hint names other processes)
            self.reuse.keep(self, pdef, key, lts, unreachable)  # type: ignore[attr-defined]
        return lts

    def _check_instance_depth(self, name: str, args: tuple[Value, ...] | None, span: Span) -> None:
        """Refuse instances nested past MAX_NESTING: `P(N) = (a -> P(N+1))` never repeats
        its arguments, so no `contains itself` check can catch it, and it never closes."""
        waiting = self._waiting or ()
        if len(self._in_progress) + max(0, len(waiting) - 1) < MAX_NESTING:
            return
        chain = [_process_key(*w[:2]) for w in waiting[:-1]] + list(self._in_progress)
        same = [k[-1] for k in chain if k[-2] == name and k[-1] is not None][:3]
        listed = ", ".join(instance_name(name, a) for a in same)
        fail(too_deep("process instances") + f": {instance_name(name, args)} is inside "
             + (f"{listed}, ..." if listed else "as many others")
             + "; its arguments never repeat, so its definition never closes", span,
             hint="bound the recursion with a guard (when (N < MAX) ...) or use an indexed local "
                  "process P[n:0..MAX] instead of a parameter", code="recursion")

    def _note(self, warns: Iterable[Diagnostic]) -> None:
        known = set(self.warnings)
        for w in warns:
            if w not in known:
                known.add(w)
                self.warnings.append(w)

    def _suffix(self, lts: LTS, pdef: A.ProcessDef, scope: Scope) -> LTS:
        if pdef.alpha_ext is None and pdef.relabel is None and pdef.hiding is None:
            return lts  # no suffix operator: ops is not imported
        from ..model import ops

        if pdef.alpha_ext is not None:
            lts = ops.extend_alphabet(lts, set_values(pdef.alpha_ext, scope))
        if pdef.relabel is not None:
            lts = ops.relabel(lts, self.relabel_pairs(pdef.relabel, scope))
        if pdef.hiding is not None:
            labels = set_values(pdef.hiding.set, scope)
            lts = ops.interface(lts, labels) if pdef.hiding.interface else ops.hide(lts, labels)
        return lts

    def _compile_other(self, name: str, args: tuple[Value, ...] | None, span: Span | None) -> LTS:
        """An imported process, a synthesised controller or a constraint / ltl_property, by name."""
        if name in self.controllers:
            if args is not None:
                fail(f"the controller {name} takes no arguments", span or Span.unknown(),
                     code="arity")
            if self.synthesiser is None:
                fail(f"the controller {name} needs synthesis: load the spec with fsmlang.load",
                     span or self.controllers[name].name_span, code="unrealisable")
            return self.synthesiser(self, name)
        if name in self.imports:
            from .imported import read_aut

            if args is not None:
                fail(f"the imported process {name} takes no arguments", span or Span.unknown(),
                     code="arity")
            return read_aut(self.imports[name], self.spec.path)
        from .ltl_process import formula_process

        adef = self.constraints[name]
        params = parameter_values(adef, args, Scope(self.globals), span or adef.span)
        return formula_process(self, adef, params, instance_name(name, args))

    def controllers_first(self, name: str) -> None:
        """Compile (synthesise) the controllers the controller `name`'s environment uses, directly or
        through composites, before it, innermost first: then a controller whose environment holds
        a controller whose environment ... 200 deep needs no stack per level, since each finds
        its own already built. A controller within its own environment is refused at the reference."""
        order: list[str] = []
        state: dict[str, int] = {name: 1}  # 1: on the walk's path, 2: done
        stack = [(name, iter(_refs_of_comp(self.controllers[name].environment)))]
        while stack:
            node, refs = stack[-1]
            ref = next(refs, None)
            if ref is None:
                stack.pop()
                state[node] = 2
                if node != name and node in self.controllers:
                    order.append(node)
                continue
            seen = state.get(ref.name)
            if seen == 1 and ref.name in self.controllers:
                fail(f"the controller {ref.name} is part of its own environment", ref.span,
                     code="recursion")
            if seen is not None:
                continue  # done, or a composite containing itself (refused when composed)
            body = self.controllers[ref.name].environment if ref.name in self.controllers else \
                self.composites[ref.name].body if ref.name in self.composites else None
            if body is not None:
                state[ref.name] = 1
                stack.append((ref.name, iter(_refs_of_comp(body))))
        for k in order:
            self.compile_process(k, None, self.controllers[k].name_span)

    def _process_modifiers(self, lts: LTS, modifiers: frozenset[str]) -> LTS:
        """LTSA's StateMachine: `property` (which must be deterministic), then `minimal` (tau is
        kept: a sequential process is minimised without the tau reduction), then `deterministic`."""
        if not modifiers:  # the common case imports neither module
            return lts
        from ..model import minimise, ops

        if "property" in modifiers:
            lts = ops.make_property(lts)
        if "minimal" in modifiers:
            lts = minimise.weak(lts, reduce_tau=False)
        if "deterministic" in modifiers:
            lts = minimise.determinise(lts)
        return lts

    def _composite_modifiers(self, lts: LTS, modifiers: frozenset[str]) -> LTS:
        """LTSA's CompositeState: `property` implies `deterministic` (tau removed, determinised,
        minimised), and only then are the ERROR moves added; else `minimal` reduces tau and
        minimises."""
        if not modifiers:  # the common case imports neither module
            return lts
        from ..model import minimise, ops

        if "property" in modifiers or "deterministic" in modifiers:
            lts = minimise.determinise(lts)
            if "property" in modifiers:
                lts = ops.make_property(lts)
        elif "minimal" in modifiers:
            lts = minimise.weak(lts)
        return lts

    def relabel_pairs(self, defs: Sequence, scope: Scope) -> list[tuple[str, str]]:
        """(new, old) action pairs of a relabelling; variables bound on the new side scope the old."""
        pairs: list[tuple[str, str]] = []
        for d in defs:
            if isinstance(d, A.RelabelForall):
                for sc in capped(index_scopes(d.indices, scope), d.span, "this forall gives",
                                 "relabellings", "use smaller ranges in the forall"):
                    pairs.extend(self.relabel_pairs(d.defs, sc))
                    refuse_past_cap(len(pairs), d.span, "this relabelling has", "pairs",
                                    "relabel fewer actions at once")
                continue
            for new, sc in bounded(expand_labels(d.new, scope), d.new.span):
                pairs.extend((new, old) for old in label_names(d.old, sc))
                # new and old are bounded; so is their product
                refuse_past_cap(len(pairs), d.new.span, "this relabelling has", "pairs",
                                "relabel fewer actions at once")
        return pairs

    def system(self, name: str, args: tuple[Value, ...] | None = None, *, span: Span | None = None):
        """What `check` explores for a target: an LTS for a process or a minimised composite, else a
        lazy Product (so that large compositions are searched without being materialised)."""
        cdef = self.composites.get(name)
        if cdef is None and name in self.process_names():
            return self.compile_process(name, args, span)
        if cdef is not None and cdef.modifiers - {"compose"}:
            return self.compile(name, args, span=span)
        return self._product(name, args, span)

    def _product(self, name: str, args: tuple[Value, ...] | None, span: Span | None):
        from ..model.compose import Product

        if name == DEFAULT and name not in self.composites:
            members = self.default_members()
            machines = [self.compile_process(p) for p in members]
            machines += [m for n, m in self.seq_instances.items() if n not in self.processes]
            if not machines:
                self._no_process()
            # DEFAULT has no text of its own: its messages point at its first process
            first = next((self.processes[m].name_span for m in members if m in self.processes), None)
            return Product(tuple(machines), DEFAULT, span=first)
        if name not in self.composites:
            raise KeyError(name)
        cdef = self.composites[name]
        key = ("system", active().key(), name, args)
        if key in self._cache:
            return self._cache[key]
        params = parameter_values(cdef, args, Scope(self.globals), span or cdef.span)
        scope = Scope(self.globals, params, {})
        # (the items read here, not through _comp_machines: a composite nested in a forced one
        # costs four frames a level, so MAX_NESTING levels fit the default recursion limit)
        machines: list[LTS] = []
        for item in self._comp_items(cdef.body, scope):
            machines.extend(item.machines if isinstance(item, _Group) else [item])
        if not machines:
            fail(f"the composition {name} has no components", cdef.span)
        hidden = expose = None
        if cdef.hiding is not None:
            hidden = frozenset(set_values(cdef.hiding.set, scope))
            expose = cdef.hiding.interface
        prio = low = None
        if cdef.priority is not None:
            high, pset = cdef.priority
            prio, low = frozenset(set_values(pset, scope)), not high
        product = Product(tuple(machines), instance_name(name, args), hidden=hidden,
                          expose=bool(expose), priority=prio, priority_low=bool(low),
                          span=cdef.name_span)
        self._cache[key] = product
        return product

    def compile(self, name: str, args: tuple[Value, ...] | None = None, *,
                span: Span | None = None, max_states: int | None = None) -> LTS:
        """The LTS of any process or composite (a composite is composed and materialised), within
        the limits in force (fsmlang.limits), with `max_states` as their state bound if given."""
        limits = active().with_states(max_states)
        with within(limits):
            return self._compiled(name, args, span, limits)

    def _compiled(self, name: str, args: tuple[Value, ...] | None, span: Span | None,
                  limits: Limits) -> LTS:
        from ..model.compose import explore, materialise

        if name not in self.composites and name in self.process_names():
            return self.compile_process(name, args, span)
        key = ("lts", limits.key(), name, args)
        if key in self._cache:
            return self._cache[key]
        product = self._product(name, args, span)
        graph = explore(product, record_edges=True, limits=limits)
        lts = materialise(graph, product.name)
        cdef = self.composites.get(name)
        if cdef is not None:
            lts = self._composite_modifiers(lts, cdef.modifiers)
        self._cache[key] = lts
        return lts

    def progress_specs(self) -> list:
        """The file's `progress` declarations, indexed ones expanded (`ANNOUNCE[pat1]`)."""
        from ..model.formulas import ProgressSpec

        out = []
        for p in self.progress:
            for values, sc in capped(index_bindings(p.indices, Scope(self.globals)), p.span,
                                     "this progress header gives", "instances",
                                     "use smaller ranges in the progress header"):
                name = p.name + "".join(f"[{v}]" for v in values)
                actions = frozenset(set_values(p.actions, sc))
                cond = None if p.condition is None else frozenset(set_values(p.condition, sc))
                out.append(ProgressSpec(name, actions, cond, p.span))
        return out

    def _comp_machines(self, c: A.CompExpr, scope: Scope) -> list[LTS]:
        """The component machines of a composition expression, flattened in composition order."""
        out: list[LTS] = []
        for item in self._comp_items(c, scope):
            out.extend(item.machines if isinstance(item, _Group) else [item])
        return out

    def _comp_items(self, c: A.CompExpr, scope: Scope) -> list:
        """Machines and, for a referenced plain composite, a _Group of its machines (LTSA keeps
        such a sub-composite uncomposed unless a relabelling merges its labels).

        Evaluated on an explicit stack of tasks (a chain of 100,000 `a:` prefixes needs no
        recursion): ("eval", expr, scope) pushes its result list on `results`; ("post", f, k)
        pops the k latest results, in order, and pushes f of them.
        """
        from ..model import ops

        tasks: list[tuple] = [("eval", c, scope)]
        results: list[list] = []
        evaluated = 0  # "eval" tasks taken: bounds the work of nested forall/labels before any machine
        top = c
        while tasks:
            task = tasks.pop()
            if task[0] == "post":
                _, combine, k = task
                parts = results[len(results) - k:]
                del results[len(results) - k:]
                results.append(combine(parts))
                continue
            _, c, scope = task
            evaluated += 1
            if evaluated > MAX_COMPONENTS:
                fail(f"this composition has more than {MAX_COMPONENTS:,} parts (its forall and "
                     "labels multiply them)", top.span, code="state_explosion",
                     hint="compose fewer instances, or reduce the ranges of its forall headers")
            if isinstance(c, A.CRef):
                results.append(self._comp_ref(c, scope))
            elif isinstance(c, A.CParallel):
                tasks.append(("post", _concat, len(c.items)))
                tasks.extend(("eval", item, scope) for item in reversed(c.items))
            elif isinstance(c, A.CLabel):
                named = list(bounded(expand_labels(c.labels, scope), c.labels.span))

                def labelled(parts, names=tuple(n for n, _ in named)):
                    return [_each(item, lambda m, label=label: ops.prefix(m, label))
                            for label, items in zip(names, parts) for item in items]
                tasks.append(("post", labelled, len(named)))
                tasks.extend(("eval", c.body, sc) for _, sc in reversed(named))
            elif isinstance(c, A.CShare):
                labels = label_names(c.labels, scope)

                def shared(parts, labels=labels, span=c.span):
                    with _explosion_at(span):
                        return [_each(item, lambda m: ops.share(m, labels)) for item in parts[0]]
                tasks.append(("post", shared, 1))
                tasks.append(("eval", c.body, scope))
            elif isinstance(c, A.CForall):
                scopes = _forall_scopes(c, scope)
                tasks.append(("post", _concat, len(scopes)))
                tasks.extend(("eval", c.body, sc) for sc in reversed(scopes))
            elif isinstance(c, A.CIf):
                branch = c.then if as_int(evaluate(c.cond, scope), c.cond) else c.orelse
                if branch is None:
                    results.append([])
                else:
                    tasks.append(("eval", branch, scope))
            elif isinstance(c, A.CRelabel):
                pairs = self.relabel_pairs(c.defs, scope)

                def relabelled(parts, pairs=pairs, span=c.span):
                    with _explosion_at(span):
                        return [self._relabel_item(item, pairs) for item in parts[0]]
                tasks.append(("post", relabelled, 1))
                tasks.append(("eval", c.body, scope))
            else:
                raise TypeError(f"not a composition: {c!r}")
        return results[0]

    def _comp_ref(self, c: A.CRef, scope: Scope) -> list:
        """The items of one reference in a composition: a machine, a group, or a composed LTS."""
        args = None if c.args is None else tuple(evaluate(a, scope) for a in c.args)
        if c.name in self.process_names():
            return [self.compile_process(c.name, args, c.span)]
        if (c.name, args) in self._in_progress:
            fail(f"the composition {c.name} contains itself", c.span, code="recursion")
        self._check_instance_depth(c.name, args, c.span)
        self._in_progress[(c.name, args)] = None
        try:
            sub = self.composites[c.name]
            if sub.hiding is None and sub.priority is None and not sub.modifiers:
                # (`compose` forces the composition, as any modifier does: needNotCreate)
                # LTSA's needNotCreate: a plain sub-composite contributes its machines
                params = parameter_values(sub, args, Scope(self.globals), c.span)
                machines = self._comp_machines(sub.body, Scope(self.globals, params, {}))
                return [_Group(instance_name(c.name, args), machines)]
            return [self._compiled(c.name, args, c.span, active())]  # (compile's body: one frame less)
        finally:
            self._in_progress.pop((c.name, args), None)

    def _relabel_item(self, item, pairs):
        """Relabel a machine, or a group: machine by machine unless the relabelling merges two of
        the group's labels into one, in which case LTSA composes the group first."""
        from ..model import ops
        from ..model.compose import parallel

        if isinstance(item, LTS):
            return ops.relabel(item, pairs)
        union: dict[str, None] = {}
        for m in item.machines:
            for a in m.alphabet:
                union.setdefault(a, None)
        probe = ops.relabel(LTS("alpha", ("S",), ("tau", *union), ()), pairs)
        if len(item.machines) > 1 and len(probe.alphabet) < len(union) + _added(pairs, union):
            return ops.relabel(parallel(item.machines, item.name), pairs)
        return _Group(item.name, [ops.relabel(m, pairs) for m in item.machines])

    # ---- targets ----------------------------------------------------------------------------------
    def default_members(self) -> list[str]:
        """LTSA's DEFAULT: every top-level process of the file in text order, imported processes
        and constraints (LTSA's compileConstraints adds them to its compiled table)."""
        return [*self.processes, *self.imports, *self.constraints]

    def targets(self) -> list[Target]:
        """What `check FILE` verifies by default, as LTSA offers it: every composite, else DEFAULT.

        A file with one (non-property) process and no composite has that process as its target.
        Synthesised controllers come first (their realisability is checked; `compile` and
        `simulate` take the first as the file's default target).
        """
        ctl = [Target(n, "controller", c.name_span) for n, c in self.controllers.items()]
        if self.composites:
            return ctl + [Target(n, "composite", c.name_span) for n, c in self.composites.items()]
        if ctl:
            return ctl
        if not self.process_names():
            self._no_process()
        plain = [p for p in self.processes.values() if "property" not in p.modifiers]
        if len(self.processes) == 1 and plain and not self.imports and not self.constraints:
            return [Target(plain[0].name, "process", plain[0].name_span)]
        return [Target(DEFAULT, "composite", None)]

    def _no_process(self):
        """A positioned error for a file of declarations only: there is nothing to verify."""
        defs = self.spec.definitions
        first = defs[0].span if defs else Span(1, 1, 1, 2, self.spec.path)
        kinds = sorted({type(d).__name__.removesuffix("Def").lower() for d in defs})
        fail(f"the file defines no process to check (LTSA composes its processes into DEFAULT; "
             f"this file has only {', '.join(kinds) or 'comments'})", first, code="no_target",
             hint="add a process, e.g. P = (a -> P).")

    def target_names(self) -> list[str]:
        """Every name `--target` accepts."""
        names = list(dict.fromkeys([*self.processes, *self.imports, *self.constraints,
                                    *self.controllers, *self.composites]))
        if not self.composites:
            names.append(DEFAULT)
        return names


# Which table a definition's name goes in (LTSA: one table per kind; duplicates only within one).
_NAMESPACE = {A.ConstDef: "const", A.RangeDef: "range", A.SetDef: "set", A.ProcessDef: "process",
              A.ImportDef: "process", A.CompositeDef: "composite", A.ControllerDef: "process",
              A.ControllerSpecDef: "controllerSpec"}


@dataclass
class _Group:
    """A referenced composite kept as its machines (LTSA's uncomposed CompositeState)."""

    name: str
    machines: list


def _concat(parts: list[list]) -> list:
    """The items of several sub-expressions, in order."""
    return [item for items in parts for item in items]


@contextmanager
def _explosion_at(span: Span):
    """Re-raise a state explosion of the operator being applied at the operator (`{a,b}::P`), not
    at the definition of the machine it was applied to."""
    try:
        yield
    except StateExplosionError as e:
        d = e.diagnostics[0]
        raise StateExplosionError([error(d.code, d.message, span, d.hint)]) from None


def _each(item, f):
    """Apply a machine operation to a machine, or to every machine of a group."""
    return _Group(item.name, [f(m) for m in item.machines]) if isinstance(item, _Group) else f(item)


def _added(pairs, alphabet) -> int:
    """How many extra labels one-to-many relabelling adds to `alphabet` (they are not merges)."""
    from collections import Counter

    from ..model.ops import covered_by

    olds = Counter(old for _, old in pairs)
    return sum(n - 1 for old, n in olds.items() if any(covered_by(a, [old]) for a in alphabet))


def index_scopes(indices, scope: Scope):
    """Every scope a `forall [i:R][j:S]` header produces, in order (scope.index_bindings' scopes)."""
    return (sc for _, sc in index_bindings(indices, scope))


def _refs_of_comp(c) -> Iterable[A.CRef]:
    """The composite references in a composition expression, in text order (no recursion)."""
    stack = [c]
    while stack:
        c = stack.pop()
        if isinstance(c, A.CRef):
            yield c
        elif isinstance(c, A.CParallel):
            stack.extend(reversed(c.items))
        elif isinstance(c, (A.CLabel, A.CShare, A.CForall, A.CRelabel)):
            stack.append(c.body)
        elif isinstance(c, A.CIf):
            if c.orelse is not None:
                stack.append(c.orelse)
            stack.append(c.then)


def _forall_scopes(c: A.CForall, scope: Scope) -> list[Scope]:
    """The scopes of a composition's `forall` header, in order; refused past MAX_COMPONENTS, before
    the rest are made (a header over 10,000,000 values is not enumerated)."""
    scopes = list(islice(index_scopes(c.indices, scope), MAX_COMPONENTS + 1))
    if len(scopes) > MAX_COMPONENTS:
        fail(f"this composition has more than {MAX_COMPONENTS:,} parts (its forall and "
             "labels multiply them)", c.span, code="state_explosion",
             hint="compose fewer instances, or reduce the ranges of its forall headers")
    return scopes
