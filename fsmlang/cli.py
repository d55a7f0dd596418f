"""`fsmlang <verb>`: argument parsing and exit codes only; each verb lives in fsmlang.commands.<verb>.

Exit codes: 0 no violations; 1 a violation was found; 2 the spec or the command line is wrong;
3 an internal error (a bug in fsmlang); 4 the environment failed (out of memory, a full disk, an
I/O error, a cluster that would not start), which is not a bug and not the input's fault.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

# verb -> one-line help; the module fsmlang.commands.<verb> has register(parser) and run(args) -> int.
# Modules are imported only to register their arguments; heavy imports stay inside run().
VERBS = {
    "check": "verify specs: reachability, determinism, deadlock, safety, progress, LTL",
    "table": "print the paper's Table 1 (states, alphabet, transitions) for a process",
    "lts": "export a process or composite LTS (json, aut, dot, mermaid)",
    "equiv": "decide strong, weak or trace equivalence of two processes",
    "compile": "compile a deterministic spec into a standalone controller module",
    "simulate": "run a potential-field simulation driven by compiled specs",
    "sweep": "run a grid of simulations on Dask and measure behavioural diversity",
    "animate": "step through a process interactively, like LTSA's animator",
    "fmt": "format FSP files canonically",
    "draw": "draw an LTS as SVG or PNG",
    "synthesize": "synthesise a controller from an environment model and goals (MTSA's controllerSpec)",
    "lsp": "run the FSP language server on stdin/stdout (for editors)",
    "rules": "list the rule codes of findings and diagnostics, or explain one",
    "studio": "the local web studio: edit, check, draw, animate and simulate specs in a browser",
}

ISSUES_URL = "https://github.com/fsmlang/fsmlang/issues"
# Optional dependencies (top-level module -> the extra that installs it): a light install
# (`pip install fsmlang[check]`) leaves them out, and a verb that needs one says which to add.
EXTRAS = {"matplotlib": "pictures", "PIL": "pictures", "dd": "symbolic", "dask": "sweep",
          "distributed": "sweep", "starlette": "studio", "uvicorn": "studio", "websockets": "studio",
          "pygls": "lsp", "lsprotocol": "lsp"}
EXIT_OK, EXIT_VIOLATION, EXIT_INPUT, EXIT_INTERNAL, EXIT_ENVIRONMENT = 0, 1, 2, 3, 4


class _Parser(argparse.ArgumentParser):
    """argparse that exits with code 2 and a one-line message on a bad command line."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message}\n")


def _verb_module(verb: str):
    """The module of one verb, or None where this installation lacks it."""
    try:
        return importlib.import_module(f"fsmlang.commands.{verb}")
    except ModuleNotFoundError as e:
        if e.name != f"fsmlang.commands.{verb}":
            raise
        return None


def _chosen_verb(argv: Sequence[str]) -> str | None:
    """The verb an argument list names (its first word that is not an option), if it is one."""
    for a in argv:
        if not a.startswith("-"):
            return a if a in VERBS else None
    return None


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The command-line parser; with `only`, that verb alone (a verb's arguments matter only when it
    runs, so `check` loads no simulator code, and builds no parser of the thirteen others)."""
    from ._version import __version__

    parser = _Parser(
        prog="fsmlang",
        description="FSP specifications of robot behaviour assemblages: verify them as LTSA does, "
                    "compile them into controllers, simulate robot teams that run them.",
        epilog="exit codes: 0 no violation, 1 a violation was found, 2 the spec or the command "
               "line is wrong, 3 an internal error (a bug), 4 the environment failed (out of memory, "
               "disk full, I/O error, a cluster that would not start). `fsmlang VERB --help` for a "
               "verb's options.")
    parser.add_argument("--version", action="version", version=f"fsmlang {__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=_Parser)
    sub.required = True
    parser.verb_parsers = {}  # verb -> its parser, which reports what is wrong with its arguments
    for verb, text in VERBS.items():
        if only is not None and verb != only:
            continue  # only `fsmlang --help` and an unknown verb list the verbs
        mod = _verb_module(verb)
        if mod is None:
            continue
        p = sub.add_parser(verb, help=text, description=text)
        mod.register(p)
        _add_limits(p, grouped=verb not in SERVERS)
        p.set_defaults(_run=mod.run)
        parser.verb_parsers[verb] = p
    return parser


def _size(text: str) -> int:
    """argparse type for sizes such as 64M or 4G."""
    from .fileio import parse_size

    try:
        return parse_size(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _seconds(text: str) -> float:
    """argparse type for a positive number of seconds."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got '{text}'")
    return value


