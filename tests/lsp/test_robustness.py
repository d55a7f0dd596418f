"""Half-typed text is the normal case: every feature answers on every corpus file and its mutants."""

from __future__ import annotations

import random
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lsprotocol import types as T

from fsmlang.diagnostics import FsmlangError
from fsmlang.lsp import actions, completion, formatting, hover, navigation, tokens
from fsmlang.lsp.analysis import Analysis, analyse_static, with_index
from fsmlang.lsp.index import index_text
from fsmlang.lsp.positions import offset, position
from fsmlang.lsp.server import to_lsp
from fsmlang.lsp.workspace import Files

from ..corpus import SPECS, corpus_files
from .client import LspClient

MUTANTS_PER_KIND = 3
SLOW = 0.4  # [s] (not a timing test: only how many mutants a file gets)
_INSERTED = "(){}[].,|-><=:;\\/@+ \nPa1"


def mutants(text: str, seed: str, per_kind: int = MUTANTS_PER_KIND) -> list[str]:
    """Prefixes (typing in progress), one character deleted, one stray character inserted."""
    rng = random.Random(seed)
    n = max(1, len(text))
    cuts = sorted(rng.randrange(n) for _ in range(per_kind))
    out = [text[:c] for c in cuts]
    out += [text[:c] + text[c + 1:] for c in (rng.randrange(n) for _ in range(per_kind))]
    out += [text[:c] + rng.choice(_INSERTED) + text[c:] for c in (rng.randrange(n + 1)
                                                                  for _ in range(per_kind))]
    return out


def every_feature(analysis: Analysis, files: Files) -> None:
    """Ask every feature about `analysis` at a spread of places; any exception fails the test."""
    ix = analysis.index
    diags = [to_lsp(ix, p) for p in analysis.problems]
    actions.code_actions("file:///x.fsp", ix, diags)
    navigation.document_symbols(ix)
    tokens.semantic_tokens(ix)
    step = max(1, len(analysis.text) // 7)
    for off in range(0, len(analysis.text) + 1, step):
        hover.hover(analysis, off, {})
        completion.completions(analysis, off)
        navigation.definitions(analysis.path, ix, off, files)
        navigation.references(analysis.path, ix, off, files)
        position(ix, off)
    try:
        edits = formatting.format_edits(ix, analysis.path)
    except FsmlangError:
        return
    formatting.formatted_text(analysis.text, edits)


def spec_texts() -> list[tuple[str, str]]:
    paths = [*corpus_files(), *sorted(SPECS.glob("*.fsp"))]
    return [(p.name, p.read_text(encoding="utf-8", errors="replace")) for p in paths]


@pytest.mark.parametrize("name,text", spec_texts(), ids=[n for n, _ in spec_texts()])
def test_every_feature_answers_on_a_corpus_file_and_its_mutants(name, text):
    files = Files(lambda path: None)
    start = time.perf_counter()
    every_feature(with_index(analyse_static(text, name)), files)
    slow = time.perf_counter() - start > SLOW  # a file that takes long to check gets fewer mutants
    for mutant in mutants(text, name, 1 if slow else MUTANTS_PER_KIND):
        every_feature(with_index(analyse_static(mutant, name)), files)


def test_the_corpus_has_files_to_try():
    assert len(corpus_files()) >= 50


_FSP_CHARS = st.sampled_from(list("PQRabc ()[]{}.,|-><=:;!+\\/@\n0129_") +
                             ["const ", "range ", "||", "->", "..", "property ", "fluent ", "assert ",
                              "when ", "forall ", "STOP", "/*", "*/", "//", "é", "\U0001F600"])


@settings(max_examples=150, deadline=None)
@given(st.lists(_FSP_CHARS, max_size=60).map("".join))
def test_index_tokens_and_completion_take_any_text(text):
    analysis = Analysis("x.fsp", text, index_text(text))
    every_feature(analysis, Files(lambda path: None))


def test_a_burst_of_broken_edits_leaves_the_server_answering(tmp_path):
    text = (SPECS / "team_forage.fsp").read_text()
    c = LspClient(cwd=tmp_path)
    c.initialize(tmp_path)
    uri = c.open(tmp_path / "team.fsp", text)
    versions = mutants(text, "burst")
    for v, mutant in enumerate(versions, start=2):
        c.change(uri, mutant, v)
    last = len(versions) + 1
    c.change(uri, text, last + 1)
    c.diagnostics(uri, last + 1)
    hover_at = {"textDocument": {"uri": uri}, "position": {"line": 11, "character": 1}}
    assert "**process ROBOT**" in c.result("textDocument/hover", hover_at)["contents"]["value"]
    assert c.close() == 0


def test_positions_count_utf16_units():
    ix = index_text("// \U0001F600 é\nP = (a -> P).\n")
    assert position(ix, 4) == T.Position(0, 5)  # the emoji takes two units
    assert position(ix, 6) == T.Position(0, 7)
    assert offset(ix, T.Position(0, 7)) == 6 and offset(ix, T.Position(1, 2)) == 9
