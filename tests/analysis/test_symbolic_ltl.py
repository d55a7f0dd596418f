"""LTL on BDDs (`--engine symbolic`): the explicit engine's verdicts, and counterexamples it accepts.

Every counterexample is replayed on the explicit engine's own product (system x fluents x the negated
formula's automaton): a safety trace must lead to a doomed automaton state; a liveness trace must
lead into a terminal strongly connected set holding an accepting state, and its cycle back to the
state it entered (or end there, at a dead state, with no cycle).
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.analysis.ltl import _Product, check_ltl
from fsmlang.analysis.symbolic import symbolic_check
from fsmlang.check import check_file
from fsmlang.limits import Limits
from fsmlang.model import formulas as F
from fsmlang.model.buchi import buchi_automaton
from fsmlang.model.compose import parallel
from fsmlang.model.lts import make_lts
from tests.corpus import CORPUS, needs_corpus
from tests.models import diners_components


def accepted_by_explicit_product(system, formula, fluents, finding) -> bool:
    """Whether `finding`'s trace (and cycle) is a violation in the explicit engine's product."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    ba = buchi_automaton(F.Not(formula))
    prod = _Product(system, ba, fluents, Limits(max_states=10**6))
    index = {name: i for i, name in enumerate(prod.names)}
    succ = defaultdict(list)
    for s, d, a in zip(prod.src.tolist(), prod.dst.tolist(), prod.edge_act):
        succ[(s, a)].append(d)

    def run(starts, labels):
        now = set(starts)
        for label in labels:
            if label not in index:
                return set()
            now = {d for s in now for d in succ[(s, index[label])]}
        return now

    if finding.details["kind"] == "safety" and finding.state == "ERROR":  # ends with a step into ERROR
        table, act = system.out_table(), index[finding.trace[-1]]

        def doomed_by(s):  # the step into ERROR from product state s dooms the automaton
            m, f, q = prod.states[s]
            f2 = (f | prod.set_mask[act]) & ~prod.clear_mask[act]
            return (act, -1) in table[m] and any(
                r in ba.doomed for r in prod._ba_moves(q, f2 | prod.act_bits[act], {}))
        return not finding.cycle and any(doomed_by(s) for s in run({0}, finding.trace[:-1]))
    after = run({0}, finding.trace)
    if finding.details["kind"] == "safety":
        return not finding.cycle and any(prod.states[s][2] in ba.doomed for s in after)
    n = len(prod.states)
    graph = coo_matrix((np.ones(len(prod.src), dtype=np.int8), (prod.src, prod.dst)), shape=(n, n))
    _, comp = connected_components(graph.tocsr(), directed=True, connection="strong")
    leaves = np.ones(comp.max() + 1, dtype=bool)
    crossing = comp[prod.src] != comp[prod.dst]
    leaves[comp[prod.src[crossing]]] = False
    accepting = np.zeros_like(leaves)
    for s, (_, _, q) in enumerate(prod.states):
        if q in ba.accepting:
            accepting[comp[s]] = True
    entered = [s for s in after if leaves[comp[s]] and accepting[comp[s]]]
    if not finding.cycle:
        return any(not any(int(x) == s for x in prod.src) for s in entered)
    return any(s in run({s}, finding.cycle) for s in entered)


# ---- the corpus, through `fsmlang check --engine symbolic` ------------------------------------------

def _ltl_rows():
    path = CORPUS / "ltl_expected.tsv"
    if not path.exists():
        return []
    rows = defaultdict(dict)
    for line in path.read_text().splitlines():
        if line and not line.startswith(("#", "file\t")):
            file, target, name, verdict, _ = line.split("\t")
            rows[(file, target)][name] = verdict
    return [pytest.param(f, t, v, id=f"{f}:{t}") for (f, t), v in sorted(rows.items())]


def _assert_verdicts(result, name):
    (target,) = [t for t in result.targets if t.name == name]
    return {v.name: v.verdict for v in target.properties if v.kind == "assert"}


@needs_corpus
@pytest.mark.parametrize("file,target,ltsa", _ltl_rows())
def test_corpus_asserts_symbolic_as_explicit_and_ltsa(file, target, ltsa):
    path = str(CORPUS / file)
    explicit = check_file(path, target=target)
    symbolic = check_file(path, target=target, engine="symbolic")
    assert not [d for d in symbolic.diagnostics if d.severity == "error"]
    want = {name: "violated" if v == "VIOLATION" else "holds" for name, v in ltsa.items()}
    assert _assert_verdicts(symbolic, target) == _assert_verdicts(explicit, target)
    assert {k: v for k, v in _assert_verdicts(symbolic, target).items() if k in want} == want
    notes = [d.message for d in symbolic.diagnostics if d.code == "symbolic"]
    by_bdds = any("checked with BDDs" in m for m in notes)
    # priority (CongestedBridge's >>) is the one case the explicit engine answers, and says so
    assert by_bdds == ("CongestedBridge" not in target)
    assert by_bdds or any("checked with the explicit engine" in m for m in notes)
    if not by_bdds:
        return
    from dataclasses import replace

    from fsmlang.loading import load
    from fsmlang.model.compose import explore, materialise
    from fsmlang.semantics.temporal import Lowering, fluents

    prog = load(path).program
    system = prog.system(target)
    lts = materialise(explore(replace(system, hidden=None, expose=False), record_edges=True))
    lower = Lowering(prog)
    ours = {f.details["assertion"]: f for t in symbolic.targets for f in t.findings if f.check == "ltl"}
    theirs = {f.details["assertion"]: f for t in explicit.targets for f in t.findings
              if f.check == "ltl"}
    for name, finding in ours.items():
        assert finding.message == f"Violation of LTL property: {name}"
        assert finding.span == theirs[name].span and finding.span.line > 0
        assert finding.details == theirs[name].details
        assert accepted_by_explicit_product(lts, lower.assertion(name), fluents(prog), finding), name
        assert len(finding.trace) == len(theirs[name].trace)  # both shortest


