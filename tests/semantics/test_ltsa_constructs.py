"""Every construct of LTSA 3's grammar on a minimal file, with what LTSA printed for it (issue 11).

States exclude ERROR; the target is the file's first composite, else DEFAULT (every process, as
LTSA composes them). Each row is parsed, elaborated and checked as `check` does it, printed by
`fsmlang fmt` and parsed again to the same definitions.
"""

from __future__ import annotations

import pytest

import fsmlang
from fsmlang.analysis.system import check_system
from fsmlang.syntax.format import format_source
from fsmlang.syntax.parser import parse
from fsmlang.syntax.printer import print_spec

# (id, file, states, transitions, safety verdict): LTSA's results
SECTION_1 = [
    ("animation-relabel", 'CHAN = (in->out->CHAN).\nanimation A = "x.xml" actions { in/begin }\n',
     2, 2, "OK"),
    ("animation-forall",
     'CHAN = (in->out->CHAN).\nanimation A = "x.xml" actions { forall[i:{in,out}] {[i]/[i]} }\n',
     2, 2, "OK"),
    ("animation-controls-compose",
     'CHAN = (in->out->CHAN).\nanimation A = "x.xml" target CHAN compose {B/{x/y} || C}'
     ' actions {in/begin} controls {forall[i:{in}] {[i]/[i]}}\n', 2, 2, "OK"),
    ("compose-keyword", "P = (a->P).\ncompose ||TC = P.\n", 1, 1, "OK"),
    ("fluent-set-difference",
     "P = (p->q->P).\nset A = {p,q}\nfluent F = <p, A\\{p}>\nassert X = []<>F\n", 2, 2, "OK"),
    ("progress-one-label", "P = (a->b->P).\nprogress W = a\n", 2, 2, "OK"),
    ("ltl-property", "assert F = [](p -> X q)  ltl_property FLTLP = F  ||C = FLTLP.\n",
     2, 4, "PROPERTY_VIOLATION"),
    ("separate-name-spaces", "L = (a->L).\n||L = L.\n", 1, 1, "OK"),
    ("index-rebound", "P = (a[i:1..2].b[i:0..1] -> P).\n", 1, 4, "OK"),
    ("undefined-local", "P = Q1, Q1 = (a -> Q2).\n", 1, 1, "PROPERTY_VIOLATION"),
    ("top-level-as-local", "P = (a -> Q).\nQ = (b -> Q).\n", 1, 2, "PROPERTY_VIOLATION"),
    ("constraint-only", "constraint P = [] (p -> X q)\n", 2, 3, "OK"),
]

# The rest of LTSA 3's grammar, with the result read off LTSA's compiler (StateDefn adds a
# self-loop on `@P` at an accepting state; an assertion takes parameters and `+ {extra}` actions).
SECTION_1_SOURCES = [
    ("accepting-state", "P@ = (a -> Q), Q = (b -> P).\n", 2, 3, "OK"),
    ("assert-params-alphabet",
     "ltl_property F(N=1) = [](a[N] -> X b) + {c}\n||C = F(2).\n", 2, 6, "PROPERTY_VIOLATION"),
    # a constant or range bound is additive (LTSA's simpleExpression), so `||S` can follow it
    ("composite-after-constant", "const N = 2\n||S = (P || Q).\nP = (a[N] -> P).\nQ = (b -> Q).\n",
     1, 2, "OK"),
    ("composite-after-fluent", "fluent F = <a, b> initially 1\n||S = (P).\nP = (a -> b -> P).\n",
     2, 2, "OK"),
    ("assertion-with-arguments",
     "assert R(N=1) = [](a[N] -> X b)\nltl_property BOTH = (R(1) && R(2))\n||C = BOTH.\n",
     2, 6, "PROPERTY_VIOLATION"),
]

SECTION_2 = [
    ("property-composite-hidden", "P = (a->b->P)\\{a}.\nproperty ||C = P.\n", 1, 1, "OK"),
    ("property-composite-nondeterministic", "P = (a->b->P | a->c->P).\nproperty ||C = P.\n",
     2, 6, "PROPERTY_VIOLATION"),
    ("minimal-process-keeps-tau", "minimal M = (a->(b->v->M | e->d->M))\\{b,e}.\n", 4, 5, "OK"),
    ("default-composes-sequential-instances", "P(K=1) = (a[K]->END).\nC = P(2);C.\n", 4, 4, "OK"),
]


def _target(program) -> str:
    return next(iter(program.composites), "DEFAULT")


ROWS = SECTION_1 + SECTION_1_SOURCES + SECTION_2


