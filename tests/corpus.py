"""Where the public LTSA corpus lives (beside the repository, never copied into it)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = (ROOT / ".." / "shared").resolve()
CORPUS = SHARED / "corpus"
SPECS = ROOT / "specs"

needs_corpus = pytest.mark.skipif(
    not CORPUS.is_dir(), reason="../shared/corpus (the LTSA test files) is not beside the repository")


def corpus_files() -> list[Path]:
    """Every corpus spec file, sorted (empty when the corpus is absent)."""
    return sorted(CORPUS.glob("*.lts")) if CORPUS.is_dir() else []


def expected_rows() -> list[dict]:
    """expected.tsv as dicts: file, target, states, transitions, safety, progress."""
    path = CORPUS / "expected.tsv"
    if not path.exists():
        return []
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))
