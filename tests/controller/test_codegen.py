"""Generated code: standalone, deterministic, injection-proof, lint-clean; JSON and C agree with the table."""

from __future__ import annotations

import json
import os
import random
import shutil
import subprocess
import sys
import textwrap

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsmlang.controller import controller_table, generate, write_atomically
from fsmlang.controller.codegen import SpecOrigin
from fsmlang.model.lts import make_lts

from ._support import REPO, hom_for_by_hand, import_generated

RUFF = shutil.which("ruff") or (os.path.join(os.path.dirname(sys.executable), "ruff"))
GCC = shutil.which("gcc") or shutil.which("cc")
ORIGIN = SpecOrigin("specs/hom_for.fsp", "ab" * 32)


@pytest.fixture
def module_path(tmp_path, hom_for):
    path = tmp_path / "hom_for_ctrl.py"
    path.write_text(generate(hom_for, "python", ORIGIN))
    return path


def test_header_names_spec_file_and_digest(module_path):
    head = module_path.read_text().splitlines()[:9]
    assert "# Spec file: 'specs/hom_for.fsp'" in head
    assert f"# Spec SHA-256: '{'ab' * 32}'" in head
    m = import_generated(module_path)
    assert (m.SPEC_PATH, m.SPEC_SHA256, m.NAME) == ("specs/hom_for.fsp", "ab" * 32, "HOM_FOR")


