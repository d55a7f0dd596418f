"""`fsmlang draw`: pictures by Graphviz when installed, by networkx + matplotlib otherwise."""

import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from fsmlang.cli import main
from fsmlang.diagnostics import UsageError
from fsmlang.report.picture import picture

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SPECS_DIR = Path(__file__).resolve().parents[2] / "specs"


def test_python_engine_draws_png_and_svg(odd_lts):
    assert picture(odd_lts, "png", "python").startswith(PNG_MAGIC)
    svg = picture(odd_lts, "svg", "python").decode("utf-8")
    assert ET.fromstring(svg).tag.endswith("svg")


def test_graphviz_engine(hom_for_lts):
    assert picture(hom_for_lts, "png", "graphviz").startswith(PNG_MAGIC)
    assert b"ACQUIRE_RED" in picture(hom_for_lts, "svg", "auto")


def test_graphviz_engine_missing_is_a_usage_error(hom_for_lts, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(UsageError, match="Graphviz"):
        picture(hom_for_lts, "svg", "graphviz")
    assert picture(hom_for_lts, "png", "auto").startswith(PNG_MAGIC)  # falls back to matplotlib


def test_cli_rejects_unknown_format(tmp_path, capsys):
    spec = tmp_path / "p.fsp"
    spec.write_text("P = (a -> P).\n")
    assert main(["draw", str(spec), "-o", str(tmp_path / "p.gif")]) == 2
    assert "must end in .svg or .png" in capsys.readouterr().err


def test_cli_writes_picture(tmp_path):
    spec = tmp_path / "p.fsp"
    spec.write_text("P = (a -> b -> P).\n")
    out = tmp_path / "p.png"
    assert main(["draw", str(spec), "-o", str(out), "--engine", "python"]) == 0
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.fsp", "p.png"]


def test_atomic_write_permissions(tmp_path):
    import os

    from fsmlang.fileio import write_atomically

    new = tmp_path / "new.svg"
    write_atomically(new, b"<svg/>")
    umask = os.umask(0)
    os.umask(umask)
    assert new.stat().st_mode & 0o777 == 0o666 & ~umask
    old = tmp_path / "old.fsp"
    old.write_text("x")
    old.chmod(0o640)
    write_atomically(old, b"y")
    assert old.read_bytes() == b"y" and old.stat().st_mode & 0o777 == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new.svg", "old.fsp"]


# A Jupyter kernel's shell with its SVG formatter on (a terminal shell keeps it off); fsmlang is
# imported after the shell starts, as in a notebook, then %load_ext in a shell started after it.
_NOTEBOOK = """
import sys
from IPython.testing.globalipapp import start_ipython
shell = start_ipython()
shell.display_formatter.formatters["image/svg+xml"].enabled = True
import fsmlang
lts = fsmlang.compile_lts(sys.argv[1])
before = shell.display_formatter.format(lts)[0]
shell.display_formatter.formatters["image/svg+xml"].pop("fsmlang.model.lts.LTS")
after_clear = shell.display_formatter.format(lts)[0]
shell.run_line_magic("load_ext", "fsmlang.report.notebook")
loaded = shell.display_formatter.format(lts)[0]
print(json.dumps([before.get("image/svg+xml", ""), sorted(after_clear), loaded.get("image/svg+xml", "")]))
"""


def test_jupyter_shows_an_lts_as_its_svg_picture():
    import json
    import subprocess
    import sys

    from tests.corpus import SPECS

    run = subprocess.run([sys.executable, "-c", "import json" + _NOTEBOOK, str(SPECS / "hom_for.fsp")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    svg, without, loaded = json.loads(run.stdout.splitlines()[-1])
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and "WANDER" in svg
    assert without == ["text/plain"]  # the model itself has no picture: report/ registered it
    assert loaded == svg


def test_the_model_draws_nothing_itself():
    from fsmlang.model.lts import LTS

    assert not hasattr(LTS, "_repr_svg_")


# ---- size guard, components, views and traces -----------------------------------------------------

def _team(tmp_path):
    from tests.corpus import SPECS

    spec = tmp_path / "team_forage.fsp"
    spec.write_text((SPECS / "team_forage.fsp").read_text())
    return spec


def test_a_composite_too_big_to_read_is_refused_with_what_to_draw_instead(tmp_path, capsys):
    spec = _team(tmp_path)
    out = tmp_path / "x.png"
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fsmlang draw: error: SAFE_TEAM has 896 states: more than a readable "
                          "drawing holds (--limit 100). Draw instead:\n")
    assert ("  --components       its 5 components side by side (states: r.1:ROBOT 10, r.2:ROBOT 10, "
            "r.3:ROBOT 10, BIN 4, ONE_AT_BIN 4)\n") in err
    for option in ("--expose r.1", "--trace FILE", "--limit 896"):
        assert f"  {option} " in err
    assert "  --expose r.1       only r.1's actions visible, minimised: 8 states\n" in err
    assert "--minimise weak" not in err  # 490 states: it would not help
    assert not out.exists()


def test_a_refusal_offers_nothing_already_given_and_what_it_offers_draws(tmp_path, capsys):
    spec = _team(tmp_path)
    out = tmp_path / "x.svg"
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "--minimise", "weak", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fsmlang draw: error: SAFE_TEAM has 490 states")
    assert "--minimise weak" not in err
    offered = [line.split()[1] for line in err.splitlines() if line.startswith("  --expose ")]
    assert offered == ["r.1", "r.2", "r.3"]
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "--minimise", "weak", "--expose", offered[0],
                 "-o", str(out)]) == 0
    # a small LTS whose minimisation fits is offered it, with its size
    small = tmp_path / "wide.fsp"
    small.write_text("range N = 0..119\nP = (a[i:N] -> Q[i]), Q[i:N] = (b -> P).\n")
    assert main(["draw", str(small), "--limit", "50", "-o", str(out)]) == 2
    assert "  --minimise weak    the LTS reduced by weak bisimulation (LTSA's minimal): " in \
        capsys.readouterr().err


