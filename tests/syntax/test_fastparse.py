"""The fast parse path (fastparse.py over the generated fsp_tables.py) gives lark's AST, spans
included, on every input it accepts, and hands every other input to lark's parser; so does its
compiled driver (_cparse.pyx, with build.py's compiled copy), which is the one in use."""

from __future__ import annotations

import dataclasses
import gc
import importlib.machinery
import itertools
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import FspSyntaxError, Span, normalise_newlines
from fsmlang.syntax import build, compiled, fastparse, fsp_tables, gentables, scan
from fsmlang.syntax import parser as P
from fsmlang.syntax.build import AstBuilder, BuildError
from fsmlang.syntax.fastparse import Unsupported, parse_with
from fsmlang.syntax.scan import state_lexer
from fsmlang.syntax.source import read_source

from ..corpus import SPECS, corpus_files
from ..robustness import harness as H

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from bench_frontend import generated_spec  # noqa: E402
from models import single_process_spec  # noqa: E402


def deep(x):
    """`x` as nested tuples with every span (AST equality ignores spans; this does not)."""
    if isinstance(x, Span):
        return ("Span", x.line, x.column, x.end_line, x.end_column, x.path)
    if dataclasses.is_dataclass(x):
        return (type(x).__name__, *((f.name, deep(getattr(x, f.name))) for f in dataclasses.fields(x)))
    if isinstance(x, (tuple, list)):
        return tuple(deep(y) for y in x)
    if isinstance(x, frozenset):
        return ("frozenset", *sorted(map(str, x)))
    if build._is_token(x):  # a token: its text and place
        return ("token", x.type, str(x), x.line, x.column, x.end_line, x.end_column)
    return x


def fast(text: str, path: str = "t.fsp"):
    builder = AstBuilder(path)
    builder.reset(path, text)
    return parse_with(builder, text)


def fast_compiled(text: str, path: str = "t.fsp"):
    """The compiled driver's result: the AST, or "lark" where it defers."""
    cfast, cbuild = compiled.hot_modules()
    builder = cbuild.AstBuilder(path)
    builder.reset(path, text)
    try:
        return cfast.parse_with(builder, text)
    except (cfast.Unsupported, cbuild.BuildError):
        return "lark"


def agree(text: str, path: str = "t.fsp") -> str:
    """'same' when the fast path's AST is lark's, 'lark' when it defers; fails on any difference,
    and where the compiled driver does not do as the Python one does."""
    try:
        want = deep(P.lark_parse(text, path))
    except FspSyntaxError:
        want = None
    try:
        got = deep(fast(text, path))
    except (Unsupported, BuildError):
        assert fast_compiled(text, path) == "lark"
        return "lark"
    assert want is not None, f"the fast path accepts what lark refuses: {text!r}"
    assert got == want
    assert deep(fast_compiled(text, path)) == want
    return "same"


def test_the_compiled_parser_is_built_and_in_use():
    # `pip install -e .` compiles it (setup.py; a C compiler and Python's headers are needed:
    # scripts/system-packages.sh installs them where the tests run)
    assert compiled.is_compiled(), ("the compiled parser is not built, or not from today's sources: "
                                   "pip install -e . (needs gcc)")
    cfast, cbuild = compiled.hot_modules()
    for module in (cfast, cbuild):
        assert module.__file__.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES))
    assert cfast.__name__ == "fsmlang.syntax._cparse" and cbuild.SOURCE
    assert build._new.__module__ == "fsmlang.syntax._cnew"
    assert P.fast_parse("P = (a -> P).\n", "t.fsp") == fast_compiled("P = (a -> P).\n")


def test_a_stale_compiled_copy_is_not_used(monkeypatch):
    cfast, cbuild = compiled.hot_modules()
    monkeypatch.setattr(cbuild, "SOURCE", cbuild.SOURCE + "\n")  # as after an edit of build.py
    compiled.hot_modules.cache_clear()
    try:
        assert compiled.hot_modules() == (fastparse, build)
    finally:
        compiled.hot_modules.cache_clear()


