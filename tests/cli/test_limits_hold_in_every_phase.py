"""`--time-limit` and `--max-memory` hold in every phase: elaboration, packing, composition and
search, materialising, LTL, BDDs, synthesis, minimisation and drawing.

Each spec below would run far past the limit; the test checks that the verb stops with the time
limit's message (so the limit, not the end of the work, stopped it) within the promised overshoot
(1 s plus 10 %), with an allowance for a loaded machine: a behaviour, not a speed measurement.
Phases too quick to drive past a limit with a small spec (packing, the synthesis fixpoints) are
given a deadline already past. The memory budget is checked on a child process's peak resident
memory, in the phases where memory grows.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time

import pytest

from fsmlang.cli import main
from fsmlang.diagnostics import StateExplosionError
from fsmlang.limits import Limits
from fsmlang.loading import load

LOADED_MACHINE = 4.0  # [s] allowed on top of the promise, for a machine shared with other work

WIDE = "P = (a -> b -> P).\n||S = (forall[i:1..{n}] p[i]:P).\n"
# a ring of philosophers: hard for BDDs (the relation's order links every neighbour pair)
DINERS = """PHIL = (sitdown->right.get->left.get->eat->left.put->right.put->arise->PHIL).
FORK = (get -> put -> FORK).
||DINERS(N=40) = forall[i:0..N-1] (phil[i]:PHIL || {phil[i].left,phil[((i-1)+N)%N].right}::FORK).
"""
SYNTH = """M = (start -> finish -> M).
||ENV = (forall[i:1..20] m[i]:M).
fluent DONE = <m[1].finish, m[1].start>
assert GOAL = DONE
controllerSpec G = {
    liveness = {GOAL}
    controllable = {m[1].start}
}
controller ||C = (ENV)~{G}.
"""

PHASES = {  # phase -> (spec, the verb's arguments, seconds, what the message says)
    "elaboration": ("P = (a[i:0..3000000] -> P).\n", ["check"], 1.0,
                    "s.lts:1:6: error: P: stopped at the time limit of 1 s ("),
    # (a set's values also stop at 1,000,000 actions, which a fast machine may reach first)
    "set values": ("set S = {x[i:0..5000000]}\nP = (a -> P) + S.\n", ["check"], 0.5,
                   ("stopped at the time limit of 0.5 s (", "denotes more than 1,000,000 actions")),
    "composition and search": (WIDE.format(n=200), ["check"], 2.0,
                               "s.lts:2:3: error: S: stopped at the time limit of 2 s ("),
    "materialising": (WIDE.format(n=22), ["lts", "-o", "s.aut"], 1.0,
                      "S: stopped at the time limit of 1 s ("),
    "ltl": (WIDE.format(n=20) + "assert L = []<>p[1].a\n", ["check", "--ignore", "progress"], 3.0,
            "LTL check of S: stopped at the time limit of 3 s ("),
    "symbolic": (DINERS, ["check", "--engine", "symbolic", "--ignore", "progress"], 0.5,
                 "DINERS: symbolic search: stopped at the time limit of 0.5 s ("),
    "synthesis": (SYNTH, ["check", "-t", "C"], 1.0, "s.lts:9:14: error: C: stopped at the time limit"),
    "minimisation": ("P = (a -> b -> P).\nminimal ||S = (forall[i:1..16] p[i]:P).\n", ["check"], 2.0,
                     "s.lts:2:11: error: S: minimisation: stopped at the time limit of 2 s ("),
}


@pytest.mark.parametrize("phase", sorted(PHASES))
def test_the_time_limit_holds_in_every_phase(tmp_path, monkeypatch, capsys, phase):
    text, args, seconds, message = PHASES[phase]
    (tmp_path / "s.lts").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    began = time.monotonic()
    code = main([*args, "--time-limit", f"{seconds:g}", "s.lts"])
    spent = time.monotonic() - began
    out = capsys.readouterr()
    assert code == 2, out.out + out.err
    said = out.out + out.err
    assert any(m in said for m in ((message,) if isinstance(message, str) else message)), said
    assert spent <= 1.1 * seconds + 1.0 + LOADED_MACHINE, f"{phase}: {spent:.1f} s"


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz is a Debian package of the image")
def test_the_time_limit_stops_graphviz(tmp_path, monkeypatch, capsys):
    (tmp_path / "s.lts").write_text(WIDE.format(n=10), encoding="utf-8")  # 1,024 states to lay out
    monkeypatch.chdir(tmp_path)
    began = time.monotonic()
    code = main(["draw", "--limit", "2000", "--time-limit", "1", "s.lts", "-o", "s.svg"])
    spent = time.monotonic() - began
    err = capsys.readouterr().err
    assert code == 2
    assert "s.lts: error: drawing: stopped at the time limit of 1 s (Graphviz was laying" in err
    assert not (tmp_path / "s.svg").exists()
    assert spent <= 1.1 + 1.0 + LOADED_MACHINE


def _expired() -> Limits:
    limits = Limits.starting_now(time_limit=0.001)
    time.sleep(0.01)
    return limits


def test_packing_looks_at_the_clock():
    from fsmlang.model.packed import PackedTables

    with pytest.raises(StateExplosionError) as e:
        PackedTables(load(WIDE.format(n=3)).program.system("S"), _expired())
    assert e.value.diagnostics[0].message == ("S: stopped at the time limit of 0.001 s (packing the "
                                              "tables of 0 of 3 components)")


def test_the_synthesis_fixpoints_look_at_the_clock():
    from fsmlang.analysis.synthesis.explicit import ExplicitArena

    arena = ExplicitArena(load(WIDE.format(n=3)).program.system("S").components,
                          frozenset({"p.1.a"}), "S")
    arena.limits = _expired()  # (explored in time; the fixpoint comes later)
    with pytest.raises(StateExplosionError) as e:
        arena.same(arena.all, arena.all)
    assert e.value.diagnostics[0].message == ("synthesis of S: stopped at the time limit of 0.001 s "
                                              "(a fixpoint over 8 states)")


# ---- the memory budget, on a child's peak resident memory --------------------------------------
BUDGET = 300 * 2 ** 20
MEMORY = {  # phase -> (spec, arguments)
    "elaboration": ("P = (a[i:0..3000000] -> P).\n", ["check"]),
    "composition and search": (WIDE.format(n=200), ["check"]),
    "materialising and minimisation": ("P = (a -> b -> P).\nminimal ||S = (forall[i:1..16] p[i]:P).\n",
                                       ["check"]),
}


# the child runs the verb, then prints its peak resident memory (VmHWM: the exec'd image's own,
# where a fork's rusage would count the parent's memory copied before the exec)
PEAK = """import sys
from fsmlang.cli import main
code = main(sys.argv[1:])
for line in open("/proc/self/status"):
    if line.startswith("VmHWM:"):
        print("peak", int(line.split()[1]) * 1024)
sys.exit(code)
"""


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="Linux's /proc gives the peak")
@pytest.mark.parametrize("phase", sorted(MEMORY))
def test_the_memory_budget_holds_where_memory_grows(tmp_path, phase):
    text, args = MEMORY[phase]
    (tmp_path / "s.lts").write_text(text, encoding="utf-8")
    done = subprocess.run([sys.executable, "-c", PEAK, *args, "--max-memory", "300M", "s.lts"],
                          cwd=tmp_path, capture_output=True, text=True, check=False)
    out = done.stdout + done.stderr
    assert done.returncode == 2, out
    assert "needs more than the memory budget of 300 MiB" in out
    peak = int(out.split("peak ")[1].split()[0])
    assert peak <= 1.15 * BUDGET, f"{phase}: peak {peak // 2 ** 20} MiB"