def test_the_refusal_in_the_docs_is_the_commands(tmp_path, capsys):
    from tests.corpus import SPECS

    docs = (SPECS.parent / "docs" / "cli.md").read_text()
    block = docs.split("    $ fsmlang draw specs/team_forage.fsp -t SAFE_TEAM -o x.png\n", 1)[1]
    shown = block.split("\n\n", 1)[0]
    assert main(["draw", str(_team(tmp_path)), "-t", "SAFE_TEAM", "-o", str(tmp_path / "x.png")]) == 2
    assert "\n".join("    " + line for line in capsys.readouterr().err.splitlines()) == shown


def test_merged_states_are_labelled_as_classes(tmp_path):
    import re

    spec = _team(tmp_path)
    out = tmp_path / "x.svg"
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "--expose", "r.1", "-o", str(out)]) == 0
    texts = [t.text for t in ET.fromstring(out.read_text()).iter("{http://www.w3.org/2000/svg}text")]
    classes = [(int(m[1]), int(m[2])) for t in texts if (m := re.fullmatch(r"(\d+): (\d+) states, e.g.", t))]
    assert (6, 96) in classes  # the class, its size, then its example member on the next line
    assert texts[texts.index("6: 96 states, e.g.") + 1] == "(ACQUIRE_RED,8,5,1,1)"
    assert sum(k for _, k in classes) == 896  # every state of SAFE_TEAM is in one class
    # a minimisation that merges nothing keeps the states' own names
    hom = tmp_path / "hom.fsp"
    hom.write_text((SPECS_DIR / "hom_for.fsp").read_text())
    assert main(["draw", str(hom), "--minimise", "strong", "-o", str(out)]) == 0
    assert "e.g." not in out.read_text() and "ACQUIRE_RED" in out.read_text()


def test_components_are_drawn_side_by_side_with_ltsa_state_names(tmp_path):
    from fsmlang.commands._target import components, load_target
    from fsmlang.model.naming import component_state_names
    from fsmlang.report.dot import components_to_dot

    spec = _team(tmp_path)
    out = tmp_path / "c.png"
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "-o", str(out), "--components",
                 "--engine", "python"]) == 0
    assert out.read_bytes().startswith(PNG_MAGIC)
    comps = components(load_target(spec, "SAFE_TEAM"))
    assert [c.name for c in comps] == ["r.1:ROBOT", "r.2:ROBOT", "r.3:ROBOT", "BIN", "ONE_AT_BIN"]
    names = component_state_names(comps[0])
    assert names[:4] == ("OFF", "WANDER", "ACQUIRE_BLUE", "DELIVER_BLUE") and names[4] == "4"
    dot = components_to_dot("SAFE_TEAM", comps)
    assert dot.count("subgraph cluster_") == 5


def test_an_exposed_view_is_small_enough_to_draw(tmp_path):
    from fsmlang.commands._target import load_target
    from fsmlang.model import minimise, ops

    spec = _team(tmp_path)
    view = minimise.weak(ops.interface(load_target(spec, "SAFE_TEAM").lts, ["r.1"]))
    assert view.n_states <= 20 and all(a.startswith("r.1.") for a in view.alphabet)
    out = tmp_path / "v.svg"
    assert main(["draw", str(spec), "-t", "SAFE_TEAM", "-o", str(out), "--expose", "r.1",
                 "--engine", "python"]) == 0
    assert ET.fromstring(out.read_text()).tag.endswith("svg")


