"""AST -> canonical FSP text, so that parse(print(ast)) == ast (round-trip tests) and messages quote code."""

from __future__ import annotations

from functools import singledispatch

from . import nodes as A

# Binding strength of expression operators (higher binds tighter), as in the grammar.
_PREC = {"||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6, "<": 7, "<=": 7, ">": 7,
         ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10}
_LTL_PREC = {"<->": 1, "->": 2, "||": 3, "&&": 4, "U": 5, "W": 5}


def _print_leaf(e: A.Expr) -> str:
    if isinstance(e, A.Int):
        return str(e.value)
    if isinstance(e, A.Label):
        return "'" + e.value
    if isinstance(e, (A.Var, A.Name)):
        return e.name
    if isinstance(e, A.Count):
        return "#" + e.set_name
    raise TypeError(f"not an expression: {e!r}")


def print_expr(e: A.Expr, parent: int = 0) -> str:
    """An expression, parenthesised only where precedence needs it.

    Iterative (an explicit stack of text pieces and nodes to print), so a 100,000-term sum or a
    long run of unary operators prints without recursion.
    """
    out: list[str] = []
    stack: list = [(e, parent)]  # (node, parent precedence) to print, or a str to emit as is
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        node, par = item
        if isinstance(node, A.At):
            stack += [")", (node.index, 0), f"@({node.set_name}, "]
        elif isinstance(node, A.Unary):
            stack += [(node.operand, 11), node.op]
        elif isinstance(node, A.Binary):
            p = _PREC[node.op]
            # left-associative: the right operand needs parentheses at equal precedence
            close, open_ = (")", "(") if p < par else ("", "")
            stack += [close, (node.right, p + 1), f" {node.op} ", (node.left, p), open_]
        else:
            out.append(_print_leaf(node))
    return "".join(out)


def print_index(ix: A.Index) -> str:
    """The inside of `[...]`."""
    return _print_labels_and_sets(ix)


def print_domain(d) -> str:
    """A range literal, a range/set name, or a set literal."""
    return _print_labels_and_sets(d)


def print_labels(labels: A.Labels) -> str:
    """`a[i:R].b`, `{a,b}.c`, ..."""
    return _print_labels_and_sets(labels)


def print_set(s) -> str:
    """A set literal or set name."""
    return _print_labels_and_sets(s)


def print_set_elem(e: A.SetElem) -> str:
    """`labels` or `labels\\minus\\...`."""
    return _print_labels_and_sets(e)


def _print_labels_and_sets(root) -> str:
    """Labels, sets, set elements, indices and domains, on an explicit stack of text pieces and
    nodes: a set in a label in a set ... (MAX_NESTING deep, a message may quote one) needs no
    recursion."""
    out: list[str] = []
    stack: list = [root]
    while stack:
        x = stack.pop()
        if isinstance(x, str):
            out.append(x)
        else:
            stack.extend(reversed(_pieces(x)))
    return "".join(out)


def _pieces(x) -> list:
    """What one label, set, set element, index or domain prints as: text and the nodes within."""
    if isinstance(x, A.Labels):
        items: list = []
        for k, p in enumerate(x.parts):
            if isinstance(p, A.PIndex):
                items += ["[", p.index, "]"]
                continue
            if k:
                items.append(".")
            items.append(p.name if isinstance(p, (A.PName, A.PUpper)) else p.set)
        return items
    if isinstance(x, A.SetElem):
        return [x.labels, *(piece for m in x.minus for piece in ("\\", m))]
    if isinstance(x, A.SetLit):
        return ["{", *(piece for k, e in enumerate(x.elems) for piece in ((", ", e) if k else (e,))),
                "}"]
    if isinstance(x, (A.SetRef, A.RangeRef)):
        return [x.name]
    if isinstance(x, A.IndexExpr):
        return [print_expr(x.expr)]
    if isinstance(x, (A.IndexRange, A.RangeLit)):
        return [f"{print_expr(x.lo)}..{print_expr(x.hi)}"]
    if isinstance(x, A.IndexBind):
        return [f"{x.var}:", x.domain]
    if isinstance(x, A.IndexSet):
        return [x.set]
    raise TypeError(f"not a label, set or index: {x!r}")


def print_label_elem(x) -> str:
    """A label element (progress, menu, fluent trigger): a set, labels, or a set difference."""
    if isinstance(x, A.Labels):
        return print_labels(x)
    if isinstance(x, A.SetElem):
        return print_set_elem(x)
    return print_set(x)


