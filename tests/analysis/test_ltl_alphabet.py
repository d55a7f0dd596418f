"""An `assert` naming an action outside the target's alphabet is warned about, at the action in the
formula; the verdicts stay LTSA's (`<> b` holds on P = (a -> P), `[] !b` is violated by `b`)."""

from __future__ import annotations

import pytest

from fsmlang.check import check_paths

SPEC = ("P = (a -> P).\n"
        "assert B = <> b\n"
        "assert E = [] !b\n"
        "assert F = []<> a\n"
        "assert G = [](a -> <> {a, c})\n"
        "assert H = (F && E)\n")


def _check(tmp_path, text: str = SPEC, **options):
    spec = tmp_path / "p.fsp"
    spec.write_text(text)
    (result,) = check_paths([str(spec)], **options)
    return result


def test_each_foreign_action_is_warned_at_its_place_once(tmp_path):
    result = _check(tmp_path)
    warned = [(d.span.line, d.span.column, d.span.end_column, d.message) for d in result.diagnostics
              if d.code == "ltl_alphabet"]
    tail = ("(not in its alphabet): LTSA lets such an action happen freely, so the verdict may be "
            "vacuous or rest on a step P cannot take")
    assert warned == [(2, 15, 16, f"assert B names b, which P never does {tail}"),
                      (3, 16, 17, f"assert E names b, which P never does {tail}"),
                      (5, 24, 28, f"assert G names c, which P never does {tail}")]
    assert all(d.severity == "warning" for d in result.diagnostics)


def test_the_verdicts_stay_ltsas(tmp_path):
    (target,) = _check(tmp_path).targets
    verdicts = {v.name: v.verdict for v in target.properties}
    assert verdicts == {"B": "holds", "E": "violated", "F": "holds", "G": "holds", "H": "violated"}
    (e,) = [f for f in target.findings if f.details.get("assertion") == "E"]
    assert e.trace == ("b",)


def test_a_composite_is_judged_by_its_alphabet_before_hiding(tmp_path):
    text = "A = (a -> A).\nB = (b -> B).\n||C = (A || B)\\{b}.\nassert X = []<> b\nassert Y = <> z\n"
    result = _check(tmp_path, text, target="C")
    assert [(d.span.line, d.message.split(",")[0]) for d in result.diagnostics
            if d.code == "ltl_alphabet"] == [(5, "assert Y names z")]


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_every_engine_warns_and_the_rule_can_be_ignored(tmp_path, engine):
    text = "A = (a -> A).\nB = (b -> B).\n||C = (A || B).\nassert Y = <> z\n"
    assert [d.code for d in _check(tmp_path, text, engine=engine).diagnostics
            if d.severity == "warning"] == ["ltl_alphabet"]
    assert not [d for d in _check(tmp_path, text, engine=engine, ignore=["ltl_alphabet"]).diagnostics
                if d.code == "ltl_alphabet"]


def test_a_fluent_changed_by_actions_the_target_lacks_is_warned_at_its_name(tmp_path):
    text = ("fluent CARRYING = <{pick}, {drop}>\nfluent ON = <{a}, {b}>\nfluent MINE = <{a}, {a2}>\n"
            "P = (a -> a2 -> P).\nassert NEVER = [](!CARRYING)\nassert O = []<> ON\n"
            "assert M = []<> MINE\n")
    warned = [(d.span.line, d.span.column, d.message.split(" (not in")[0])
              for d in _check(tmp_path, text).diagnostics if d.code == "ltl_alphabet"]
    assert warned == [
        (5, 20, "assert NEVER names the fluent CARRYING, changed by drop, pick, none of which P ever does"),
        (6, 17, "assert O names the fluent ON, changed by b, which P never does")]
