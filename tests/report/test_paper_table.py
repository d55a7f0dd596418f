"""`fsmlang table` against the seed paper's Table 1 (../shared/seed): the same states, alphabet,
transitions and state names for HOM_FOR, the soccer forward and the goalkeeper; LTSA's numbering by
default, the paper's own with `--order`, as the tutorial shows."""

from __future__ import annotations

import re

import pytest

from fsmlang import cli
from tests.corpus import ROOT, SHARED

PAPER = sorted((SHARED / "seed").glob("*.txt"))
COLUMNS = {"hom_for.fsp": 1, "soccer_forward.fsp": 2, "soccer_goalkeeper.fsp": 3}  # Table 1's columns


def _paper_column(k: int) -> dict[str, list[str]]:
    """Column `k` of the paper's Table 1: its rows as lists of entries."""
    assert PAPER, "the seed paper is in ../shared/seed"
    text = PAPER[0].read_text(encoding="utf-8")
    table = text[text.index("Table 1 Behavioral assemblages"):]
    rows = {}
    for line in table.splitlines()[1:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] in ("States #", "Alphabet", "Transitions", "States"):
            rows[cells[0]] = [e.strip() for e in re.split(r"<br>|, ", cells[k]) if e.strip()]
        if cells[0] == "States":
            break
    return rows


def _table(capsys, spec: str, *options: str) -> dict[str, list[str]]:
    assert cli.main(["table", str(ROOT / "specs" / spec), *options]) == 0
    out, blocks, head = capsys.readouterr().out.splitlines(), {}, None
    for line in out[1:]:
        if line.startswith("States # "):
            blocks["States #"] = [line.removeprefix("States # ")]
        elif not line.startswith("  "):
            head = line
            blocks[head] = []
        else:
            blocks[head].append(line.strip())
    return blocks


@pytest.mark.parametrize("spec", sorted(COLUMNS))
def test_the_table_is_the_papers_up_to_numbering(spec, capsys):
    paper, ours = _paper_column(COLUMNS[spec]), _table(capsys, spec)
    assert ours["States #"] == paper["States #"]
    assert sorted(ours["Alphabet"]) == sorted(paper["Alphabet"])
    assert len(ours["Transitions"]) == len(paper["Transitions"])
    names = lambda rows: sorted(r.split(" = ")[1] for r in rows)  # noqa: E731
    assert names(ours["States"]) == names(paper["States"])
    assert ours["States"][0] == paper["States"][0] == "0 = OFF"


@pytest.mark.parametrize("spec", sorted(COLUMNS))
def test_order_gives_the_papers_numbering_exactly(spec, capsys):
    paper = _paper_column(COLUMNS[spec])
    order = ",".join(r.split(" = ")[1] for r in paper["States"])
    ours = _table(capsys, spec, "--order", order)
    assert ours["Transitions"] == paper["Transitions"]
    assert ours["States"] == paper["States"]
    if spec == "hom_for.fsp":  # the tutorial says how the two differ, with this very command
        tutorial = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")
        assert f"$ fsmlang table hom_for.fsp --order {order}\n" in tutorial


def test_ltsas_numbering_stays_the_default(capsys):
    ours = _table(capsys, "hom_for.fsp")
    assert ours["States"][:2] == ["0 = OFF", "1 = WANDER"]


@pytest.mark.parametrize("order, message", [
    ("WANDER", "--order: state 0 is the start state, OFF: begin with it"),
    ("OFF,WANDR", "--order: HOM_FOR has no state 'WANDR'; did you mean 'WANDER'?"),
    ("OFF,WANDER,WANDER", "--order: WANDER is given twice"),
])
def test_a_bad_order_is_a_usage_error(order, message, capsys):
    assert cli.main(["table", str(ROOT / "specs" / "hom_for.fsp"), "--order", order]) == 2
    assert capsys.readouterr().err.strip() == f"fsmlang table: error: {message}"
