"""A non-editable install, run from another folder, has every file the package reads (package data).

The tree is copied (so the build leaves nothing in the worktree), installed with `pip install
--no-deps --no-build-isolation` into a fresh venv that sees this venv's dependencies through a .pth
line, and its console script is run where no fsmlang source is: each task's default simulation (the
shipped specs), check, table and the grammar the parser loads.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from fsmlang.sim.tasks.registry import TASK_NAMES

ROOT = Path(__file__).resolve().parents[2]
SPEC = "P = (a -> b -> P).\nQ = (b -> STOP).\n||S = (P || Q).\n"
# files of fsmlang/ that the package never reads at run time, so an install need not carry them
NOT_READ = {"studio/refresh_vendor.sh": "the maintainer's script that fetches the vendored files"}
# what a build makes from the sources (the compiled parser: C files and extension modules), which
# an install makes again or goes without (lark's parser alone is the fallback)
BUILT = ("*.so", "*.c")


def _run(cmd: list[str], cwd: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> tuple[Path, Path, dict]:
    """(the installed fsmlang script, a folder without sources, the environment to run it in)."""
    base = tmp_path_factory.mktemp("install")
    src = base / "src"
    shutil.copytree(ROOT / "fsmlang", src / "fsmlang",
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc", *BUILT))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    venv = base / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = Path(_run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                        base, dict(os.environ)).stdout.strip())
    # this venv's packages (lark, numpy, setuptools...) are the new one's dependencies; a .pth
    # line adds the folder without running its own .pth files (so not this venv's editable fsmlang)
    (purelib / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n", encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    done = _run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps",
                 "--no-build-isolation", "--no-index", str(src)], base, env)
    assert done.returncode == 0, done.stderr
    elsewhere = base / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "s.fsp").write_text(SPEC, encoding="utf-8")
    shutil.rmtree(src)  # nothing of the tree is left to be read by accident
    return venv / "bin" / "fsmlang", elsewhere, env


def test_every_file_of_the_package_is_installed(installed):
    script, cwd, env = installed
    where = _run([str(script.with_name("python")), "-c",
                  "import fsmlang, pathlib; print(pathlib.Path(fsmlang.__file__).parent)"], cwd, env)
    package = Path(where.stdout.strip())
    tree = {p.relative_to(ROOT / "fsmlang").as_posix() for p in (ROOT / "fsmlang").rglob("*")
            if p.is_file() and "__pycache__" not in p.parts
            and not any(p.match(pattern) for pattern in BUILT)}
    missing = sorted(f for f in tree - set(NOT_READ) if not (package / f).is_file())
    assert not missing


def test_the_installed_package_is_the_copy_not_the_tree(installed):
    script, cwd, env = installed
    where = _run([str(script.with_name("python")), "-c", "import fsmlang; print(fsmlang.__file__)"],
                 cwd, env)
    assert Path(where.stdout.strip()).is_relative_to(script.parents[1]), where.stdout


@pytest.mark.parametrize("task", TASK_NAMES)
def test_every_task_simulates_with_its_shipped_specs(installed, task):
    script, cwd, env = installed
    done = _run([str(script), "simulate", task, "--steps", "5", "--out", str(cwd / task)], cwd, env)
    assert done.returncode == 0, done.stderr
    assert (cwd / task).is_dir()


def test_check_and_table_read_the_grammar(installed):
    script, cwd, env = installed
    check = _run([str(script), "check", "s.fsp"], cwd, env)
    assert check.returncode == 1 and "Trace to DEADLOCK:" in check.stdout, check.stdout + check.stderr
    table = _run([str(script), "table", "s.fsp"], cwd, env)
    assert table.returncode == 0 and "S" in table.stdout, table.stderr