def test_tokens_made_from_c_are_the_tokens_python_makes():
    from fsmlang.syntax import _cnew

    fields = ("LOWERID", 3, 6, 2, 1, 2, 4)
    made = _cnew.token(fastparse.Token, "abc", *fields)
    plain = fastparse._plain_token(fastparse.Token, "abc", *fields)
    assert type(made) is type(plain) is fastparse.Token and made == plain == "abc"
    assert [getattr(made, f) for f in _cnew.TOKEN_FIELDS] == [getattr(plain, f) for f in _cnew.TOKEN_FIELDS]
    assert set(_cnew.TOKEN_FIELDS) == set(fastparse.Token.__slots__)

    class WithInit(str):  # an __init__ the C path would skip: refused
        __slots__ = _cnew.TOKEN_FIELDS

        def __init__(self, value):
            super().__init__()

    with pytest.raises(TypeError, match="made by str.__new__ alone"):
        _cnew.token(WithInit, "abc", *fields)


def test_records_made_from_c_are_the_records_their_classes_make():
    from fsmlang.diagnostics import Diagnostic
    from fsmlang.syntax import _cnew
    from fsmlang.syntax import ast as A

    def fields(x) -> list:
        return [(f.name, getattr(x, f.name)) for f in dataclasses.fields(x)]

    span = Span(1, 2, 3, 4, "p.fsp")
    made = _cnew.new(Span, 1, 2, 3, 4, "p.fsp")  # a slotted record: stored into its slots
    assert deep(made) == deep(span) and made.path == "p.fsp" and fields(made) == fields(span)
    assert not hasattr(made, "__dict__") and not gc.is_tracked(made)
    assert deep(_cnew.new(Span, 1, 2, 3, 4)) == deep(Span(1, 2, 3, 4))  # a default
    ref = _cnew.new(A.Ref, "P")  # defaults, a default factory among them
    assert deep(ref) == deep(A.Ref("P")) and fields(ref) == fields(A.Ref("P"))
    between = _cnew.span_between(Span(1, 2, 3, 4, "a"), Span(5, 6, 7, 8, "b"), "q.fsp")
    assert deep(between) == deep(Span(1, 2, 7, 8, "q.fsp")) and not gc.is_tracked(between)
    note = _cnew.new(Diagnostic, "note", "x", "m", span)  # a record with a dict: set as attributes
    assert vars(note) == vars(Diagnostic("note", "x", "m", span))
    with pytest.raises(TypeError):
        _cnew.new(A.Ref)  # a missing field: the class's own error
    with pytest.raises(dataclasses.FrozenInstanceError):
        made.line = 5


def test_the_compiled_drivers_ast_tuples_are_left_to_reference_counting():
    # a tuple of records made in C holds only untracked records, so it is untracked too: the cycle
    # collector's first pass after a large parse would otherwise visit every one of them
    spec = fast_compiled("P = (a -> b[1] -> P | c -> Q[2]),\nQ[i:0..2] = (d -> P).\n")
    tuples = []

    def walk(x):
        if type(x) is tuple:
            tuples.append(x)
        if dataclasses.is_dataclass(x):
            for f in dataclasses.fields(x):
                walk(getattr(x, f.name))
        elif isinstance(x, tuple):
            for y in x:
                walk(y)

    walk(spec.definitions[0])
    made_in_c = [t for t in tuples if t and all(dataclasses.is_dataclass(y) for y in t)]
    assert len(made_in_c) >= 5 and not any(gc.is_tracked(t) for t in made_in_c)
    assert not gc.is_tracked(spec.definitions[0].modifiers)


