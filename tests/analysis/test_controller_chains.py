"""A controller whose environment holds a controller whose environment holds ... : each is
synthesised before the one that uses it (Program.controllers_first), so a chain of any length
needs no stack per level; a controller within its own environment is refused at the reference."""

from __future__ import annotations

import pytest

from fsmlang.diagnostics import FsmlangError
from fsmlang.loading import load_text

GOAL = ("fluent F = <a, b>\nENV = (a -> b -> ENV).\nassert S = F\ncontrollerSpec G = {\n"
        "  liveness = {S}\n  controllable = {a}\n}\ncontroller ||K0 = (ENV)~{G}.\n")
CHAINS = {
    "direct": GOAL + "".join(f"controller ||K{i} = (K{i - 1})~{{G}}.\n" for i in range(1, 250)),
    "through composites": GOAL + "".join(f"||C{i} = (K{i - 1}).\ncontroller ||K{i} = (C{i})~{{G}}.\n"
                                         for i in range(1, 250)),
}


@pytest.mark.parametrize("name", CHAINS)
def test_the_last_controller_of_a_long_chain_is_synthesised(name, tmp_path, capsys):
    from fsmlang.cli import main

    path = tmp_path / "chain.lts"
    path.write_text(CHAINS[name])
    assert main(["check", "--target", "K249", str(path)]) == 0
    assert main(["synthesize", "--target", "K249", str(path)]) == 0
    assert "K249: realisable" in capsys.readouterr().out


def test_a_controller_in_its_own_environment_is_refused_at_the_reference():
    text = GOAL + "controller ||K1 = (K2)~{G}.\ncontroller ||K2 = (ENV || K1)~{G}.\n"
    with pytest.raises(FsmlangError) as e:
        load_text(text, "cycle.lts").program.compile("K1")
    d = e.value.diagnostics[0]
    assert d.message == "the controller K1 is part of its own environment"
    assert (d.span.line, d.span.column) == (10, 27)
