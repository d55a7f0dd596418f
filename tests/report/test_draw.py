"""`fsmlang draw`: pictures by Graphviz when installed, by networkx + matplotlib otherwise."""

import shutil
import xml.etree.ElementTree as ET

import pytest

import fsmlang
from fsmlang.cli import main
from fsmlang.diagnostics import UsageError
from fsmlang.report.picture import picture

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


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


def test_jupyter_rich_display_is_an_svg():
    from tests.corpus import SPECS

    svg = fsmlang.compile_lts(SPECS / "hom_for.fsp")._repr_svg_()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and "WANDER" in svg
