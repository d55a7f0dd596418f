"""Highlighting: the Pygments lexer covers the text exactly; the TextMate grammar knows the keywords."""

import json
import re
from pathlib import Path

import pytest

from fsmlang.syntax.format import DECLARATION_KEYWORDS, KEYWORDS

pygments = pytest.importorskip("pygments")
from pygments.token import Comment, Error, Keyword, Name, Operator  # noqa: E402 (after the path set-up / importorskip above)

from fsmlang.syntax.pygments_lexer import FspLexer  # noqa: E402 (after the path set-up / importorskip above)

GRAMMAR = Path(__file__).resolve().parents[2] / "editors" / "fsp.tmLanguage.json"
SPEC = """\
// homogeneous foraging
const N = 2
HOM_FOR = OFF,
OFF = (on -> WANDER | when (N > 1) off -> STOP). /* end */
"""


def test_tokens_cover_the_text():
    tokens = list(FspLexer().get_tokens_unprocessed(SPEC))
    assert "".join(v for _, _, v in tokens) == SPEC
    offsets = [o for o, _, _ in tokens]
    assert offsets == sorted(offsets) and offsets[0] == 0


def test_token_types():
    types = {v: t for _, t, v in FspLexer().get_tokens_unprocessed(SPEC) if v.strip()}
    assert types["// homogeneous foraging"] in Comment
    assert types["const"] in Keyword and types["when"] in Keyword
    assert types["STOP"] is Keyword.Constant
    assert types["HOM_FOR"] is Name.Class and types["on"] is Name.Function
    assert types["->"] in Operator
    assert all(t is not Error for t in types.values())


def test_stray_character_is_an_error_token():
    tokens = list(FspLexer().get_tokens_unprocessed("P = (a ` P)."))
    assert any(t is Error and v == "`" for _, t, v in tokens)


def test_highlight_renders_html():
    from pygments import highlight
    from pygments.formatters import HtmlFormatter

    html = highlight(SPEC, FspLexer(), HtmlFormatter())
    assert "HOM_FOR" in html and 'class="k"' in html


def test_textmate_grammar_keywords_and_regexes():
    grammar = json.loads(GRAMMAR.read_text(encoding="utf-8"))
    assert grammar["scopeName"] == "source.fsp"
    repo = grammar["repository"]
    listed = set(re.findall(r"\w+", repo["declarations"]["match"][3:-3]))
    listed |= set(re.findall(r"\w+", repo["keywords"]["match"][3:-3]))
    listed |= {"STOP", "END", "ERROR"}
    assert listed == set(KEYWORDS)
    assert set(re.findall(r"\w+", repo["declarations"]["match"][3:-3])) == set(DECLARATION_KEYWORDS)
    operators = re.compile(repo["operators"]["match"])
    assert [m.group() for m in operators.finditer("a->b || c <-> d")] == ["->", "||", "<->"]
