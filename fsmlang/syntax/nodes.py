"""The FSP abstract syntax tree: frozen dataclasses, each with a Span that equality ignores.

Each is a `record` (fsmlang.records): a frozen dataclass whose methods are made with the others'
at the `seal` below, not compiled one class at a time (this module is on every start of the CLI).
"""

from __future__ import annotations

from dataclasses import field
from typing import Union

from ..diagnostics import Span
from ..records import record, seal

_NOSPAN = Span.unknown()


def _span() -> Span:
    return field(default=_NOSPAN, compare=False, repr=False)


# ---- expressions -------------------------------------------------------------------------------
@record(slots=True)
class Int:
    """An integer literal."""
    value: int
    span: Span = _span()


@record(slots=True)
class Label:
    """A quoted label constant such as 'pat1 (its value is the string 'pat1' without the quote)."""
    value: str
    span: Span = _span()


@record(slots=True)
class Var:
    """A lower-case bound variable (an index variable)."""
    name: str
    span: Span = _span()


@record(slots=True)
class Name:
    """An upper-case name in an expression: a constant, a parameter, or a range/set (in an index)."""
    name: str
    span: Span = _span()


@record(slots=True)
class Unary:
    """`-e` or `!e`."""
    op: str
    operand: Expr
    span: Span = _span()


@record(slots=True)
class Binary:
    """`l op r` for the arithmetic, comparison, logical and bitwise operators."""
    op: str
    left: Expr
    right: Expr
    span: Span = _span()


@record(slots=True)
class Count:
    """`#S`: the number of elements of set S."""
    set_name: str
    span: Span = _span()


@record(slots=True)
class At:
    """`@(S, i)`: the i-th element of set S."""
    set_name: str
    index: Expr
    span: Span = _span()


Expr = Union[Int, Label, Var, Name, Unary, Binary, Count, At]


# ---- ranges, sets and action labels ------------------------------------------------------------
@record(slots=True)
class RangeLit:
    """`lo..hi`."""
    lo: Expr
    hi: Expr
    span: Span = _span()


@record(slots=True)
class RangeRef:
    """A named range or set used as an index domain (`R`)."""
    name: str
    span: Span = _span()


@record(slots=True)
class SetElem:
    """One element of a set literal: labels, minus others (`Value\\{[c]}`)."""
    labels: Labels
    minus: tuple[Labels, ...] = ()
    span: Span = _span()


@record(slots=True)
class SetLit:
    """`{a, b[1..2], S}`."""
    elems: tuple[SetElem, ...]
    span: Span = _span()


@record(slots=True)
class SetRef:
    """A set named by a `set` declaration."""
    name: str
    span: Span = _span()


SetExpr = Union[SetLit, SetRef]


@record(slots=True)
class IndexExpr:
    """`[e]`: a single value (or, when e is a range/set name, all of it)."""
    expr: Expr
    span: Span = _span()


@record(slots=True)
class IndexRange:
    """`[lo..hi]`: every value of an anonymous range."""
    lo: Expr
    hi: Expr
    span: Span = _span()


@record(slots=True)
class IndexBind:
    """`[v:D]`: binds v to each value of the domain D (a range literal, a name, or a set)."""
    var: str
    domain: Union[RangeLit, RangeRef, SetLit]
    span: Span = _span()


@record(slots=True)
class IndexSet:
    """`[{a,b}]`: each element of a set literal."""
    set: SetLit
    span: Span = _span()


Index = Union[IndexExpr, IndexRange, IndexBind, IndexSet]


@record(slots=True)
class PName:
    """A lower-case name part of a label (`a`, or `b` in `a.b`)."""
    name: str
    span: Span = _span()


@record(slots=True)
class PUpper:
    """An upper-case name part: a set name in a label, or the process name of a reference."""
    name: str
    span: Span = _span()


@record(slots=True)
class PSet:
    """A set literal part (`{a,b}` or `.{a,b}`)."""
    set: SetLit
    span: Span = _span()


@record(slots=True)
class PIndex:
    """An index part (`[i]`, `[i:R]`)."""
    index: Index
    span: Span = _span()


Part = Union[PName, PUpper, PSet, PIndex]


@record(slots=True)
class Labels:
    """An action-label expression denoting one or more actions: `a[i:R].b`, `{a,b}.c`, `S`."""
    parts: tuple[Part, ...]
    span: Span = _span()


# ---- sequential processes ----------------------------------------------------------------------
@record(slots=True)
class Stop:
    """STOP: no action is possible (a deadlock)."""
    span: Span = _span()


@record(slots=True)
class End:
    """END: successful termination."""
    span: Span = _span()


@record(slots=True)
class Error:
    """ERROR: the error state (-1)."""
    span: Span = _span()


