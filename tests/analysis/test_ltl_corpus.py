"""LTL verdicts against LTSA's (shared/corpus/ltl_expected.tsv).

The asserts and fluents are written here as `fsmlang.analysis.ltl` formulas, transcribed from the
corpus files (the front end does not lower `assert` yet); the systems come from the compiler, or for
the bridge from the model operators, so this also checks them. Every verdict must match; the
counterexample length must match for safety violations (a shortest trace, as LTSA's); for liveness
violations LTSA's length depends on its depth-first order and is not compared.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fsmlang.analysis.ltl import Always, And, Atom, Eventually, Fluent, Implies, Not, Or, check_ltl
from fsmlang.model import ops
from fsmlang.model.compose import parallel
from fsmlang.model.lts import ERROR, lts_from_labelled

CORPUS = Path(__file__).resolve().parents[2] / ".." / "shared" / "corpus"
pytestmark = pytest.mark.skipif(not (CORPUS / "ltl_expected.tsv").exists(),
                                reason="shared/corpus (LTSA's verdicts) is not beside the repository")


def expected_rows(prefix: str):
    rows = []
    for line in (CORPUS / "ltl_expected.tsv").read_text().splitlines():
        if line.startswith(prefix):
            _, target, name, verdict, length = line.split("\t")
            rows.append((target, name, verdict, length))
    return rows


def conj(fs):
    return fs[0] if len(fs) == 1 else And(fs[0], conj(fs[1:]))


def disj(fs):
    return fs[0] if len(fs) == 1 else Or(fs[0], disj(fs[1:]))


def check_rows(prefix, systems, asserts, fluents):
    rows = expected_rows(prefix)
    assert rows, f"no rows for {prefix}"
    for target, name, verdict, length in rows:
        found = check_ltl(systems(target), asserts[name], fluents, name)
        assert ("VIOLATION" if found else "OK") == verdict, (target, name)
        if found is not None and found.details["kind"] == "safety":
            assert str(len(found.trace) + len(found.cycle)) == length, (target, name, found.trace)


# ---- SingleLaneBridge_fluent.lts, built with the model operators --------------------------------
def bridge_systems():
    def seq(name, n, moves):
        return lts_from_labelled(name, [str(i) for i in range(n)], moves)

    car = seq("CAR", 2, [(0, "enter", 1), (1, "exit", 0)])
    nopass1 = seq("NOPASS1", 2, [(0, "1.enter", 1), (1, "2.enter", 0)])
    nopass2 = seq("NOPASS2", 2, [(0, "1.exit", 1), (1, "2.exit", 0)])
    convoy = parallel([ops.prefix(car, "1"), ops.prefix(car, "2"), nopass1, nopass2], "CONVOY")
    cars = parallel([ops.prefix(convoy, "red"), ops.prefix(convoy, "blue")], "CARS")
    index = {(r, b): 3 * r + b for r in range(3) for b in range(3)}
    moves = []
    for (r, b), s in index.items():
        for i in (1, 2):
            if b == 0:
                moves.append((s, f"red.{i}.enter", index.get((r + 1, b), ERROR)))
            moves.append((s, f"red.{i}.exit", index.get((r - 1, b), ERROR)))
            if r == 0:
                moves.append((s, f"blue.{i}.enter", index.get((r, b + 1), ERROR)))
            moves.append((s, f"blue.{i}.exit", index.get((r, b - 1), ERROR)))
    bridge = parallel([cars, seq("BRIDGE", 9, moves)], "SingleLaneBridge")
    congested = ops.priority(bridge, [f"{c}.{i}.exit" for c in ("red", "blue") for i in (1, 2)],
                             high=False)
    return {"CONVOY": convoy, "CARS": cars, "SingleLaneBridge": bridge, "CongestedBridge": congested}


def test_single_lane_bridge():
    systems = bridge_systems()
    assert [(systems[n].n_states, systems[n].n_transitions) for n in
            ("CONVOY", "CARS", "SingleLaneBridge", "CongestedBridge")] == \
        [(6, 8), (36, 96), (20, 32), (9, 10)]
    fluents = {f"{f}.{i}": Fluent(f"{f}.{i}", frozenset({f"{c}.{i}.enter"}), frozenset({f"{c}.{i}.exit"}))
               for f, c in (("RED", "red"), ("BLUE", "blue")) for i in (1, 2)}
    oneway = Always(Not(And(disj([Atom("RED.1"), Atom("RED.2")]),
                            disj([Atom("BLUE.1"), Atom("BLUE.2")]))))
    redcross = Always(Eventually(disj([Atom("red.1.enter"), Atom("red.2.enter")])))
    bluecross = Always(Eventually(disj([Atom("blue.1.enter"), Atom("blue.2.enter")])))
    asserts = {
        "ONEWAY": oneway, "ONEWAY_": oneway,
        "FIRSTRED": Eventually(Atom("red.1.enter")),
        "REDCROSS": redcross, "BLUECROSS": bluecross, "CROSS": And(redcross, bluecross),
        "STRONGRED": conj([Always(Eventually(Atom(f"red.{i}.enter"))) for i in (1, 2)]),
        "REDEXIT": Always(Implies(Atom("red.1.enter"), Eventually(Atom("red.1.exit")))),
    }
    check_rows("book__chapter14_lts__SingleLaneBridge_fluent.lts", systems.__getitem__, asserts, fluents)


# ---- files the compiler reads ------------------------------------------------------------------
def compiled(file):
    fsmlang = pytest.importorskip("fsmlang")
    cache = {}

    def system(target):
        if target not in cache:
            cache[target] = fsmlang.compile_lts(CORPUS / file, target)
        return cache[target]
    return system


def test_database_ring():
    nodes, values = (1, 2, 3), ("red", "green", "blue")
    fluents = {}
    for i in nodes:
        fluents[f"PASSIVE.{i}"] = Fluent(f"PASSIVE.{i}", frozenset({f"node.{i}.passive"}),
                                         frozenset(f"node.{i}.change.{v}" for v in values))
        for c in values:
            fluents[f"VALUE.{i}.{c}"] = Fluent(
                f"VALUE.{i}.{c}", frozenset({f"node.{i}.change.{c}"}),
                frozenset(f"node.{i}.change.{v}" for v in values if v != c))
    quiescent = conj([Atom(f"PASSIVE.{i}") for i in nodes])
    consistent = disj([conj([Atom(f"VALUE.{i}.{c}") for i in nodes]) for c in values])
    live = Always(Eventually(quiescent))
    asserts = {"QUIESCENT": quiescent, "CONSISTENT": consistent, "LIVE": live,
               "SAFE": Always(Implies(quiescent, consistent)), "WITNESS_LIVE": Not(live),
               "WITNESS_SAFE": Eventually(And(quiescent, Not(consistent)))}
    file = "book__chapter14_lts__DatabaseRing.lts"
    check_rows(file, compiled(file), asserts, fluents)


def test_pca_pump():
    fluents = {"InAdmin": Fluent("InAdmin", frozenset({"fEnterAdmin"}), frozenset({"fLeaveAdmin"}))}
    for name, x in (("PrescribedDose", "dose"), ("PrescribedDelay", "delay"), ("PrescribedLimit", "limit")):
        fluents[name] = Fluent(name, frozenset({f"set_{x}.2"}), frozenset({f"set_{x}.0"}))
    prop = Always(Implies(Atom("InAdmin"), conj([Atom("PrescribedDose"), Atom("PrescribedDelay"),
                                                Atom("PrescribedLimit")])))
    file = "cmu-soda__specs__pcapump.lts"
    check_rows(file, compiled(file), {"P": prop}, fluents)
