"""Every nestable construct one level inside the nesting bound works through every verb, the LSP's
analysis and the studio's; one level past it is the positioned nesting error; never exit 3.

The bound is fsmlang.nesting.MAX_NESTING: brackets of any kind (the parser counts them) and process
or composite instances inside one another (the compiler counts them). Each walk of each layer is
iterative or fits the bound within Python's default recursion limit, also in a worker thread with
a small stack (the language server and the studio analyse there).
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from fsmlang.nesting import MAX_NESTING
from fsmlang.syntax.parser import _deepest_nesting
from fsmlang.syntax.source import strip_comments


def _nest(opener: str, inner: str, closer: str, n: int) -> str:
    return opener * n + inner + closer * n


GOAL = "fluent F = <a, b>\nENV = (a -> b -> ENV).\ncontrollerSpec G = {\n  liveness = {S}\n" \
       "  controllable = {a, b}\n}\ncontroller ||K = (ENV)~{G}.\nassert S = "
# n -> a spec whose deepest bracket nesting grows with n (sized to the bound below)
BRACKETED = {
    "set braces": lambda n: "set S = " + _nest("{", "a", "}", n) + "\nP = (S -> P).\n",
    "set in a prefix": lambda n: "P = (" + _nest("{", "a", "}", n) + " -> P).\n",
    "alphabet extension": lambda n: "P = (a -> P) + " + _nest("{", "a", "}", n) + ".\n",
    "hiding": lambda n: "P = (a -> b -> P)\\" + _nest("{", "a", "}", n) + ".\n",
    "interface": lambda n: "P = (a -> b -> P)@" + _nest("{", "a", "}", n) + ".\n",
    "relabelling set": lambda n: "P = (a -> P)/{b/" + _nest("{", "a", "}", n) + "}.\n",
    "relabelling forall": lambda n: "P = (a -> P)/" + "{forall[i:1..1] " * n + "{b/a}" + "}" * n
    + ".\n",
    "set index @": lambda n: "set S = {a, b}\nP = (a[" + "@(S, " * n + "0" + ")" * n + "] -> P).\n",
    "label sets": lambda n: "P = (a" + ".{b" * n + "}" * n + " -> P).\n",
    "a set where a process stands": lambda n: "P = (a -> " + _nest("{", "b", "}", n) + ").\n",
    "prefixes in choices": lambda n: "P = " + "(a -> " * n + "P" + ")" * n + ".\n",
    "if-then-else in choices": lambda n: "P = " + "(a -> if 1 then " * n + "P" + ")" * n + ".\n",
    "sequential composition": lambda n: "E = (e -> END).\nP = " + "(a -> E;" * n + "P" + ")" * n
    + ".\n",
    "expression parentheses": lambda n: "const N = " + _nest("(", "1", ")", n) + "\nP = (a[N] -> P).\n",
    "expression operators": lambda n: "const N = " + "(1+" * n + "1" + ")" * n + "\nP = (a[N] -> P).\n",
    "index expression": lambda n: "P = (a[" + _nest("(", "1", ")", n) + "] -> P).\n",
    "range bound": lambda n: "range R = 0.." + _nest("(", "1", ")", n) + "\nP = (a[i:R] -> P).\n",
    "guard": lambda n: "P = (when " + _nest("(", "1", ")", n) + " a -> P).\n",
    "composite parentheses": lambda n: "P = (a -> P).\n||S = " + _nest("(", "P", ")", n) + ".\n",
    "composites nested": lambda n: "P = (a -> P).\n||S = " + "(P || " * n + "P" + ")" * n + ".\n",
    "relabelling nested": lambda n: "P = (a -> P).\n||S = " + "(" * n + "P" + ")/{b/a}" * n + ".\n",
    "labels nested": lambda n: "P = (a -> P).\n||S = " + "(x:" * n + "P" + ")" * n + ".\n",
    "sharing nested": lambda n: "P = (a -> P).\n||S = " + "({x}::" * n + "P" + ")" * n + ".\n",
    "forall nested": lambda n: "P = (a -> P).\n||S = " + "(forall[i:1..1] " * n + "P" + ")" * n
    + ".\n",
    "composite if": lambda n: "P = (a -> P).\n||S = " + "(if 1 then " * n + "P" + ")" * n + ".\n",
    "priority set": lambda n: "P = (a -> b -> P).\n||S = (P) << " + _nest("{", "a", "}", n) + ".\n",
    "LTL parentheses": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = "
    + _nest("(", "F", ")", n) + "\n",
    "LTL temporal operators": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = "
    + "([]<>" * n + "F" + ")" * n + "\n",
    "LTL connectives": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = "
    + "(F && " * n + "F" + ")" * n + "\n",
    "LTL action set": lambda n: "P = (a -> b -> P).\nassert A = []<>" + _nest("{", "a", "}", n) + "\n",
    "fluent trigger": lambda n: "P = (a -> b -> P).\nfluent F = <" + _nest("{", "a", "}", n)
    + ", b>\nassert A = []<>F\n",
    "progress set": lambda n: "P = (a -> P).\nprogress G = " + _nest("{", "a", "}", n) + "\n",
    "ltl_property": lambda n: "P = (a -> b -> P).\nltl_property L = " + "([]" * n + "a" + ")" * n
    + "\n||S = (P || L).\n",
    "constraint": lambda n: "P = (a -> b -> P).\nconstraint L = " + "([]" * n + "a" + ")" * n
    + "\n||S = (P || L).\n",
    "synthesis goal": lambda n: GOAL + "(F && " * n + "F" + ")" * n + "\n",
}
# n -> a spec whose instances nest n deep
INSTANCES = {
    "parameter recursion": lambda n: f"const N = {n}\nP(I=0) = if (I < N) then (a -> P(I+1)) "
                                     "else STOP.\n",
    "sequential recursion": lambda n: f"const N = {n}\nSEQ(I=1) = if (I<=N) then "
                                      "(act[I]-> SEQ(I+1);END) else END.\n",
    "composite recursion": lambda n: f"P = (a -> P).\n||C(I=0) = if (I < {n}) then (P || C(I+1)) "
                                     "else (P).\n",
    "composite chain": lambda n: "P = (a -> P).\n" + "".join(f"||C{i} = (C{i + 1}).\n"
                                                             for i in range(n)) + f"||C{n} = (P).\n",
}


def _bracketed(name: str, depth: int) -> str:
    """BRACKETED[name] with its deepest bracket nesting exactly `depth`."""
    make = BRACKETED[name]
    n = depth
    while _deepest_nesting(strip_comments(make(n))) > depth:
        n -= 1
    text = make(n)
    assert _deepest_nesting(strip_comments(text)) == depth
    return text


def _spec(name: str, past: bool) -> str:
    """The construct one level inside the bound, or one past it."""
    depth = MAX_NESTING + 1 if past else MAX_NESTING - 1
    if name in BRACKETED:
        return _bracketed(name, depth)
    return INSTANCES[name](depth)


# the target whose instances nest (the others' is P, or the controller K)
TARGET = {"parameter recursion": "P", "sequential recursion": "SEQ", "composite recursion": "C",
          "composite chain": "C0"}


def _verbs(path, tmp_path, target: str | None) -> list[list[str]]:
    out = tmp_path / "out"
    t = ["--target", target] if target else []
    return [["check", path], ["check", "--engine", "symbolic", path], ["lts", path, *t],
            ["table", path, *t], ["draw", path, "-o", f"{out}.svg", "--engine", "python", *t],
            ["compile", path, "-o", f"{out}.py", "--allow-unsafe", *t], ["fmt", "--check", path],
            ["equiv", path, target or "P", target or "P"], ["synthesize", path]]


NESTING_MESSAGE = "nested more than 200 levels deep"


@pytest.mark.parametrize("past", [False, True], ids=["limit-1", "limit+1"])
@pytest.mark.parametrize("name", [*BRACKETED, *INSTANCES])
def test_every_verb_answers_at_the_bound(name, past, tmp_path, cli):
    path = tmp_path / "deep.lts"
    path.write_text(_spec(name, past))
    for argv in _verbs(str(path), tmp_path, TARGET.get(name)):
        code, out, err = cli(*argv)
        said = out + err
        assert code != 3 and "internal error" not in said and "Traceback" not in said, (argv, said[-800:])
        # (fmt compiles no instance; without a controller, synthesize has none to compile)
        if past and (name in BRACKETED or argv[0] not in ("fmt", "synthesize")):
            assert code == 2 and NESTING_MESSAGE in said, (argv, said[-800:])
            assert f"{path}:" in said  # positioned: file:line:col
        else:
            assert NESTING_MESSAGE not in said, (argv, said[-800:])


@pytest.mark.parametrize("past", [False, True], ids=["limit-1", "limit+1"])
@pytest.mark.parametrize("name", [*BRACKETED, *INSTANCES])
def test_the_editors_analyses_answer_at_the_bound(name, past):
    from fsmlang.lsp.analysis import analyse_static, explore
    from fsmlang.studio import analysis as studio

    text = _spec(name, past)
    problems = analyse_static(text, "deep.lts").problems + explore(text, "deep.lts", 2000)[0]
    diagnostics = studio.diagnose(text)["diagnostics"] + studio.check(text, 2000).get(
        "diagnostics", [])
    messages = [p.message for p in problems] + [d["message"] for d in diagnostics]
    assert all("internal error" not in m for m in messages), messages
    nesting = [p for p in problems if NESTING_MESSAGE in p.message]
    if past:
        assert nesting and all(p.line >= 1 for p in nesting)
        assert any(NESTING_MESSAGE in d["message"] for d in diagnostics)
    else:
        assert not nesting and all(NESTING_MESSAGE not in m for m in messages)


SMALL_STACK = textwrap.dedent("""
    import json, sys, threading
    from tests.robustness.test_nesting import BRACKETED, INSTANCES, _spec
    from fsmlang.check import check_loaded
    from fsmlang.diagnostics import FsmlangError
    from fsmlang.loading import load_text
    from fsmlang.lsp.analysis import analyse_static
    from fsmlang.syntax.format import verified_format

    assert sys.getrecursionlimit() == 1000
    threading.stack_size(int(sys.argv[1]))
    found = {}

    def work():
        for name in [*BRACKETED, *INSTANCES]:
            text = _spec(name, past=False)
            try:
                analyse_static(text, "deep.lts")
                check_loaded(load_text(text, "deep.lts"), max_states=2000)
                verified_format(text, "deep.lts")
                found[name] = "ok"
            except FsmlangError as e:
                found[name] = "input" if "nested more than" not in str(e) else "nesting"
            except BaseException as e:
                found[name] = type(e).__name__

    t = threading.Thread(target=work)
    t.start()
    t.join()
    print(json.dumps(found))
