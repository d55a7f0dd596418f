"""Replayable counterexample files (`fsmlang.trace/1`): one per violation, as TLC writes its traces.

Each file names the spec, the target and the check, and lists every step with the action, the state
it leads to and the place the action is written; `fsmlang animate SPEC --trace FILE` and `fsmlang draw
--trace FILE` replay it. Both also read a whole `fsmlang check --format json` report and take its first
finding with a trace.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..analysis.findings import FileResult, Finding, TargetResult

SCHEMA_ID = "fsmlang.trace/1"
_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]+")


@dataclass(frozen=True)
class Trace:
    """A counterexample read back: whose it is, its actions (then its cycle) and the states after them."""

    target: str | None
    check: str
    message: str
    actions: tuple[str, ...]
    cycle: tuple[str, ...] = ()
    states: tuple[str, ...] = ()
    final_state: str | None = None
    file: str | None = None  # the spec the check read, as it was named
    spec_sha256: str | None = None  # the digest of that spec's text then (trace files since 0.x)


def text_digest(text: str) -> str:
    """The digest a trace file records of its spec's text, to tell a changed spec on replay."""
    import hashlib

    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def trace_json(fr: FileResult, t: TargetResult, f: Finding) -> dict:
    """The `fsmlang.trace/1` document of one finding."""
    steps = [{"action": s.action, "state": s.state,
              "line": s.span.line if s.span else None, "column": s.span.column if s.span else None}
             for s in f.steps]
    digest = {"spec_sha256": text_digest(fr.source)} if fr.source is not None else {}
    return {"schema": SCHEMA_ID, "file": fr.path, **digest, "target": t.name, "check": f.check,
            "message": f.message, "state": f.state, "trace": list(f.trace), "cycle": list(f.cycle),
            "steps": steps}


def trace_files(results: Sequence[FileResult]) -> list[tuple[str, dict]]:
    """(file name, document) for every error finding with a trace, names unique and readable:
    `<spec>.<target>.<check>[.<n>].json`."""
    out: list[tuple[str, dict]] = []
    seen: dict[str, int] = {}
    for fr in results:
        stem = Path(fr.path).stem
        for t in fr.targets:
            for f in t.findings:
                if f.severity != "error" or not (f.trace or f.cycle or f.check == "deadlock"):
                    continue
                base = _UNSAFE.sub("_", f"{stem}.{t.name}.{f.check}")
                seen[base] = seen.get(base, 0) + 1
                name = base if seen[base] == 1 else f"{base}.{seen[base]}"
                out.append((name + ".json", trace_json(fr, t, f)))
    return out


def write_trace_dir(results: Sequence[FileResult], folder: str | Path) -> list[Path]:
    """Write one trace file per violation into `folder` (created when missing), atomically each."""
    from ..fileio import write_atomically

    folder = Path(folder)
    written = []
    for name, doc in trace_files(results):
        path = folder / name
        write_atomically(path, json.dumps(doc, indent=2, ensure_ascii=False) + "\n")
        written.append(path)
    return written


def _from_finding(target: str | None, f: dict, file: object = None, digest: object = None) -> Trace:
    steps = f.get("steps") or []
    return Trace(target=target, check=str(f.get("check", "?")), message=str(f.get("message", "")),
                 actions=tuple(map(str, f.get("trace") or ())), cycle=tuple(map(str, f.get("cycle") or ())),
                 states=tuple(str(s.get("state")) for s in steps if isinstance(s, dict)),
                 final_state=f.get("state"), file=file if isinstance(file, str) else None,
                 spec_sha256=digest if isinstance(digest, str) else None)


def read_trace(path: str | Path, target: str | None = None) -> Trace:
    """The trace in a `fsmlang.trace/1` file, or the first finding with a trace in a check report
    (of `target`, when given); UsageError when the file holds neither."""
    from ..diagnostics import SourceError, UsageError
    from ..fileio import read_limited

    p = Path(path)
    try:
        doc = json.loads(read_limited(p).decode("utf-8"))
    except SourceError as e:
        raise UsageError(f"--trace {p}: {e.diagnostics[0].message}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise UsageError(f"--trace {p}: not a JSON trace ({e}); write one with "
                         "`fsmlang check --format json` or `--trace-dir`") from None
    if isinstance(doc, dict) and doc.get("schema") == SCHEMA_ID:
        return _from_finding(doc.get("target"), doc, doc.get("file"), doc.get("spec_sha256"))
    if isinstance(doc, dict) and doc.get("schema") == "fsmlang.check/1":
        for fr in doc.get("files") or ():
            for t in fr.get("targets") or ():
                if target is not None and t.get("name") != target:
                    continue
                for f in t.get("findings") or ():
                    if f.get("severity") == "error" and (f.get("trace") or f.get("check") == "deadlock"):
                        return _from_finding(t.get("name"), f, fr.get("path"))
        which = f" of target {target}" if target else ""
        raise UsageError(f"--trace {p}: the report has no finding with a trace{which}")
    raise UsageError(f"--trace {p}: neither a fsmlang.trace/1 file nor a fsmlang.check/1 report")
