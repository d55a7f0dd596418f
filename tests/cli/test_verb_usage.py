"""A wrong command line is said by the verb it names, and output options are spelt alike in every verb."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fsmlang import cli

SPECS = Path(__file__).resolve().parents[2] / "specs"


def _verbs() -> list[str]:
    """The verbs this installation has."""
    return sorted(cli.build_parser().verb_parsers)


@pytest.mark.parametrize("verb", _verbs())
def test_an_unknown_option_gets_the_verbs_usage_and_name(verb, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([verb, str(SPECS / "hom_for.fsp"), "--bogus-option"])
    err = capsys.readouterr().err
    assert e.value.code == cli.EXIT_INPUT
    assert f"usage: fsmlang {verb} " in err
    assert f"fsmlang {verb}: error: " in err
    assert "fsmlang: error" not in err


def test_check_names_the_unrecognised_option(capsys):
    with pytest.raises(SystemExit):
        cli.main(["check", str(SPECS / "hom_for.fsp"), "--bogus"])
    assert capsys.readouterr().err.splitlines()[-1] == \
        "fsmlang check: error: unrecognized arguments: --bogus"


def test_an_unknown_option_before_the_verb_is_the_top_levels(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--bogus", "check", str(SPECS / "hom_for.fsp")])
    assert capsys.readouterr().err.splitlines()[-1] == "fsmlang: error: unrecognized arguments: --bogus"


@pytest.mark.parametrize("verb", _verbs())
def test_format_and_output_have_the_same_short_options_in_every_verb(verb):
    p = cli.build_parser(verb).verb_parsers[verb]
    flags = {s for a in p._actions for s in a.option_strings}
    for long, short in (("--format", "-f"), ("--output", "-o"), ("--target", "-t")):
        if long in flags:
            assert short in flags, f"{verb} takes {long} but not {short}"


def test_equiv_takes_f_json(capsys):
    code = cli.main(["equiv", str(SPECS / "hom_for.fsp"), "HOM_FOR", "HOM_FOR", "-f", "json"])
    assert code == 0
    assert json.loads(capsys.readouterr().out)["equivalent"] is True
