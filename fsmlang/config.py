"""Which rules run and how severe: `[tool.fsmlang]`, `fsmlang.toml`, the command line, inline comments.

Settings come in layers, as ruff and mypy read them: the rule registry's defaults, then the nearest
configuration file above the spec (`fsmlang.toml`, else a `pyproject.toml` with a `[tool.fsmlang]`
table), then its `[[overrides]]` whose `files` match the spec, then the command line. Each layer may
`select` the rules that run (replacing the set so far), `ignore` some, and move rules to `error` or
`warning`. A `// fsmlang: ignore[CODE, ...]` comment drops the findings reported on its own line.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import field, replace
from fnmatch import fnmatch
from pathlib import Path

from .diagnostics import Diagnostic, Span, UsageError, did_you_mean, error
from .records import record, seal
from .rules import RULES, Severity, find_rule, normalise

__all__ = ["COMMAND_LINE", "CONFIG_KEYS", "Config", "ConfigFinder", "Policy", "Selection",
           "inline_suppressions"]

CONFIG_KEYS = ("select", "ignore", "error", "warning")
COMMAND_LINE = "command line"  # the `where` of the command line's layer: its keys are named as options
_TUNABLE = frozenset(c for c, r in RULES.items() if r.tunable)
# `// fsmlang: ignore` (every rule) or `// fsmlang: ignore[a, b]` (those), anywhere in a line comment.
_SUPPRESSION = re.compile(r"//.*?\bfsmlang\s*:\s*ignore\b(?:\s*\[([^\]]*)\])?")


@record
class Selection:
    """One layer of settings; `select` None keeps the rules selected so far. Codes are canonical."""

    select: frozenset[str] | None = None
    ignore: frozenset[str] = frozenset()
    error: frozenset[str] = frozenset()
    warning: frozenset[str] = frozenset()

    @staticmethod
    def of(where: str, select: Iterable[str] | None = None, ignore: Iterable[str] = (),
           error: Iterable[str] = (), warning: Iterable[str] = ()) -> Selection:
        """A layer from rule names as a user wrote them; UsageError names `where` for a bad one."""
        sel = None if select is None else _codes(where, "select", select, allow_all=True)
        out = Selection(sel, _codes(where, "ignore", ignore), _codes(where, "error", error),
                        _codes(where, "warning", warning))
        both = out.error & out.warning
        if both:
            raise UsageError(f"{where}: {', '.join(sorted(both))} is both in error and in warning")
        return out


def _codes(where: str, key: str, names: Iterable[str], allow_all: bool = False) -> frozenset[str]:
    """The canonical codes of `names`; an unknown or untunable name is a usage error."""
    key = f"--{key}" if where == COMMAND_LINE else key
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise UsageError(f"{where}: {key} must be a list of rule names")
    out: set[str] = set()
    for name in names:
        if allow_all and normalise(name) == "all":
            out |= _TUNABLE
            continue
        found = find_rule(name)
        if found is None:
            hint = did_you_mean(normalise(name), RULES)
            raise UsageError(f"{where}: {key}: unknown rule '{name}'"
                             + (f"; {hint}" if hint else "") + " (the rules: docs/rules.md)")
        if not found.tunable:
            raise UsageError(f"{where}: {key}: '{found.code}' cannot be tuned: the file cannot be "
                             "checked until it is fixed")
        out.add(found.code)
    return frozenset(out)


@record
class Policy:
    """The rules that run on one file and the severities the user chose for some of them."""

    enabled: frozenset[str] = _TUNABLE
    severity: Mapping[str, Severity] = field(default_factory=dict)

    def then(self, layer: Selection) -> Policy:
        """This policy with one more layer on top (later layers win)."""
        enabled = set(self.enabled if layer.select is None else layer.select) - layer.ignore
        severity = dict(self.severity)
        severity.update(dict.fromkeys(layer.error, "error"))
        severity.update(dict.fromkeys(layer.warning, "warning"))
        return Policy(frozenset(enabled), severity)

    def runs(self, code: str) -> bool:
        """Whether the rule's findings are wanted (so its check must run); untunable rules always are."""
        return code in self.enabled or code not in _TUNABLE

    def finding(self, f, line: int, suppressed: Mapping[int, frozenset[str] | None]):
        """`f` with the chosen severity, or None when it is off or suppressed on `line`."""
        if not self.runs(f.check) or _suppressed(f.check, line, suppressed):
            return None
        chosen = self.severity.get(f.check)
        return f if chosen is None or chosen == f.severity else replace(f, severity=chosen)

    def diagnostic(self, d: Diagnostic, suppressed: Mapping[int, frozenset[str] | None]):
        """A warning or note with the chosen severity, or None when off; errors stay as they are."""
        code = normalise(d.code)
        if d.severity == "error" or code not in _TUNABLE:
            return d
        if not self.runs(code) or _suppressed(code, d.span.line, suppressed):
            return None
        chosen = self.severity.get(code)
        return d if chosen is None or chosen == d.severity else replace(d, severity=chosen)


