"""Classes 1-3 of issue 12: bounded elaboration, an honest memory budget, no recursion limits."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from fsmlang.loading import load
from fsmlang.model.budget import default_max_memory, total_memory
from fsmlang.syntax.format import same_ast, verified_format
from fsmlang.syntax.parser import parse

FSMLANG = str(Path(sys.executable).with_name("fsmlang"))
N = 20_000  # elements of one flat construct: twenty times past the old recursion crash
HUGE = 100_000  # the bound, for the constructs that are cheap to compile


@pytest.mark.parametrize("spec", [
    "P = (a[i:0..9999999][j:0..9999999] -> P).\n",
    "P = (a[i:0..9000000] -> P).\n",
    "range R = 0..9999999\nP = P[0], P[i:R] = (a -> P[(i + 1) % 10000000]).\n",
])
def test_elaborating_one_process_stops_at_max_states(cli, tmp_path, spec):
    f = tmp_path / "big.fsp"
    f.write_text(spec)
    code, out, err = cli("check", f, "--max-states", "1000")
    assert code == 2
    assert re.search(rf"{re.escape(str(f))}:[1-9]\d*:[1-9]\d*: error: P: more than 1,000 states "
                     "and transitions while elaborating", out)


def test_table_and_lts_are_bounded_too(cli, tmp_path):
    f = tmp_path / "big.fsp"
    f.write_text("P = (a[i:0..9999999][j:0..9999999] -> P).\n")
    code, _, err = cli("lts", f, "--max-states", "500")
    assert code == 2 and f"{f}:1:6: error: P: more than 500 states" in err


BIG = "C = C[0],\nC[i:0..9] = (tick[i] -> C[(i + 1) % 10]).\n||BIG = (forall [k:1..12] c[k]:C).\n"


def test_a_composition_stops_within_its_memory_budget(tmp_path):
    f = tmp_path / "big.fsp"
    f.write_text(BIG)
    budget = 300 * 2 ** 20
    # a fresh parent, so that the children's peak is this check's alone
    probe = ("import resource, subprocess, sys\n"
             "p = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
             "print(p.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024)\n"
             "print(p.stdout)")
    proc = subprocess.run([sys.executable, "-c", probe, FSMLANG, "check", str(f), "--max-memory",
                           "300M"], capture_output=True, text=True, timeout=300)
    head, _, out = proc.stdout.partition("\n")
    code, peak = map(int, head.split())
    assert code == 2, proc.stdout
    assert f"{f}:3:3: error: BIG: the state space needs more than the memory budget of 300 MiB" in out
    assert peak <= budget


def test_the_default_budget_is_a_quarter_of_ram_at_most_4_gib():
    assert default_max_memory() <= 4 * 2 ** 30
    if total_memory():
        assert default_max_memory() <= total_memory() // 4


LONG = {
    "arrows": "P = (" + " -> ".join(["a"] * N) + " -> STOP).\n",
    "sum": "const N = " + " + ".join(["1"] * N) + "\nP = (a[N % 2] -> STOP).\n",
    "neg": "const N = " + "- " * N + "1\nP = (a[N] -> STOP).\n",
    "not": "const N = " + "!" * N + "1\nP = (a[N] -> STOP).\n",
    "if": "P = " + "if 1 then " * N + "(a -> STOP).\n",
    "if_in_prefix": "P = (b -> " + "if 1 then " * N + "STOP).\n",
    "dots": "P = (" + ".".join(["a"] * N) + " -> STOP).\n",
    "indices": "P = (a" + "[1]" * N + " -> STOP).\n",
    "guard": "P = (when " + " && ".join(["1"] * N) + " a -> P).\n",
    "prefixes": "P = (a -> P).\n||S = " + "x:" * N + "P.\n",
    "choice": "P = (" + " | ".join(f"a{i} -> STOP" for i in range(N // 10)) + ").\n",
}


@pytest.mark.parametrize("name", LONG)
def test_long_flat_constructs_compile_and_format_without_recursion(name):
    limit = sys.getrecursionlimit()
    loaded = load(LONG[name])
    target = loaded.program.targets()[0].name
    lts = loaded.program.compile(target)
    assert lts.n_states >= 1
    formatted = verified_format(LONG[name])
    assert same_ast(parse(formatted), parse(LONG[name]))
    assert sys.getrecursionlimit() == limit  # the interpreter's limit is never raised


@pytest.mark.parametrize("spec", [
    "const N = " + " + ".join(["1"] * HUGE) + "\nP = (a[N % 2] -> STOP).\n",
    "P = " + "if 1 then " * HUGE + "(a -> STOP).\n",
    "const N = " + "!" * HUGE + "1\nP = (a[N] -> STOP).\n",
])
def test_one_hundred_thousand_elements(spec):
    assert load(spec).program.compile("P").n_states == 2


def test_a_long_chain_names_its_states_shortly():
    lts = load(LONG["arrows"]).program.compile("P")
    assert lts.n_states == N + 1 and max(len(s) for s in lts.state_names) < 300


def test_deep_bracket_nesting_keeps_its_positioned_limit(cli, tmp_path):
    f = tmp_path / "deep.fsp"
    f.write_text("const N = " + "(" * 5000 + "1" + ")" * 5000 + "\n")
    code, out, _ = cli("check", f)
    assert code == 2 and f"{f}:1:" in out and "nested more than 200 levels" in out


@pytest.mark.parametrize("name", ["sum", "neg", "not", "if", "guard"])
def test_the_printer_round_trips_long_constructs(name):
    from fsmlang.syntax.printer import print_spec

    tree = parse(LONG[name])
    assert same_ast(parse(print_spec(tree)), tree)
