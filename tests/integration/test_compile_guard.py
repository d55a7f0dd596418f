"""`fsmlang compile` builds controllers from verified specs only; `python -m fsmlang` is the CLI."""

from __future__ import annotations

import subprocess
import sys

from fsmlang.cli import main

BROKEN = """\
HOM_FOR = OFF,
OFF = (on -> WANDER),
WANDER = (red_visible -> DELIVER_RED | off -> OFF),
DELIVER_RED = (close_to_red_bin -> STOP).
"""


def test_a_spec_whose_check_fails_is_refused_and_nothing_written(tmp_path, capsys):
    spec = tmp_path / "broken.fsp"
    spec.write_text(BROKEN)
    out = tmp_path / "c.py"
    assert main(["compile", str(spec), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"fsmlang compile: HOM_FOR fails `fsmlang check {spec} -t HOM_FOR`:\n" in err
    assert "  Trace to DEADLOCK: (line 4)\n      on\n      red_visible\n      close_to_red_bin\n" in err
    assert err.rstrip().endswith("refusing to compile an unverified controller; fix the spec, or "
                                 "pass --allow-unsafe to compile it anyway")
    assert not out.exists()


def test_allow_unsafe_writes_it_and_says_what_fails(tmp_path, capsys):
    spec = tmp_path / "broken.fsp"
    spec.write_text(BROKEN)
    out = tmp_path / "c.py"
    assert main(["compile", str(spec), "-o", str(out), "--allow-unsafe"]) == 0
    err = capsys.readouterr().err
    assert "Trace to DEADLOCK:" in err and "compiling it anyway (--allow-unsafe)" in err
    assert "class" in out.read_text() or "def " in out.read_text()


def test_a_verified_spec_compiles_quietly(tmp_path, capsys):
    spec = tmp_path / "ok.fsp"
    spec.write_text(BROKEN.replace("STOP", "WANDER"))
    assert main(["compile", str(spec), "-o", str(tmp_path / "c.py")]) == 0
    assert capsys.readouterr().err.startswith("fsmlang compile: wrote ")


def test_python_dash_m_fsmlang_runs_the_cli():
    r = subprocess.run([sys.executable, "-m", "fsmlang", "--version"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0 and r.stdout.startswith("fsmlang ")


def test_a_missing_optional_dependency_names_the_extra(monkeypatch, tmp_path, capsys):
    """A light install (`fsmlang[check]`) leaves matplotlib out: drawing without Graphviz says so."""
    import fsmlang.report.picture as picture

    def no_matplotlib(*args, **kwargs):
        raise ModuleNotFoundError("No module named 'matplotlib'", name="matplotlib")

    monkeypatch.setattr(picture, "draw_with_matplotlib", no_matplotlib)
    spec = tmp_path / "p.fsp"
    spec.write_text("P = (a -> P).\n")
    assert main(["draw", str(spec), "-o", str(tmp_path / "p.png"), "--engine", "python"]) == 2
    assert capsys.readouterr().err == ("fsmlang draw: error: this needs matplotlib, which is not "
                                       "installed: pip install 'fsmlang[pictures]' (or 'fsmlang[all]')\n")
