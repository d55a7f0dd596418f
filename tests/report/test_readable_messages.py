"""A 1 MB identifier is not echoed whole: each output cuts a long word of a message to its start and
its length (fsmlang.diagnostics.readable, applied where a Diagnostic, Finding or editor Problem is
made), and the source excerpt to a window around the caret."""

from __future__ import annotations

import json

import pytest

from fsmlang.analysis.findings import Finding
from fsmlang.diagnostics import Span, error, readable, render

NAME = "A" * 1_000_000
CUT = "...(1,000,000 characters)"
CUT_ANY = "...(1,000,00"  # (the name, or the name and a letter more)
# one spec per kind of message that quotes a name: undefined, duplicate, unexpected token, a
# warning, an LTL atom, a hint
SPECS = {
    "undefined": "P = (a -> P).\n||S = (" + NAME + ").\n",
    "duplicate": "const " + NAME + " = 1\nconst " + NAME + " = 2\nP = (a -> P).\n",
    "unexpected": "P = (a -> P\n" + NAME + "\n",
    "warning": "P = (a -> " + NAME + ").\n",
    "ltl atom": "P = (a -> P).\nassert X = []" + NAME + "\n",
    "did you mean": "P = (a -> P).\n||" + NAME + "B = (P).\n||S = (" + NAME + "C).\n",
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("long")
    out = {}
    for kind, text in SPECS.items():
        out[kind] = folder / f"{kind.replace(' ', '_')}.lts"
        out[kind].write_text(text)
    return out


@pytest.mark.parametrize("kind", SPECS)
def test_check_output_stays_short(kind, files, cli):
    code, out, err = cli("check", files[kind])
    said = out + err
    assert code in (1, 2)
    assert len(said) < 3000, said[:3000]
    assert CUT_ANY in said
    assert all(len(line) < 260 for line in said.splitlines())  # the excerpt is a window too


@pytest.mark.parametrize("form", ["json", "sarif"])
def test_report_messages_stay_short(form, files, cli):
    code, out, _ = cli("check", "--format", form, files["undefined"])
    assert code == 2 and len(out) < 100_000
    report = json.loads(out)
    messages = [r["message"]["text"] for run in report["runs"] for r in run["results"]] \
        if form == "sarif" else [d["message"] for f in report["files"] for d in f["diagnostics"]]
    assert messages and all(len(m) < 400 and CUT in m for m in messages)


@pytest.mark.parametrize("kind", SPECS)
def test_the_editors_show_short_messages(kind):
    from fsmlang.lsp.analysis import analyse_static, explore
    from fsmlang.studio.analysis import diagnose

    problems = analyse_static(SPECS[kind], "long.lts").problems
    problems += explore(SPECS[kind], "long.lts", 1000)[0]
    shown = [p.message + (p.hint or "") for p in problems]
    shown += [d["message"] + d.get("hint", "") for d in diagnose(SPECS[kind])["diagnostics"]]
    assert shown and all(len(m) < 400 for m in shown)
    assert any(CUT_ANY in m for m in shown)


def test_a_long_word_keeps_its_start_length_and_quotes():
    assert readable("the process '" + NAME + "' is not defined") == \
        "the process '" + "A" * 60 + CUT + "' is not defined"
    state = "(" + ",".join(["P"] * 200) + ")"
    assert readable(f"state {state} has a tau") == f"state {state[:61]}...(399 characters)) has a tau"
    short = "x" * 200 + " and " + "y" * 10
    assert readable(short) == short  # up to MAX_WORD characters a word is whole


def test_every_made_message_is_cut_once_where_it_is_made():
    d = error("undefined", f"'{NAME}' is not defined", Span(1, 1, 1, 2), hint=f"did you mean '{NAME}B'?")
    assert len(d.message) < 120 and len(d.hint) < 120
    f = Finding("deadlock", "error", f"deadlock in state {NAME}")
    assert f.message == "deadlock in state " + "A" * 60 + CUT


def test_the_excerpt_is_a_window_around_the_caret():
    text = "x" * 500_000 + " oops " + "y" * 500_000
    d = error("syntax", "unexpected 'oops'", Span(1, 500_002, 1, 500_006))
    lines = render(d, text).splitlines()
    assert len(lines) == 3 and all(len(line) < 260 for line in lines)
    assert lines[2].index("^") - 4 == lines[1].index("oops") - 4  # the caret under the word


def test_a_hover_on_a_long_name_stays_short():
    from fsmlang.lsp.analysis import analyse_static, with_index
    from fsmlang.lsp.hover import hover

    text = "P = (a -> P).\nQ = (" + NAME.lower() + " -> Q).\n||" + NAME + " = (P || Q).\n"
    analysis = with_index(analyse_static(text, "long.lts"))  # (as the server, before a hover)
    for offset in (len(text) - 20, text.index(NAME.lower()) + 5):
        shown = hover(analysis, offset, {}).contents.value
        assert len(shown) < 2000 and CUT in shown