@record(slots=True)
class Ref:
    """A reference to a local or top-level process: `P`, `P[i+1]`, `P(3)`."""
    name: str
    indices: tuple[Expr, ...] = ()
    args: tuple[Expr, ...] | None = None
    span: Span = _span()


@record(slots=True)
class Seq:
    """Sequential composition `P;Q;R`: each but the last must terminate (END)."""
    parts: tuple[Term, ...]
    span: Span = _span()


@record(slots=True)
class ChoiceItem:
    """`when g a -> b -> P`: optional guard, the action labels in order, the continuation."""
    guard: Expr | None
    actions: tuple[Labels, ...]
    then: Term
    span: Span = _span()


@record(slots=True)
class Choice:
    """`(item | item | ...)`."""
    items: tuple[ChoiceItem, ...]
    span: Span = _span()


@record(slots=True)
class If:
    """`if e then P else Q` (else optional: then STOP... as LTSA, no else means no behaviour)."""
    cond: Expr
    then: Term
    orelse: Term | None
    span: Span = _span()


Term = Union[Stop, End, Error, Ref, Seq, Choice, If]


@record(slots=True)
class RelabelPair:
    """`new/old` in a relabelling."""
    new: Labels
    old: Labels
    span: Span = _span()


@record(slots=True)
class RelabelForall:
    """`forall [i:R] {new/old, ...}` in a relabelling."""
    indices: tuple[Index, ...]
    defs: tuple[RelabelDef, ...]
    span: Span = _span()


RelabelDef = Union[RelabelPair, RelabelForall]


@record(slots=True)
class Hiding:
    """`\\S` (hide S) or `@S` (interface: hide all but S)."""
    interface: bool
    set: SetExpr
    span: Span = _span()


@record(slots=True)
class Param:
    """`N=3` in a process head."""
    name: str
    default: Expr
    span: Span = _span()


@record(slots=True)
class LocalDef:
    """`NAME[i:R][j:S] = body` inside a process definition (`NAME@ = ...`: an accepting state)."""
    name: str
    indices: tuple[Index, ...]
    body: Term
    span: Span = _span()
    accept: bool = False


@record(slots=True)
class ProcessDef:
    """A sequential process definition, its local definitions and its suffix operators."""
    name: str
    params: tuple[Param, ...]
    body: Term
    locals: tuple[LocalDef, ...]
    alpha_ext: SetExpr | None = None
    relabel: tuple[RelabelDef, ...] | None = None
    hiding: Hiding | None = None
    modifiers: frozenset[str] = frozenset()
    span: Span = _span()
    name_span: Span = _span()
    accept: bool = False  # `P@ = ...`: the start state is accepting


@record(slots=True)
class ImportDef:
    """`import P = "file.aut"`: a process read from an Aldebaran file (relative to the spec)."""
    name: str
    file: str
    span: Span = _span()
    name_span: Span = _span()


# ---- composites --------------------------------------------------------------------------------
@record(slots=True)
class CRef:
    """A process or composite named in a composition, with arguments."""
    name: str
    args: tuple[Expr, ...] | None = None
    span: Span = _span()


@record(slots=True)
class CParallel:
    """`(A || B || ...)`."""
    items: tuple[CompExpr, ...]
    span: Span = _span()


@record(slots=True)
class CLabel:
    """`a:P` (or `{a,b}:P`: one labelled copy per label, in parallel)."""
    labels: Labels
    body: CompExpr
    span: Span = _span()


@record(slots=True)
class CShare:
    """`{a,b}::P`: every action of P shared under each prefix."""
    labels: Labels
    body: CompExpr
    span: Span = _span()


@record(slots=True)
class CForall:
    """`forall [i:R] body`: the parallel composition of body for each binding."""
    indices: tuple[Index, ...]
    body: CompExpr
    span: Span = _span()


@record(slots=True)
class CIf:
    """`if e then A else B` in a composition."""
    cond: Expr
    then: CompExpr
    orelse: CompExpr | None
    span: Span = _span()


@record(slots=True)
class CRelabel:
    """`body /{new/old, ...}`."""
    body: CompExpr
    defs: tuple[RelabelDef, ...]
    span: Span = _span()


CompExpr = Union[CRef, CParallel, CLabel, CShare, CForall, CIf, CRelabel]


@record(slots=True)
class CompositeDef:
    """`||NAME(params) = body << S \\ H.`"""
    name: str
    params: tuple[Param, ...]
    body: CompExpr
    priority: tuple[bool, SetExpr] | None = None  # (high?, set): `<<` high, `>>` low
    hiding: Hiding | None = None
    modifiers: frozenset[str] = frozenset()
    span: Span = _span()
    name_span: Span = _span()


# ---- declarations and analyses -----------------------------------------------------------------
@record(slots=True)
class ConstDef:
    """`const N = e`."""
    name: str
    expr: Expr
    span: Span = _span()


@record(slots=True)
class RangeDef:
    """`range R = lo..hi`."""
    name: str
    lo: Expr
    hi: Expr
    span: Span = _span()


