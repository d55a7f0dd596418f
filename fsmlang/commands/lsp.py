"""`fsmlang lsp`: the FSP language server on stdin/stdout, for any LSP client (VS Code, Neovim, ...)."""

from __future__ import annotations

import argparse


def register(p: argparse.ArgumentParser) -> None:
    """Arguments of `lsp`."""
    p.add_argument("--stdio", action="store_true",
                   help="talk LSP on stdin/stdout (the only transport; accepted for clients that pass it)")
    p.add_argument("--max-states", type=int, default=None, metavar="N",
                   help="explore at most N states per target while editing (default 100,000)")
    p.add_argument("--no-explore", action="store_true",
                   help="static checks only: no deadlock, safety, progress or LTL search while editing")


def run(args: argparse.Namespace) -> int:
    """Serve until the client exits; 0 on a normal end."""
    from ..diagnostics import UsageError
    from ..lsp.server import Settings, serve

    settings = Settings()
    if args.max_states is not None:
        if args.max_states <= 0:
            raise UsageError("--max-states must be a positive number")
        settings.max_states = args.max_states
    settings.explore = not args.no_explore
    return serve(settings)
