"""One version of a document checked: its index, its loaded program (when it parses) and its problems."""

from __future__ import annotations

import gc
from collections.abc import Callable
from dataclasses import dataclass, field

from ..diagnostics import FsmlangError, UsageError
from ..loading import Loaded
from .compiled import CompiledProcesses
from .incremental import ChunkCache
from .index import Index, Lines, lines_of
from .problems import Problem, problems_of

# Stops the static pass between its phases when a newer version of the text has arrived.
Cancelled = Callable[[], bool]


class Superseded(Exception):
    """The text changed while it was being checked; the result would be thrown away."""


@dataclass
class Analysis:
    """What the server knows about one version of one document."""

    path: str
    text: str
    # made after the static checks, which need only `lines` (the server sets it before requests
    # see the analysis)
    index: Index | None = None
    loaded: Loaded | None = None  # None while the text does not parse or index
    problems: list[Problem] = field(default_factory=list)
    lines: Lines = field(default=None)  # type: ignore[assignment]  # (made from the text if not given)

    def __post_init__(self) -> None:
        if self.lines is None:
            self.lines = Lines(self.text, self.index.line_starts) if self.index is not None \
                else lines_of(self.text)

    @property
    def has_errors(self) -> bool:
        """Whether the front end rejected the text (explored checks would not run)."""
        return any(p.severity == "error" for p in self.problems)


def with_index(analysis: Analysis) -> Analysis:
    """`analysis` with its index made (as the server does after publishing its diagnostics)."""
    from .index import index_text

    if analysis.index is None:
        analysis.index = index_text(analysis.text)
    return analysis


def internal_problem(exc: BaseException) -> Problem:
    """A fault of fsmlang itself on this text, shown at the top of the file instead of a crash."""
    return Problem("error", "internal", f"fsmlang internal error while checking this file: "
                   f"{type(exc).__name__}: {exc} (please report it)", 1, 1, 1, 1)


def analyse_static(text: str, path: str, cancelled: Cancelled = lambda: False,
                   chunks: ChunkCache | None = None,
                   compiled: CompiledProcesses | None = None) -> Analysis:
    """Parse and run the static checks (no state-space search), as `check` does them; no index is
    made (see Analysis.index); `chunks` keeps the parsed definitions of earlier versions, so only
    edited ones parse again; `compiled` their compiled processes, so only those whose definition
    or names changed compile again."""
    from ..check import check_loaded

    analysis = Analysis(path, text)
    if cancelled():
        raise Superseded
    try:
        analysis.loaded = _load(analysis.lines, path, chunks)
    except FsmlangError as e:
        analysis.problems = problems_of_error(e)
        return analysis
    except Exception as e:  # noqa: BLE001 - a bug must not take the editor's session with it
        analysis.problems = [internal_problem(e)]
        return analysis
    if cancelled():
        raise Superseded
    if compiled is not None:
        compiled.retain(analysis.loaded.program, analysis.lines)
        analysis.loaded.program.reuse = compiled
    freeze = gc.get_freeze_count() == 0  # (as check_file: what a caller froze stays as it is)
    if freeze:
        gc.freeze()  # the AST, the caches' machines: no collection while checking walks them again
    try:
        result = check_loaded(analysis.loaded, explore=False, **configuration(path))
    except UsageError as e:  # the project's configuration file is wrong: say so where it shows
        analysis.problems = [Problem("error", "config", str(e), 1, 1, 1, 1)]
        return analysis
    except Exception as e:  # noqa: BLE001 - see above
        analysis.problems = [internal_problem(e)]
        return analysis
    finally:
        if freeze:
            gc.unfreeze()
    analysis.problems = problems_of(result)
    return analysis


def _load(lines: Lines, path: str, chunks: ChunkCache | None) -> Loaded:
    """The text loaded as `loading.load_text` loads it, from cached pieces where they parse."""
    from ..loading import load_text
    from ..semantics.program import Program

    if chunks is None:
        return load_text(lines.text, path)
    try:
        return Loaded(path, lines.text, Program.of(chunks.parse(lines, path)))
    except FsmlangError as e:
        e.source = lines.text
        raise


def problems_of_error(e: FsmlangError) -> list[Problem]:
    """The diagnostics of a rejected text."""
    from .problems import from_diagnostic

    return [from_diagnostic(d) for d in e.diagnostics]


def explore(text: str, path: str, max_states: int) -> tuple[list[Problem], dict[str, tuple[int, int]]]:
    """Every check, searches included, within `max_states`; and (states, transitions) per target."""
    from ..check import check_loaded
    from ..loading import load_text
    from .problems import as_budget_note

    try:
        loaded = load_text(text, path)
    except FsmlangError as e:
        return problems_of_error(e), {}
    try:
        result = check_loaded(loaded, max_states=max_states, **configuration(path))
    except UsageError as e:
        return [Problem("error", "config", str(e), 1, 1, 1, 1)], {}
    sizes = {t.name: (t.states, t.transitions) for t in result.targets if t.explored}
    return [as_budget_note(p, max_states) for p in problems_of(result)], sizes


def configuration(path: str) -> dict:
    """check_loaded's keyword for the rules the project configures for `path` (`[tool.fsmlang]`,
    `fsmlang.toml`), read afresh each time so that an edited configuration counts at the next change."""
    from ..config import ConfigFinder

    return {"policy": ConfigFinder().policy(path)}
