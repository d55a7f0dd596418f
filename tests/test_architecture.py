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


def test_public_api_type_checks(tmp_path):
    result = _run("mypy", "--cache-dir", str(tmp_path / "mypy-cache"))
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_is_marked_typed():
    assert (ROOT / "fsmlang" / "py.typed").is_file()
