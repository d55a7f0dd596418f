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


def hom_for_lts():
    """HOM_FOR built by hand, numbered as LTSA numbers it, for tests that must not use the parser."""
    from fsmlang.model.lts import lts_from_labelled

    names = ["OFF", "WANDER", "ACQUIRE_BLUE", "DELIVER_BLUE", "ACQUIRE_RED", "DELIVER_RED"]
    labelled = [(0, "on", 1), (1, "red_visible", 4), (1, "blue_visible", 2), (1, "off", 0),
                (4, "red_in_gripper", 5), (4, "not_red_visible", 1), (5, "close_to_red_bin", 1),
                (2, "blue_in_gripper", 3), (2, "not_blue_visible", 1),
                (3, "close_to_blue_bin", 1)]
    return lts_from_labelled("HOM_FOR", names, labelled)
