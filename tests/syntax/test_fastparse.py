"""The fast parse path (the compiled driver _cparse.pyx over the generated fsp_tables.json) gives
lark's AST, spans included, on every input it accepts, and hands every other input to lark's
parser; the pure configuration is lark's parser alone."""

from __future__ import annotations

import dataclasses
import importlib.machinery
import inspect
import itertools
import sys
from pathlib import Path

import pytest
from fsmlang.syntax._cparse import parse_with
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import FspSyntaxError, Span, normalise_newlines
from fsmlang.syntax import _cparse, build, gentables, scan
from fsmlang.syntax import parser as P
from fsmlang.syntax.build import AstBuilder, BuildError
from fsmlang.syntax.scan import Unsupported, state_lexer
from fsmlang.syntax.source import read_source
from fsmlang.syntax.tables import data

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


def agree(text: str, path: str = "t.fsp") -> str:
    """'same' when the fast path's AST is lark's, 'lark' when it defers; fails on any difference."""
    try:
        want = deep(P.lark_parse(text, path))
    except FspSyntaxError:
        want = None
    try:
        got = deep(fast(text, path))
    except (Unsupported, BuildError):
        return "lark"
    assert want is not None, f"the fast path accepts what lark refuses: {text!r}"
    assert got == want
    return "same"


def test_the_compiled_parser_is_built_and_in_use():
    # `pip install -e .` compiles it (setup.py; a C compiler and Python's headers are needed:
    # scripts/system-packages.sh installs them where the tests run)
    assert P.accelerator() is parse_with, "the compiled parser is not built: pip install -e . (needs gcc)"
    assert _cparse.__file__.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES))
    assert deep(P.fast_parse("P = (a -> P).\n", "t.fsp")) == deep(P.lark_parse("P = (a -> P).\n", "t.fsp"))


# a fresh interpreter in the pure configuration: (no accelerator, the compiled modules it
# imported, deep() of its parse of the file); deep's source is this module's
PURE_PROBE = """
import dataclasses, json, sys
from fsmlang.diagnostics import Span
from fsmlang.syntax import build, parser as P
{deep}
spec = P.parse(open(sys.argv[1], encoding="utf-8").read(), "s.fsp")
print(json.dumps([P.accelerator() is None, sorted(m for m in sys.modules if "_cparse" in m),
                  repr(deep(spec))]))
"""


def test_the_pure_configuration_is_larks_parser_alone_and_imports_no_compiled_module(tmp_path):
    import json
    import os
    import subprocess

    text = generated_spec(3_000)
    spec = tmp_path / "s.fsp"
    spec.write_text(text, encoding="utf-8")
    probe = PURE_PROBE.format(deep=inspect.getsource(deep))
    out = subprocess.run([sys.executable, "-c", probe, str(spec)], capture_output=True, text=True,
                         env={**os.environ, "FSMLANG_PURE_PARSER": "1"}, check=True)
    pure, compiled, got = json.loads(out.stdout.strip().splitlines()[-1])
    assert (pure, compiled) == (True, [])
    assert got == repr(deep(P.parse(text, "s.fsp")))  # the accelerated configuration's, span for span


@settings(max_examples=300, deadline=None, database=None)
@given(text=st.text(alphabet=st.sampled_from(list("aZ_0 \t\n.'\"/*-<>=|&![]{}()+,:;#@\\~^%é$")),
                    min_size=1, max_size=12))
def test_the_lexer_of_a_character_finds_the_root_lexers_token(text):
    import re

    root = re.compile(_lark_root_pattern()).match(text)
    code = min(ord(text[0]), 128)
    match, group = scan.character_lexer([None] * 129, code)
    mine = match(text, 0)
    assert (mine is None) == (root is None)
    if root is not None:
        assert (mine.group(), data().TERMINALS[group[mine.lastindex]]) == (root.group(), root.lastgroup)


def _root_token_or_regex(text: str, pos: int):
    """(end, terminal) of the root lexer's token at `pos` as _scan gives it, "regex" where _scan
    defers to the regex engine, None where nothing matches."""
    found = _cparse.root_token(text, pos)
    if found == scan.SCAN_REGEX:
        return "regex"
    if found == scan.SCAN_NONE:
        return None
    return found // scan.TID_BASE, data().TERMINALS[found % scan.TID_BASE]


@settings(max_examples=500, deadline=None, database=None)
@given(text=st.text(alphabet=st.sampled_from(list("aZ_0 \t\n.'\"/*-<>=|&![]{}()+,:;#@\\~^%é$")),
                    min_size=1, max_size=12))
def test_the_shape_scanner_finds_the_root_lexers_token_or_defers(text):
    import re

    root = re.compile(_lark_root_pattern()).match(text)
    mine = _root_token_or_regex(text, 0)
    if mine != "regex":
        assert mine == (None if root is None else (root.end(), root.lastgroup))


def test_the_shape_scanner_decides_most_tokens_of_the_corpus_as_the_root_lexer():
    import re

    root = re.compile(_lark_root_pattern())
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
    assert gentables.TABLES.read_text(encoding="utf-8") == gentables.render()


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


def _lark_root_pattern() -> str:
    """The regular expression of lark's own root lexer (read off its objects: test support only)."""
    (pattern,) = [m.pattern for m in P.grammar_parser().parser.lexer.root_lexer.scanner._mres]
    return pattern


def _lark_state_lexers() -> dict[int, tuple[str, dict]]:
    """Per state (numbered as in the tables): lark's own contextual lexer there, as (its regular
    expression, {retyped terminal: {word: keyword}}), read off lark's objects (test support only)."""
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    data, _memo = P.grammar_parser().memo_serialize([TerminalDef, Rule])
    table = data["parser"]["parser"]
    (start,) = table["start_states"].values()
    number, _ = gentables._canonical_states(table["states"], start, table["tokens"])
    out = {}
    for old, lexer in P.grammar_parser().parser.lexer.lexers.items():
        pattern = "|".join(m.pattern for m in lexer.scanner._mres)  # (built on first use)
        unless = {r: {t.pattern.value: t.name for t in cb.scanner.terminals}
                  for r, cb in lexer.callback.items() if hasattr(cb, "scanner")}
        out[number[old]] = (pattern, unless)
    return out


def test_each_state_lexes_as_larks_contextual_lexer_there():
    lark = _lark_state_lexers()
    assert len(lark) == len(data().ACTIONS)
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
