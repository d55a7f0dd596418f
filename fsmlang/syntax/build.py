"""Grammar rules -> AST. Builds only; the few shape errors it finds raise BuildError.

Both parsers call it: lark's (as its transformer, with lark's tokens) and the fast one (_cparse.pyx,
with tables.Token). A token has lark's fields and is read through str(): both are str subclasses,
so a plain str (a modifier word this builder made) is never a token. It imports no lark, so the
fast path needs none.
"""

from __future__ import annotations

from ..diagnostics import Span

# isort: off
from .nodes import (AnimationDef, AssertDef, At, Binary, CForall, CIf, CLabel, CParallel, CRef,
                  CRelabel, CShare, Choice, ChoiceItem, CompositeDef, ConstDef, ControllerDef,
                  ControllerSpecDef, Count, End, Error, FluentDef, Hiding, If, ImportDef, IndexBind,
                  IndexExpr, IndexRange, IndexSet, Int, LBinary, LCall, LNot, LQuant, LRef, LRigid,
                  LUnary, Label, Labels, LocalDef, MenuDef, Name, PIndex, PName, PSet, PUpper,
                  Param, ProcessDef, ProgressDef, RangeDef, RangeLit, RangeRef, Ref, RelabelForall,
                  RelabelPair, Seq, SetDef, SetElem, SetLit, SetRef, Spec, SpecName, Stop, Term,
                  Unary, Var)
# isort: on

def _between(first, last, path: str) -> Span:
    """The span from the start of `first` to the end of `last` (each a token or a Span)."""
    return Span(first.line, first.column, last.end_line, last.end_column, path)


def _is_token(x) -> bool:
    """Whether `x` is a token: lark's or tables.Token (a str of a subclass)."""
    return isinstance(x, str) and type(x) is not str


class BuildError(Exception):
    """A construct that parses but has the wrong shape (e.g. `a -> b` ending in a label)."""

    def __init__(self, message: str, line: int, column: int, end_line: int, end_column: int):
        super().__init__(message)
        self.message = message
        self.line, self.column, self.end_line, self.end_column = line, column, end_line, end_column


# How _edge reads an item, by its type (found once a type, _edge_kind): a token; a thing of no
# place (a modifier word, a plain str; None); a sequence of items; a record with a `span` field;
# anything else (its `span` attribute, if it has one).
TOKEN, PLACELESS, SEQUENCE, NODE, OTHER = range(5)
_EDGE_KINDS: dict[type, int] = {str: PLACELESS, type(None): PLACELESS, tuple: SEQUENCE, list: SEQUENCE}


def _edge_kind(t: type) -> int:
    """How _edge reads an item of type `t` (remembered in _EDGE_KINDS)."""
    if issubclass(t, str):
        kind = PLACELESS if t is str else TOKEN
    elif issubclass(t, (tuple, list)):
        kind = SEQUENCE
    else:
        kind = NODE if "span" in getattr(t, "__dataclass_fields__", ()) else OTHER
    _EDGE_KINDS[t] = kind
    return kind


def _edge(x, last: bool):
    """The first (or the last) positioned item of `x`: a token or a Span, both of which have line,
    column, end_line and end_column; None when nothing in `x` has a place."""
    kind = _EDGE_KINDS.get(type(x))
    if kind is None:
        kind = _edge_kind(type(x))
    if kind == TOKEN:
        return x
    if kind == NODE or kind == OTHER:
        sp = x.span if kind == NODE else getattr(x, "span", None)
        return sp if sp is not None and sp.line > 0 else None
    if kind == SEQUENCE:
        for y in (reversed(x) if last else x):
            found = _edge(y, last)
            if found is not None:
                return found
    return None


