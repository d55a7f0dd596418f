"""Where the public LTSA corpus lives (beside the repository, never copied into it)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = (ROOT / ".." / "shared").resolve()
CORPUS = SHARED / "corpus"
SPECS = ROOT / "specs"

# The seed paper's HOM_FOR exactly as printed (section 3.1); specs/hom_for.fsp is this text under a
# comment header. Tests that pin positions use this text, so line 1 is the process head.
PAPER_HOM_FOR = """HOM_FOR       = OFF,
OFF           = (on->WANDER),
WANDER        = (red_visible->ACQUIRE_RED
                |blue_visible->ACQUIRE_BLUE
                |off->OFF),
ACQUIRE_RED   = (red_in_gripper->DELIVER_RED
                |not_red_visible->WANDER),
DELIVER_RED   = (close_to_red_bin->WANDER),
ACQUIRE_BLUE  = (blue_in_gripper->DELIVER_BLUE
                |not_blue_visible->WANDER),
DELIVER_BLUE  = (close_to_blue_bin->WANDER).
"""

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
