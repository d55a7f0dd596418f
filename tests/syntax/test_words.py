"""FSP's words are defined once, in fsp.lark: the formatter and the highlighters read them from it."""

from fsmlang.syntax import format as fmt
from fsmlang.syntax.parser import grammar_keywords, parse


def test_keywords_are_the_grammars_words():
    words = grammar_keywords()
    assert {"const", "range", "when", "forall", "STOP", "controller", "heuristic"} <= words
    assert fmt.KEYWORDS == words
    assert {"U", "W", "X"}.isdisjoint(words)  # LTL operators only inside a formula


def test_the_formatters_word_classes_are_grammar_words():
    assert fmt.DECLARATION_KEYWORDS <= fmt.KEYWORDS
    assert fmt._MODIFIERS <= fmt.KEYWORDS


def test_a_word_the_grammar_does_not_reserve_is_a_name():
    # `safe` was once in the formatter's own list; the grammar reads it as an ordinary action
    assert "safe" not in fmt.KEYWORDS
    parse("P = (safe -> P).\n", "<string>")
