"""Values, expressions and action labels: LTSA's evaluation rules in one place.

LTSA joins the parts of a label with '.', so `a[1]` and the label `a.1` are the same action and
`phil[i].left` with i = 0 is the action `phil.0.left`; fsmlang keeps that spelling for actions (it is
what LTSA prints in traces) and writes state names FSP-style (`C[2]`).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from itertools import repeat
from typing import TypeVar, Union

from ..diagnostics import FspSemanticError, Span, did_you_mean, error
from ..records import record, seal
from ..syntax import nodes as A

Value = Union[int, str]
T = TypeVar("T")
INT_MIN, INT_MAX = -(2 ** 31), 2 ** 31 - 1
MAX_SET_ACTIONS = 1_000_000  # [actions] in one set, label list or relabelling: its parts multiply,
# so `{a,b}.{a,b}. ...` thirty times over is 2**30 actions; past this the spec is refused, not run
MAX_SET_CHARACTERS = 50_000_000  # [characters] of all the actions of one such label, together
_MEMORY_EVERY = 4096  # [actions] how often a growing set looks at the memory budget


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


@record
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


seal(__name__)  # the records above get their methods, made at once


def _java_div(a: int, b: int) -> int:
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def _wrap(v: int) -> int:
    """Java int arithmetic wraps at 32 bits; so does LTSA's."""
    return (v + 2 ** 31) % 2 ** 32 - 2 ** 31


def _leaf(e: A.Expr, scope: Scope) -> Value:
    """The value of an expression without sub-expressions."""
    if isinstance(e, A.Int):
        if not INT_MIN <= e.value <= INT_MAX:
            fail(f"the number {_short(e.value)} does not fit in 32 bits (LTSA's integers run from "
                 f"{INT_MIN} to {INT_MAX})", e.span)
        return e.value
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
    raise TypeError(f"not an expression: {e!r}")


def _short(n: int) -> str:
    """A number for a message: its digits, or its first digits and length when it is huge."""
    text = str(n) if n.bit_length() < 4000 else None
    if text is not None and len(text) <= 30:
        return text
    return f"{str(n)[:12] if text else ''}... ({len(text) if text else 'over 1200'} digits)"


def evaluate(e: A.Expr, scope: Scope) -> Value:
    """The value of an expression: an int, or a label string ('pat1 or a set-bound variable).

    Iterative (an explicit stack of (node, stage)), so a 100,000-term sum or a long chain of unary
    operators cannot reach Python's recursion limit. Operands are evaluated left to right, and
    `&&`/`||` short-circuit as in Java.
    """
    if type(e) not in _COMPOUND:
        return _leaf(e, scope)
    stack: list[tuple[A.Expr, int]] = [(e, 0)]
    values: list[Value] = []
    while stack:
        node, stage = stack.pop()
        if isinstance(node, A.Unary):
            if stage == 0:
                stack += [(node, 1), (node.operand, 0)]
                continue
            v = as_int(values.pop(), node.operand)
            values.append(int(not v) if node.op == "!" else _wrap(-v))
        elif isinstance(node, A.Binary):
            if stage == 0:
                if node.op in ("&&", "||"):
                    stack += [(node, 1), (node.left, 0)]
                else:
                    stack += [(node, 3), (node.right, 0), (node.left, 0)]
            elif stage == 1:  # short-circuit: the left operand decides, or the right one is needed
                left = as_int(values.pop(), node.left)
                if (node.op == "&&") != bool(left):
                    values.append(int(bool(left)))
                else:
                    stack += [(node, 2), (node.right, 0)]
            elif stage == 2:
                values.append(int(bool(as_int(values.pop(), node.right))))
            else:
                b = values.pop()
                values.append(_binary(node, values.pop(), b))
        elif isinstance(node, A.At):
            if stage == 0:
                stack += [(node, 1), (node.index, 0)]
                continue
            items = set_named(node.set_name, scope, node.span)
            i = as_int(values.pop(), node.index)
            if not 0 <= i < len(items):
                fail(f"@({node.set_name}, {i}): index out of range 0..{len(items) - 1}", node.span)
            values.append(items[i])
        else:
            values.append(_leaf(node, scope))
    return values[0]


_COMPOUND = (A.Unary, A.Binary, A.At)  # the expressions with sub-expressions