def print_term(t: A.Term, indent: str = "") -> str:
    """A local process term."""
    if isinstance(t, A.Stop):
        return "STOP"
    if isinstance(t, A.End):
        return "END"
    if isinstance(t, A.Error):
        return "ERROR"
    if isinstance(t, A.Ref):
        text = t.name + "".join(f"[{print_expr(i)}]" for i in t.indices)
        if t.args is not None:
            text += "(" + ", ".join(print_expr(a) for a in t.args) + ")"
        return text
    if isinstance(t, A.Seq):
        return "; ".join(print_term(p, indent) for p in t.parts)
    if isinstance(t, A.If):
        # a chain of `if ... then if ...` is walked, not recursed into
        heads, tails = [], []
        while isinstance(t, A.If):
            heads.append(f"if {print_expr(t.cond)} then ")
            tails.append("" if t.orelse is None else f" else {print_term(t.orelse, indent)}")
            t = t.then
        return "".join(heads) + print_term(t, indent) + "".join(reversed(tails))
    if isinstance(t, A.Choice):
        items = []
        for it in t.items:
            guard = f"when ({print_expr(it.guard)}) " if it.guard is not None else ""
            chain = " -> ".join(print_labels(a) for a in it.actions)
            items.append(f"{guard}{chain} -> {print_term(it.then, indent + '    ')}")
        sep = "\n" + indent + "  | "
        return "(" + sep.join(items) + ")"
    raise TypeError(f"not a process term: {t!r}")


def print_relabel(defs) -> str:
    """`/{new/old, ...}`."""
    return "/" + print_relabel_set(defs)


def print_relabel_set(defs) -> str:
    """`{new/old, forall [i:R] {...}, ...}`."""
    def one(d):
        if isinstance(d, A.RelabelPair):
            return f"{print_labels(d.new)}/{print_labels(d.old)}"
        head = "".join(f"[{print_index(i)}]" for i in d.indices)
        return f"forall {head} " + print_relabel_set(d.defs)
    return "{" + ", ".join(one(d) for d in defs) + "}"


def print_comp(c: A.CompExpr) -> str:
    """A composition expression."""
    if isinstance(c, A.CRef):
        args = "" if c.args is None else "(" + ", ".join(print_expr(a) for a in c.args) + ")"
        return c.name + args
    if isinstance(c, A.CParallel):
        return "(" + " || ".join(print_comp(x) for x in c.items) + ")"
    if isinstance(c, A.CLabel):
        return f"{print_labels(c.labels)}:{print_comp(c.body)}"
    if isinstance(c, A.CShare):
        return f"{print_labels(c.labels)}::{print_comp(c.body)}"
    if isinstance(c, A.CForall):
        return "forall " + "".join(f"[{print_index(i)}]" for i in c.indices) + " " + print_comp(c.body)
    if isinstance(c, A.CIf):
        text = f"if {print_expr(c.cond)} then {print_comp(c.then)}"
        return text + (f" else {print_comp(c.orelse)}" if c.orelse is not None else "")
    if isinstance(c, A.CRelabel):
        body = print_comp(c.body)
        if isinstance(c.body, (A.CForall, A.CIf)):
            body = f"({body})"
        return f"{body}{print_relabel(c.defs)}"
    raise TypeError(f"not a composition: {c!r}")


def print_formula(f: A.Formula, parent: int = 0) -> str:
    """An LTL formula."""
    if isinstance(f, A.LRef):
        return print_labels(f.labels)
    if isinstance(f, A.LRigid):
        return f"rigid({print_expr(f.expr)})"
    if isinstance(f, A.LCall):
        return f.name + "(" + ", ".join(print_expr(a) for a in f.args) + ")"
    if isinstance(f, A.LNot):
        return "!" + print_formula(f.operand, 9)
    if isinstance(f, A.LUnary):
        sep = " " if f.op == "X" else ""
        return f.op + sep + print_formula(f.operand, 9)
    if isinstance(f, A.LQuant):
        head = ("forall " if f.forall else "exists ") + "".join(f"[{print_index(i)}]" for i in f.indices)
        text = f"{head} {print_formula(f.body, 9)}"
        return f"({text})" if parent > 0 else text
    if isinstance(f, A.LBinary):
        p = _LTL_PREC[f.op]
        right_assoc = f.op in ("->", "U", "W")
        lp, rp = (p + 1, p) if right_assoc else (p, p + 1)
        if f.op == "<->":
            lp = rp = p + 1
        text = f"{print_formula(f.left, lp)} {f.op} {print_formula(f.right, rp)}"
        return f"({text})" if p < parent else text
    raise TypeError(f"not a formula: {f!r}")


def _head(mods, name, params) -> str:
    text = "".join(m + " " for m in sorted(mods))
    if params:
        name += "(" + ", ".join(f"{p.name}={print_expr(p.default)}" for p in params) + ")"
    return text + name


@singledispatch
def print_definition(d) -> str:
    """One top-level definition as canonical text."""
    raise TypeError(f"not a definition: {d!r}")


