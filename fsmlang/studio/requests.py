"""The shape of every request the page sends (HTTP bodies and WebSocket messages), checked in one place.

`validated(kind, message)` returns the request's fields, each of the type and size its handler may
rely on (absent optional fields are None or their default), or raises WorkspaceError (400) naming
the field and what it must be. Handlers read nothing else from a request.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from .workspace import WorkspaceError

MAX_TEXT = 4 * 1024 * 1024  # [characters] of a spec sent by the page
# [bytes] of a request body or WebSocket message: a MAX_TEXT spec whose every character JSON
# escapes as \uXXXX (6 bytes), and room for the other fields
MAX_BODY = 6 * MAX_TEXT + 64 * 1024
MAX_NAME = 4096  # [characters] of a target, file or session name
MAX_LIST = 100_000  # [items] of a list (a trace's states, a walk's actions)
MAX_SIM_STEPS = 20_000
SIM_TASKS = ("foraging", "soccer", "formation")
JOB_KINDS = ("check", "model", "minimised", "sim")
ANIMATE_OPS = ("reset", "back", "step", "walk")

Check = Callable[[str, Any], Any]  # (field name, value or None when absent) -> the checked value


def unicode_text(name: str, value: str) -> str:
    """`value` unchanged, or WorkspaceError where it holds a lone surrogate (not Unicode text:
    it cannot be encoded, parsed or saved)."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as e:
        line = value.count("\n", 0, e.start) + 1
        column = e.start - (value.rfind("\n", 0, e.start) + 1) + 1
        raise WorkspaceError(f"{name} is not Unicode text: a lone surrogate "
                             f"U+{ord(value[e.start]):04X} at line {line}, column {column}") from None
    return value


def text(required: bool = True) -> Check:
    """A spec text: a string of at most MAX_TEXT characters."""
    def check(name: str, value: Any) -> str | None:
        if value is None and not required:
            return None
        if not isinstance(value, str):
            raise WorkspaceError("the request has no spec text")
        if len(value) > MAX_TEXT:
            raise WorkspaceError(f"a spec of {len(value):,} characters is too big (at most "
                                 f"{MAX_TEXT:,})")
        return unicode_text(name, value)
    return check


def name(required: bool = False, what: str = "a name") -> Check:
    """A short string (a target, a path, a version); '' counts as absent unless required."""
    def check(field: str, value: Any) -> str | None:
        if value is None or (value == "" and not required):
            if required:
                raise WorkspaceError(f"the request names no {field}")
            return None
        if not isinstance(value, str):
            raise WorkspaceError(f"{field} must be {what} (a string)")
        if len(value) > MAX_NAME:
            raise WorkspaceError(f"{field} is {len(value):,} characters long: at most {MAX_NAME:,}")
        return unicode_text(field, value)
    return check


def flag(default: bool = False) -> Check:
    """A JSON boolean."""
    def check(field: str, value: Any) -> bool:
        if value is None:
            return default
        if not isinstance(value, bool):
            raise WorkspaceError(f"{field} must be true or false")
        return value
    return check


def integer(low: int, high: int, default: int | None = None) -> Check:
    """An integer within [low, high] (a string of digits too, as a form field sends it)."""
    def check(field: str, value: Any) -> int | None:
        if value is None or value == "":
            return default
        wrong = f"{field} must be an integer from {low} to {high}"
        if isinstance(value, bool) or not isinstance(value, (int, str)) or \
                (isinstance(value, str) and len(value) > 20):
            raise WorkspaceError(wrong)
        try:
            number = int(value)
        except ValueError:
            raise WorkspaceError(wrong) from None
        if not low <= number <= high:
            raise WorkspaceError(f"{wrong}, got {number}")
        return number
    return check