def _binary(e: A.Binary, a: Value, b: Value) -> Value:
    """`a op b` for an operator that is not short-circuiting."""
    op = e.op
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


def refuse_past_cap(count: int, span: Span, subject: str, unit: str, hint: str) -> None:
    """The positioned error for `count` things past MAX_SET_ACTIONS (read when called)."""
    if count > MAX_SET_ACTIONS:
        fail(f"{subject} more than {MAX_SET_ACTIONS:,} {unit}", span, hint, code="state_explosion")


def capped(items: Iterable[T], span: Span, subject: str, unit: str, hint: str) -> Iterator[T]:
    """`items`, refused with a positioned error past MAX_SET_ACTIONS of them or past the memory
    budget: for the places that keep every value of a header or label at once."""
    count = 0
    for item in items:
        count += 1
        refuse_past_cap(count, span, subject, unit, hint)
        if count % _MEMORY_EVERY == 0:
            from ..model import budget

            budget.check(f"{subject} {unit.split()[0]}", span, f"{count:,} {unit.split()[0]} so far")
        yield item


def bounded(walk: Iterator[tuple[str, Scope]], span: Span) -> Iterator[tuple[str, Scope]]:
    """`walk` (an expand_labels), refused past MAX_SET_ACTIONS actions, MAX_SET_CHARACTERS of their
    text (a label of 1,000 parts costs 1,000 times a short one), or the memory budget."""
    count = chars = 0
    for name, sc in walk:
        count += 1
        chars += len(name)
        if count > MAX_SET_ACTIONS or chars > MAX_SET_CHARACTERS or count % _MEMORY_EVERY == 0:
            _label_past_bounds(count, chars, span)
        yield name, sc


def _label_actions(labels: A.Labels, scope: Scope) -> list[str]:
    """The actions of `labels`, bounded as `bounded` bounds them, as a list: a plain loop, so
    that a set nested in a set costs three frames a level (set_values, this, expand_labels) and
    MAX_NESTING levels of braces fit in Python's default recursion limit."""
    out: list[str] = []
    count = chars = 0
    for name, _ in expand_labels(labels, scope):
        count += 1
        chars += len(name)
        if count > MAX_SET_ACTIONS or chars > MAX_SET_CHARACTERS or count % _MEMORY_EVERY == 0:
            _label_past_bounds(count, chars, labels.span)
        out.append(name)
    return out


def _label_past_bounds(count: int, chars: int, span: Span) -> None:
    """Refuse a label's walk past MAX_SET_ACTIONS actions or MAX_SET_CHARACTERS characters, or
    when the memory budget is spent (looked at every _MEMORY_EVERY actions)."""
    hint = "use fewer or smaller sets and ranges in one label"
    refuse_past_cap(count, span, "this label denotes", "actions (its sets and ranges multiply them)",
                    hint)
    if chars > MAX_SET_CHARACTERS:
        fail(f"the actions of this label are more than {MAX_SET_CHARACTERS:,} characters long "
             "in all (its sets and ranges multiply them)", span, hint, code="state_explosion")
    if count % _MEMORY_EVERY == 0:
        from ..model import budget

        budget.check("this label denotes actions", span, f"{count:,} actions so far")


def set_values(s: A.SetExpr | A.LabelElem, scope: Scope) -> tuple[str, ...]:
    """The actions of a set expression (or a label element: labels, or a set minus others), in
    order, without repeats."""
    if isinstance(s, A.SetRef):
        return set_named(s.name, scope, s.span)
    if isinstance(s, A.Labels):
        return tuple(dict.fromkeys(label_names(s, scope)))
    out: dict[str, None] = {}
    for elem in (s,) if isinstance(s, A.SetElem) else s.elems:
        names = _label_actions(elem.labels, scope)
        minus: set[str] = set()
        for m in elem.minus:
            minus.update(_label_actions(m, scope))
        for n in names:
            if n not in minus:
                out.setdefault(n, None)
        # each element is bounded; so is their union
        refuse_past_cap(len(out), elem.span, "this set has", "actions",
                        "use fewer or smaller sets and ranges in one set")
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