def _span_of(children, path: str) -> Span:
    """From the first positioned item of `children` to the last (_edge); unknown if none. (The
    usual ends, a token or a node, are read here without a call: this runs once a node.)"""
    first = end = None
    if children:
        x = children[0]
        kind = _EDGE_KINDS.get(type(x))
        first = x if kind == TOKEN else x.span if kind == NODE and x.span.line > 0 else None
        x = children[-1]
        kind = _EDGE_KINDS.get(type(x))
        end = x if kind == TOKEN else x.span if kind == NODE and x.span.line > 0 else None
    if first is None:
        for x in children:
            if x is not None and (first := _edge(x, False)) is not None:
                break
        else:
            return Span.unknown(path)
    if end is None:
        for x in reversed(children):  # (one is found: `first` at the latest)
            if x is not None and (end := _edge(x, True)) is not None:
                break
    if end is first and type(first) is Span and first.path == path:
        return first  # one node's span: the same value (spans are frozen)
    return Span(first.line, first.column, end.end_line, end.end_column, path)


def _tok_span(t, path: str) -> Span:
    return Span(t.line, t.column, t.end_line or t.line, t.end_column or t.column + len(t), path)


class AstBuilder:
    """Callbacks from the grammar's rules to fsmlang.syntax.nodes; every node gets its Span.

    The builder runs inside the LALR parser (lark's `transformer=`), so no parse tree is built;
    a node's span runs from its first to its last positioned child (named tokens and sub-nodes;
    the grammar's anonymous punctuation is not passed to callbacks, so `(a -> P)` spans `a -> P`).
    """

    __slots__ = ("path", "text", "_open_braces", "_empty_braces")  # (a callback reads self.path
    #                                                                   from a slot, not a dict)

    def __init__(self, path: str = "<string>"):
        self.path = path
        self.reset(path, "")

    def reset(self, path: str, text: str) -> None:
        """Start a new parse of `text` from `path`."""
        self.path, self.text = path, text
        self._open_braces: list = []  # tokens
        self._empty_braces: list[tuple] = []  # `{}` pairs, in text order

    def on_brace(self, tok):
        """Lexer callback for '{' and '}': remembers empty pairs, which give `{}` its position."""
        if str(tok) == "{":
            self._open_braces.append(tok)
        elif self._open_braces:
            opening = self._open_braces.pop()
            if not self.text[opening.end_pos:tok.start_pos].strip():
                self._empty_braces.append((opening, tok))
        return tok

    def _span(self, children) -> Span:
        """From the first positioned item of `children` to the last (_edge); unknown if none."""
        return _span_of(children, self.path)

    def _fail(self, message: str, span: Span):
        raise BuildError(message, span.line, span.column, span.end_line, span.end_column)

    # ---- top level ------------------------------------------------------------------------------
    def start(self, children):
        return Spec(tuple(children), self.path)

    def modifier(self, c):
        return str(c[0])

    def params(self, c):
        return tuple(c)

    def process_def(self, c):
        mods = frozenset([x for x in c if type(x) is str])  # (lists, not generators: cheaper compiled)
        rest = [x for x in c if type(x) is not str]
        # name, params (or None), accept (True or None), body, local definitions..., suffix
        name_tok, params, accept = rest[0], rest[1] or (), bool(rest[2])
        body = self._as_process(rest[3])
        locals_ = tuple([x for x in rest[4:] if isinstance(x, LocalDef)])
        alpha, relabel, hiding = [x for x in rest[4:] if isinstance(x, tuple)][0]
        return ProcessDef(str(name_tok), params, body, locals_, alpha, relabel, hiding, mods,
                            _span_of(c, self.path), _tok_span(name_tok, self.path), accept)

    def local_def(self, c):
        name, accept, indices, body = c
        return LocalDef(str(name), tuple(indices or ()), self._as_process(body),
                    _span_of(c, self.path), bool(accept))

    def accept(self, c):
        return True

    def import_def(self, c):
        name, file = c
        return ImportDef(str(name), str(file)[1:-1], _span_of(c, self.path),
                    _tok_span(name, self.path))

    def suffix(self, c):
        return tuple(c)

    def alpha_ext(self, c):
        return c[0]

    # ---- process terms --------------------------------------------------------------------------
    def _as_process(self, x) -> Term:
        """Interpret a label-shaped element as a process reference where a process must stand."""
        if _is_token(x):
            span = _tok_span(x, self.path)
            return {"STOP": Stop, "END": End, "ERROR": Error}[x.type](span)
        if isinstance(x, Labels):
            parts = x.parts
            if not isinstance(parts[0], PUpper):
                self._fail(f"'{_labels_text(x)}' is an action, but a process is expected here "
                           "(a process name starts with an upper-case letter)", x.span)
            indices = []
            for p in parts[1:]:
                if not isinstance(p, PIndex) or not isinstance(p.index, IndexExpr):
                    self._fail(f"'{_labels_text(x)}' is not a process reference: after the process "
                               "name only indices such as [i+1] may follow", x.span)
                indices.append(p.index.expr)
            return Ref(parts[0].name, tuple(indices), None, x.span)
        return x

    def call(self, c):
        ref = self._as_process(c[0])
        return Ref(ref.name, ref.indices, tuple(c[1]), _span_of(c, self.path))

    def args(self, c):
        return tuple(c)

    def seq(self, c):
        return Seq(tuple(self._as_process(x) for x in c), _span_of(c, self.path))

    def if_term(self, c):
        cond, then, orelse = c
        return If(cond, self._as_process(then),
                    None if orelse is None else self._as_process(orelse), _span_of(c, self.path))

    def guard(self, c):
        return c[0]

    def choice_item(self, c):
        guard, (actions, then) = c
        return ChoiceItem(guard, actions, then, _span_of(c, self.path))

    def prefix(self, c):
        *actions, last = c
        for a in actions:
            if not isinstance(a, Labels):
                what = ("a process" if isinstance(a, (Ref, Seq, Choice, If)) or _is_token(a)
                        else "this")
                span = getattr(a, "span", None) or (_tok_span(a, self.path) if _is_token(a)
                                                    else _span_of(c, self.path))
                self._fail(f"{what} cannot be followed by '->': only action labels can", span)
        return tuple(actions), self._as_process(last)

    # ---- composites -----------------------------------------------------------------------------
    def composite_def(self, c):
        mods = frozenset([x for x in c if type(x) is str])
        rest = [x for x in c if type(x) is not str]
        name_tok, params, body, priority, hiding = rest[:5]
        return CompositeDef(str(name_tok), tuple(params or ()), body, priority, hiding, mods,
                              _span_of(c, self.path), _tok_span(name_tok, self.path))

    def comp_expr(self, c):
        body, relabel = c
        if relabel is not None:
            return CRelabel(body, relabel, _span_of(c, self.path))
        return body

    def comp_forall(self, c):
        return CForall(tuple(c[0]), c[1], _span_of(c, self.path))

    def comp_ref(self, c):
        return CRef(str(c[0]), None if c[1] is None else tuple(c[1]), _span_of(c, self.path))

    def priority_low(self, c):
        return (False, c[0])

    def priority_high(self, c):
        return (True, c[0])

    # ---- relabelling ----------------------------------------------------------------------------
    def relabel(self, c):
        return c[0]

    def relabel_set(self, c):
        return tuple(c)

    def relabel_forall(self, c):
        return RelabelForall(tuple(c[0]), c[1], _span_of(c, self.path))

    # ---- labels and sets ------------------------------------------------------------------------
    def brackets(self, c):
        return tuple(c)

    def bracket(self, c):
        return c[0]

    def range_set(self, c):
        return c[0]

    def set_expr(self, c):
        x = c[0]
        if _is_token(x):
            return SetRef(str(x), _tok_span(x, self.path))
        return x

    def set_literal(self, c):
        elems = tuple(e for e in c if e is not None)
        if not elems and self._empty_braces:  # `{}`: its braces are its only tokens
            return SetLit(elems, _span_of(self._empty_braces[-1], self.path))
        return SetLit(elems, _span_of(c, self.path))

    def set_elem(self, c):
        labels = [x for x in c if isinstance(x, Labels)]
        return SetElem(labels[0], tuple(labels[1:]), _span_of(c, self.path))

    def label_elem(self, c):
        """Labels; a lone set as its SetLit/SetRef; a difference (`A\\{p}`) as a SetElem."""
        labels = [x for x in c if isinstance(x, Labels)]
        if len(labels) > 1:
            return SetElem(labels[0], tuple(labels[1:]), _span_of(c, self.path))
        return labels[0]

    @staticmethod
    def _as_set(x):
        """A label element where a set stands: `{a,b}` and `S` become the set itself."""
        if isinstance(x, Labels) and len(x.parts) == 1:
            p = x.parts[0]
            if isinstance(p, PSet):
                return p.set
            if isinstance(p, PUpper):
                return SetRef(p.name, p.span)
        return x

    # ---- analyses -------------------------------------------------------------------------------
    def progress_def(self, c):
        name, indices, body = c
        actions, condition = body
        return ProgressDef(str(name), tuple(indices or ()), actions, condition,
                    _span_of(c, self.path))

    def progress_simple(self, c):
        return (self._as_set(c[0]), None)

    def progress_conditional(self, c):
        return (self._as_set(c[1]), self._as_set(c[0]))

    def menu_def(self, c):
        return MenuDef(str(c[0]), self._as_set(c[1]), _span_of(c, self.path))

    def fluent_def(self, c):
        name, indices, init, term, initially = c
        return FluentDef(str(name), tuple(indices or ()), init, term, initially,
                    _span_of(c, self.path))

    def initially(self, c):
        return c[0]

    def _assertion(self, kind, c):
        name, params, indices, formula, alpha = c
        return AssertDef(kind, str(name), tuple(indices or ()), formula, _span_of(c, self.path),
                           tuple(params or ()), alpha, _tok_span(name, self.path))

    # ---- controller synthesis ---------------------------------------------------------------------
    def controller_spec_def(self, c):
        name, clauses = c[0], c[1:]
        fields: dict = {}
        for key, value, span in clauses:
            if key in fields:
                where = span if span.line > 0 else _tok_span(name, self.path)
                self._fail(f"the controllerSpec {name} has two '{key}' clauses", where)
            fields[key] = value
        return ControllerSpecDef(str(name), fields.get("safety", ()), fields.get("assumption", ()),
                                   fields.get("liveness", ()), fields.get("controllable"),
                                   fields.get("marking"), "nonblocking" in fields, _span_of(c, self.path),
                                   _tok_span(name, self.path))

    def _clause(self, key, c):
        return (key, c[0] if c else True, _span_of(c, self.path) if c else Span.unknown(self.path))

    def spec_safety(self, c):
        return self._clause("safety", c)

    def spec_assumption(self, c):
        return self._clause("assumption", c)

    def spec_liveness(self, c):
        return self._clause("liveness", c)

    def spec_controllable(self, c):
        return self._clause("controllable", c)

    def spec_marking(self, c):
        return self._clause("marking", c)

    def spec_nonblocking(self, c):
        return ("nonblocking", True, Span.unknown(self.path))

    def spec_names(self, c):
        return tuple(x for x in c if x is not None)

    def spec_name(self, c):
        return SpecName(str(c[0]), _tok_span(c[0], self.path))

    def controller_def(self, c):
        kind, name, env, goal = c[0], c[1], c[2], c[3]
        return ControllerDef(str(name), env, SpecName(str(goal), _tok_span(goal, self.path)),
                               str(kind) == "heuristic", _span_of(c, self.path), _tok_span(name, self.path))

    def ltl_alpha(self, c):
        return c[0]

    def assert_def(self, c):
        return self._assertion("assert", c)

    def constraint_def(self, c):
        return self._assertion("constraint", c)

    def ltl_property_def(self, c):
        return self._assertion("ltl_property", c)

    def ltl_forall(self, c):
        return LQuant(True, tuple(c[0]), c[1], _span_of(c, self.path))

    def ltl_exists(self, c):
        return LQuant(False, tuple(c[0]), c[1], _span_of(c, self.path))

    def ltl_call(self, c):
        return LCall(str(c[0]), tuple(c[1]), _span_of(c, self.path))

    def animation_def(self, c):
        name, file, *clauses = c
        return AnimationDef(str(name), str(file)[1:-1], tuple(clauses), _span_of(c, self.path))

    def anim_target(self, c):
        return ("target", str(c[0]))

    def anim_compose(self, c):
        return ("compose", tuple(c[1:]))

    def anim_part(self, c):
        return (str(c[0]), c[1])

    def anim_actions(self, c):
        return ("actions", c[0])

    def anim_controls(self, c):
        return ("controls", c[0])

    # ---- expressions ----------------------------------------------------------------------------
    def e_int(self, c):
        text = str(c[0])
        if len(text) <= 9:  # below 2**31 whatever its digits (INT is /[0-9]+/)
            return Int(int(text), _span_of(c, self.path))
        digits = text.lstrip("0") or "0"
        if len(digits) > 10 or int(digits) > 2 ** 31 - 1:  # never converts a huge literal
            shown = digits if len(digits) <= 20 else f"{digits[:12]}... ({len(digits)} digits)"
            self._fail(f"the number {shown} is too large: LTSA's integers are 32-bit "
                       f"(at most {2 ** 31 - 1})", _span_of(c, self.path))
        return Int(int(digits), _span_of(c, self.path))

    def e_label(self, c):
        return Label(str(c[0])[1:], _span_of(c, self.path))

    def unary_expr(self, c):  # unary plus
        return c[0]