@record(slots=True)
class SetDef:
    """`set S = {...}`."""
    name: str
    set: SetExpr
    span: Span = _span()


# Where LTSA takes one label element (progress, menu, fluent triggers): a set, labels such as
# `{a,b}.x` or `a`, or a set minus others (`A\{p}`, a SetElem).
LabelElem = Union[SetLit, SetRef, Labels, SetElem]


@record(slots=True)
class ProgressDef:
    """`progress P[i:R] = {a}` or `progress P = if {c} then {a}` (`progress P = a` too)."""
    name: str
    indices: tuple[Index, ...]
    actions: LabelElem
    condition: LabelElem | None = None
    span: Span = _span()


@record(slots=True)
class MenuDef:
    """`menu M = {...}` or `menu M = {a,b}.x` (steers LTSA's animator; kept)."""
    name: str
    set: LabelElem
    span: Span = _span()


@record(slots=True)
class FluentDef:
    """`fluent F[i:R] = <initiating, terminating> initially e`."""
    name: str
    indices: tuple[Index, ...]
    initiating: Labels | SetElem
    terminating: Labels | SetElem
    initially: Expr | None = None
    span: Span = _span()


@record(slots=True)
class LNot:
    """`!f`."""
    operand: Formula
    span: Span = _span()


@record(slots=True)
class LUnary:
    """`[]f`, `<>f` or `X f` (op is '[]', '<>' or 'X')."""
    op: str
    operand: Formula
    span: Span = _span()


@record(slots=True)
class LBinary:
    """`f op g` with op in && || -> <-> U W."""
    op: str
    left: Formula
    right: Formula
    span: Span = _span()


@record(slots=True)
class LQuant:
    """`forall [i:R] f` or `exists [i:R] f`."""
    forall: bool
    indices: tuple[Index, ...]
    body: Formula
    span: Span = _span()


@record(slots=True)
class LRef:
    """An atom: a fluent or assertion name (upper case) or action labels (lower case)."""
    labels: Labels
    span: Span = _span()


@record(slots=True)
class LCall:
    """`F(2)`: a parameterised assertion, with arguments."""
    name: str
    args: tuple[Expr, ...]
    span: Span = _span()


@record(slots=True)
class LRigid:
    """`rigid(e)`: a constant truth value."""
    expr: Expr
    span: Span = _span()


Formula = Union[LNot, LUnary, LBinary, LQuant, LRef, LRigid, LCall]


@record(slots=True)
class AssertDef:
    """`assert NAME(P=1) = formula + {a}` (kind also 'constraint' or 'ltl_property')."""
    kind: str
    name: str
    indices: tuple[Index, ...]
    formula: Formula
    span: Span = _span()
    params: tuple[Param, ...] = ()
    alpha: SetExpr | None = None  # `+ {a}`: actions added to the formula's alphabet
    name_span: Span = _span()


@record(slots=True)
class AnimationDef:
    """`animation NAME = "file" target T compose {A/{..} || B} actions {x/y} controls {...}`.

    Clauses: ("target", name), ("compose", ((name, relabel defs or None), ...)), ("actions",
    relabel defs), ("controls", relabel defs); kept for LTSA's animator.
    """
    name: str
    file: str
    clauses: tuple[tuple[str, object], ...]
    span: Span = _span()


@record(slots=True)
class SpecName:
    """A name listed in a controllerSpec clause (`safety = {P}`), with its place."""
    name: str
    span: Span = _span()


@record(slots=True)
class ControllerSpecDef:
    """MTSA's `controllerSpec G = {safety = {P} assumption = {A} liveness = {L} controllable = {a}
    marking = {m} nonblocking}` (every clause optional, in any order)."""
    name: str
    safety: tuple[SpecName, ...] = ()
    assumptions: tuple[SpecName, ...] = ()
    liveness: tuple[SpecName, ...] = ()
    controllable: SetExpr | None = None
    marking: SetExpr | None = None
    nonblocking: bool = False
    span: Span = _span()
    name_span: Span = _span()


@record(slots=True)
class ControllerDef:
    """`controller ||C = (ENV)~{G}.` (`heuristic` for MTSA's on-the-fly form): a synthesised process."""
    name: str
    environment: CompExpr
    goal: SpecName
    heuristic: bool = False
    span: Span = _span()
    name_span: Span = _span()


Definition = Union[ConstDef, RangeDef, SetDef, ProcessDef, CompositeDef, ProgressDef, MenuDef,
                   FluentDef, AssertDef, AnimationDef, ImportDef, ControllerSpecDef, ControllerDef]


@record(slots=True)
class Spec:
    """A whole FSP file: its definitions in text order."""
    definitions: tuple[Definition, ...]
    path: str = field(default="<string>", compare=False)


seal(__name__)  # the records above get their methods, made at once
