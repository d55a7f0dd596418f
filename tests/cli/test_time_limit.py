"""`--time-limit SECONDS` ends state-space work with a positioned exit 2 instead of a kill by CI.

The limit is a wall-clock deadline looked at where the memory budget is (each explored chunk, every
4,096 elaborated items) and between the BDD engine's steps; it is lifted when the verb returns.
"""

from __future__ import annotations

import time

import pytest

from fsmlang.cli import main
from fsmlang.diagnostics import StateExplosionError
from fsmlang.limits import Limits
from fsmlang.model import budget

HUGE = "P = (a -> b -> P).\n||S = forall[i:1..30] p[i]:P.\n"  # 2^30 states, none shared


def _run(tmp_path, monkeypatch, capsys, *args: str) -> tuple[int, str]:
    (tmp_path / "s.fsp").write_text(HUGE, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code = main([*args, "s.fsp"])
    out = capsys.readouterr()
    return code, out.err + out.out


@pytest.mark.parametrize("verb, extra", [("check", []), ("check", ["--engine", "symbolic"]),
                                         ("table", []), ("lts", [])])
def test_the_time_limit_stops_the_search_with_a_positioned_message(tmp_path, monkeypatch, capsys,
                                                                   verb, extra):
    code, text = _run(tmp_path, monkeypatch, capsys, verb, *extra, "--time-limit", "0.001")
    assert code == 2, text
    assert "stopped at the time limit of 0.001 s (" in text
    assert "hint: raise --time-limit" in text
    assert "Traceback" not in text
    assert budget.time_limit() is None  # lifted when the verb returned


def test_explicit_search_names_the_target(tmp_path, monkeypatch, capsys):
    _code, text = _run(tmp_path, monkeypatch, capsys, "check", "--time-limit", "0.001")
    assert "s.fsp:2:3: error: S: stopped at the time limit of 0.001 s (" in text


@pytest.mark.parametrize("bad", ["0", "-1", "soon", "inf", "nan"])
def test_a_time_limit_is_a_positive_number_of_seconds(tmp_path, monkeypatch, capsys, bad):
    with pytest.raises(SystemExit) as e:
        _run(tmp_path, monkeypatch, capsys, "check", "--time-limit", bad)
    assert e.value.code == 2
    assert f"argument --time-limit: expected a positive number of seconds, got '{bad}'" in \
        capsys.readouterr().err


def test_check_time_raises_only_past_the_deadline():
    Limits.starting_now(time_limit=60).check_time("S", None, "now")  # well before: nothing
    late = Limits.starting_now(time_limit=0.001)
    time.sleep(0.01)
    with pytest.raises(StateExplosionError) as e:
        late.check_time("S", None, "3 states")
    assert e.value.diagnostics[0].message == "S: stopped at the time limit of 0.001 s (3 states)"
    Limits().check_time("S", None, "no limit")
