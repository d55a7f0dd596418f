"""Values, expressions and action labels: LTSA's evaluation rules in one place.

LTSA joins the parts of a label with '.', so `a[1]` and the label `a.1` are the same action and
`phil[i].left` with i = 0 is the action `phil.0.left`; fsmlang keeps that spelling for actions (it is
what LTSA prints in traces) and writes state names FSP-style (`C[2]`).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Union

from ..diagnostics import FspSemanticError, Span, did_you_mean, error
from ..syntax import ast as A

Value = Union[int, str]
INT_MIN, INT_MAX = -(2 ** 31), 2 ** 31 - 1


def fail(message: str, span: Span, hint: str | None = None, code: str = "semantic"):
    """Raise a positioned semantic error."""
    raise FspSemanticError([error(code, message, span, hint)])


@dataclass
class Globals:
    """The file's constants, ranges and sets, and where each was defined."""

    consts: dict[str, Value] = field(default_factory=dict)
    ranges: dict[str, tuple[int, int]] = field(default_factory=dict)
    sets: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def names(self) -> list[str]:
        """Every declared name (for 'did you mean' hints)."""
        return [*self.consts, *self.ranges, *self.sets]


@dataclass(frozen=True)
class Scope:
    """What a name means at one point: globals, process parameters, and bound index variables."""

    globals: Globals
    params: Mapping[str, Value] = field(default_factory=dict)
    vars: Mapping[str, Value] = field(default_factory=dict)

    def bind(self, name: str, value: Value) -> Scope:
        """A scope with one more bound variable."""
        return Scope(self.globals, self.params, {**self.vars, name: value})

    def with_params(self, params: Mapping[str, Value]) -> Scope:
        """A scope for a process body with these parameter values."""
        return Scope(self.globals, params, {})


def _java_div(a: int, b: int) -> int:
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def _wrap(v: int) -> int:
    """Java int arithmetic wraps at 32 bits; so does LTSA's."""
    return (v + 2 ** 31) % 2 ** 32 - 2 ** 31


def evaluate(e: A.Expr, scope: Scope) -> Value:
    """The value of an expression: an int, or a label string ('pat1 or a set-bound variable)."""
    if isinstance(e, A.Int):
        return _wrap(e.value)
    if isinstance(e, A.Label):
        return e.value
    if isinstance(e, A.Var):
        if e.name in scope.vars:
            return scope.vars[e.name]
        fail(f"the variable '{e.name}' is not bound here", e.span,
             did_you_mean(e.name, scope.vars) or "bind it in an index, e.g. a[i:0..3]")
    if isinstance(e, A.Name):
        if e.name in scope.params:
            return scope.params[e.name]
        g = scope.globals
        if e.name in g.consts:
            return g.consts[e.name]
        if e.name in g.ranges or e.name in g.sets:
            fail(f"'{e.name}' is a {'range' if e.name in g.ranges else 'set'}, not a value", e.span)
        fail(f"'{e.name}' is not defined", e.span,
             did_you_mean(e.name, [*scope.params, *g.consts]), code="undefined")
    if isinstance(e, A.Count):
        return len(set_named(e.set_name, scope, e.span))
    if isinstance(e, A.At):
        items = set_named(e.set_name, scope, e.span)
        i = as_int(evaluate(e.index, scope), e.index)
        if not 0 <= i < len(items):
            fail(f"@({e.set_name}, {i}): index out of range 0..{len(items) - 1}", e.span)
        return items[i]
    if isinstance(e, A.Unary):
        v = evaluate(e.operand, scope)
        if e.op == "!":
            return int(not as_int(v, e.operand))
        return _wrap(-as_int(v, e.operand))
    if isinstance(e, A.Binary):
        return _binary(e, scope)
    raise TypeError(f"not an expression: {e!r}")


def _binary(e: A.Binary, scope: Scope) -> Value:
    op = e.op
    if op in ("&&", "||"):  # short-circuit, as in Java
        left = as_int(evaluate(e.left, scope), e.left)
        if op == "&&" and not left:
            return 0
        if op == "||" and left:
            return 1
        return int(bool(as_int(evaluate(e.right, scope), e.right)))
    a, b = evaluate(e.left, scope), evaluate(e.right, scope)
    if op in ("==", "!="):
        same = a == b
        return int(same if op == "==" else not same)
    x, y = as_int(a, e.left), as_int(b, e.right)
    if op in ("/", "%") and y == 0:
        fail("division by zero", e.span, code="division_by_zero")
    result = {
        "+": lambda: x + y, "-": lambda: x - y, "*": lambda: x * y,
        "/": lambda: _java_div(x, y), "%": lambda: x - y * _java_div(x, y),
        "<": lambda: int(x < y), "<=": lambda: int(x <= y), ">": lambda: int(x > y),
        ">=": lambda: int(x >= y), "&": lambda: x & y, "|": lambda: x | y, "^": lambda: x ^ y,
        "<<": lambda: x << (y & 31), ">>": lambda: x >> (y & 31),
    }[op]()
    return _wrap(result)


