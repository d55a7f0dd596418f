"""Source positions, diagnostics and the error hierarchy: how fsmlang says what is wrong and where."""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import field

from .records import record, seal

MAX_WORD = 200  # [characters] a longer word in a message (a quoted name, a state) is cut
_KEPT = 60  # [characters] of a cut word's start that a message keeps
_LONG_WORD = re.compile(rf"\S{{{MAX_WORD + 1},}}")


def readable(text: str) -> str:
    """`text` with each word longer than MAX_WORD characters cut to its start and its length
    (`'AAAA...(1,000,000 characters)'`), its closing quote or bracket kept: a 1 MB identifier
    quoted in a message would otherwise be echoed whole by every report and editor."""
    return _LONG_WORD.sub(_cut_word, text) if len(text) > MAX_WORD else text


def _cut_word(m: re.Match) -> str:
    word = m.group()
    start, end = 0, len(word)
    while start < 3 and not word[start].isalnum():  # up to 3 opening marks: ', (, ['
        start += 1
    while end > len(word) - 3 and not word[end - 1].isalnum():  # and closing ones: '), ';
        end -= 1
    return f"{word[:start + _KEPT]}...({end - start:,} characters){word[end:]}"


@record(order=True, slots=True)
class Span:
    """A region of a source file: 1-based line and column, end exclusive in column."""

    line: int
    column: int
    end_line: int
    end_column: int
    path: str = field(default="<string>", compare=False)

    @staticmethod
    def unknown(path: str = "<string>") -> Span:
        """A span for things that have no place in the text (generated or built in)."""
        return Span(0, 0, 0, 0, path)

    def __str__(self) -> str:
        if self.line <= 0:  # a whole-file message (unreadable, missing): no position to name
            return self.path
        return f"{self.path}:{self.line}:{self.column}"


@record
class Diagnostic:
    """One message about the input: severity, its rule's code (fsmlang.rules), the text, where, a hint."""

    severity: str  # "error" | "warning" | "note"
    code: str  # a code of fsmlang.rules.RULES (tests/test_rules.py checks every one the package uses)
    message: str
    span: Span
    hint: str | None = None

    def __post_init__(self) -> None:
        # every output (text, JSON, SARIF, JUnit, the LSP, the studio) reads these: cut here, once
        if len(self.message) > MAX_WORD:
            object.__setattr__(self, "message", readable(self.message))
        if self.hint is not None and len(self.hint) > MAX_WORD:
            object.__setattr__(self, "hint", readable(self.hint))

    def to_json(self) -> dict:
        """The diagnostic as the `fsmlang.check/1` JSON report shapes it."""
        return {
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "line": self.span.line,
            "column": self.span.column,
            "end_line": self.span.end_line,
            "end_column": self.span.end_column,
            **({"hint": self.hint} if self.hint else {}),
        }


seal(__name__)  # the records above get their methods, made at once


class FsmlangError(Exception):
    """Base of every error fsmlang raises on purpose: invalid input or misuse, never a bug.

    `source` is the text the diagnostics point into, when known (for caret lines); the loader sets it
    on its way out, so code deep in the front end need not carry the text.
    """

    source: str | None

    def __init__(self, diagnostics: Sequence[Diagnostic], source: str | None = None):
        self.diagnostics = tuple(diagnostics)
        self.source = source
        super().__init__("\n".join(f"{d.span}: {d.severity}: {d.message}" for d in self.diagnostics))


class SourceError(FsmlangError):
    """The file cannot be read as FSP text (not UTF-8, binary, empty)."""


class FspSyntaxError(FsmlangError):
    """The text does not follow the FSP grammar; carries the first error only."""


class FspSemanticError(FsmlangError):
    """The text parses but means nothing: undefined names, bad ranges, division by zero, ..."""


class StateExplosionError(FsmlangError):
    """A state space grew past the configured limit."""


class EnvironmentFailure(Exception):
    """The machine could not do what was asked (memory, disk, a cluster): exit 4, not a bug."""


class ControllerSpecError(FsmlangError):
    """The LTS cannot be run as a controller: it is nondeterministic, moves silently, or reaches ERROR."""


class UsageError(Exception):
    """The command line or an API call is wrong (unknown target, bad option)."""


def error(code: str, message: str, span: Span, hint: str | None = None) -> Diagnostic:
    """Shorthand for an error diagnostic."""
    return Diagnostic("error", code, message, span, hint)


def warning(code: str, message: str, span: Span, hint: str | None = None) -> Diagnostic:
    """Shorthand for a warning diagnostic."""
    return Diagnostic("warning", code, message, span, hint)


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A 'did you mean' hint naming the closest candidate, or None when nothing is close."""
    import difflib  # only when a name is unknown: not on every start

    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


_LINE_BREAKS = re.compile("\r\n|[\r\u2028\u2029\x85]")


def grouped(diagnostics: Iterable[Diagnostic]) -> list[tuple[Diagnostic, int]]:
    """Each diagnostic that starts a run of its kind (severity, code, place, hint) with the run's size,
    in order of first appearance: a composite's 192 states that each reach ERROR at one definition
    are one error said once with its count, not 768 lines."""
    groups: dict[tuple, list] = {}
    for d in diagnostics:
        key = (d.severity, d.code, d.span.path, d.span.line, d.span.column, d.hint)
        groups.setdefault(key, [d, 0])[1] += 1
    return [(first, n) for first, n in groups.values()]


def more_like_it(d: Diagnostic, n: int, how: str = "--all prints each") -> str:
    """The line after the first of `n` diagnostics of one kind at one place: how many more, and
    how to see them."""
    return f"  ... and {n - 1:,} more {d.code} {d.severity}s at this place ({how})"


def normalise_newlines(text: str) -> str:
    """CRLF, a lone CR and the Unicode line separators as '\\n', so that the parser, every verb and
    the caret rendering count lines alike (a form feed stays blank space, as in LTSA's lexer)."""
    return _LINE_BREAKS.sub("\n", text) if ("\r" in text or not text.isascii()) else text


def render(diagnostic: Diagnostic, source: str | None = None) -> str:
    """`path:line:col: severity: message`, then the source line with a caret under the span and the hint."""
    d = diagnostic
    out = [f"{d.span}: {d.severity}: {d.message}"]
    if source is not None and d.span.line > 0:
        lines = normalise_newlines(source).split("\n")
        if d.span.line <= len(lines):
            text = lines[d.span.line - 1].expandtabs(1)
            if len(text) > 200:  # keep the caret readable on generated one-line files
                start = max(0, d.span.column - 100)
                text = text[start:start + 200]
                col = d.span.column - start
            else:
                col = d.span.column
            width = 1
            if d.span.end_line == d.span.line and d.span.end_column > d.span.column:
                width = d.span.end_column - d.span.column
            width = max(1, min(width, len(text) - col + 2))
            out.append(f"    {text}")
            out.append("    " + " " * (col - 1) + "^" * width)
    if d.hint:
        out.append(f"  hint: {d.hint}")
    return "\n".join(out)
