"""File input and output with limits: capped reads, atomic writes, outputs that never clobber inputs.

Reads stop at a size cap (so /dev/zero or a multi-GB file cannot exhaust memory) and never block on
opening a FIFO; the path `-` (STDIN) reads the standard input, as Unix tools do. Writes go to a
temporary file in the target's folder, named `.NAME.fsmlang-PID.tmp` so a later run can tell a
stale one (its process is gone) and remove it, then an atomic rename; an interrupted write (SIGINT,
SIGTERM) removes its temporary file.
"""

from __future__ import annotations

import atexit
import errno
import os
import re
import signal
import stat
from collections.abc import Iterable
from pathlib import Path

from .diagnostics import SourceError, Span, UsageError, error

STDIN = "-"  # the path that names the standard input
DEFAULT_MAX_FILE_SIZE = 64 * 2 ** 20  # [bytes] the largest spec read; FSP specs are kilobytes
_limits = {"max_file_size": DEFAULT_MAX_FILE_SIZE}
_pending: set[str] = set()  # temporary files being written now (removed on exit or signal)
_TMP = re.compile(r"^\.(?P<name>.+)\.fsmlang-(?P<pid>\d+)\.tmp$")


def set_max_file_size(n: int) -> None:
    """Set the size cap for every later read (the CLI's --max-file-size)."""
    _limits["max_file_size"] = int(n)


def max_file_size() -> int:
    """The size cap in force, in bytes."""
    return _limits["max_file_size"]