# ---- generated models and formulas ------------------------------------------------------------------

POOL = ("a", "b", "c")
FLUENTS = {"FA": F.Fluent("FA", frozenset({"a"}), frozenset({"b"})),
           "FC": F.Fluent("FC", frozenset({"c"}), frozenset({"a"}), initially=True)}


@st.composite
def component(draw, index: int):
    n = draw(st.integers(1, 4))
    alphabet = draw(st.lists(st.sampled_from(POOL), min_size=1, max_size=3, unique=True))
    acts = ["tau", *alphabet]
    trans = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, len(acts) - 1),
                                    st.integers(-1 if draw(st.booleans()) else 0, n - 1)),
                          max_size=3 * n, unique=True))
    if draw(st.booleans()):
        trans = [t for t in trans if t[1] != 0]
    return make_lts(f"P{index}", [f"s{k}" for k in range(n)], acts, trans)


def formulas():
    atoms = st.sampled_from([F.Atom(x) for x in (*POOL, "d", *FLUENTS)])
    unary = (F.Not, F.Next, F.Always, F.Eventually)
    binary = (F.And, F.Or, F.Implies, F.Until, F.WeakUntil)
    return st.recursive(atoms, lambda sub: st.one_of(
        st.builds(lambda op, x: op(x), st.sampled_from(unary), sub),
        st.builds(lambda op, x, y: op(x, y), st.sampled_from(binary), sub, sub)), max_leaves=5)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 3).flatmap(lambda k: st.tuples(*(component(i) for i in range(k)))),
       st.lists(formulas(), min_size=1, max_size=3))
def test_random_formulas_symbolic_as_explicit(components, fs):
    system = parallel(list(components), "SYS")
    asserts = [(f"A{k}", f) for k, f in enumerate(fs)]
    got = symbolic_check(list(components), ltl=asserts, fluents=FLUENTS)
    ours = {f.details["assertion"]: f for f in got.ltl_findings}
    for name, formula in asserts:
        theirs = check_ltl(system, formula, FLUENTS, name)
        mine = ours.get(name)
        assert (mine is None) == (theirs is None), (name, formula)
        if mine is None:
            continue
        assert mine.details == theirs.details and mine.message == theirs.message
        assert accepted_by_explicit_product(system, formula, FLUENTS, mine), (formula, mine)
        assert len(mine.trace) == len(theirs.trace)  # both shortest: to a nearest bad state or set


@pytest.mark.parametrize("backend", ["cudd", "autoref"])
def test_diners_liveness_is_violated_by_the_deadlock(backend):
    comps = diners_components(3)
    eat = F.Always(F.Eventually(F.Atom("phil.0.eat")))
    got = symbolic_check(comps, ltl=[("EAT", eat)], fluents={}, backend=backend)
    (finding,) = got.ltl_findings
    assert finding.details == {"assertion": "EAT", "kind": "liveness"}
    assert finding.cycle == ()  # the deadlock: a dead state, a terminal set of its own
    assert finding.state == "(P2,F1,P2,F1,P2,F1)"  # the one deadlock: every philosopher holds a fork
    assert finding.state == check_ltl(parallel(comps, "D"), eat, {}, "EAT").state
    assert accepted_by_explicit_product(parallel(comps, "D"), eat, {}, finding)


# ---- through check_file: the explicit engine's state names, every finding placed ---------------------

SPEC = """P = (a -> b -> P).
Q = (b -> STOP).
fluent F = <a, b>
assert L = []<>a
assert S = []!F
||C = (P || Q).
"""


def test_symbolic_findings_read_as_the_explicit_engines_and_are_placed(tmp_path):
    path = tmp_path / "spec.lts"
    path.write_text(SPEC)
    explicit = check_file(str(path))
    symbolic = check_file(str(path), engine="symbolic")
    assert [d.message for d in symbolic.diagnostics] == [
        "C: checked with BDDs (deadlock, safety, progress and LTL)"]
    (e,) = explicit.targets
    (s,) = symbolic.targets
    assert [(f.check, f.message, f.state, f.trace) for f in s.findings] == \
        [(f.check, f.message, f.state, f.trace) for f in e.findings]
    assert [f.state for f in s.findings if f.check == "deadlock"] == ["(1,STOP)"]
    # placed where the explicit engine places them (a progress finding with no property: nowhere)
    assert [(f.check, f.span, [st.span for st in f.steps]) for f in s.findings] == \
        [(f.check, f.span, [st.span for st in f.steps]) for f in e.findings]
    assert all(f.span is not None and f.span.line > 0 for f in s.findings if f.check != "progress")
    assert {f.details["assertion"]: f.span.line for f in s.findings if f.check == "ltl"} == {"S": 5}
    assert [(v.name, v.verdict) for v in s.properties] == [(v.name, v.verdict) for v in e.properties]
