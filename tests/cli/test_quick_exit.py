"""`fsmlang check` run as the console program ends without freeing the spec it loaded (cli._exit_now):
what it prints, writes and exits with is what main() gives in-process, and atexit functions still run."""

import contextlib
import io
import subprocess
import sys

import pytest

from fsmlang.check import check_file
from fsmlang.cli import main

SPECS = {"clean": "P = (a -> b -> P | c -> P).\n", "deadlock": "P = (a -> STOP).\n",
         "bad": "P = (a -> ).\n"}


def _in_process(args: list[str]) -> tuple[int, str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        code = main(args)
    return code, out.getvalue()


@pytest.mark.parametrize("name", SPECS)
def test_the_console_program_prints_and_exits_as_main_returns(tmp_path, name):
    spec = tmp_path / f"{name}.fsp"
    spec.write_text(SPECS[name])
    code, text = _in_process(["check", str(spec)])
    done = subprocess.run([sys.executable, "-m", "fsmlang.cli", "check", str(spec)],
                          capture_output=True, text=True)
    assert (done.returncode, done.stdout) == (code, text)
    assert code == {"clean": 0, "deadlock": 1, "bad": 2}[name]


def test_the_report_file_is_written_and_atexit_functions_run(tmp_path):
    spec = tmp_path / "p.fsp"
    spec.write_text(SPECS["deadlock"])
    report = tmp_path / "report.json"
    probe = ("import atexit, sys\n"
             "atexit.register(lambda: print('atexit ran', file=sys.stderr))\n"
             "from fsmlang.cli import main\n"
             f"sys.argv = ['fsmlang', 'check', '-f', 'json', '-o', {str(report)!r}, {str(spec)!r}]\n"
             "sys.exit(main())\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert done.returncode == 1 and "atexit ran" in done.stderr
    code, _ = _in_process(["check", "-f", "json", "-o", str(tmp_path / "again.json"), str(spec)])
    assert code == 1
    assert report.read_text() == (tmp_path / "again.json").read_text()


def test_check_file_keeps_the_last_spec_only(tmp_path):
    keep: list = []
    for k in range(3):
        spec = tmp_path / f"p{k}.fsp"
        spec.write_text(f"P{k} = (a -> P{k}).\n")
        assert not check_file(str(spec), keep=keep).has_errors
        assert [loaded.path for loaded in keep] == [str(spec)]


def test_the_loaded_spec_is_never_freed_when_the_console_program_ends(tmp_path):
    spec = tmp_path / "p.fsp"
    spec.write_text(SPECS["clean"])
    probe = ("import sys, weakref\n"
             "import fsmlang.check as check\n"
             "load, refs = check.load, []\n"
             "def watched(path):\n"
             "    loaded = load(path)\n"
             "    refs.append(weakref.ref(loaded.program, lambda _: print('freed', file=sys.stderr)))\n"
             "    return loaded\n"
             "check.load = watched\n"
             "from fsmlang.cli import main\n"
             f"sys.argv = ['fsmlang', 'check', {str(spec)!r}]\n"
             "sys.exit(main())\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert done.returncode == 0 and "freed" not in done.stderr
    # in-process, main(argv) leaves nothing behind: the spec is freed when the check is done
    inproc = probe.replace("sys.argv = ['fsmlang', 'check', ", "sys.exit(main(['check', ")
    inproc = inproc.replace("]\nsys.exit(main())\n", "]))\n")
    done = subprocess.run([sys.executable, "-c", inproc], capture_output=True, text=True)
    assert done.returncode == 0 and "freed" in done.stderr