@pytest.mark.parametrize("name, text, states, transitions, safety", ROWS, ids=[r[0] for r in ROWS])
def test_minimal_file_gives_ltsas_result(name, text, states, transitions, safety):
    program = fsmlang.load(text).program
    result = check_system(program.system(_target(program)), progress=program.progress_specs())
    assert (result.states, result.transitions, result.safety) == (states, transitions, safety)
    spec = parse(text)
    assert parse(print_spec(spec)).definitions == spec.definitions
    assert parse(format_source(text)).definitions == spec.definitions


def test_menu_with_a_set_prefixed_label_is_accepted():
    program = fsmlang.load("P = (a.x -> b.x -> P).\nmenu M = {a,b}.x\n").program
    from fsmlang.semantics.scope import Scope, set_values

    assert set_values(program.menus[0].set, Scope(program.globals)) == ("a.x", "b.x")


@pytest.mark.parametrize("text, where, message", [
    ("P = Q1, Q1 = (a -> Q2).\n", (1, 20),
     "Q2 is not a local process of P: taken to be ERROR, as LTSA does"),
    ("P = (a -> Q).\nQ = (b -> Q).\n", (1, 11),
     "Q is not a local process of P: taken to be ERROR, as LTSA does"),
])
def test_ltsa_warnings_are_positioned_and_fail_under_strict(tmp_path, text, where, message):
    from fsmlang.check import check_paths, exit_code

    spec = tmp_path / "w.lts"
    spec.write_text(text)
    (result,) = check_paths([spec])
    (w,) = [d for d in result.diagnostics if d.severity == "warning"]
    assert w.message == message and (w.span.line, w.span.column) == where
    assert exit_code([result], True) == 1


def test_a_file_with_only_assertions_names_its_problem():
    from fsmlang.diagnostics import FsmlangError

    program = fsmlang.load("assert A = []a\n").program
    with pytest.raises(FsmlangError) as info:
        program.system("DEFAULT")
    assert info.value.diagnostics[0].message.startswith("the file defines no process to check")


def test_a_liveness_constraint_is_refused_at_its_name():
    from fsmlang.diagnostics import FsmlangError

    program = fsmlang.load("P = (a -> P).\nconstraint L = []<>a\n").program
    with pytest.raises(FsmlangError) as info:
        program.system("DEFAULT")
    d = info.value.diagnostics[0]
    assert "is not a safety formula" in d.message and (d.span.line, d.span.column) == (2, 12)


def test_import_reads_an_aldebaran_file_beside_the_spec(tmp_path):
    (tmp_path / "p.aut").write_text('des (0, 3, 2)\n(0, "a", 1)\n(1, "b", 0)\n(1, tau, 1)\n')
    spec = tmp_path / "s.lts"
    spec.write_text('import P = "p.aut"\n||C = (P || Q).\nQ = (a -> Q).\n')
    program = fsmlang.load(spec).program
    result = check_system(program.system("C"), progress=program.progress_specs())
    assert (result.states, result.transitions) == (2, 3)


def test_a_missing_import_is_an_error_at_the_import(tmp_path):
    from fsmlang.diagnostics import FsmlangError

    spec = tmp_path / "s.lts"
    spec.write_text('P = (a -> P).\nimport Q = "missing.aut"\n||C = (P || Q).\n')
    with pytest.raises(FsmlangError) as info:
        fsmlang.load(spec).program.system("C")
    d = info.value.diagnostics[0]
    assert d.message.startswith("cannot read the imported file missing.aut") and d.span.line == 2


def test_a_primitive_property_with_hidden_actions_is_refused_as_in_ltsa():
    # LTSA: "primitive property processes must be deterministic"
    from fsmlang.diagnostics import FsmlangError

    program = fsmlang.load("property P = (a -> b -> P)\\{a}.\n").program
    with pytest.raises(FsmlangError) as info:
        program.compile("P")
    assert info.value.diagnostics[0].message.startswith(
        "property P must be deterministic: state P has a tau transition")


@pytest.mark.parametrize("text", ["P = ERROR.\n", "P = Q.\n"])
def test_a_process_that_is_error_is_one_state_with_tau_to_error(text):
    lts = fsmlang.load(text).program.compile("P")
    assert (lts.n_states, lts.transitions) == (1, ((0, 0, -1),))


def test_assertion_names_are_checked_as_ltsa_checks_them():
    from fsmlang.diagnostics import FsmlangError

    with pytest.raises(FsmlangError) as info:
        fsmlang.load("assert A = []a\nassert A = []b\nP = (a -> b -> P).\n")
    assert info.value.diagnostics[0].message == "'A' is defined twice (first at line 1)"
    with pytest.raises(FsmlangError) as info:  # LTSA: "name already defined"
        fsmlang.load("A = (a -> A).\nassert A = []a\n")
    assert info.value.diagnostics[0].message.startswith("'A' is already defined as a process")
    # LTSA looks back only: a process defined after the assertion may share its name
    assert fsmlang.load("assert A = []a\nA = (a -> A).\n").program.assertions[0].name == "A"
