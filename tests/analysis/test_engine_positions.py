"""Every engine places its findings alike: each step of a trace at the action's own prefix in the
spec (the same place the explicit graph gives for that trace), a property violation at the step
that breaks it, a deadlock at the last step into it. The BDD engine builds no explicit graph, yet
its places are the same."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsmlang.analysis.steps import steps_in_lts, steps_of_actions
from fsmlang.check import check_file
from fsmlang.loading import load
from fsmlang.model.compose import explore
from fsmlang.model.product import Product

SPECS = Path(__file__).resolve().parents[2] / "specs"
DEADLOCK = ("A = (a -> b -> A | a -> c -> STOP).\nB = (b -> B | c -> STOP).\n"
            "||AB = (A || B).\n")
PROGRESS = ("P = (go -> Q), Q = (spin -> Q | stop -> P).\nR = (stop -> R | other -> R).\n"
            "||PR = (P || R).\nprogress GO = {go}\n")
LTL = "A = (a -> b -> A).\nB = (b -> c -> B).\n||AB = (A || B).\nassert NO_C = [] !c\n"
LONE = "P = (on -> off -> P | on -> broken -> STOP).\n"
ENGINES = [("explicit", "por"), ("explicit", "none"), ("symbolic", "none"), ("auto", "por")]


def _cases(tmp_path):
    for name, text, target in (("d.fsp", DEADLOCK, "AB"), ("p.fsp", PROGRESS, "PR"),
                               ("l.fsp", LTL, "AB"), ("lone.fsp", LONE, "P")):
        (tmp_path / name).write_text(text)
        yield str(tmp_path / name), target
    yield str(SPECS / "team_forage.fsp"), "UNSAFE_TEAM"


def _reference_steps(path: str, target: str, trace, cycle):
    """The places of a trace's steps walked on the explicit graph of the whole target."""
    system = load(path).program.system(target)
    if isinstance(system, Product):
        return steps_of_actions(explore(system, record_edges=True), trace, cycle)
    return steps_in_lts(system, (*trace, *cycle))


def _where(steps):
    return [(s.action, s.span.line if s.span else None, s.span.column if s.span else None)
            for s in steps]


@pytest.mark.parametrize("engine, reduction", ENGINES)
def test_every_engines_steps_are_placed_at_their_actions(tmp_path, engine, reduction):
    seen = set()
    for path, target in _cases(tmp_path):
        (t,) = [t for t in check_file(path, target=target, engine=engine, reduction=reduction).targets
                if t.name == target]
        for f in t.findings:
            if not (f.trace or f.cycle) or f.severity != "error":
                continue
            seen.add(f.check)
            assert f.steps, f"{engine}: {target}'s {f.check} finding has no steps"
            assert _where(f.steps) == _where(_reference_steps(path, target, f.trace, f.cycle))
            if f.check in ("property", "deadlock"):  # placed at the step that causes it
                assert f.span == next(s.span for s in reversed(f.steps) if s.span is not None)
    assert seen == {"property", "deadlock", "progress", "ltl"}


def test_the_symbolic_engine_places_unsafe_teams_violation_at_enter_bin():
    path = str(SPECS / "team_forage.fsp")
    places = {}
    for engine in ("explicit", "symbolic"):
        (t,) = check_file(path, target="UNSAFE_TEAM", engine=engine).targets
        (f,) = [f for f in t.findings if f.check == "property"]
        places[engine] = (f.steps[-1].action, f.steps[-1].state, f.span.line in (19, 22),
                          len(f.steps))
    assert places["symbolic"] == places["explicit"] == ("r.2.enter_bin", "ERROR", True, 10)


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_findings_of_one_spec_sit_on_the_same_lines_in_every_engine(tmp_path, engine):
    (tmp_path / "d.fsp").write_text(DEADLOCK)
    (t,) = [t for t in check_file(str(tmp_path / "d.fsp"), target="AB", engine=engine).targets
            if t.name == "AB"]
    (f,) = [f for f in t.findings if f.check == "deadlock"]
    assert (f.span.line, f.span.column) == (1, 25)  # the `c` that leads both into STOP