def test_module_runs_isolated_without_site(module_path):
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(module_path.parent)!r})
        import hom_for_ctrl as m
        assert "numpy" not in sys.modules and "fsmlang" not in sys.modules
        c = m.Controller()
        c.fire("on")
        print(c.step({{"red_visible": True, "blue_visible": True}}))
        try:
            c.fire("off")
        except m.TransitionError as e:
            print(type(e).__mro__[1].__name__, e)
    """)
    out = subprocess.run([sys.executable, "-I", "-S", "-c", code], capture_output=True,
                         text=True, check=True).stdout
    assert out.splitlines() == [
        "ACQUIRE_RED",
        ("ValueError HOM_FOR: 'off' is not enabled in state ACQUIRE_RED; "
         "enabled: red_in_gripper, not_red_visible")]


def test_generated_controller_agrees_with_lts_on_a_5000_step_walk(module_path, hom_for):
    c, rng, state = import_generated(module_path).Controller(), random.Random(11), 0
    for _ in range(5000):
        a, state = rng.choice(hom_for.successors(state))
        assert c.fire(a) == hom_for.state_names[state]
        assert c.enabled() == tuple(x for x, _ in hom_for.successors(state))


@pytest.mark.skipif(not os.path.exists(RUFF), reason="ruff is not installed")
def test_generated_module_passes_ruff(module_path):
    for extra in (["--isolated"], ["--config", str(REPO / "pyproject.toml")]):
        r = subprocess.run([RUFF, "check", "--no-cache", *extra, str(module_path)],
                           capture_output=True, text=True, check=False)
        assert r.returncode == 0, r.stdout + r.stderr


def test_output_is_byte_identical_across_processes_and_hash_seeds(tmp_path):
    here = os.path.dirname(__file__)
    code = (f"import sys; sys.path.insert(0, {here!r}); from _support import hom_for_by_hand; "
            "from fsmlang.controller import generate; "
            "sys.stdout.write(''.join(generate(hom_for_by_hand(), f) for f in ('python', 'json', 'c')))")
    outs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": seed}).stdout
            for seed in ("0", "1", "12345")}
    assert len(outs) == 1


PAYLOAD = "X'); import os; os._exit(42) #\n\"\"\"*/ #define bad ??= \\"


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.text(min_size=1, max_size=8), min_size=1, max_size=3, unique=True),
       st.lists(st.text(min_size=1, max_size=8).filter(lambda s: s != "tau"), min_size=1,
                max_size=3, unique=True))
def test_names_from_the_spec_cannot_inject_code(tmp_path_factory, states, actions):
    states = [PAYLOAD, *[s for s in states if s != PAYLOAD]]
    lts = make_lts("P" + PAYLOAD, states, actions, [(0, 0, len(states) - 1)])
    path = tmp_path_factory.mktemp("inj") / "m.py"
    path.write_text(generate(lts, "python", SpecOrigin(PAYLOAD, PAYLOAD)), encoding="utf-8")
    m = import_generated(path)
    assert m.STATES == tuple(states) and m.RELEASERS == tuple(actions)
    assert m.SPEC_PATH == PAYLOAD and m.NAME == "P" + PAYLOAD
    assert m.Controller().fire(actions[0]) == states[-1]
    data = json.loads(generate(lts, "json", SpecOrigin(PAYLOAD, "")))
    assert data["states"] == states and data["spec"]["path"] == PAYLOAD


def test_json_table(hom_for):
    data = json.loads(generate(hom_for, "json", ORIGIN))
    t = controller_table(hom_for)
    assert data["format"] == "fsmlang.controller/1"
    assert data["next_state"] == [list(r) for r in t.next_state] and data["not_enabled"] == -2
    assert data["releasers"] == list(t.releasers) and data["spec"]["sha256"] == "ab" * 32


@pytest.mark.skipif(GCC is None, reason="no C compiler")
def test_c_header_compiles_and_agrees(tmp_path, hom_for):
    lts = make_lts("weird name", [PAYLOAD, "p.1", "p_1"], ["go", "Go"], [(0, 0, 1), (1, 1, 2)])
    (tmp_path / "hom.h").write_text(generate(hom_for, "c", ORIGIN))
    (tmp_path / "weird.h").write_text(generate(lts, "c", SpecOrigin(PAYLOAD, PAYLOAD)))
    (tmp_path / "main.c").write_text(textwrap.dedent("""
        #include <stdio.h>
        #include "hom.h"
        #include "weird.h"
        int main(void) {
            int s = HOM_FOR_NEXT_STATE[HOM_FOR_INITIAL_STATE][HOM_FOR_RELEASER_ON];
            s = HOM_FOR_NEXT_STATE[s][HOM_FOR_RELEASER_RED_VISIBLE];
            printf("%s %d\\n", HOM_FOR_STATE_NAMES[s], WEIRD_NAME_NEXT_STATE[WEIRD_NAME_STATE_P_1]
                   [WEIRD_NAME_RELEASER_GO_2]);
            printf("%s|%s\\n", WEIRD_NAME_STATE_NAMES[0], WEIRD_NAME_STATE_NAMES[2]);
            return 0;
        }
    """))
    subprocess.run([GCC, "-std=c99", "-Wall", "-Werror", "-o", str(tmp_path / "t"),
                    str(tmp_path / "main.c")], check=True, capture_output=True)
    out = subprocess.run([str(tmp_path / "t")], capture_output=True, check=True).stdout
    assert out.decode() == f"ACQUIRE_RED 2\n{PAYLOAD}|p_1\n"


def test_write_atomically_replaces_and_leaves_no_temp(tmp_path, monkeypatch):
    target = tmp_path / "out.py"
    target.write_text("old")
    write_atomically(target, "new\n")
    assert target.read_text() == "new\n" and os.listdir(tmp_path) == ["out.py"]

    def broken(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken)
    with pytest.raises(OSError):
        write_atomically(target, "newer\n")
    assert target.read_text() == "new\n" and os.listdir(tmp_path) == ["out.py"]


def test_hand_built_hom_for_matches_the_spec_when_the_front_end_exists():
    from ._support import hom_for_from_spec

    lts = hom_for_from_spec()
    if lts is None:
        pytest.skip("fsmlang.compile_lts or specs/hom_for.fsp not there yet")
    ours, theirs = controller_table(hom_for_by_hand()), controller_table(lts)
    assert theirs.releasers == ours.releasers
    assert sorted(theirs.state_names) == sorted(ours.state_names)
    rename = {n: i for i, n in enumerate(ours.state_names)}
    for s, row in enumerate(theirs.next_state):
        mine = ours.next_state[rename[theirs.state_names[s]]]
        assert [d if d < 0 else rename[theirs.state_names[d]] for d in row] == list(mine)
