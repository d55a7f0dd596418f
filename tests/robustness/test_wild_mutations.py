"""Inputs as they come from elsewhere: valid specs with odd characters, NUL bytes, CRLF or CR line
ends, numbers past 32 bits or 50,000-character names in them, and constructs repeated up to 10,000
times (every bracket kind nested, unary operators and prefixes chained, 10,000-alternative choices).
Each ends in an answer or a positioned error, within the harness's CPU alarm, never an internal
error; through the CLI, the exit code is 0, 1 or 2."""

import random
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from . import harness as H

# self-written specs that use most of the language (the corpus mutants of test_fuzz cover the rest)
BASES = [
    "const N = 3\nrange R = 0..N\nP = P[0],\nP[i:R] = (when (i < N) up[i] -> P[i + 1]\n"
    "    | when (i > 0) down -> P[i - 1]).\n||S = (a:P || b:P) / {go/a.up[0]} \\ {b.down}.\n",
    "set A = {x, y}\nQ = ([v:A] -> out[v] -> Q | stop -> END).\nR = Q; R.\nproperty OK = (out[A] -> OK).\n"
    "progress GO = {out[x]}\n||T = (forall[i:1..2] c[i]:Q || OK) >> {stop}.\n",
    "fluent ON = <on, off> initially 0\nL = (on -> off -> L).\nassert NEVER = [](ON -> <>!ON)\n"
    "assert BOTH = (ON && []<>ON)\nminimal ||M = (L || L/{on/off, off/on}).\n",
]


@settings(max_examples=120, deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(base=st.sampled_from(BASES), seed=st.integers(0, 2 ** 32 - 1))
def test_targeted_mutants_are_answered_or_positioned(base, seed):
    text = H.targeted(base, random.Random(seed))
    with H.temp_folder() as d:
        outcome, detail = H.run_one(text, Path(d))
    assert outcome in ("ok", "input"), f"{outcome}: {detail}\n{text[:300]!r}"


@pytest.fixture
def lower_caps(monkeypatch):
    """The label and remapping caps a hundredth as high: the same errors, sooner."""
    from fsmlang.model import ops
    from fsmlang.semantics import scope

    monkeypatch.setattr(scope, "MAX_SET_ACTIONS", 10_000)
    monkeypatch.setattr(scope, "MAX_SET_CHARACTERS", 500_000)
    monkeypatch.setattr(ops, "MAX_REMAPPED", 10_000)


@pytest.mark.parametrize("kind", sorted(H.STRUCTURES))
def test_each_structure_at_ten_thousand(kind, lower_caps):
    text = H.STRUCTURES[kind](10_000)
    with H.temp_folder() as d:
        outcome, detail = H.run_one(text, Path(d))
    assert outcome in ("ok", "input"), f"{kind}: {outcome}: {detail}"


@pytest.mark.parametrize("kind, code, message", [
    ("parens", 2, "brackets nested more than 200 levels deep"),
    ("set braces", 2, "brackets nested more than 200 levels deep"),
    ("label sets", 2, "the actions of this label are more than 50,000,000 characters long in all"),
    ("unary minus", 0, None),
    ("choice", 0, None),
    ("nested forall", 0, None),
])
def test_the_cli_answers_structures_with_an_exit_code_and_a_position(cli, tmp_path, kind, code,
                                                                      message):
    f = tmp_path / "s.fsp"
    f.write_text(H.STRUCTURES[kind](10_000))
    got, out, err = cli("check", f)
    assert got == code, out + err
    if message is not None:
        assert re.search(re.escape(str(f)) + r":[1-9]\d*:[1-9]\d*: error: " + re.escape(message),
                         out), out[:500]
    assert "Traceback" not in out + err


def test_a_nul_byte_is_named_where_it_is(cli, tmp_path):
    f = tmp_path / "nul.fsp"
    f.write_bytes(b"P = (a -> P).\nQ = (b \x00-> Q).\n")
    code, out, _ = cli("check", f)
    assert code == 2
    assert f"{f}:2:8: error: " in out, out