def index_bindings(indices, scope: Scope) -> Iterator[tuple[tuple[Value, ...], Scope]]:
    """Every (values, scope) an index header such as `[i:R][j:S]` produces, in range order.

    Depth first on an explicit stack (one iterator per index reached): no recursion per index.
    """
    n = len(indices)
    if n == 0:
        yield (), scope
        return
    stack = [((), index_values(indices[0], scope))]
    while stack:
        done, values = stack[-1]
        try:
            v, sc = next(values)
        except StopIteration:
            stack.pop()
            continue
        if len(stack) == n:
            yield (*done, v), sc
        else:
            stack.append(((*done, v), index_values(indices[len(stack)], sc)))


def expand_labels(labels: A.Labels, scope: Scope) -> Iterator[tuple[str, Scope]]:
    """Every action a label expression denotes, in LTSA's order, with the bindings it made.

    A depth-first walk over the parts with an explicit stack of iterators (one per part reached)
    and the current piece of each part, joined only when an action is complete: a label of
    100,000 dotted parts needs neither recursion nor quadratic memory.
    """
    single = _single_label(labels, scope)  # (evaluated at the first step, as the walk would be)
    if single is not None:
        yield single, scope
        return
    parts = labels.parts
    n = len(parts)
    if n == 0:
        yield "", scope
        return
    pieces: list[str] = []  # pieces[k]: the current value of part k, for k < len(stack)
    p = parts[0]
    stack: list[Iterator[tuple[str, Scope]]] = [
        _part_values(p, scope) if type(p) is not A.PSet else zip(set_values(p.set, scope),
                                                                repeat(scope))]
    while stack:
        try:
            piece, sc = next(stack[-1])
        except StopIteration:
            stack.pop()
            continue
        depth = len(stack) - 1
        del pieces[depth:]
        pieces.append(piece)
        if depth == n - 1:
            yield ".".join(pieces), sc
        else:
            p = parts[depth + 1]
            # a set part is evaluated here, not in a generator of its own: a set nested in a
            # label nested in a set costs no frame more (see _label_actions)
            stack.append(_part_values(p, sc) if type(p) is not A.PSet else
                         zip(set_values(p.set, sc), repeat(sc)))


def static_label(labels: A.Labels) -> str | None:
    """The one action of a label made of names and in-range integer indices only (`a.b[2].c`), else
    None: what expand_labels yields for it, without a scope (the common case of exported specs)."""
    pieces = []
    for p in labels.parts:
        kind = type(p)
        if kind is A.PName:
            pieces.append(p.name)
            continue
        if kind is not A.PIndex or type(p.index) is not A.IndexExpr:
            return None
        e = p.index.expr
        if type(e) is not A.Int or not INT_MIN <= e.value <= INT_MAX:
            return None
        pieces.append(str(e.value))
    return ".".join(pieces) if pieces else None


def _single_label(labels: A.Labels, scope: Scope) -> str | None:
    """The action of a label whose every part has one value (names, and indices that are expressions
    other than a range or set name: `a[i+1].b[N]`), evaluated part by part as the walk would; None
    for any other label (a binding, a set, a range), left to the walk."""
    g = scope.globals
    for p in labels.parts:
        kind = type(p)
        if kind is A.PName:
            continue
        if kind is not A.PIndex or type(p.index) is not A.IndexExpr:
            return None
        e = p.index.expr
        if type(e) is A.Name and e.name not in scope.params and e.name not in g.consts:
            return None  # a range or set name (every value), or undefined: the walk says which
    if not labels.parts:
        return None
    return ".".join(p.name if type(p) is A.PName else value_text(evaluate(p.index.expr, scope))
                    for p in labels.parts)


def _part_values(p, sc: Scope) -> Iterator[tuple[str, Scope]]:
    """Each value of one part of a label, with the scope it leaves."""
    if isinstance(p, A.PName):
        yield p.name, sc
    elif isinstance(p, A.PUpper):
        for v in set_named(p.name, sc, p.span):
            yield v, sc
    else:  # (a set part is evaluated in expand_labels)
        for v, sc2 in index_values(p.index, sc):
            yield value_text(v), sc2


def label_names(labels: A.Labels, scope: Scope) -> list[str]:
    """The actions of a label expression, without the bindings (at most MAX_SET_ACTIONS)."""
    return _label_actions(labels, scope)