def size_text(n: int) -> str:
    """A byte count as people say it: 64 MiB, 1.5 GiB, 512 bytes."""
    for unit, size in (("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if n >= size:
            v = n / size
            return f"{v:.0f} {unit}" if v == int(v) else f"{v:.1f} {unit}"
    return f"{n} bytes"


def parse_size(text: str) -> int:
    """`64M`, `4GiB`, `1000` -> bytes; ValueError on anything else."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kKmMgGtT]?)(?:i?[bB])?\s*", text)
    if not m:
        raise ValueError(f"not a size: {text!r} (write e.g. 64M or 4G)")
    scale = {"": 1, "k": 2 ** 10, "m": 2 ** 20, "g": 2 ** 30, "t": 2 ** 40}[m.group(2).lower()]
    value = int(float(m.group(1)) * scale)
    if value <= 0:
        raise ValueError(f"a size must be positive: {text!r}")
    return value


def _io_error(path: str, message: str, hint: str | None = None) -> SourceError:
    return SourceError([error("io", message, Span(0, 0, 0, 0, path), hint)])


def read_limited(path: str | os.PathLike, limit: int | None = None) -> bytes:
    """The bytes of a file, at most `limit` (default: the cap in force), or a SourceError.

    A FIFO is opened without blocking (no writer means an empty file, not a hang); a character
    device such as /dev/zero or a file past the cap stops at the cap with a clear message.
    """
    p = str(path)
    limit = max_file_size() if limit is None else limit
    try:
        # (a copy of the standard input's descriptor: closing it below leaves stdin open)
        fd = os.dup(0) if p == STDIN else os.open(p, os.O_RDONLY | os.O_NONBLOCK)
    except IsADirectoryError:
        raise _io_error(p, "is a directory, not a spec file") from None
    except OSError as e:
        if e.errno == errno.ENOENT:
            raise _io_error(p, "no such file") from None
        raise _io_error(p, f"cannot read: {e.strerror}") from None
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise _io_error(p, "is a directory, not a spec file")
        os.set_blocking(fd, True)
        chunks, total = [], 0
        while total <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as e:
        raise _io_error(p, f"cannot read: {e.strerror}") from None
    finally:
        os.close(fd)
    if total > limit:
        raise _io_error(p, f"is larger than {size_text(limit)}, the limit for a spec file",
                        hint="raise --max-file-size if this really is a spec")
    return b"".join(chunks)


# ---- output ---------------------------------------------------------------------------------------
def check_output_path(output: str | os.PathLike, inputs: Iterable[str | os.PathLike] = (),
                      *, kind: str = "file") -> None:
    """Refuse (UsageError, exit 2) an output that names an input, a read-only file, a path of the
    wrong kind, or one whose missing folders cannot be made: checked before any work is done.

    `kind` is "file" for a report or module, "dir" for a folder of outputs.
    """
    out = Path(output)
    for src in inputs:
        try:
            if out.exists() and Path(src).exists() and os.path.samefile(out, src):
                raise UsageError(f"{output}: refusing to overwrite the input {src}; "
                                 "choose another output path")
        except OSError:
            continue
    if kind == "file" and out.is_dir():
        raise UsageError(f"{output}: is a directory; name a file to write")
    if kind == "dir" and out.exists() and not out.is_dir():
        raise UsageError(f"{output}: is a file; name a folder for the outputs")
    if kind == "file":
        refuse_read_only(out)
    folders_to_make(out if kind == "dir" else out.parent, output)


def folders_to_make(folder: str | os.PathLike, named: str | os.PathLike | None = None) -> list[Path]:
    """The missing folders of `folder`, outermost first, which a write creates (as `mkdir -p`).

    The one rule of every verb's outputs: missing folders are made, but a path that climbs (`..`)
    out of a folder that does not exist is refused (UsageError), as is a part that is a file, so
    a refused or failed run leaves no stray folder behind.
    """
    named = folder if named is None else named
    missing: list[Path] = []
    prefix = Path()
    for part in Path(folder).parts:
        prefix = prefix / part
        if missing:
            if part == "..":
                raise UsageError(f"{named}: climbs out of the folder {missing[-1]}, which does not "
                                 "exist; name the output's folder without '..'")
            missing.append(prefix)
        elif not prefix.exists():
            missing.append(prefix)
        elif not prefix.is_dir():
            raise UsageError(f"{named}: {prefix} is a file, not a folder")
    return missing


def refuse_read_only(path: str | os.PathLike) -> None:
    """UsageError (exit 2) when `path` is an existing regular file its owner made read-only: a
    rename would replace it anyway (the folder is writable), against the owner's intent."""
    try:
        st = os.stat(path)
    except OSError:
        return
    if stat.S_ISREG(st.st_mode) and (not st.st_mode & 0o222 or not os.access(path, os.W_OK)):
        raise UsageError(f"{path}: is read-only; fsmlang does not replace it (make it writable, "
                         "or write elsewhere)")


def stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Temporary files in `folder` left by fsmlang processes that are gone (killed mid-write)."""
    out = []
    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return out
    for f in entries:
        m = _TMP.match(f.name)
        if m and not _alive(int(m.group("pid"))):
            out.append(f)
    return out


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_pending() -> None:
    for tmp in list(_pending):
        try:
            os.unlink(tmp)
        except OSError:
            pass
        _pending.discard(tmp)


atexit.register(_remove_pending)


def install_signal_cleanup() -> None:
    """Make SIGTERM (and SIGHUP) unwind like SIGINT does, so interrupted writes clean up."""
    def handler(signum, frame):
        _remove_pending()
        raise SystemExit(128 + signum)

    for sig in (signal.SIGTERM, getattr(signal, "SIGHUP", None)):
        if sig is None:
            continue
        try:
            if signal.getsignal(sig) in (signal.SIG_DFL, None):
                signal.signal(sig, handler)
        except (ValueError, OSError):  # not the main thread, or not allowed here
            pass


def write_atomically(path: str | os.PathLike, data: str | bytes) -> None:
    """Write `data` to `path` so that it never holds half of it: a temporary file in the same
    folder, then an atomic rename.

    Through a symlink the link's target is rewritten (the link stays a link); an existing target
    keeps its permissions; a read-only one is refused (UsageError); a hard-linked one is rewritten
    in place, so every name keeps sharing it (`_rewrite_in_place`); missing folders are made by the
    rule of `folders_to_make`; stale temporaries of earlier killed runs are removed first. A path
    that names no regular file (a device such as /dev/full, a FIFO, /dev/stdout) is written in
    place: renaming over it would replace the device node.
    """
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        st = os.stat(path)  # through any symlink: what the path names in the end
    except OSError:
        st = None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise UsageError(f"{path}: is a directory; name a file to write")
    if st is not None and not stat.S_ISREG(st.st_mode):
        # a device, FIFO or /dev/stdout: written in place; a rename would replace the node itself
        with open(path, "wb") as fh:
            fh.write(payload)
        return
    refuse_read_only(path)
    target = Path(path)
    if target.is_symlink():
        target = Path(os.path.realpath(target))
    if st is not None and st.st_nlink > 1:
        _rewrite_in_place(target, payload)
        return
    folder = target.parent if str(target.parent) else Path(".")
    for missing in folders_to_make(folder, path):
        missing.mkdir(exist_ok=True)
    for old in stale_temporaries(folder):
        if old.name.startswith(f".{target.name}."):
            try:
                old.unlink()
            except OSError:
                pass
    tmp = str(folder / f".{target.name}.fsmlang-{os.getpid()}.tmp")
    _pending.add(tmp)
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        if target.exists():  # a rewritten file keeps its permissions
            os.chmod(tmp, target.stat().st_mode & 0o7777)
        else:  # a new file gets the usual 0666 less the umask
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException as e:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(e, OSError) and e.errno is not None:  # name the user's path, not the temporary
            raise OSError(e.errno, e.strerror, str(path)) from None
        raise
    finally:
        _pending.discard(tmp)


def _rewrite_in_place(target: Path, payload: bytes) -> None:
    """Overwrite a hard-linked file's own inode (a rename would give this name a new inode and
    split it from its other names). The space is reserved before a byte changes, so a full disk
    fails with the file untouched; only a crash mid-write could leave it partly rewritten."""
    try:
        fd = os.open(target, os.O_WRONLY)
    except OSError as e:
        raise OSError(e.errno, e.strerror, str(target)) from None
    try:
        try:
            if payload:
                os.posix_fallocate(fd, 0, len(payload))
        except OSError as e:
            if e.errno not in (errno.EOPNOTSUPP, errno.EINVAL, errno.ENOSYS):
                raise
        view = memoryview(payload)
        offset = 0
        while offset < len(payload):
            offset += os.pwrite(fd, view[offset:], offset)
        os.ftruncate(fd, len(payload))
        os.fsync(fd)
    except OSError as e:
        raise OSError(e.errno, e.strerror, str(target)) from None
    finally:
        os.close(fd)


__all__ = ["DEFAULT_MAX_FILE_SIZE", "check_output_path", "folders_to_make", "install_signal_cleanup",
           "max_file_size", "parse_size", "read_limited", "refuse_read_only", "set_max_file_size",
           "size_text", "stale_temporaries", "write_atomically"]