def as_int(v: Value, where) -> int:
    """The value as an int, or a positioned error when it is a label."""
    if isinstance(v, int):
        return v
    fail(f"'{v}' is a label, but a number is needed here", where.span)


def value_text(v: Value) -> str:
    """How a value appears inside an action or state name."""
    return str(v)


# ---- ranges and sets ----------------------------------------------------------------------------
def range_values(lo: A.Expr, hi: A.Expr, scope: Scope, span: Span) -> range:
    """The ints lo..hi (an empty range is an error, as in LTSA)."""
    a, b = as_int(evaluate(lo, scope), lo), as_int(evaluate(hi, scope), hi)
    if a > b:
        fail(f"the range {a}..{b} is empty (its lower bound is above its upper bound)", span)
    if b - a > 10_000_000:
        fail(f"the range {a}..{b} has more than ten million values", span, code="state_explosion")
    return range(a, b + 1)


def set_named(name: str, scope: Scope, span: Span) -> tuple[str, ...]:
    """The elements of a declared set."""
    g = scope.globals
    if name in g.sets:
        return g.sets[name]
    hint = did_you_mean(name, g.sets)
    if name in g.ranges or name in g.consts:
        fail(f"'{name}' is not a set", span)
    fail(f"the set '{name}' is not defined", span, hint, code="undefined")


def set_values(s: A.SetExpr | A.LabelElem, scope: Scope) -> tuple[str, ...]:
    """The actions of a set expression (or a label element: labels, or a set minus others), in
    order, without repeats."""
    if isinstance(s, A.SetRef):
        return set_named(s.name, scope, s.span)
    if isinstance(s, A.Labels):
        return tuple(dict.fromkeys(label_names(s, scope)))
    out: dict[str, None] = {}
    for elem in (s,) if isinstance(s, A.SetElem) else s.elems:
        names = [n for n, _ in expand_labels(elem.labels, scope)]
        minus: set[str] = set()
        for m in elem.minus:
            minus.update(n for n, _ in expand_labels(m, scope))
        for n in names:
            if n not in minus:
                out.setdefault(n, None)
    return tuple(out)


def domain_values(d, scope: Scope, span: Span) -> list[Value]:
    """The values an index variable ranges over: a range literal, a range or set name, or a set."""
    if isinstance(d, A.RangeLit):
        return list(range_values(d.lo, d.hi, scope, d.span))
    if isinstance(d, A.RangeRef):
        g = scope.globals
        if d.name in g.ranges:
            lo, hi = g.ranges[d.name]
            return list(range(lo, hi + 1))
        if d.name in g.sets:
            return list(g.sets[d.name])
        fail(f"'{d.name}' is not a range or set", d.span,
             did_you_mean(d.name, [*g.ranges, *g.sets]), code="undefined")
    return list(set_values(d, scope))


def index_values(ix: A.Index, scope: Scope) -> Iterator[tuple[Value, Scope]]:
    """Each value an index denotes, with the scope extended by its binding (if it binds)."""
    if isinstance(ix, A.IndexBind):
        # binding a bound name again rebinds it for what follows, as LTSA's locals table does
        for v in domain_values(ix.domain, scope, ix.span):
            yield v, scope.bind(ix.var, v)
    elif isinstance(ix, A.IndexRange):
        for v in range_values(ix.lo, ix.hi, scope, ix.span):
            yield v, scope
    elif isinstance(ix, A.IndexSet):
        for v in set_values(ix.set, scope):
            yield v, scope
    else:
        e = ix.expr
        g = scope.globals
        if isinstance(e, A.Name) and e.name not in scope.params and e.name not in g.consts:
            if e.name in g.ranges:
                lo, hi = g.ranges[e.name]
                for v in range(lo, hi + 1):
                    yield v, scope
                return
            if e.name in g.sets:
                for v in g.sets[e.name]:
                    yield v, scope
                return
        yield evaluate(e, scope), scope


def expand_labels(labels: A.Labels, scope: Scope) -> Iterator[tuple[str, Scope]]:
    """Every action a label expression denotes, in LTSA's order, with the bindings it made."""
    parts = labels.parts

    def walk(k: int, prefix: str, sc: Scope) -> Iterator[tuple[str, Scope]]:
        if k == len(parts):
            yield prefix, sc
            return
        p = parts[k]

        def join(piece: str) -> str:
            return piece if not prefix else f"{prefix}.{piece}"

        if isinstance(p, A.PName):
            yield from walk(k + 1, join(p.name), sc)
        elif isinstance(p, A.PUpper):
            for v in set_named(p.name, sc, p.span):
                yield from walk(k + 1, join(v), sc)
        elif isinstance(p, A.PSet):
            for v in set_values(p.set, sc):
                yield from walk(k + 1, join(v), sc)
        else:
            for v, sc2 in index_values(p.index, sc):
                yield from walk(k + 1, join(value_text(v)), sc2)

    yield from walk(0, "", scope)


def label_names(labels: A.Labels, scope: Scope) -> list[str]:
    """The actions of a label expression, without the bindings."""
    return [n for n, _ in expand_labels(labels, scope)]
