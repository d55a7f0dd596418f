"""Parsing only the edited definitions gives the whole-file parse's AST and its exact errors."""

from __future__ import annotations

import random
import re
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.diagnostics import FspSyntaxError
from fsmlang.lsp.analysis import analyse_static
from fsmlang.lsp.compiled import CompiledProcesses
from fsmlang.lsp.incremental import MIN_PIECES, ChunkCache
from fsmlang.lsp.index import index_text, lines_of
from fsmlang.syntax.parser import parse

from ..corpus import corpus_files
from .test_robustness import mutants

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from bench_frontend import generated_spec  # noqa: E402

TEXT = generated_spec(6000)


def test_a_warm_cache_parses_an_edit_as_the_whole_file_parse_does():
    cache = ChunkCache()
    assert cache.parse(lines_of(TEXT), "x.fsp") == parse(TEXT, "x.fsp")
    edited = TEXT.replace("tick", "tack", 1)
    assert cache.parse(lines_of(edited), "x.fsp") == parse(edited, "x.fsp")
    spans = [d.span for d in cache.parse(lines_of(edited), "x.fsp").definitions]
    assert spans == [d.span for d in parse(edited, "x.fsp").definitions]


def test_a_broken_edit_raises_the_whole_file_parses_error():
    cache = ChunkCache()
    cache.parse(lines_of(TEXT), "x.fsp")
    broken = TEXT.replace("ROBOT3(M=N) = OFF,", "ROBOT3(M=N) = OFF", 1)
    with pytest.raises(FspSyntaxError) as whole:
        parse(broken, "x.fsp")
    with pytest.raises(FspSyntaxError) as pieces:
        cache.parse(lines_of(broken), "x.fsp")
    assert pieces.value.diagnostics == whole.value.diagnostics


def big_corpus_files() -> list[Path]:
    out = []
    for p in corpus_files():
        text = p.read_text(encoding="utf-8", errors="replace")
        if len(index_text(text).top_level()) >= MIN_PIECES and len(text) < 6000:
            out.append(p)
    return out[:6]


@pytest.mark.parametrize("path", big_corpus_files(), ids=lambda p: p.name)
def test_editing_with_the_cache_gives_the_problems_of_a_fresh_check(path):
    text = path.read_text(encoding="utf-8", errors="replace")
    cache = ChunkCache()
    analyse_static(text, path.name, chunks=cache)
    rng = random.Random(path.name)
    for mutant in [*mutants(text, path.name, 2), text.replace("\n", "\n\n", 1)]:
        warm = analyse_static(mutant, path.name, chunks=cache).problems
        assert warm == analyse_static(mutant, path.name).problems
        if rng.random() < 0.5:
            analyse_static(text, path.name, chunks=cache)  # back to the original, as undo does


def test_there_are_corpus_files_with_enough_definitions():
    assert len(big_corpus_files()) >= 3


def _edit_sources() -> list[tuple[str, str]]:
    """Shipped specs and corpus files of enough definitions to be split, small enough to be quick."""
    paths = [*sorted((Path(__file__).resolve().parents[2] / "specs").glob("*.fsp")), *corpus_files()]
    from .test_compiled import SPEC  # (whose constant, range and set decide its findings)

    out = [("consts.fsp", SPEC)]
    for p in paths:
        text = p.read_text(encoding="utf-8", errors="replace")
        if len(text) < 5000 and len(index_text(text).top_level()) >= MIN_PIECES:
            out.append((p.name, text))
    return out[:13]


_EDIT_SOURCES = _edit_sources()
_INSERTS = st.sampled_from(["", "a", "P", "1", "9", " ", "\n", ".", ",", "(", ")", "->", ";",
                            "// x.\n", "/*", "*/", "const K = 2\n", "Q = (q -> Q).\n", "{", "}"])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(range(len(_EDIT_SOURCES))),
       st.lists(st.tuples(st.floats(0, 1), st.booleans(), st.integers(0, 6), _INSERTS),
                min_size=1, max_size=4))
def test_random_edits_through_the_caches_give_the_problems_of_a_fresh_check(which, edits):
    """Edits anywhere, and edits of numbers (a constant's or a range's value changes what its
    users compile to): the caches' problems are a fresh check's after each."""
    name, text = _EDIT_SOURCES[which]
    chunks, compiled = ChunkCache(), CompiledProcesses()
    analyse_static(text, name, chunks=chunks, compiled=compiled)
    for where, at_number, deleted, inserted in edits:
        at = int(where * len(text))
        number = re.compile(r"\d").search(text, at) if at_number else None
        if number is not None:  # a digit of a number: inserted next to it, or deleted with it
            at, deleted = number.start(), min(deleted, 1)
            inserted = inserted if inserted.isdigit() else "1"
        text = text[:at] + inserted + text[at + deleted:]
        warm = analyse_static(text, name, chunks=chunks, compiled=compiled).problems
        assert warm == analyse_static(text, name).problems


def test_an_edit_that_keeps_the_lines_parses_only_its_own_pieces(monkeypatch):
    from fsmlang.syntax import parser

    cache = ChunkCache()
    cache.parse(lines_of(TEXT), "x.fsp")
    parsed: list[int] = []  # the length of each text parsed, its padding left out
    real = parser.parse
    monkeypatch.setattr(parser, "parse", lambda text, path="<string>":
                        parsed.append(len(text.lstrip(" \n"))) or real(text, path))
    at = TEXT.index("timeout", len(TEXT) // 2)
    for edited in (TEXT.replace("tick", "tack", 1), TEXT[:at] + "x" + TEXT[at:],
                   TEXT.replace("{red, blue, green}", "{red, blue}")):  # each from the original
        assert cache.parse(lines_of(edited), "x.fsp") == real(edited, "x.fsp")
        parsed.clear()
        assert cache.parse(lines_of(TEXT), "x.fsp") == real(TEXT, "x.fsp")  # and undone
        assert len(parsed) == 1 and parsed[0] < len(TEXT) // 4  # one piece, not the whole file
        parsed.clear()