@print_definition.register
def _(d: A.ConstDef) -> str:
    return f"const {d.name} = {print_expr(d.expr, _PREC['+'])}"


@print_definition.register
def _(d: A.RangeDef) -> str:
    return f"range {d.name} = {print_expr(d.lo, _PREC['+'])}..{print_expr(d.hi, _PREC['+'])}"


@print_definition.register
def _(d: A.SetDef) -> str:
    return f"set {d.name} = {print_set(d.set)}"


@print_definition.register
def _(d: A.ProcessDef) -> str:
    accept = "@" if d.accept else ""
    lines = [f"{_head(d.modifiers, d.name, d.params)}{accept} = {print_term(d.body, '    ')}"]
    for loc in d.locals:
        head = loc.name + ("@" if loc.accept else "") + "".join(f"[{print_index(i)}]"
                                                             for i in loc.indices)
        lines.append(f"{head} = {print_term(loc.body, '    ')}")
    text = ",\n".join(lines)
    if d.alpha_ext is not None:
        text += " + " + print_set(d.alpha_ext)
    if d.relabel is not None:
        text += " " + print_relabel(d.relabel)
    if d.hiding is not None:
        text += (" @" if d.hiding.interface else " \\") + print_set(d.hiding.set)
    return text + "."


@print_definition.register
def _(d: A.CompositeDef) -> str:
    text = f"{_head(d.modifiers, '||' + d.name, d.params)} = {print_comp(d.body)}"
    if d.priority is not None:
        text += (" << " if d.priority[0] else " >> ") + print_set(d.priority[1])
    if d.hiding is not None:
        text += (" @" if d.hiding.interface else " \\") + print_set(d.hiding.set)
    return text + "."


@print_definition.register
def _(d: A.ProgressDef) -> str:
    head = d.name + "".join(f"[{print_index(i)}]" for i in d.indices)
    if d.condition is not None:
        return (f"progress {head} = if {print_label_elem(d.condition)} "
                f"then {print_label_elem(d.actions)}")
    return f"progress {head} = {print_label_elem(d.actions)}"


@print_definition.register
def _(d: A.MenuDef) -> str:
    return f"menu {d.name} = {print_label_elem(d.set)}"


@print_definition.register
def _(d: A.ImportDef) -> str:
    return f'import {d.name} = "{d.file}"'

@print_definition.register
def _(d: A.FluentDef) -> str:
    head = d.name + "".join(f"[{print_index(i)}]" for i in d.indices)
    text = (f"fluent {head} = <{print_label_elem(d.initiating)}, "
            f"{print_label_elem(d.terminating)}>")
    if d.initially is not None:
        text += f" initially {print_expr(d.initially, _PREC['+'])}"
    return text


@print_definition.register
def _(d: A.AssertDef) -> str:
    head = _head((), d.name, d.params) + "".join(f"[{print_index(i)}]" for i in d.indices)
    # the top of an assertion is a unary formula, as in LTSA: a binary one is parenthesised
    top = print_formula(d.formula, 99 if isinstance(d.formula, A.LBinary) else 0)
    alpha = "" if d.alpha is None else " + " + print_set(d.alpha)
    return f"{d.kind} {head} = {top}{alpha}"


@print_definition.register
def _(d: A.AnimationDef) -> str:
    text = f'animation {d.name} = "{d.file}"'
    for key, value in d.clauses:
        if key == "target":
            text += f" target {value}"
        elif key == "compose":
            parts = [name + ("" if rel is None else print_relabel(rel)) for name, rel in value]
            text += " compose {" + " || ".join(parts) + "}"
        else:
            text += f" {key} " + print_relabel_set(value)
    return text


@print_definition.register
def _(d: A.ControllerSpecDef) -> str:
    lines = []
    for key, names in (("safety", d.safety), ("assumption", d.assumptions), ("liveness", d.liveness)):
        if names:
            lines.append(f"    {key} = {{" + ", ".join(n.name for n in names) + "}")
    for key, value in (("controllable", d.controllable), ("marking", d.marking)):
        if value is not None:
            lines.append(f"    {key} = {print_set(value)}")
    if d.nonblocking:
        lines.append("    nonblocking")
    return f"controllerSpec {d.name} = {{\n" + "\n".join(lines) + "\n}"


@print_definition.register
def _(d: A.ControllerDef) -> str:
    kind = "heuristic" if d.heuristic else "controller"
    return f"{kind} ||{d.name} = {print_comp(d.environment)}~{{{d.goal.name}}}."


def print_spec(spec: A.Spec) -> str:
    """The whole spec, one definition per paragraph."""
    return "\n\n".join(print_definition(d) for d in spec.definitions) + "\n"