# verbs that serve a client rather than print a report: --all (how a report groups) means nothing there
SERVERS = frozenset({"lsp", "studio"})


def _add_limits(p: argparse.ArgumentParser, grouped: bool = True) -> None:
    """The resource limits every verb takes, and --all where the verb prints grouped messages."""
    if grouped:
        p.add_argument("--all", action="store_true",
                       help="print every message; by default the messages of one kind at one place "
                            "are said once, with their count")
    g = p.add_argument_group("limits")
    g.add_argument("--max-file-size", type=_size, default=None, metavar="SIZE",
                   help="refuse spec files larger than this (default 64M)")
    g.add_argument("--max-memory", type=_size, default=None, metavar="SIZE",
                   help="stop a state space before its tables need more memory than this "
                        "(default: a quarter of this machine's RAM, at most 4G)")
    g.add_argument("--time-limit", type=_seconds, default=None, metavar="SECONDS",
                   help="stop building or searching a state space past this much wall time, with a "
                        "message (exit 2) (default: no limit)")


@contextlib.contextmanager
def _limits(args: argparse.Namespace):
    """The verb's --max-file-size, and its --max-memory and --time-limit as the one limits record in
    force while it runs (the clock starts here); then the previous ones: main() called in-process, as
    tests and the pytest plugin do, leaves no limit behind."""
    from . import fileio
    from .limits import Limits, within

    old_size = fileio.max_file_size()
    if getattr(args, "max_file_size", None):
        fileio.set_max_file_size(args.max_file_size)
    record = Limits.starting_now(max_memory=getattr(args, "max_memory", None) or None,
                                 time_limit=getattr(args, "time_limit", None) or None)
    try:
        with within(record):
            yield
    finally:
        fileio.set_max_file_size(old_size)


# option dest -> kind of path
_OUTPUTS = {"output": "file", "render": "file", "out": "dir", "trace_dir": "dir"}


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse (exit 2) outputs that name an input spec or a path of the wrong kind, before any work."""
    from pathlib import Path

    from .fileio import check_output_path

    inputs: list[str] = []
    for key, value in vars(args).items():
        if key in _OUTPUTS or key.startswith("_"):
            continue
        for v in value if isinstance(value, (list, tuple)) else [value]:
            if isinstance(v, str) and v != "-" and Path(v).is_file():
                inputs.append(v)
    for key, kind in _OUTPUTS.items():
        value = getattr(args, key, None)
        if isinstance(value, str) and value not in ("", "-"):
            check_output_path(value, inputs, kind=kind)


def _source_of(e) -> str | None:
    """The text to show carets in: the error's own, else the file its first diagnostic names."""
    source = getattr(e, "source", None)
    if source is not None or not e.diagnostics:
        return source
    path = e.diagnostics[0].span.path
    if not path or path.startswith("<") or e.diagnostics[0].span.line <= 0:
        return None
    try:
        from .syntax.source import read_source

        return read_source(path)
    except Exception:  # noqa: BLE001 - no caret is better than a second error
        return None