def one_of(options: tuple[str, ...], what: str, required: bool = True) -> Check:
    """One of a few words (absent: None, unless required)."""
    def check(field: str, value: Any) -> str | None:
        if value is None or value == "":
            if required:
                raise WorkspaceError(f"the request names no {field}; choose one of "
                                     f"{', '.join(options)}")
            return None
        if value not in options:
            shown = repr(value) if isinstance(value, str) and len(value) < 80 else \
                f"of type {type(value).__name__}"
            raise WorkspaceError(f"unknown {what} {shown}; choose one of {', '.join(options)}")
        return value
    return check


def list_of(kind: type, what: str) -> Check:
    """A list of at most MAX_LIST items of `kind` (strings: names)."""
    def check(field: str, value: Any) -> list | None:
        if value is None:
            return None
        if not isinstance(value, list) or len(value) > MAX_LIST:
            raise WorkspaceError(f"{field} must be a list of at most {MAX_LIST:,} {what}")
        for item in value:
            if isinstance(item, bool) or not isinstance(item, kind):
                raise WorkspaceError(f"{field} must be a list of {what}")
            if isinstance(item, str):
                name()(field, item)
        return value
    return check


def seq_of(message: Any) -> int | str | None:
    """The request number to echo in any answer, even a refusal (None when it is ill-typed)."""
    try:
        return _seq("seq", message.get("seq")) if isinstance(message, dict) else None
    except WorkspaceError:
        return None


def _seq(field: str, value: Any) -> int | str | None:
    """The page's request number, echoed in the answer: an integer, a short string or absent."""
    if value is None or (isinstance(value, int) and not isinstance(value, bool)) or \
            (isinstance(value, str) and len(value) <= 100):
        return value
    raise WorkspaceError("seq must be an integer or a short string")


# every request: its fields and how each is checked (a message's `seq` is echoed by `seq_of`)
REQUESTS: dict[str, dict[str, Check]] = {
    # HTTP bodies
    "diagnostics": {"text": text()},
    "format": {"text": text()},
    "controller": {"text": text(), "target": name(), "path": name()},
    "save": {"path": name(True, "a file name"), "text": text(), "base": name(),
             "force": flag(), "session": name()},
    # WebSocket messages
    "diagnose": {"text": text()},
    "check": {"text": text()},
    "model": {"text": text(), "target": name()},
    "minimised": {"text": text(), "target": name(True, "a target")},
    "neighbourhood": {"focus": list_of(int, "state numbers")},
    "animate": {"op": one_of(ANIMATE_OPS, "animator request"),
                "choice": integer(-2**63, 2**63), "actions": list_of(str, "action names")},
    "simulate": {"task": one_of(SIM_TASKS, "task"),
                 "steps": integer(1, MAX_SIM_STEPS, 1500), "seed": integer(0, 2**31 - 1, 0),
                 "robots": integer(1, 200, 4), "use_spec": flag(True), "text": text(False)},
    "stop": {"what": one_of(JOB_KINDS, "job", required=False)},
    "watch": {"path": name()},
}


def validated(kind: str, message: Any) -> dict[str, Any]:
    """The checked fields of a request of `kind` (unknown fields are ignored)."""
    if not isinstance(message, dict):
        raise WorkspaceError("a request must be a JSON object")
    fields = REQUESTS.get(kind) if isinstance(kind, str) else None
    if fields is None:
        shown = repr(kind) if isinstance(kind, str) and len(kind) < 80 else \
            f"of type {type(kind).__name__}"
        raise WorkspaceError(f"unknown request {shown}")
    return {field: check(field, message.get(field)) for field, check in fields.items()}


def parse_json(data: bytes | str) -> Any:
    """The JSON value of a body or message, or WorkspaceError saying why it is not one."""
    if len(data) > MAX_BODY:
        raise WorkspaceError(f"a request of {len(data):,} bytes is too big (at most {MAX_BODY:,})",
                             413)
    try:
        return json.loads(data)
    except RecursionError:
        raise WorkspaceError("the request is not JSON the studio reads: nested too deeply") from None
    except (ValueError, UnicodeDecodeError) as e:  # ValueError: JSONDecodeError, a 5000-digit number
        raise WorkspaceError(f"the request is not JSON: {str(e)[:200]}") from None