def test_a_deadlock_trace_is_marked_and_its_state_filled_red(tmp_path, capsys):
    from fsmlang.commands._target import load_target
    from fsmlang.report.dot import edge_label, lts_to_dot
    from fsmlang.report.trace_view import trace_highlight
    from fsmlang.report.tracefile import read_trace

    spec = tmp_path / "stuck.fsp"
    spec.write_text("P = (on -> Q | off -> P),\nQ = (go -> STOP | back -> P).\n")
    assert main(["check", str(spec), "--trace-dir", str(tmp_path / "tr")]) == 1
    capsys.readouterr()
    trace_file = tmp_path / "tr" / "stuck.P.deadlock.json"
    trace = read_trace(trace_file)
    assert (trace.target, trace.check, trace.actions, trace.states) == \
        ("P", "deadlock", ("on", "go"), ("Q", "STOP"))
    lts = load_target(spec).lts
    dot = lts_to_dot(lts, trace_highlight(lts, trace))
    assert f's0 -> s1 [label={edge_label(["on"])}, color="#dd4400", fontcolor="#dd4400", penwidth=3];' in dot
    assert f's1 -> s2 [label={edge_label(["go"])}, color="#dd4400", fontcolor="#dd4400", penwidth=3];' in dot
    assert f's1 -> s0 [label={edge_label(["back"])}];' in dot
    assert 's2 [label="2: STOP", style="filled,bold", fillcolor="#ff8888", penwidth=2.5];' in dot
    out = tmp_path / "t.png"
    assert main(["draw", str(spec), "-o", str(out), "--trace", str(trace_file),
                 "--engine", "python"]) == 0
    assert out.read_bytes().startswith(PNG_MAGIC)


def test_a_large_lts_is_cut_down_to_the_trace_and_its_neighbourhood(tmp_path, capsys):
    from fsmlang.commands._target import load_target
    from fsmlang.report.trace_view import neighbourhood, trace_highlight
    from fsmlang.report.tracefile import read_trace

    spec = _team(tmp_path)
    report = tmp_path / "r.json"
    assert main(["check", str(spec), "-t", "UNSAFE_TEAM", "-f", "json", "-o", str(report)]) == 1
    lts = load_target(spec, "UNSAFE_TEAM").lts
    hl = trace_highlight(lts, read_trace(report, "UNSAFE_TEAM"))
    assert len(hl.edges) == 10 and hl.last == -1
    sub, moved = neighbourhood(lts, hl, 0)
    assert sub.n_states == 10 and moved.numbers[0] == 0 and len(moved.edges) == 10
    wider, _ = neighbourhood(lts, hl, 1)
    assert 10 < wider.n_states <= 100
    assert main(["draw", str(spec), "-t", "UNSAFE_TEAM", "-o", str(tmp_path / "n.svg"),
                 "--trace", str(report), "--engine", "python"]) == 0


def test_a_trace_that_does_not_fit_is_a_usage_error(tmp_path, capsys):
    import json

    spec = tmp_path / "p.fsp"
    spec.write_text("P = (a -> P).\n")
    bad = tmp_path / "t.json"
    bad.write_text(json.dumps({"schema": "fsmlang.trace/1", "target": "P", "check": "deadlock",
                               "message": "", "trace": ["a", "a"], "cycle": [], "steps": []}))
    assert main(["draw", str(spec), "-o", str(tmp_path / "p.svg"), "--trace", str(bad)]) == 0
    spec.write_text("P = (a -> P | zz -> STOP),\nQ = (b -> Q).\n")
    bad.write_text(json.dumps({"schema": "fsmlang.trace/1", "target": "P", "check": "deadlock",
                               "message": "", "trace": ["zz", "a"], "cycle": [], "steps": []}))
    assert main(["draw", str(spec), "-t", "P", "-o", str(tmp_path / "p.svg"), "--trace", str(bad)]) == 2
    assert "the trace does not fit P: step 2, a, is not possible in state STOP" in capsys.readouterr().err
    (tmp_path / "junk.json").write_text("[1, 2]")
    assert main(["draw", str(spec), "-o", str(tmp_path / "p.svg"), "--trace",
                 str(tmp_path / "junk.json")]) == 2
    assert "neither a fsmlang.trace/1 file nor a fsmlang.check/1 report" in capsys.readouterr().err
