"""Every row of the corpus' expected.tsv: LTSA 3's states, transitions and verdicts, reproduced.

The corpus lives beside the project (../shared/corpus) and is never copied in; without it these tests
skip. Rows whose state space is large (GolfClub's 1.5 million states) are collected only with
FSMLANG_CORPUS_FULL=1: tests/semantics/test_elaborate.py checks every row, those included, on every run.
"""

from __future__ import annotations

import csv
import functools
import os
from pathlib import Path

import pytest

from fsmlang.analysis.progress import ProgressSpec
from fsmlang.analysis.system import check_system
from fsmlang.diagnostics import FsmlangError

CORPUS = Path(__file__).resolve().parents[2] / ".." / "shared" / "corpus"
EXPECTED = CORPUS / "expected.tsv"
FULL = os.environ.get("FSMLANG_CORPUS_FULL") == "1"
LARGE = 200_000  # rows above this many states are the slow ones


def rows() -> list[tuple[str, str, str, str, str, str]]:
    if not EXPECTED.exists():
        return []
    with EXPECTED.open() as fh:
        lines = [r for r in csv.reader(fh, delimiter="\t") if r and not r[0].startswith("#")]
    return [tuple(r) for r in lines[1:] if FULL or r[4] == "LTSA_FAILED" or int(r[2]) <= LARGE]


@functools.cache
def loaded(file: str):
    from fsmlang.loading import load

    return load(CORPUS / file)


def progress_specs(program) -> list[ProgressSpec]:
    """The file's progress declarations as ProgressSpecs (indexed ones expanded)."""
    from fsmlang.semantics.program import index_scopes
    from fsmlang.semantics.scope import Scope, set_values

    out = []
    for d in program.progress:
        for scope in index_scopes(d.indices, Scope(program.globals)):
            cond = None if d.condition is None else frozenset(set_values(d.condition, scope))
            out.append(ProgressSpec(d.name, frozenset(set_values(d.actions, scope)), cond, d.span))
    return out


def row_id(row) -> str:
    return f"{row[0].removesuffix('.lts')}:{row[1]}"


@pytest.mark.skipif(not EXPECTED.exists(), reason="the shared corpus (../shared/corpus) is not present")
@pytest.mark.parametrize("row", rows(), ids=row_id)
def test_corpus_row_matches_ltsa(row):
    file, target, states, transitions, safety, progress = row
    if safety == "LTSA_FAILED":
        with pytest.raises(FsmlangError):
            loaded(file).program.system(target)
        return
    program = loaded(file).program
    result = check_system(program.system(target), progress=progress_specs(program))
    got = (result.states, result.transitions, result.safety, result.progress)
    assert got == (int(states), int(transitions), safety, progress)