# ---- nodes made from their children by position alone -------------------------------------------
CHILD, TEXT, ALL, CONST = range(4)  # how a node field comes from a rule's children: the child at
#                                     an index (-1: the last), that child's text, every child (a
#                                     tuple), or a constant

# rule -> (node class, (how, index or constant) for each of its fields but the last, the span over
# all the children): AstBuilder's methods for these rules are made from this table (_node_method).
NODE_RULES: dict[str, tuple] = {
    "const_def": (ConstDef, (TEXT, 0), (CHILD, 1)),
    "range_def": (RangeDef, (TEXT, 0), (CHILD, 1), (CHILD, 2)),
    "set_def": (SetDef, (TEXT, 0), (CHILD, 1)),
    "param": (Param, (TEXT, 0), (CHILD, 1)),
    "hide": (Hiding, (CONST, False), (CHILD, 1)),
    "interface": (Hiding, (CONST, True), (CHILD, 0)),
    "choice": (Choice, (ALL, None)),
    "comp_if": (CIf, (CHILD, 0), (CHILD, 1), (CHILD, 2)),
    "comp_label": (CLabel, (CHILD, 0), (CHILD, 1)),
    "comp_share": (CShare, (CHILD, 0), (CHILD, 1)),
    "comp_parallel": (CParallel, (ALL, None)),
    "relabel_pair": (RelabelPair, (CHILD, 0), (CHILD, 1)),
    "labels": (Labels, (ALL, None)),
    "lab_name": (PName, (TEXT, 0)),
    "lab_upper": (PUpper, (TEXT, 0)),
    "lab_set": (PSet, (CHILD, 0)),
    "lab_index": (PIndex, (CHILD, -1)),
    "lab_dot_name": (PName, (TEXT, 1)),
    "lab_dot_upper": (PUpper, (TEXT, 1)),
    "lab_dot_set": (PSet, (CHILD, 1)),
    "index_expr": (IndexExpr, (CHILD, 0)),
    "index_range": (IndexRange, (CHILD, 0), (CHILD, 1)),
    "index_bind": (IndexBind, (TEXT, 0), (CHILD, 1)),
    "index_set": (IndexSet, (CHILD, 0)),
    "range_literal": (RangeLit, (CHILD, 0), (CHILD, 1)),
    "range_named": (RangeRef, (TEXT, 0)),
    "ltl_iff": (LBinary, (CONST, "<->"), (CHILD, 0), (CHILD, 1)),
    "ltl_implies": (LBinary, (CONST, "->"), (CHILD, 0), (CHILD, 1)),
    "ltl_or": (LBinary, (CONST, "||"), (CHILD, 0), (CHILD, 1)),
    "ltl_and": (LBinary, (CONST, "&&"), (CHILD, 0), (CHILD, 1)),
    "ltl_until": (LBinary, (CONST, "U"), (CHILD, 0), (CHILD, 2)),
    "ltl_weak_until": (LBinary, (CONST, "W"), (CHILD, 0), (CHILD, 2)),
    "ltl_not": (LNot, (CHILD, 0)),
    "ltl_always": (LUnary, (CONST, "[]"), (CHILD, 0)),
    "ltl_eventually": (LUnary, (CONST, "<>"), (CHILD, 0)),
    "ltl_next": (LUnary, (CONST, "X"), (CHILD, 1)),
    "ltl_ref": (LRef, (CHILD, 0)),
    "ltl_rigid": (LRigid, (CHILD, 0)),
    "e_var": (Var, (TEXT, 0)),
    "e_name": (Name, (TEXT, 0)),
    "e_count": (Count, (TEXT, 0)),
    "e_at": (At, (TEXT, 0), (CHILD, 1)),
    "e_neg": (Unary, (CONST, "-"), (CHILD, 0)),
    "e_not": (Unary, (CONST, "!"), (CHILD, 0)),
    "e_or": (Binary, (CONST, "||"), (CHILD, 0), (CHILD, 1)),
    "e_and": (Binary, (CONST, "&&"), (CHILD, 0), (CHILD, 1)),
    "e_bor": (Binary, (CONST, "|"), (CHILD, 0), (CHILD, 1)),
    "e_xor": (Binary, (CONST, "^"), (CHILD, 0), (CHILD, 1)),
    "e_band": (Binary, (CONST, "&"), (CHILD, 0), (CHILD, 1)),
    "e_eq": (Binary, (CONST, "=="), (CHILD, 0), (CHILD, 1)),
    "e_ne": (Binary, (CONST, "!="), (CHILD, 0), (CHILD, 1)),
    "e_lt": (Binary, (CONST, "<"), (CHILD, 0), (CHILD, 1)),
    "e_le": (Binary, (CONST, "<="), (CHILD, 0), (CHILD, 1)),
    "e_gt": (Binary, (CONST, ">"), (CHILD, 0), (CHILD, 1)),
    "e_ge": (Binary, (CONST, ">="), (CHILD, 0), (CHILD, 1)),
    "e_shl": (Binary, (CONST, "<<"), (CHILD, 0), (CHILD, 1)),
    "e_shr": (Binary, (CONST, ">>"), (CHILD, 0), (CHILD, 1)),
    "e_add": (Binary, (CONST, "+"), (CHILD, 0), (CHILD, 1)),
    "e_sub": (Binary, (CONST, "-"), (CHILD, 0), (CHILD, 1)),
    "e_mul": (Binary, (CONST, "*"), (CHILD, 0), (CHILD, 1)),
    "e_div": (Binary, (CONST, "/"), (CHILD, 0), (CHILD, 1)),
    "e_mod": (Binary, (CONST, "%"), (CHILD, 0), (CHILD, 1)),
}


