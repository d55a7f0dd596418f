"""The grammar and the AST builder: the corpus parses, the printer round-trips, errors read well."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import FsmlangError, FspSyntaxError, SourceError, render
from fsmlang.syntax import nodes as A
from fsmlang.syntax.parser import parse
from fsmlang.syntax.printer import print_spec
from fsmlang.syntax.source import decode_source, read_source
from tests.corpus import PAPER_HOM_FOR as HOM_FOR
from tests.corpus import corpus_files, needs_corpus


def test_paper_spec_builds_the_expected_ast():
    spec = parse(HOM_FOR)
    (p,) = spec.definitions
    assert isinstance(p, A.ProcessDef) and p.name == "HOM_FOR"
    assert p.body == A.Ref("OFF")
    assert [loc.name for loc in p.locals] == ["OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED",
                                              "ACQUIRE_BLUE", "DELIVER_BLUE"]
    wander = p.locals[1].body
    assert [it.actions[0].parts[0].name for it in wander.items] == ["red_visible", "blue_visible", "off"]


def test_spans_point_at_the_text():
    spec = parse(HOM_FOR, "hom_for.fsp")
    wander = spec.definitions[0].locals[1]
    assert (wander.span.line, wander.span.column, wander.span.path) == (3, 1, "hom_for.fsp")


@pytest.mark.parametrize("text", [
    "set S = {a, b}\nP = (S -> P).",                       # a set name as the action
    "P = (a -> S.b -> P).\nset S = {x}",                     # label dot vs definition dot
    "P = ([x:{a,b}].go -> P).",
    "P = (jets. tieRed -> P).",                              # a space after a label dot
    "||S = ({a,b}::value:P || Q) >> {a.x} @ {a, b}.",
    "P(N=2) = Q[N], Q[i:0..N] = (when (i > 0) d -> Q[i-1] | when (i < N) u -> Q[i+1]).",
    "P = (a -> if 1 == 1 then P else STOP).",
    "P = A;B;P.",
    "fluent F[i:0..1] = <a[i], {b, c}> initially 1\nassert X = ([](F[0] -> <>b) && forall[i:0..1] !F[i] U c)",
    "progress G = if {a} then {b}",
    "P = (a -> P) + {b} / {c/a} \\ {b}.",
    "const X = ((3 << 1) >> 1 & 7 | 1 ^ 2)\nP = (a[X % 2] -> P).",
    "const N = 3\n||S = (P || Q).\nrange R = 0..N - 1\n||T = P.",
    'animation A = "x.xml" target T compose {B/{x/y} || C} actions {b/c}'
    ' controls {forall[i:{a,b}] {[i]/[i]}}',
    'animation A = "x.xml" actions {in/begin}',
    "P = (a->P).\ncompose ||TC = P.",
    "P = (p->q->P).\nset A = {p,q}\nfluent F = <p, A\\{p}>\nassert X = []<>F",
    "P = (a.x -> b.x -> P).\nmenu M = {a,b}.x",
    "P = (a->b->P).\nprogress W = a\nprogress V = if a then {b}",
    "assert F = [](p -> X q)  ltl_property FLTLP = F  ||C = FLTLP.",
    "assert G(N=2) = [](a[N] -> X b) + {c}",
    "P@ = (a -> Q), Q@ = (b -> P).",
    'import P = "p.aut"',
    "constraint P = [] (p -> X q)",
])
def test_constructs_parse_and_round_trip(text):
    spec = parse(text)
    again = parse(print_spec(spec))
    assert again.definitions == spec.definitions


@needs_corpus
@pytest.mark.parametrize("path", corpus_files(), ids=lambda p: p.name)
def test_every_corpus_file_parses_and_round_trips(path):
    try:
        text = read_source(path)
        spec = parse(text, str(path))
    except FsmlangError as e:
        # coursework q2 holds only a comment: LTSA fails on it too (expected.tsv says LTSA_FAILED)
        assert path.name == "coursework__q2.lts", render(e.diagnostics[0])
        assert e.diagnostics[0].message == "the file has no definitions"
        return
    assert parse(print_spec(spec)).definitions == spec.definitions


def _error_text(text: str, path: str = "t.fsp") -> str:
    with pytest.raises(FsmlangError) as info:
        parse(text, path)
    return render(info.value.diagnostics[0], text)


def test_missing_dot_names_the_definition():
    assert _error_text("P = (a -> P)\nQ = (b -> Q).\n") == (
        "t.fsp:1:13: error: missing '.' at the end of the definition of P (found 'Q')\n"
        "    P = (a -> P)\n"
        "                ^")


def test_missing_dot_at_end_of_file():
    assert _error_text("WANDER = (a -> WANDER)").startswith(
        "t.fsp:1:23: error: missing '.' at the end of the definition of WANDER (found the end of the file)")


def test_unexpected_character():
    assert _error_text("P = (a -> $ P).") == (
        "t.fsp:1:11: error: unexpected character '$'\n"
        "    P = (a -> $ P).\n"
        "              ^")


def test_action_where_a_process_must_stand():
    assert _error_text("P = (a -> b).").startswith(
        "t.fsp:1:11: error: 'b' is an action, but a process is expected here")


def test_empty_file_and_comment_only_file():
    for text in ("", "   \n", "// nothing here\n/* at all */"):
        with pytest.raises(FspSyntaxError) as info:
            parse(text, "e.fsp")
        assert info.value.diagnostics[0].message == "the file has no definitions"


def test_deep_nesting_is_refused_with_a_position():
    text = "P = " + "(" * 3000 + "a -> P" + ")" * 3000 + "."
    with pytest.raises(FspSyntaxError) as info:
        parse(text, "deep.fsp")
    d = info.value.diagnostics[0]
    assert (d.span.line, d.span.column) == (1, 205)
    assert d.message == "brackets nested more than 200 levels deep"


def test_binary_and_non_utf8_files():
    with pytest.raises(SourceError, match="not a text file"):
        decode_source(b"P = (a -> P).\x00", "b.fsp")
    with pytest.raises(SourceError) as info:
        decode_source("P = (caf\u00e9 -> P).".encode("latin-1"), "l.fsp")
    assert (info.value.diagnostics[0].span.line, info.value.diagnostics[0].span.column) == (1, 9)
    warnings: list = []
    text = decode_source(b"// caf\xe9\nP = (a -> P).", "c.fsp", warnings)
    assert text.endswith("P = (a -> P).") and warnings[0].code == "encoding"


# ---- property tests ----------------------------------------------------------------------------
lower = st.sampled_from(["a", "b", "c", "go", "red_visible"])
upper = st.sampled_from(["P", "Q", "R"])


@st.composite
def labels(draw):
    parts = [A.PName(draw(lower))]
    for _ in range(draw(st.integers(0, 2))):
        parts.append(draw(st.one_of(
            st.builds(A.PName, lower),
            st.builds(lambda n: A.PIndex(A.IndexExpr(A.Int(n))), st.integers(0, 3)))))
    return A.Labels(tuple(parts))


@st.composite
def terms(draw, depth=0):
    if depth > 2 or draw(st.booleans()):
        return draw(st.one_of(st.builds(A.Ref, upper), st.just(A.Stop()), st.just(A.End())))
    items = []
    for _ in range(draw(st.integers(1, 3))):
        actions = tuple(draw(labels()) for _ in range(draw(st.integers(1, 2))))
        guard = draw(st.one_of(st.none(), st.builds(lambda a, b: A.Binary("<", A.Int(a), A.Int(b)),
                                                    st.integers(0, 3), st.integers(0, 3))))
        items.append(A.ChoiceItem(guard, actions, draw(terms(depth + 1))))
    return A.Choice(tuple(items))


@st.composite
def specs(draw):
    locs = tuple(A.LocalDef(n, (), draw(terms()), accept=draw(st.booleans())) for n in ("Q", "R"))
    return A.Spec((A.ProcessDef("P", (), draw(terms()), locs, accept=draw(st.booleans())),))


@settings(max_examples=60, deadline=None)
@given(specs())
def test_print_then_parse_is_the_identity(spec):
    assert parse(print_spec(spec)).definitions == spec.definitions


_tokens = st.sampled_from(["P", "Q", "a", "b", "(", ")", "->", "|", ",", "=", ".", "[", "]", "0",
                           "..", "i", ":", "when", "||", "{", "}", "+", "\\", "/", "@", "STOP",
                           "const", "N", "range", "set", "property", ";", "if", "then", "else"])


@settings(max_examples=200, deadline=None)
@given(st.lists(_tokens, min_size=1, max_size=25))
def test_random_token_soup_raises_only_fsmlang_errors(tokens):
    import fsmlang

    text = " ".join(tokens)
    try:
        fsmlang.compile_lts(text + "\n")
    except FsmlangError:
        pass
    except Exception as e:  # UsageError for a missing target is also ours
        from fsmlang.diagnostics import UsageError
        assert isinstance(e, UsageError), f"{type(e).__name__}: {e} on {text!r}"


def test_suffixes_out_of_order_get_a_hint():
    with pytest.raises(FspSyntaxError) as info:
        parse("P = (a -> P)\\{a}/{b/a}.", "s.fsp")
    d = info.value.diagnostics[0]
    assert d.message == "'/' is out of place at the end of the definition of P"
    assert (d.span.line, d.span.column) == (1, 17) and "relabelling" in d.hint


def test_set_written_as_a_label_expression_gets_a_hint():
    with pytest.raises(FspSyntaxError) as info:
        parse("set S = {a,b}.{c}\nP = (S -> P).", "s.fsp")
    d = info.value.diagnostics[0]
    assert d.message == "a '.' that joins labels cannot follow here"
    assert (d.span.line, d.span.column) == (1, 14) and "{{a, b}.c}" in d.hint


def test_a_binary_formula_at_the_top_of_an_assertion_gets_ltsas_rule_as_a_hint():
    with pytest.raises(FspSyntaxError) as info:
        parse("P = (p -> q -> P).\nassert A = p -> q\n", "a.fsp")
    d = info.value.diagnostics[0]
    assert (d.span.line, d.span.column) == (2, 14) and d.message.startswith("unexpected '->'")
    assert "put a binary formula in parentheses" in d.hint


@pytest.mark.parametrize("text, place", [
    ("P = (a -> P).\n/* never closed\nQ = (b -> Q).\n", "2:1"),
    ("P = (a -> /* inside a definition\n P).\n", "1:11"),
    ("/* a /* b */ c */\nP = (a -> P).\n", None),  # comments do not nest: '*/' closes the first one
])
def test_a_block_comment_never_closed_is_named(text, place):
    message = _error_text(text)
    if place is None:
        assert "never closed" not in message
    else:
        assert message.startswith(f"t.fsp:{place}: error: this comment is never closed: "
                                  "'/*' has no '*/' after it")


def test_a_string_not_closed_on_its_line_is_named():
    assert _error_text('import "foo\nP = (a -> P).\n').startswith(
        "t.fsp:1:8: error: this string is not closed on its line: '\"' has no closing '\"'")
    assert "not closed" not in _error_text('P = "x".\n')


@given(st.text(alphabet="([{)]}a ", max_size=300))
def test_deepest_nesting_is_the_walk_that_never_goes_below_zero(text):
    from fsmlang.syntax.parser import _deepest_nesting

    depth = deepest = 0
    for ch in text:  # the reference: one step per bracket, a closer without an opener ignored
        if ch in "([{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in ")]}":
            depth = max(0, depth - 1)
    assert _deepest_nesting(text) == deepest


@given(st.text(alphabet="([{)]}a ", max_size=300))
def test_the_nesting_bound_is_between_the_deepest_nesting_and_twice_it(text):
    from fsmlang.syntax.parser import _deepest_nesting, _nesting_bound

    deepest = _deepest_nesting(text)
    assert deepest <= _nesting_bound(text) <= 2 * deepest