""")


def test_deep_but_legal_inputs_run_in_a_thread_with_a_small_stack():
    # a process of its own: a C stack overflow would end it, not the suite
    result = subprocess.run([sys.executable, "-c", SMALL_STACK, str(512 * 1024)],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    found = json.loads(result.stdout)
    assert set(found) == {*BRACKETED, *INSTANCES}
    assert {k: v for k, v in found.items() if v not in ("ok", "input")} == {}


@pytest.mark.parametrize("text,code", [
    # the examples: 190 braces (under the parser's bound), `if`-guarded `;` recursion
    # (it ends in END: LTSA's progress check finds the terminal set, exit 1)
    ("set S = " + _nest("{", "a", "}", 190) + "\nP = (S -> P).\n", 0),
    ("P = (a -> P) + " + _nest("{", "a", "}", 190) + ".\n", 0),
    ("const N = 100\nSEQ(I=1) = if (I<=N) then (act[I]-> SEQ(I+1);END) else END.\n", 1),
    ("const N = 300\nSEQ(I=1) = if (I<=N) then (act[I]-> SEQ(I+1);END) else END.\n", 2),
])
def test_the_cli_exits_0_or_2_never_3(tmp_path, text, code):
    (tmp_path / "deep.lts").write_text(text)
    result = subprocess.run([sys.executable, "-m", "fsmlang.cli", "check", "deep.lts"],
                            capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert result.returncode == code, result.stdout[-1000:] + result.stderr[-1000:]
    if code == 2:
        assert "deep.lts:2:" in result.stdout + result.stderr
