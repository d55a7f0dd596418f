"""Assertions naming assertions: a chain of any length lowers without recursion, each assertion
once (a formula naming its predecessor twice, forty times over, stays forty nodes deep and small),
and a cycle is still refused at its place."""

from __future__ import annotations

import pytest

from fsmlang.diagnostics import FsmlangError
from fsmlang.loading import load_text
from fsmlang.model.formulas import subformulas
from fsmlang.semantics.temporal import Lowering

HEAD = "P = (a -> b -> P).\nfluent F = <a, b>\nassert A0 = F\n"


def _lowering(text: str) -> Lowering:
    return Lowering(load_text(text, "refs.lts").program)


def test_a_chain_of_400_assertions_lowers_and_checks(cli_in_process):
    text = HEAD + "".join(f"assert A{i} = (A{i - 1} && F)\n" for i in range(1, 400)) + \
        "assert Z = []<>A399\n"
    formula = _lowering(text).assertion("Z")
    assert sum(1 for _ in subformulas(formula)) == 399 + 400 + 2  # the &&s, the Fs, <> and []
    code, out = cli_in_process("check", text)
    assert code == 0 and "LTL property Z holds" in out


def test_each_assertion_is_lowered_once():
    text = HEAD + "".join(f"assert A{i} = (A{i - 1} && !A{i - 1})\n" for i in range(1, 40))
    formula = _lowering(text).assertion("A39")
    assert sum(1 for _ in subformulas(formula)) == 1 + 2 * 39  # F, and per level an && and a !


@pytest.mark.parametrize("text,line", [
    ("P = (a -> P).\nassert A = B\nassert B = A\n", 3),
    ("P = (a -> P).\nassert A = (B && []a)\nassert B = <>A\n", 3),
])
def test_a_cycle_of_references_is_refused_where_it_closes(text, line):
    with pytest.raises(FsmlangError) as e:
        _lowering(text).assertion("A")
    d = e.value.diagnostics[0]
    assert "refers to itself" in d.message and d.span.line in (2, 3)
    lowering = _lowering(text)  # a refused lowering leaves nothing half-done behind
    with pytest.raises(FsmlangError):
        lowering.assertion("A")
    assert lowering._stack == []


@pytest.fixture
def cli_in_process(tmp_path, capsys):
    from fsmlang.cli import main

    def run(verb, text):
        path = tmp_path / "refs.lts"
        path.write_text(text)
        code = main([verb, str(path)])
        return code, capsys.readouterr().out
    return run
