"""The spec files of the editor's folders, each indexed once per change (open ones from their buffer)."""

from __future__ import annotations

import os
import stat
from collections.abc import Callable, Iterator
from pathlib import Path

from ..diagnostics import FsmlangError
from ..fileio import read_limited
from ..loading import SPEC_SUFFIXES
from .index import Index, index_text

MAX_FILES = 5000  # a folder holding more spec files than this is indexed up to this many
MAX_BYTES = 4_000_000  # [bytes] larger files are left out of cross-file navigation
_SKIPPED_DIRS = frozenset({".git", ".hg", ".svn", "node_modules", ".venv", "venv", "__pycache__"})


class Files:
    """Spec files by path: the live index of an open document, else the file's indexed text."""

    def __init__(self, live: Callable[[str], Index | None]):
        self.roots: list[Path] = []
        self._live = live  # path -> the index of its open buffer, or None
        self._disk: dict[str, tuple[tuple[float, int], Index]] = {}

    def set_roots(self, roots: list[str]) -> None:
        """The workspace folders to search."""
        self.roots = [Path(r) for r in roots if r and Path(r).is_dir()]

    def paths(self) -> list[str]:
        """Every spec file below the roots, sorted, at most MAX_FILES."""
        found: list[str] = []
        for root in self.roots:
            for folder, dirs, files in os.walk(root):
                dirs[:] = sorted(d for d in dirs if d not in _SKIPPED_DIRS and not d.startswith("."))
                for f in sorted(files):
                    if f.endswith(SPEC_SUFFIXES):
                        found.append(os.path.join(folder, f))
                        if len(found) >= MAX_FILES:
                            return found
        return found

    def index(self, path: str) -> Index | None:
        """The index of one file (its open buffer first), None when it cannot be read as text."""
        live = self._live(path)
        if live is not None:
            return live
        try:
            st = os.stat(path)
            if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_BYTES:
                return None  # a device (/dev/zero), FIFO or folder is no spec file
            key = (st.st_mtime, st.st_size)
            cached = self._disk.get(path)
            if cached and cached[0] == key:
                return cached[1]
            text = read_limited(path, MAX_BYTES).decode("utf-8")  # (it may have grown since)
        except (OSError, UnicodeDecodeError, FsmlangError, ValueError):
            return None
        idx = index_text(text)
        self._disk[path] = (key, idx)
        return idx

    def indexes(self, first: str | None = None) -> Iterator[tuple[str, Index]]:
        """(path, index) of every file, `first` (the asking document) before the rest."""
        seen = set()
        for path in ([first] if first else []) + self.paths():
            key = os.path.normcase(os.path.abspath(path))
            if key in seen:
                continue
            seen.add(key)
            idx = self.index(path)
            if idx is not None:
                yield path, idx
