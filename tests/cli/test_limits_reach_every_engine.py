"""The one limits record (fsmlang.limits) reaches every search: a test per limit per engine.

`--max-states` through the CLI: each engine stops with the limit's positioned message, exit 2 (the
LTL search used its own bound of 2,000,000 before). The memory budget and the deadline through the
record itself, given to each engine's entry point: a budget of one byte or a deadline already past
stops each one at its first look, so what is tested is that the record arrives, not a speed.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from fsmlang.cli import main
from fsmlang.diagnostics import StateExplosionError
from fsmlang.limits import Limits, active, within
from fsmlang.loading import load

ROOT = Path(__file__).resolve().parents[2]
WIDE = "P = (a -> b -> P).\n||S = (forall[i:1..12] p[i]:P).\n"  # 4,096 states
LTL = ("P = (a -> b -> c -> P).\nQ = (x -> y -> z -> Q).\n||S = (P || Q).\n"
       "fluent A = <a, b>\nassert LIVE = []<>(A && x)\n")  # 9 states, more in the LTL product
LONE = "P = (a[i:0..40] -> P).\n"
# two counters sharing s[0], s[1]: the stubborn sets reduce nothing, 400 states
COUNTERS = ("A = A[0], A[i:0..19] = (a -> A[(i+1)%20] | s[i%2] -> A[i]).\n"
            "B = B[0], B[i:0..19] = (b -> B[(i+1)%20] | s[i%2] -> B[i]).\n||S = (A || B).\n")
MINIMAL = "P = (a -> b -> P).\nminimal ||S = (forall[i:1..12] p[i]:P).\n"


def _check(tmp_path, capsys, text: str, *args: str) -> tuple[int, str]:
    spec = tmp_path / "s.lts"
    spec.write_text(text, encoding="utf-8")
    code = main(["check", *args, str(spec)])
    out = capsys.readouterr()
    return code, out.out + out.err


@pytest.mark.parametrize("engine, text, args, message", [
    ("explicit", WIDE, ["--max-states", "100"], "s.lts:2:3: error: S: more than 100 states ("),
    ("por", COUNTERS, ["--max-states", "100", "--ignore", "progress"],
     "s.lts:3:3: error: S: more than 100 states ("),
    ("sequential", LONE, ["--max-states", "20"],
     "s.lts:1:6: error: P: more than 20 states and transitions while elaborating the process"),
    ("ltl", LTL, ["--max-states", "9"], "s.lts:3:3: error: LTL check of S: more than 9 product states"),
    ("symbolic", WIDE, ["--max-states", "100", "--engine", "symbolic"],
     "error: S: symbolic search: more than 100 states (after "),
    ("minimisation", MINIMAL, ["--max-states", "100"], "s.lts:2:11: error: S: more than 100 states ("),
])
def test_max_states_stops_every_engine_with_its_positioned_message(tmp_path, capsys, engine, text,
                                                                   args, message):
    code, out = _check(tmp_path, capsys, text, *args)
    assert code == 2, out
    assert message in out
    assert "hint: raise --max-states" in out


def test_max_states_stops_synthesis(tmp_path, capsys):
    # (FORAGER elaborates within 25 states and transitions; the game has 32 states)
    code = main(["check", "--max-states", "25", "-t", "FORAGE", str(ROOT / "specs/forage_synth.fsp")])
    out = capsys.readouterr()
    assert code == 2, out.out + out.err
    assert "forage_synth.fsp:46:14: error: FORAGE: more than 25 states (" in out.out + out.err


def test_max_states_lets_a_spec_within_it_through(tmp_path, capsys):
    code, out = _check(tmp_path, capsys, LTL, "--max-states", "200")
    assert code == 0 and "S (composite): 9 states" in out


# ---- the memory budget and the deadline, given to each engine ----------------------------------
def _product(text: str = WIDE, name: str = "S"):
    return load(text).program.system(name)


def _explicit(limits: Limits) -> None:
    from fsmlang.model.explore import explore

    explore(_product(), limits=limits)


def _por(limits: Limits) -> None:
    from fsmlang.analysis.search import search

    search(_product(COUNTERS), record_edges=False, reduction="por", limits=limits)


def _sequential(limits: Limits) -> None:
    from fsmlang.analysis.system import check_system

    check_system(load(LONE).program.system("P"), limits=limits)


def _ltl(limits: Limits) -> None:
    from fsmlang.analysis.ltl import check_ltl
    from fsmlang.semantics.temporal import Lowering, fluents

    prog = load(LTL).program
    check_ltl(prog.compile("S"), Lowering(prog).assertion("LIVE"), fluents(prog), "LIVE",
              limits=limits)


def _symbolic(limits: Limits) -> None:
    from fsmlang.analysis.symbolic import symbolic_check

    symbolic_check(_product().components, limits=limits)


def _synthesis(engine: str):
    def run(limits: Limits) -> None:
        from fsmlang.analysis.synthesis.lowering import solve

        solve(load(str(ROOT / "specs/forage_synth.fsp")).program, "FORAGE", engine, limits)
    return run


def _minimisation(limits: Limits) -> None:
    from fsmlang.model.minimise import weak

    lts = load(MINIMAL.replace("minimal ", "")).program.compile("S")
    with within(limits):
        weak(lts)


def _determinisation(limits: Limits) -> None:
    from fsmlang.model.minimise import determinise

    lts = load("P = (a -> (b -> P | b -> STOP)).\n||S = (forall[i:1..6] p[i]:P).\n").program.compile("S")
    with within(limits):
        determinise(lts)


ENGINES = {"explicit": _explicit, "por": _por, "sequential": _sequential, "ltl": _ltl,
           "symbolic": _symbolic, "synthesis": _synthesis("explicit"),
           "symbolic synthesis": _synthesis("symbolic"), "minimisation": _minimisation,
           "determinisation": _determinisation}


@pytest.mark.parametrize("engine", sorted(ENGINES))
def test_each_engine_runs_within_roomy_limits(engine):
    ENGINES[engine](Limits.starting_now(time_limit=600))


@pytest.mark.parametrize("engine", sorted(ENGINES))
def test_the_memory_budget_reaches_every_engine(engine):
    with pytest.raises(StateExplosionError) as e:
        ENGINES[engine](Limits(max_memory=1))
    message = e.value.diagnostics[0].message
    assert "needs more than the memory budget of 1 bytes" in message, message
    assert e.value.diagnostics[0].hint.startswith("raise --max-memory")


@pytest.mark.parametrize("engine", sorted(ENGINES))
def test_the_deadline_reaches_every_engine(engine):
    limits = Limits.starting_now(time_limit=0.001)
    time.sleep(0.01)
    with pytest.raises(StateExplosionError) as e:
        ENGINES[engine](limits)
    message = e.value.diagnostics[0].message
    assert "stopped at the time limit of 0.001 s (" in message, message
    assert e.value.diagnostics[0].hint.startswith("raise --time-limit")


def test_the_record_is_frozen_and_lifted_after_a_verb(tmp_path, capsys):
    import dataclasses

    with pytest.raises(dataclasses.FrozenInstanceError):
        Limits().max_states = 1  # type: ignore[misc]
    _check(tmp_path, capsys, WIDE, "--time-limit", "60", "--max-memory", "8G")
    assert active() == Limits()


def test_check_paths_keeps_its_keywords_and_takes_a_record(tmp_path):
    import fsmlang
    from fsmlang.check import check_paths

    spec = tmp_path / "s.lts"
    spec.write_text(WIDE, encoding="utf-8")
    (old,) = fsmlang.check_paths([spec], max_states=100)
    (new,) = check_paths([spec], limits=Limits(max_states=100))
    assert [d.message for d in old.diagnostics] == [d.message for d in new.diagnostics]
    assert "S: more than 100 states (" in old.diagnostics[0].message


def test_limits_are_part_of_the_cache_key():
    prog = load(LONE).program
    assert prog.compile("P").n_transitions == 41  # made within the default limits
    with pytest.raises(StateExplosionError):  # a smaller bound is not answered from the cache
        prog.compile("P", max_states=20)
