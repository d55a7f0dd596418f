"""CI runs exactly the README's set-up-and-test command, and it prints the 20 slowest tests."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_test_command() -> str:
    """The README's one indented command that creates the venv and runs pytest."""
    lines = [line.strip() for line in (ROOT / "README.md").read_text().splitlines()
             if line.startswith("    ") and "-m pytest" in line]
    assert len(lines) == 1, lines
    return lines[0]


def ci_test_command() -> str:
    """The command line of .ci/run that runs pytest."""
    lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()
             if "-m pytest" in line and not line.lstrip().startswith("#")]
    assert len(lines) == 1, lines
    return lines[0]


def test_ci_runs_the_readme_command():
    assert ci_test_command() == readme_test_command()


def test_the_test_command_prints_the_twenty_slowest_tests():
    pytest_args = readme_test_command().split("-m pytest", 1)[1].split()
    assert "--durations=20" in pytest_args
