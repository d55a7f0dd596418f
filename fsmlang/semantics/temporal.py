"""Fluents and `assert` formulas lowered to the plain formulas of fsmlang.model.formulas.

Quantifiers and indexed names are expanded here: `forall [i:R] F[i]` becomes a conjunction,
`RED[ID]` (a fluent indexed by a whole range) a disjunction, an action set a disjunction of actions,
and an assertion named inside another (`assert CROSS = (REDCROSS && BLUECROSS)`) is substituted.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import reduce
from typing import TYPE_CHECKING

from ..diagnostics import Span, did_you_mean
from ..syntax import nodes as A
from .scope import Scope, as_int, bounded, evaluate, expand_labels, fail, label_names, set_values

if TYPE_CHECKING:
    from .program import Program


def instance_name(name: str, dotted_values: str) -> str:
    """`RED[1]` from the fluent name and LTSA's dotted index values ("1")."""
    if not dotted_values:
        return name
    return name + "".join(f"[{v}]" for v in dotted_values.split("."))


def _index_suffixes(parts, scope: Scope) -> list[tuple[str, Scope]]:
    """The dotted values of index parts (`[i][c]`), with the bindings they make."""
    if not parts:
        return [("", scope)]
    probe = A.Labels((A.PName("x"), *parts))
    span = next((s for p in parts for s in (p.span, getattr(p.index, "span", p.span)) if s.line > 0),
                Span.unknown())
    return [(name[2:], sc) for name, sc in bounded(expand_labels(probe, scope), span)]


def fluents(program: Program):
    """Every fluent instance of the file, by name, as fsmlang.model.formulas.Fluent."""
    from ..model.formulas import Fluent

    out = {}
    for f in program.fluents:
        for values, sc in _index_suffixes([A.PIndex(ix) for ix in f.indices], Scope(program.globals)):
            name = instance_name(f.name, values)
            init = frozenset(set_values(f.initiating, sc))
            term = frozenset(set_values(f.terminating, sc))
            initially = bool(as_int(evaluate(f.initially, sc), f.initially)) if f.initially else False
            try:
                out[name] = Fluent(name, init, term, initially)
            except ValueError as e:
                fail(str(e), f.span)
    return out


def _any(items):
    from ..model.formulas import FalseF, Or

    items = list(items)
    if not items:
        return FalseF()
    return reduce(Or, items)


def _all(items):
    from ..model.formulas import And, TrueF

    items = list(items)
    if not items:
        return TrueF()
    return reduce(And, items)


@dataclass(frozen=True)
class _Apply:
    """An operator waiting for its lowered operands: `build(*operands)`, arity len(operands)."""

    build: Callable
    operands: tuple

    @property
    def arity(self) -> int:
        return len(self.operands)


@dataclass(frozen=True)
class _Inline:
    """A reference to an assertion, whose formula is lowered in its place (`args`: None for the
    parameters' defaults)."""

    name: str
    args: tuple | None
    span: object


@dataclass(frozen=True)
class _Done:
    """The end of an inlined assertion's formula: its lowered value is on top of the value stack."""

    key: tuple


