"""Helpers for the robustness tests: run the CLI in-process and capture its exit code and output."""

import pytest

from fsmlang.cli import main


@pytest.fixture
def cli(capsys):
    """cli(*argv) -> (exit code, stdout, stderr)."""
    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err
    return run
