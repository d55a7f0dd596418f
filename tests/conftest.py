"""Test-wide set-up."""

# C extensions cannot be loaded twice in one process, and pytester's in-process runs (the plugin
# tests) drop modules first imported inside them: import the compiled dependencies up front.
import numpy  # noqa: F401
import pytest  # noqa: E402
import scipy.sparse.csgraph  # noqa: F401


@pytest.fixture
def cli(capsys):
    """cli(*argv) -> (exit code, stdout, stderr): the CLI run in-process, its output captured."""
    from fsmlang.cli import main

    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err
    return run
