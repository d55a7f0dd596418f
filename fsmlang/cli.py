"""`fsmlang <verb>`: argument parsing and exit codes only; each verb lives in fsmlang.commands.<verb>.

Exit codes: 0 no violations; 1 a violation was found; 2 the spec or the command line is wrong;
3 an internal error (a bug in fsmlang).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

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
EXIT_OK, EXIT_VIOLATION, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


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
    """The command-line parser; with `only`, the other verbs are listed but their modules not
    imported (a verb's arguments matter only when it runs, so `check` loads no simulator code)."""
    from ._version import __version__

    parser = _Parser(
        prog="fsmlang",
        description="FSP specifications of robot behaviour assemblages: verify them as LTSA does, "
                    "compile them into controllers, simulate robot teams that run them.",
        epilog="exit codes: 0 no violation, 1 a violation was found, 2 the spec or the command "
               "line is wrong, 3 an internal error. `fsmlang VERB --help` for a verb's options.")
    parser.add_argument("--version", action="version", version=f"fsmlang {__version__}")
    sub = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=_Parser)
    sub.required = True
    for verb, text in VERBS.items():
        if only is not None and verb != only:
            sub.add_parser(verb, help=text, description=text)
            continue
        mod = _verb_module(verb)
        if mod is None:
            continue
        p = sub.add_parser(verb, help=text, description=text)
        mod.register(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    from .diagnostics import FsmlangError, UsageError, render

    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_chosen_verb(argv))
    args = parser.parse_args(argv)
    try:
        return int(args._run(args))
    except FsmlangError as e:
        for d in e.diagnostics:
            print(render(d, e.source), file=sys.stderr)
        return EXIT_INPUT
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
    except BrokenPipeError:
        return EXIT_OK
    except Exception as e:  # a bug: say so and where to report it
        return _internal_error(e)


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