class Lowering:
    """Lowers the assertions of one program; assertion references are substituted (cycles refused),
    each (assertion, arguments) once: `A2 = (A1 && A1)`, `A3 = (A2 && A2)`, ... shares its parts."""

    def __init__(self, program: Program):
        self.program = program
        self.asserts = {a.name: a for a in program.assertions}
        self.fluent_names = {f.name for f in program.fluents}
        self._stack: list[str] = []
        self.atoms: list[tuple[str, object]] = []  # (action, the span of its atom) of each lowered
        self.fluent_atoms: list[tuple[str, object]] = []  # (fluent instance, its atom's span)
        self._lowered: dict[tuple, object] = {}

    def assertion(self, name: str, args: tuple | None = None, span=None):
        """The lowered formula of the assertion `name` (with its parameters' defaults, or `args`)."""
        return self._walk(_Inline(name, args, span))

    def formula(self, f: A.Formula, scope: Scope):
        """One formula node, lowered in `scope`."""
        return self._walk((f, scope))

    def _walk(self, start):
        """Lower `start` (a (node, scope) or an _Inline) without recursion, so that a formula of any
        depth, and a chain of assertions each naming the one before, lowers: an explicit stack of
        nodes to expand, assertions to inline and operators to apply, the lowered operands on a
        value stack in their written order."""
        values: list = []
        todo: list = [start]
        depth = len(self._stack)
        try:
            while todo:
                item = todo.pop()
                if isinstance(item, _Apply):
                    args = values[len(values) - item.arity:] if item.arity else []
                    del values[len(values) - item.arity:]
                    values.append(item.build(*args))
                    continue
                if isinstance(item, _Done):
                    self._lowered[item.key] = values[-1]
                    self._stack.pop()
                    continue
                parts = self._inline(item) if isinstance(item, _Inline) else self._parts(*item)
                if isinstance(parts, _Apply):
                    todo.append(parts)
                    todo.extend(reversed(parts.operands))
                elif isinstance(parts, (_Inline, list)):
                    todo.extend(parts if isinstance(parts, list) else [parts])
                else:
                    values.append(parts)
        finally:
            del self._stack[depth:]
        (out,) = values
        return out

    def _inline(self, ref: _Inline):
        """An assertion's lowered formula when known, else the steps that lower it in its place."""
        from .elaborate import parameter_values

        a = self.asserts[ref.name]
        params = parameter_values(a, ref.args, Scope(self.program.globals), ref.span or a.span)
        key = (ref.name, tuple(sorted(params.items())))
        if key in self._lowered:
            return self._lowered[key]
        if ref.name in self._stack:
            fail(f"the assertion {ref.name} refers to itself", a.span)
        self._stack.append(ref.name)
        return [_Done(key), (a.formula, Scope(self.program.globals, params, {}))]

    def _parts(self, f: A.Formula, scope: Scope):
        """A leaf's lowered formula, or the operator (an _Apply) over the node's operands."""
        from ..model import formulas as L

        if isinstance(f, A.LNot):
            return _Apply(L.Not, ((f.operand, scope),))
        if isinstance(f, A.LUnary):
            op = {"[]": L.Always, "<>": L.Eventually, "X": L.Next}[f.op]
            return _Apply(op, ((f.operand, scope),))
        if isinstance(f, A.LBinary):
            op = {"&&": L.And, "||": L.Or, "->": L.Implies, "<->": L.Iff, "U": L.Until,
                  "W": L.WeakUntil}[f.op]
            return _Apply(op, ((f.left, scope), (f.right, scope)))
        if isinstance(f, A.LQuant):
            parts = [A.PIndex(ix) for ix in f.indices]
            bodies = tuple((f.body, sc) for _, sc in _index_suffixes(parts, scope))
            join = _all if f.forall else _any
            return _Apply(lambda *xs: join(xs), bodies)
        if isinstance(f, A.LRigid):
            return L.TrueF() if as_int(evaluate(f.expr, scope), f.expr) else L.FalseF()
        if isinstance(f, A.LRef):
            return self._ref(f, scope)
        if isinstance(f, A.LCall):
            if f.name not in self.asserts:
                fail(f"'{f.name}' is not an assertion", f.span,
                     did_you_mean(f.name, self.asserts), code="undefined")
            return _Inline(f.name, tuple(evaluate(x, scope) for x in f.args), f.span)
        raise TypeError(f"not a formula: {f!r}")

    def _ref(self, f: A.LRef, scope: Scope):
        from ..model import formulas as L

        head, rest = f.labels.parts[0], f.labels.parts[1:]
        if isinstance(head, A.PUpper):
            name = head.name
            if name in self.asserts and not rest:
                return _Inline(name, None, None)
            if name in self.fluent_names:
                instances = [instance_name(name, v) for v, _ in _index_suffixes(rest, scope)]
                self.fluent_atoms += [(i, f.span) for i in instances]
                return _any(L.Atom(i) for i in instances)
            if name in {"True", "TRUE"} and not rest:
                return L.TrueF()
            if name in {"False", "FALSE"} and not rest:
                return L.FalseF()
            if name in self.program.globals.consts and not rest:
                return L.TrueF() if self.program.globals.consts[name] else L.FalseF()
            if name not in self.program.globals.sets:
                fail(f"'{name}' is not a fluent, an assertion or a set", head.span,
                     did_you_mean(name, [*self.fluent_names, *self.asserts]), code="undefined")
        names = label_names(f.labels, scope)
        self.atoms += [(a, f.span) for a in names]
        return _any(L.Atom(a) for a in names)
