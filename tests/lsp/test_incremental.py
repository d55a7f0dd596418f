"""Parsing only the edited definitions gives the whole-file parse's AST and its exact errors."""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

from fsmlang.diagnostics import FspSyntaxError
from fsmlang.lsp.analysis import analyse_static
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
