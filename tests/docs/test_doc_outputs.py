"""Every command output the docs show is a real run: each console block of docs/*.md and README.md
is run and its output compared (the convention: tests/docs/doc_blocks.py)."""

from __future__ import annotations

import doctest
import io
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from .doc_blocks import Block, blocks

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted(ROOT.glob("docs/*.md")) + [ROOT / "README.md"]
NUMBER = re.compile(r"-?\d+(?:,\d{3})*(?:\.\d+)?(?:e[-+]?\d+)?")
TIMEOUT = 120  # [s] one command


def session(tmp_path: Path) -> Path:
    """A folder that reads like the repository root (links to its top-level entries, `../shared`
    beside it) where the page's commands write their files."""
    here = tmp_path / "session"
    here.mkdir()
    for entry in ROOT.iterdir():
        if entry.name not in (".git", ".venv") and not entry.name.startswith(".pytest"):
            (here / entry.name).symlink_to(entry)
    (tmp_path / "shared").symlink_to(ROOT.parent / "shared")
    return here


def environment() -> dict[str, str]:
    """This interpreter's bin first on PATH (`fsmlang`, `python3`), unbuffered, a plain terminal."""
    bin_dir = str(Path(sys.executable).parent)
    return {**os.environ, "PATH": bin_dir + os.pathsep + os.environ.get("PATH", ""),
            "PYTHONUNBUFFERED": "1", "COLUMNS": "80", "NO_COLOR": "1", "TERM": "dumb"}


def run(command: str, cwd: Path, env: dict[str, str]) -> tuple[int, list[str]]:
    """(exit code, output lines) of `command` in bash, standard error merged as a terminal shows it."""
    try:
        done = subprocess.run(["bash", "-c", command], check=False, cwd=cwd, env=env,
                              stdin=subprocess.DEVNULL,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return -1, [f"(no answer within {TIMEOUT} s)"]
    return done.returncode, done.stdout.rstrip("\n").split("\n") if done.stdout.strip() else []


def same_line(expected: str, got: str, tol: float | None) -> bool:
    """A line as shown against a line as printed: equal, or with numbers within `tol`."""
    if expected.rstrip() == got.rstrip():
        return True
    if tol is None:
        return False
    if NUMBER.split(expected.rstrip()) != NUMBER.split(got.rstrip()):
        return False
    for a, b in zip(NUMBER.findall(expected), NUMBER.findall(got)):
        x, y = float(a.replace(",", "")), float(b.replace(",", ""))
        if abs(x - y) > tol * max(1.0, abs(x)):
            return False
    return True


def matches(expected: list[str], got: list[str], tol: float | None) -> bool:
    """Whether `got` is `expected`, a line `...` standing for any number of lines."""
    if not expected:
        return not got
    if expected[0].strip() == "...":
        return any(matches(expected[1:], got[k:], tol) for k in range(len(got) + 1))
    return bool(got) and same_line(expected[0], got[0], tol) and matches(expected[1:], got[1:], tol)


def write_in_session(here: Path, name: str, text: str) -> None:
    """Write the session's file `name`: a link to the repository's file of that name is replaced,
    never written through (the page's files never touch the repository)."""
    target = here / name
    assert target.parent.resolve().is_relative_to(here.resolve()), f"{name}: outside the session"
    if target.is_symlink():
        target.unlink()
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")


def repository_status() -> str:
    """`git status` of the repository, to show that a page's commands changed nothing in it."""
    done = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT,
                          capture_output=True, text=True, check=False)
    return done.stdout


def python_session(block: Block, here: Path) -> list[str]:
    """The failures of a `>>> ` block run as a doctest in folder `here` (none: it is a real run)."""
    parser, report = doctest.DocTestParser(), io.StringIO()
    test = parser.get_doctest(block.text, {}, f"{block.page}:{block.line}", block.page, block.line)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    cwd = os.getcwd()
    os.chdir(here)
    try:
        failed = runner.run(test, out=report.write).failed
    finally:
        os.chdir(cwd)
    return [report.getvalue()] if failed else []


def prepare(block: Block, here: Path, env: dict[str, str]) -> list[str]:
    """Run the block's set-up commands, then write its files; what failed."""
    problems = []
    for command in block.options.get("run", []):
        setup, lines = run(command, here, env)
        if setup != 0:
            problems.append(f"{block.page}:{block.line}: set-up {command!r} exited {setup}: "
                            + "\n".join(lines))
    files = {**block.hidden, **{name: block.text for name in block.options.get("file", [])}}
    for name, text in files.items():
        write_in_session(here, name, text + "\n")
    return problems


def tolerance(block: Block) -> float | None:
    """The block's float tolerance (floats=TOL), or None: exact."""
    floats = block.options.get("floats")
    return float(floats[0]) if floats else None


def produced(block: Block, here: Path, env: dict[str, str]) -> list[str]:
    """Whether each produced-by command prints the block's paragraph; what differs."""
    problems = []
    for command in block.options.get("produced-by", []):
        _, got = run(command, here, env)
        if not matches(block.text.split("\n"), got, tolerance(block)):
            problems.append(f"{block.page}:{block.line}: produced by {command}\n--- the page "
                            f"shows\n{block.text}\n--- the command printed\n" + "\n".join(got))
    return problems


