"""The package's architecture as checked facts: the layer contract and type checking of the public API."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(tool: str, *args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """Run a console tool installed beside this interpreter (the [test] extra installs both)."""
    exe = Path(sys.executable).with_name(tool)
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_imports_follow_the_layer_contract():
    # pyproject.toml's [tool.importlinter]: imports point down the layers, named exceptions only
    result = _run("lint-imports", "--no-cache")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "broken" not in result.stdout.split("Contracts:")[-1].split("\n")[0].replace("0 broken", "")
    assert "Warnings" not in result.stdout, result.stdout  # e.g. a deprecated option name


def test_subpackages_have_their_own_exhaustive_layers():
    # inside sim/, sim/tasks/ and report/ the order is checked too, every module in a layer (issue 29 §5)
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib

    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]
    inner = {c["containers"][0]: c for c in contracts if c["type"] == "layers" and "containers" in c}
    assert {"fsmlang.sim", "fsmlang.sim.tasks", "fsmlang.report"} <= set(inner)
    for package, contract in inner.items():
        listed = {m.strip() for layer in contract["layers"] for m in layer.replace(":", "|").split("|")}
        folder = ROOT.joinpath(*package.split("."))
        children = {p.stem for p in folder.glob("*.py") if p.stem != "__init__"}
        children |= {p.parent.name for p in folder.glob("*/__init__.py")}
        assert contract["exhaustive"] is True and listed == children, package


def test_public_api_type_checks(tmp_path):
    result = _run("mypy", "--cache-dir", str(tmp_path / "mypy-cache"))
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_is_marked_typed():
    assert (ROOT / "fsmlang" / "py.typed").is_file()