def _field(how: tuple) -> str:
    """The expression of one field of a NODE_RULES node, from its rule's children `c`."""
    kind, arg = how
    return {CHILD: f"c[{arg}]", TEXT: f"str(c[{arg}])", ALL: "tuple(c)"}.get(kind, repr(arg))


def _node_methods() -> dict:
    """AstBuilder's methods of the NODE_RULES rules, each written out as one expression (a node per
    reduction: a loop over its fields would cost a third more), compiled as one source."""
    source = "".join(f"def {name}(self, c):\n"
                     f"    return {cls.__name__}({', '.join(map(_field, fields))}, _span_of(c, self.path))\n"
                     for name, (cls, *fields) in NODE_RULES.items())
    namespace = {"_span_of": _span_of, **{cls.__name__: cls for cls, *_ in NODE_RULES.values()}}
    exec(source, namespace)
    methods = {name: namespace[name] for name in NODE_RULES}
    for name, method in methods.items():
        method.__doc__ = f"`{name}`: a {NODE_RULES[name][0].__name__} from its children (NODE_RULES)."
    return methods


for _name, _method in _node_methods().items():
    setattr(AstBuilder, _name, _method)


def _labels_text(labels: Labels) -> str:
    """A short rendering of labels for messages."""
    from .printer import print_labels

    return print_labels(labels)