def console(block: Block, here: Path, env: dict[str, str], code: int) -> tuple[list[str], int]:
    """Run a console block's commands; (what differs, the last exit code, for `echo $?`)."""
    problems = []
    for command, expected in block.commands():
        if command.strip() == "echo $?":
            got = [str(code)]
        else:
            code, got = run(command, here, env)
        if not matches(expected, got, tolerance(block)):
            problems.append(f"{block.page}:{block.line}: $ {command}\n--- the page shows\n"
                            + "\n".join(expected) + "\n--- the run printed\n" + "\n".join(got))
    return problems, code


def differences(page: Path, tmp_path: Path) -> list[str]:
    """What differs between the page's blocks and a run of their commands, in page order."""
    here, env, problems = session(tmp_path), environment(), []
    before, code = repository_status(), 0
    for block in blocks(page, ROOT):
        if "checked-by" in block.options:
            problems += [f"{block.page}:{block.line}: checked-by {path}: no such file"
                         for path in block.options["checked-by"] if not (ROOT / path).exists()]
            continue
        problems += prepare(block, here, env) + produced(block, here, env)
        problems += [f"{block.page}:{block.line}: not the text of {path}"
                     for path in block.options.get("same-as", [])
                     if block.text.strip() != (ROOT / path).read_text(encoding="utf-8").strip()]
        if {"file", "shows", "same-as"} & set(block.options):
            continue
        if block.is_python:
            problems += python_session(block, here)
        elif block.is_console:
            found, code = console(block, here, env, code)
            problems += found
    if repository_status() != before:
        problems.append(f"{page.name}: its commands changed the repository:\n{repository_status()}")
    return problems


def _has_console_blocks(page: Path) -> bool:
    return any(b.is_console or b.is_python or b.options for b in blocks(page, ROOT))


@pytest.mark.parametrize("page", [p for p in PAGES if _has_console_blocks(p)],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_the_page_shows_real_runs(page, tmp_path):
    problems = differences(page, tmp_path)
    assert not problems, "\n\n".join(problems)


def test_the_convention_is_read_as_documented(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("Text.\n\n<!-- doc: file=a.txt -->\n```\nhello\n```\n\n<!-- doc: file=c.txt\nc\n-->\n"
                    "<!-- doc: run=\"cp a.txt b.txt\" floats=0.01 -->\n```console\n$ cat b.txt\n"
                    "hello\n$ echo 1.004; echo x; echo y\n1.0\n...\n$ echo $?\n0\n```\n\n"
                    "    $ printf 'a\\nb\\n'\n    a\n    ...\n", encoding="utf-8")
    found = blocks(page, tmp_path)
    assert [(b.line, b.is_console, b.options) for b in found] == [
        (5, False, {"file": ["a.txt"]}),
        (13, True, {"run": ["cp a.txt b.txt"], "floats": ["0.01"]}),
        (22, True, {})]
    assert found[1].hidden == {"c.txt": "c"}
    assert found[1].commands()[1] == ("echo 1.004; echo x; echo y", ["1.0", "..."])
    assert matches(["1.0", "..."], ["1.004", "x", "y"], 0.01)
    assert not matches(["1.0"], ["1.02"], 0.01) and not matches(["a", "b"], ["a"], None)


def test_a_stale_output_a_failed_set_up_and_a_missing_producer_are_reported(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- doc: file=p.fsp\nP = (a -> P).\n-->\n\n    $ fsmlang check p.fsp\n"
                    "    == p.fsp\n    P (process): 2 states, 1 transition\n    ...\n\n"
                    "<!-- doc: run=false -->\n```\n$ echo ok\nok\n```\n\n"
                    "<!-- doc: checked-by=benchmarks/no_such_bench.py -->\n```\n$ slow\n```\n",
                    encoding="utf-8")
    (tmp_path / "work").mkdir()
    problems = differences(page, tmp_path / "work")
    assert len(problems) == 3, problems
    assert "P (process): 1 state, 1 transition" in problems[0]  # what the run printed
    assert "set-up 'false' exited 1" in problems[1]
    assert "checked-by benchmarks/no_such_bench.py: no such file" in problems[2]


def test_a_page_s_file_replaces_the_repository_s_link_and_leaves_the_repository_alone(tmp_path):
    readme = (ROOT / "README.md").read_bytes()
    page = tmp_path / "page.md"
    page.write_text("<!-- doc: file=README.md\nmine\n-->\n```\n$ cat README.md\nmine\n```\n",
                    encoding="utf-8")
    (tmp_path / "work").mkdir()
    assert differences(page, tmp_path / "work") == []
    assert (ROOT / "README.md").read_bytes() == readme


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_bare_block_is_a_session_or_says_what_it_is(page):
    unchecked = [f"{b.page}:{b.line}" for b in blocks(page, ROOT)
                 if b.language == "" and not (b.is_console or b.is_python or b.options)]
    assert not unchecked, f"blocks without a language, a $ or >>> prompt or a doc marker: {unchecked}"


def test_a_shown_file_that_is_not_the_repository_s_is_reported(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- doc: same-as=specs/hom_for.fsp -->\n```\nHOM_FOR = STOP.\n```\n",
                    encoding="utf-8")
    (tmp_path / "work").mkdir()
    assert differences(page, tmp_path / "work") == ["page.md:3: not the text of specs/hom_for.fsp"]
