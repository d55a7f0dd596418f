"""The tree stays clean under the project's ruff rules (pyproject.toml), as generated code must."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_passes_on_the_tree():
    ruff = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    if not Path(ruff).exists():
        pytest.skip("ruff is not installed (it comes with the [test] extra)")
    result = subprocess.run([ruff, "check", "fsmlang", "tests", "benchmarks"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


def _ruff_on(source: str, filename: str) -> subprocess.CompletedProcess:
    """ruff, with the project's settings, on `source` as if it were the file `filename`."""
    ruff = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    return subprocess.run([ruff, "check", "--stdin-filename", filename, "-"], input=source, cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def _branchy(n: int) -> str:
    """A function of McCabe complexity n + 1 (n `if`s in a row)."""
    body = "".join(f"    if x == {k}:\n        return {k}\n" for k in range(n))
    return f'def f(x: int) -> int:\n    """A function with {n} branches."""\n{body}    return -1\n'


def test_a_function_over_complexity_15_is_refused():
    """The rule of ../shared/design.md ("functions a reader can hold") is ruff's C901 at 15 on
    every module, the fast parser's included."""
    assert _ruff_on(_branchy(14), "fsmlang/new_module.py").returncode == 0  # complexity 15
    over = _ruff_on(_branchy(15), "fsmlang/new_module.py")  # complexity 16
    assert over.returncode == 1 and "C901 `f` is too complex (16 > 15)" in over.stdout, over.stdout
    assert _ruff_on(_branchy(15), "tests/test_new.py").returncode == 1
    assert _ruff_on(_branchy(15), "fsmlang/syntax/scan.py").returncode == 1