def test_spans_made_from_c_are_the_spans_python_makes(monkeypatch):
    # build.py's plain _span_of, _between and _new and its NODE_RULES methods (what runs without
    # the compiled module) against _cnew's and the compiled driver's, on every shipped spec, the
    # corpus and a generated spec
    texts = [p.read_text(encoding="utf-8", errors="replace")
             for p in [*sorted(SPECS.glob("*.fsp")), *corpus_files()]]
    texts.append(generated_spec(20_000))
    with_c = [_ast_or_none(t) for t in texts]
    driver = [None if x == "lark" else deep(x) for x in map(fast_compiled, texts)]  # makers in place
    assert build._span_of.__module__ == "fsmlang.syntax._cnew"
    assert type(AstBuilder("t.fsp").callback("lab_name")).__module__ == "fsmlang.syntax._cnew"
    monkeypatch.setattr(build, "_span_of", build._plain_span_of)
    monkeypatch.setattr(build, "_between", build._plain_between)
    monkeypatch.setattr(build, "_new", build._plain_new)
    monkeypatch.setattr(build, "_node_maker", None)  # NODE_RULES through their methods
    monkeypatch.setattr(build, "_rule_maker", None)  # and prefix and choice_item
    plain = [_ast_or_none(t) for t in texts]
    assert sum(x is not None for x in plain) > 50  # (the others defer to lark)
    assert plain == with_c == driver


def _ast_or_none(text: str):
    """deep() of the pure fast path's AST of `text`, None where it defers to lark."""
    try:
        return deep(fast(text))
    except (Unsupported, BuildError):
        return None


@settings(max_examples=300, deadline=None, database=None)
@given(text=st.text(alphabet=st.sampled_from(list("aZ_0 \t\n.'\"/*-<>=|&![]{}()+,:;#@\\~^%é$")),
                    min_size=1, max_size=12))
def test_the_lexer_of_a_character_finds_the_root_lexers_token(text):
    import re

    root = re.compile(fsp_tables.PATTERN).match(text)
    code = min(ord(text[0]), 128)
    match, group = scan.character_lexer([None] * 129, code)
    mine = match(text, 0)
    assert (mine is None) == (root is None)
    if root is not None:
        assert (mine.group(), fsp_tables.TERMINALS[group[mine.lastindex]]) == (root.group(), root.lastgroup)


def _root_token_or_regex(text: str, pos: int):
    """(end, terminal) of the root lexer's token at `pos` as _scan gives it, "regex" where _scan
    defers to the regex engine, None where nothing matches."""
    plan, members = fastparse._lexer()[-1]
    found = scan.scan(text, pos, len(text), min(ord(text[pos]), 128), plan, members)
    if found == scan.SCAN_REGEX:
        return "regex"
    if found == scan.SCAN_NONE:
        return None
    return found // scan.TID_BASE, fsp_tables.TERMINALS[found % scan.TID_BASE]


@settings(max_examples=500, deadline=None, database=None)
@given(text=st.text(alphabet=st.sampled_from(list("aZ_0 \t\n.'\"/*-<>=|&![]{}()+,:;#@\\~^%é$")),
                    min_size=1, max_size=12))
def test_the_shape_scanner_finds_the_root_lexers_token_or_defers(text):
    import re

    root = re.compile(fsp_tables.PATTERN).match(text)
    mine = _root_token_or_regex(text, 0)
    if mine != "regex":
        assert mine == (None if root is None else (root.end(), root.lastgroup))


def test_the_shape_scanner_decides_most_tokens_of_the_corpus_as_the_root_lexer():
    import re

    root = re.compile(fsp_tables.PATTERN)
    decided = total = 0
    for path in [*sorted(SPECS.glob("*.fsp")), *corpus_files()][:80]:
        text = path.read_text(encoding="utf-8", errors="replace")
        pos = 0
        while pos < len(text) and (m := root.match(text, pos)) is not None:
            mine = _root_token_or_regex(text, pos)
            total += 1
            if mine != "regex":
                decided += 1
                assert mine == (m.end(), m.lastgroup), (path.name, pos)
            pos = m.end()
    assert total > 10_000 and decided > 0.9 * total  # names, numbers, blanks, operators: no regex


