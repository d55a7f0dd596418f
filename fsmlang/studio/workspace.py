"""The folder the studio serves: spec files listed, read and written only under its root.

A file's version is the SHA-256 of its bytes; a save names the version it was edited from, so a
save over someone else's newer save is refused (a conflict) unless the page asks to overwrite.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

from ..diagnostics import UsageError
from ..fileio import write_atomically
from ..loading import SPEC_SUFFIXES

MAX_FILE_BYTES = 4 * 1024 * 1024  # a spec bigger than this is not opened in the editor
NAME_MAX = 255  # [bytes] of one part of a path (Linux, macOS and Windows file systems)
PATH_MAX = 4096  # [bytes] of a whole path


class WorkspaceError(Exception):
    """A request names a file outside the root, of another kind, or that cannot be read or written."""

    def __init__(self, message: str, status: int = 400):
        super().__init__(message)
        self.status = status


def version_of(data: bytes) -> str:
    """The version string of a file's content."""
    return hashlib.sha256(data).hexdigest()[:16]


@dataclass(frozen=True)
class Saved:
    """The outcome of a save: the new version, or the conflict's current text and version."""

    ok: bool
    version: str
    text: str | None = None


class Workspace:
    """Spec files under `root` (a folder, or one file whose folder is the root)."""

    def __init__(self, root: str | Path):
        path = Path(root).resolve()
        if path.is_file():
            self.root, self.initial = path.parent, path.name
        elif path.is_dir():
            self.root, self.initial = path, None
        else:
            raise WorkspaceError(f"{root}: no such file or folder")

    def resolve(self, rel: str) -> Path:
        """The file `rel` names under the root; WorkspaceError for anything outside it, not a spec,
        or not a name this system can hold (a part longer than NAME_MAX, a lone surrogate)."""
        if not isinstance(rel, str) or not rel or "\x00" in rel:
            raise WorkspaceError("no file named")
        try:
            encoded = os.fsencode(rel)
        except UnicodeEncodeError:
            raise WorkspaceError("the file name is not Unicode text") from None
        longest = max(len(part) for part in encoded.split(b"/"))
        if longest > NAME_MAX or len(os.fsencode(self.root)) + len(encoded) > PATH_MAX:
            raise WorkspaceError(f"{rel[:60]}...: a file name of {longest:,} bytes (at most "
                                 f"{NAME_MAX}) or a path this long cannot be opened")
        try:
            target = (self.root / rel).resolve()
        except (OSError, RuntimeError) as e:  # a symlink loop, a name the system refuses
            raise WorkspaceError(f"{rel}: cannot be opened: {getattr(e, 'strerror', None) or e}") \
                from None
        if target != self.root and self.root not in target.parents:
            raise WorkspaceError(f"{rel}: outside the studio's folder", 403)
        if target.suffix not in SPEC_SUFFIXES:
            raise WorkspaceError(f"{rel}: only .fsp and .lts files are opened", 403)
        return target

    def files(self) -> list[str]:
        """The spec files under the root, as relative POSIX paths, sorted."""
        out = []
        for p in self.root.rglob("*"):
            if p.suffix in SPEC_SUFFIXES and p.is_file() and not any(
                    part.startswith(".") for part in p.relative_to(self.root).parts):
                out.append(p.relative_to(self.root).as_posix())
        return sorted(out)

    def read(self, rel: str) -> tuple[str, str]:
        """(text, version) of a spec file."""
        path = self.resolve(rel)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise WorkspaceError(f"{rel}: no such file", 404) from None
        except OSError as e:
            raise WorkspaceError(f"{rel}: cannot read: {e.strerror or e}") from None
        if len(data) > MAX_FILE_BYTES:
            raise WorkspaceError(f"{rel}: {len(data):,} bytes is too big to edit here")
        try:
            return data.decode("utf-8"), version_of(data)
        except UnicodeDecodeError as e:
            raise WorkspaceError(f"{rel}: not UTF-8 text (byte {e.start})") from None

    def write(self, rel: str, text: str, base: str | None, force: bool = False) -> Saved:
        """Save `text` if the file is still at version `base` (None: a new file), or `force`."""
        path = self.resolve(rel)
        data = text.encode("utf-8")
        try:
            if path.exists() and not force:
                current = path.read_bytes()
                if version_of(current) != base:
                    return Saved(False, version_of(current), current.decode("utf-8", "replace"))
            elif not path.exists() and base is not None and not force:
                return Saved(False, "", "")  # deleted since it was opened
            write_atomically(path, data)
        except UsageError as e:  # a read-only file, a folder in the way: fsmlang's output rule
            raise WorkspaceError(f"{rel}: cannot write: {e}", 403) from None
        except OSError as e:
            raise WorkspaceError(f"{rel}: cannot write: {e.strerror or e}") from None
        return Saved(True, version_of(data))