def _suppressed(code: str, line: int, suppressed: Mapping[int, frozenset[str] | None]) -> bool:
    if line not in suppressed:
        return False
    codes = suppressed[line]
    return codes is None or code in codes


def inline_suppressions(text: str, path: str) -> tuple[dict[int, frozenset[str] | None], list[Diagnostic]]:
    """{line: codes it suppresses (None: every rule)} of the `// fsmlang: ignore[...]` comments, and an
    error per unknown rule name in them (at the name)."""
    out: dict[int, frozenset[str] | None] = {}
    problems: list[Diagnostic] = []
    if "fsmlang" not in text:  # no line can hold one (a scan in C, not a split of every line)
        return out, problems
    for number, line in enumerate(text.splitlines(), 1):
        if "fsmlang" not in line:
            continue
        m = _SUPPRESSION.search(line)
        if m is None:
            continue
        if m.group(1) is None:
            out[number] = None
            continue
        codes: set[str] = set()
        offset = m.start(1)
        for part in m.group(1).split(","):
            name = part.strip()
            column = offset + len(part) - len(part.lstrip()) + 1
            offset += len(part) + 1
            if not name:
                continue
            found = find_rule(name)
            if found is None:
                hint = did_you_mean(normalise(name), RULES)
                problems.append(error("unknown_rule", f"unknown rule '{name}' in a suppression comment",
                                      Span(number, column, number, column + len(name), path),
                                      hint or "the rules are listed in docs/rules.md"))
                continue
            codes.add(found.code)
        out[number] = frozenset(codes)
    return out, problems


@record
class Config:
    """A configuration file's settings: one layer for every file, and overrides for some files."""

    path: Path
    base: Selection
    overrides: tuple[tuple[tuple[str, ...], Selection], ...] = ()

    def layers(self, spec: str | Path) -> list[Selection]:
        """The layers that apply to `spec`: the base, then each override whose `files` match it."""
        p = Path(spec).resolve()
        try:
            rel = p.relative_to(self.path.parent.resolve()).as_posix()
        except ValueError:
            rel = p.as_posix()
        out = [self.base]
        out += [sel for patterns, sel in self.overrides if any(_matches(rel, pat) for pat in patterns)]
        return out


seal(__name__)  # the records above get their methods, made at once


def _matches(rel: str, pattern: str) -> bool:
    """Whether a path relative to the config's folder matches a glob (`specs/*.fsp`, `**/old/*.lts`)."""
    pattern = pattern.removeprefix("./")
    if fnmatch(rel, pattern) or fnmatch(rel.rsplit("/", 1)[-1], pattern):
        return True
    return pattern.startswith("**/") and fnmatch(rel, pattern[3:])


