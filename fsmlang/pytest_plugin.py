"""pytest plugin: FSP specifications (`*.fsp`, `*.lts`) as tests, one per target, when a project asks.

It is opt-in, as pytest-mypy and pytest-ruff are: nothing is collected unless the run says
`pytest --fsmlang` (every matching file pytest visits) or the ini file names `fsmlang_paths`
(only files below those folders or equal to those files, relative to the ini file's folder). So a
project that merely has fsmlang installed never gets an unrelated `.fsp` fixture as a failing test.

A target's test fails when `fsmlang check` reports an error on it (or a warning, with
`fsmlang_strict = true`); the failure shows each finding with its position and trace in LTSA's words.
A file that does not compile is one failing item showing the diagnostics. `--no-fsmlang` (or
`-p no:fsmlang`) switches it off for one run whatever the ini says; `fsmlang_patterns` chooses the
file names (glob patterns matched against names).
"""

from __future__ import annotations

from fnmatch import fnmatch
from pathlib import Path

import pytest

DEFAULT_PATTERNS = ["*.fsp", "*.lts"]


def pytest_addoption(parser: pytest.Parser) -> None:
    """The plugin's command-line switches and ini options."""
    group = parser.getgroup("fsmlang", "FSP specifications checked by fsmlang")
    group.addoption("--fsmlang", action="store_true", default=False,
                    help="collect FSP specifications (*.fsp, *.lts) as tests, one per target")
    group.addoption("--no-fsmlang", action="store_true", default=False,
                    help="do not collect FSP specifications, whatever the ini file says")
    parser.addini("fsmlang_paths", type="paths", default=[],
                  help="collect the FSP specifications below these folders (or these files); "
                       "naming any switches the plugin on")
    parser.addini("fsmlang_patterns", type="args", default=DEFAULT_PATTERNS,
                  help="file name patterns of FSP specifications (default: *.fsp *.lts)")
    parser.addini("fsmlang_strict", type="bool", default=False,
                  help="warnings fail a target too, as with `fsmlang check --strict`")


def _chosen(config: pytest.Config, file_path: Path) -> bool:
    """Whether this run collects `file_path`: asked for with --fsmlang, or below fsmlang_paths."""
    if config.getoption("no_fsmlang"):
        return False
    if config.getoption("fsmlang"):
        return True
    roots = [Path(p).resolve() for p in config.getini("fsmlang_paths")]
    if not roots:
        return False
    here = file_path.resolve()
    return any(here == r or r in here.parents for r in roots)


def pytest_collect_file(file_path: Path, parent: pytest.Collector):
    """An FspFile for each chosen file whose name matches `fsmlang_patterns`."""
    config = parent.config
    if not any(fnmatch(file_path.name, pattern) for pattern in config.getini("fsmlang_patterns")):
        return None
    if not _chosen(config, file_path):
        return None
    return FspFile.from_parent(parent, path=file_path)


class FspCheckFailed(Exception):
    """A target's check found errors; carries the lines to show."""


class FspFile(pytest.File):
    """One specification: checked once at collection, one item per target."""

    def collect(self):
        """Items for the file's diagnostics (when it does not compile) and for each target."""
        from . import check_paths
        from .analysis.findings import FileResult
        from .diagnostics import FsmlangError, Span, UsageError, error

        strict = bool(self.config.getini("fsmlang_strict"))
        try:  # the rules come from [tool.fsmlang] / fsmlang.toml above the file, as for `check`
            results = check_paths([str(self.path)], strict=strict)
        except FsmlangError as e:  # a file that cannot even be read is one failing item
            results = [FileResult(str(self.path), None, e.diagnostics, ())]
        except UsageError as e:  # a configuration naming an unknown rule fails the file, clearly
            results = [FileResult(str(self.path), None,
                                  (error("config", str(e), Span.unknown(str(self.path))),), ())]
        for fr in results:
            if fr.diagnostics:
                yield FspDiagnosticsItem.from_parent(self, name="compile", file_result=fr,
                                                     strict=strict)
            for t in fr.targets:
                yield FspTargetItem.from_parent(self, name=t.name, file_result=fr, target=t,
                                                strict=strict)


class FspDiagnosticsItem(pytest.Item):
    """The file itself: fails when it has error diagnostics, showing them with caret lines."""

    def __init__(self, *, file_result, strict: bool = False, **kwargs):
        super().__init__(**kwargs)
        self.file_result = file_result
        self.strict = strict

    def runtest(self) -> None:
        from .report.text import diagnostic_text

        fr = self.file_result
        warned = self.strict and any(d.severity == "warning" for d in fr.diagnostics)
        if fr.has_errors or warned:  # as `fsmlang check --strict` exits 1 on warnings
            raise FspCheckFailed([diagnostic_text(d, fr) for d in fr.diagnostics])

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, FspCheckFailed):
            return "\n".join(excinfo.value.args[0])
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, 0, f"fsmlang: {self.path.name} compiles"


class FspTargetItem(pytest.Item):
    """One target (process or composite) of a specification and its findings."""

    def __init__(self, *, file_result, target, strict: bool, **kwargs):
        super().__init__(**kwargs)
        self.file_result = file_result
        self.target = target
        self.strict = strict

    def _failing(self):
        return [f for f in self.target.findings
                if f.severity == "error" or (self.strict and f.severity == "warning")]

    def runtest(self) -> None:
        from .report.text import finding_lines, grouped_findings, more_findings

        failing = self._failing()
        if not failing:
            return
        t, path = self.target, self.file_result.path
        head = (f"fsmlang check: {t.name} ({t.kind}) in {path}: {t.states} states, "
                f"{t.transitions} transitions")
        lines = [head]
        for f, n in grouped_findings(failing):  # one of a kind on one line, with the count
            span = f.span if f.span is not None and f.span.line > 0 else t.span
            where = f"{path}:{span.line}:{span.column}" if span and span.line > 0 else path
            lines.append(f"{where}: {f.severity}: {f.check}: {f.message}")  # f.check: its rule code
            lines += [f"    {line}" for line in finding_lines(f)]
            if n > 1:
                lines.append(f"  {more_findings(f, n, f'fsmlang check {path} --all lists each')}")
        raise FspCheckFailed(lines)

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, FspCheckFailed):
            return "\n".join(excinfo.value.args[0])
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        line = self.target.span.line - 1 if self.target.span and self.target.span.line > 0 else 0
        return self.path, line, f"fsmlang: {self.target.name}"