def test_the_generated_tables_are_those_of_the_grammar():
    # after an edit of fsp.lark: python -m fsmlang.syntax.gentables
    assert Path(fsp_tables.__file__).read_text(encoding="utf-8") == gentables.render()


@pytest.mark.parametrize("path", sorted(SPECS.rglob("*.fsp")) + corpus_files(), ids=lambda p: p.name)
def test_every_spec_and_corpus_file_parses_as_lark_parses_it(path):
    try:
        text = read_source(path)
    except FspSyntaxError:
        return
    agree(text, str(path))


def test_the_benchmark_specs_parse_as_lark_parses_them():
    assert agree(generated_spec(60_000)) == "same"
    assert agree(single_process_spec(60_000)) == "same"


@settings(max_examples=30, deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(text=H.grammar_strategy())
def test_grammar_drawn_specs_parse_as_lark_parses_them(text):
    agree(text)


def test_corpus_mutants_parse_as_lark_parses_them_or_go_to_lark():
    seen = set()
    for text in itertools.islice(H.mutants(17), 400):
        if isinstance(text, str) and "\x00" not in text:
            seen.add(agree(normalise_newlines(text)))
    assert seen == {"same", "lark"}


def test_each_state_lexes_as_larks_contextual_lexer_there():
    lark = gentables.lark_state_lexers()
    assert len(lark) == len(fsp_tables.ACTIONS)
    assert all(state_lexer(s) == lark[s] for s in lark)


@pytest.mark.parametrize("text", [
    "constN = 3\nP = (a -> P).\n",             # lark lexes `const` here: only keywords may stand
    "P = (a -> when -> P).\n",                 # `when` is a label where no guard may stand
    "P(U=1) = (a -> P).\n",                    # U is the LTL until only inside a formula
    "controller ||C = (E)~{G}.\n",             # a keyword only where a definition starts
    "assert A = (a U b)\nP(U=1) = (U -> P).\n",
])
def test_words_lexed_by_context_parse_as_lark_parses_them(text):
    assert agree(text) == "same"


@pytest.mark.parametrize("text", [
    "set S = {}\nP = (a -> P) + S.\n",          # `{}` takes its braces' place
    "set S = { /* none */ }\nset T = {}\nP = (a -> P)\\{}.\n",
    "P = (a.b -> P) . \n",                      # a dot that ends the definition
    "P = (jets. tieRed -> P).\n",               # a dot that joins labels, across a blank
    "P = (a -> P).\r\nQ = (b -> Q).\r\n",
    "/* a comment\nover lines */ P = (a -> P).\n// last",
])
def test_edge_cases_of_the_lexer_parse_as_lark_parses_them(text):
    assert agree(normalise_newlines(text)) == "same"


@pytest.mark.parametrize("text", [
    "P = (a -> P)\nQ = (b -> Q).\n", "P = (a -> b).\n", "P = (a -> $).\n", "const N = 99999999999\n",
])
def test_errors_come_from_lark_with_todays_messages(text):
    with pytest.raises((Unsupported, BuildError)):
        fast(text)
    with pytest.raises(FspSyntaxError) as got:
        P.parse(text)
    with pytest.raises(FspSyntaxError) as want:
        P.lark_parse(text, "<string>")
    assert got.value.diagnostics == want.value.diagnostics


def test_the_reserved_words_from_the_tables_are_larks_terminals():
    lark_words = {t.pattern.value for t in P.grammar_parser().terminals
                  if t.pattern.type == "str" and t.pattern.value.isidentifier()}
    lark_words |= {"controller", "heuristic"}  # CONTROLLER_KIND, an alternation of words
    assert P.grammar_keywords() == frozenset(lark_words - {"U", "W", "X"})