def _load_toml(path: Path) -> dict:
    """The parsed TOML document; a file that is not TOML is a usage error naming it."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise UsageError(f"{path}: not valid TOML: {e}") from None
    except UnicodeDecodeError as e:
        raise UsageError(f"{path}: not valid TOML: not UTF-8 text (byte 0x{e.object[e.start]:02x} "
                         f"at offset {e.start})") from None
    except OSError as e:
        raise UsageError(f"{path}: cannot read: {e.strerror}") from None


def _selection(where: str, table: object, allowed: Sequence[str]) -> Selection:
    """A layer from a TOML table; unknown keys are usage errors, as ruff makes them."""
    if not isinstance(table, dict):
        raise UsageError(f"{where} must be a table")
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise UsageError(f"{where}: unknown key '{unknown[0]}' (known: {', '.join(allowed)})")
    return Selection.of(where, **{k: table[k] for k in CONFIG_KEYS if k in table})


def read_config(path: Path, table: object, section: str) -> Config:
    """A Config from the settings table of the file `path` (`section` names it in messages)."""
    where = f"{path}: {section}" if section else str(path)
    if not isinstance(table, dict):
        raise UsageError(f"{where} must be a table")
    base = _selection(where, {k: v for k, v in table.items() if k != "overrides"}, CONFIG_KEYS)
    raw = table.get("overrides", [])
    if not isinstance(raw, list):
        raise UsageError(f"{where}: overrides must be an array of tables ([[...overrides]])")
    overrides = []
    for i, o in enumerate(raw):
        at = f"{where}: overrides[{i}]"
        if not isinstance(o, dict) or "files" not in o:
            raise UsageError(f"{at} needs files = [\"glob\", ...]")
        files = o["files"]
        if isinstance(files, str):
            files = [files]
        if not isinstance(files, list) or not all(isinstance(x, str) for x in files):
            raise UsageError(f"{at}: files must be a list of glob patterns")
        rest = {k: v for k, v in o.items() if k != "files"}
        overrides.append((tuple(files), _selection(at, rest, CONFIG_KEYS)))
    return Config(path, base, tuple(overrides))


class ConfigFinder:
    """Finds the configuration that governs a spec, searching upward from its folder (cached)."""

    def __init__(self) -> None:
        self._by_dir: dict[Path, Config | None] = {}

    def config_for(self, spec: str | Path) -> Config | None:
        """The nearest `fsmlang.toml`, or `pyproject.toml` with `[tool.fsmlang]`, above `spec`."""
        start = Path(spec).resolve().parent
        chain = []
        found: Config | None = None
        for d in (start, *start.parents):
            if d in self._by_dir:
                found = self._by_dir[d]
                break
            chain.append(d)
            try:
                found = _config_in(d)
            except PermissionError:  # a folder we may not look into holds no configuration of ours
                found = None
            if found is not None:
                break
        for d in chain:
            self._by_dir[d] = found
        return found

    def policy(self, spec: str | Path, *, command_line: Selection | None = None) -> Policy:
        """The policy for `spec`: defaults, its configuration's layers, then the command line."""
        policy = Policy()
        config = self.config_for(spec)
        for layer in config.layers(spec) if config is not None else ():
            policy = policy.then(layer)
        return policy.then(command_line) if command_line is not None else policy


def _config_in(folder: Path) -> Config | None:
    """The configuration file of `folder`, if it has one (fsmlang.toml before pyproject.toml)."""
    own = folder / "fsmlang.toml"
    if own.is_file():
        doc = _load_toml(own)
        if "tool" in doc:  # the same file may also be written as [tool.fsmlang]
            return read_config(own, _tool_table(doc), "[tool.fsmlang]")
        return read_config(own, doc, "")
    project = folder / "pyproject.toml"
    if project.is_file():
        table = _tool_table(_load_toml(project))
        if table is not None:
            return read_config(project, table, "[tool.fsmlang]")
    return None


def _tool_table(doc: dict) -> object:
    """The document's `[tool.fsmlang]` value, or None when it has none."""
    tool = doc.get("tool")
    return tool.get("fsmlang") if isinstance(tool, dict) else None