_ENVIRONMENT_ERRNOS = {"ENOSPC", "EDQUOT", "EIO", "ENOMEM", "EMFILE", "ENFILE", "EROFS", "EFBIG",
                       "EACCES", "EPERM"}  # (a file the user may not write: not a bug of fsmlang)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    import errno

    from .diagnostics import EnvironmentFailure, FsmlangError, UsageError
    from .fileio import install_signal_cleanup

    ends_process = argv is None  # the console script (or python -m): the process ends with main
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_chosen_verb(argv))
    args = _parse(parser, argv)
    quick = ends_process and args.verb in _QUICK_EXIT
    args._keep = [] if quick else None  # what the verb leaves unfreed, alive until _exit_now
    install_signal_cleanup()
    try:
        with _limits(args):
            _check_outputs(args)
            code = int(args._run(args))
        if quick:
            _exit_now(code)
        return code
    except FsmlangError as e:
        _print_diagnostics(e, getattr(args, "all", False))
        return EXIT_INPUT
    except BrokenPipeError:
        return EXIT_OK
    except EnvironmentFailure as e:
        print(f"fsmlang {args.verb}: environment failure: {e}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except MemoryError:
        print(f"fsmlang {args.verb}: environment failure: out of memory; lower --max-memory or "
              "--max-states, or run on a machine with more memory", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except OSError as e:
        if errno.errorcode.get(e.errno or -1) not in _ENVIRONMENT_ERRNOS:
            return _internal_error(e)
        where = f" ({e.filename})" if e.filename else ""
        print(f"fsmlang {args.verb}: environment failure: {e.strerror}{where}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except UsageError as e:
        print(f"fsmlang {args.verb}: error: {e}", file=sys.stderr)
        return EXIT_INPUT
    except ModuleNotFoundError as e:
        top = (e.name or "").split(".")[0]
        if top not in EXTRAS:
            return _internal_error(e)
        print(f"fsmlang {args.verb}: error: this needs {top}, which is not installed: "
              f"pip install 'fsmlang[{EXTRAS[top]}]' (or 'fsmlang[all]')", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("fsmlang: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # a bug: say so and where to report it
        return _internal_error(e)


def _parse(parser: argparse.ArgumentParser, argv: list[str]) -> argparse.Namespace:
    """The parsed arguments; an unknown one past the verb is said by the verb's parser (its usage,
    `fsmlang VERB: error: ...`), one before it by the top level's (exit 2 both)."""
    args, unknown = parser.parse_known_args(argv)
    if unknown:
        before_verb = argv[:argv.index(args.verb)]
        said_by = parser if any(a in before_verb for a in unknown) else parser.verb_parsers[args.verb]
        said_by.error(f"unrecognized arguments: {' '.join(unknown)}")
    return args


def _print_diagnostics(e, everything: bool) -> None:
    """An error's diagnostics on stderr with their carets; repeats of one kind at one place are
    counted after the first unless `everything` (--all)."""
    from .diagnostics import grouped, more_like_it, render

    source = _source_of(e)
    for d, n in ([(d, 1) for d in e.diagnostics] if everything else grouped(e.diagnostics)):
        print(render(d, source), file=sys.stderr)
        if n > 1:
            print(more_like_it(d, n), file=sys.stderr)


# Verbs whose process, run as the console script, ends without freeing what it made: `check` of a
# 2 MB spec spent a tenth of a second freeing its two million AST objects (and more at exit).
_QUICK_EXIT = {"check"}


def _exit_now(code: int) -> NoReturn:
    """End the process with `code` as the interpreter's own exit would, but without freeing its
    objects one by one: the atexit functions run and the output is flushed first."""
    import atexit
    import os

    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _internal_error(e: BaseException) -> int:
    """Say that `e` is a bug in fsmlang, where it happened and where to report it; exit 3."""
    import traceback

    where = traceback.extract_tb(e.__traceback__)[-1]
    print(f"fsmlang: internal error: {type(e).__name__}: {e}\n"
          f"  at {where.filename}:{where.lineno} in {where.name}\n"
          f"  this is a bug in fsmlang; please report it at {ISSUES_URL}", file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
