"""`fsmlang animate FILE [--target T]`: LTSA's animator in the terminal, scriptable through stdin.

Shows the current state and the enabled actions, numbered; a command is a number or an action name,
`back`, `trace`, `reset`, `help` or `quit`. It reads lines from stdin, so a session can be replayed:
`printf 'on\\nred_visible\\nback\\ntrace\\nquit\\n' | fsmlang animate specs/hom_for.fsp`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

from ..model.lts import ERROR, LTS

HELP = "commands: a number or an action name, back, trace, reset, help, quit"


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="an FSP file (.fsp or .lts)")
    parser.add_argument("--target", "-t", metavar="T",
                        help="the process or composite to animate (default: LTSA's choice)")


class Animator:
    """A walk through an LTS: the current state, the path taken, and moves along enabled transitions."""

    def __init__(self, lts: LTS):
        self.lts = lts
        self.table = lts.out_table()
        self.path: list[tuple[int, int]] = []  # (action index, state reached), in order taken
        self.state = 0

    def enabled(self) -> list[tuple[str, int]]:
        """The (action, next state) pairs leaving the current state, in action order."""
        if self.state == ERROR:
            return []
        return [(self.lts.actions[a], d) for a, d in self.table[self.state]]

    def step(self, choice: int) -> None:
        """Take the enabled transition numbered `choice` (from 1, as shown)."""
        a, d = self.table[self.state][choice - 1]
        self.path.append((a, d))
        self.state = d

    def back(self) -> bool:
        """Undo the last step; False when at the start."""
        if not self.path:
            return False
        self.path.pop()
        self.state = self.path[-1][1] if self.path else 0
        return True

    def reset(self) -> None:
        """Return to the start state with an empty trace."""
        self.path.clear()
        self.state = 0

    @property
    def trace(self) -> list[str]:
        """The actions taken from the start state."""
        return [self.lts.actions[a] for a, _ in self.path]

    def describe(self) -> list[str]:
        """The current state and its numbered enabled actions, as the animator shows them."""
        name = self.lts.state_name(self.state)
        num = "-1" if self.state == ERROR else str(self.state)
        lines = [f"state {num} {name}"]
        enabled = self.enabled()
        if self.state == ERROR:
            lines.append("  ERROR: a property was violated (back or reset to go on)")
        elif not enabled:
            kind = "END: terminated" if self.state in self.lts.end_states else "DEADLOCK"
            lines.append(f"  no action is enabled: {kind} (back or reset to go on)")
        actions = [a for a, _ in enabled]
        for i, (a, d) in enumerate(enabled, 1):
            extra = f" (-> {self.lts.state_name(d)})" if actions.count(a) > 1 else ""
            lines.append(f"  {i} {a}{extra}")
        return lines

    def resolve(self, command: str) -> int | str:
        """The 1-based number of the transition a command names, or an error message."""
        enabled = self.enabled()
        if command.isdigit():
            n = int(command)
            if 1 <= n <= len(enabled):
                return n
            return f"no action numbered {n} here (1..{len(enabled)})" if enabled else \
                "no action is enabled here"
        matches = [i for i, (a, _) in enumerate(enabled, 1) if a == command]
        if len(matches) == 1:
            return matches[0]
        if matches:
            return (f"'{command}' leads to {len(matches)} states here; choose by number: "
                    + ", ".join(str(m) for m in matches))
        from ..diagnostics import did_you_mean

        hint = did_you_mean(command, [a for a, _ in enabled])
        known = "" if command in self.lts.actions else " (not in the alphabet)"
        return (f"'{command}' is not enabled here{known}"
                + (f"; {hint}" if hint else "") + f"; {HELP}")


def run_session(lts: LTS, stdin: TextIO, stdout: TextIO, echo: bool = False) -> int:
    """Run the animator on `lts`, reading commands from `stdin` until `quit` or end of input.

    `echo` repeats each command after the prompt, so a scripted session reads as a transcript.
    """
    anim = Animator(lts)

    def say(*lines: str) -> None:
        stdout.write("\n".join(lines) + "\n")

    say(f"Animating {lts.name}: {lts.n_states} states, {lts.n_transitions} transitions", HELP)
    say(*anim.describe())
    while True:
        stdout.write("> ")
        stdout.flush()
        line = stdin.readline()
        if not line:
            say("")
            return 0
        command = line.strip()
        if echo:
            stdout.write(command + "\n")
        if not command:
            continue
        if command in ("quit", "exit", "q"):
            return 0
        if command == "help":
            say(HELP)
        elif command == "trace":
            say("trace:", *([f"    {a}" for a in anim.trace] or ["    (empty)"]))
        elif command == "reset":
            anim.reset()
            say(*anim.describe())
        elif command == "back":
            if anim.back():
                say(*anim.describe())
            else:
                say("already at the start state")
        else:
            choice = anim.resolve(command)
            if isinstance(choice, str):
                say(choice)
            else:
                action = anim.enabled()[choice - 1][0]
                anim.step(choice)
                say(f"-> {action}", *anim.describe())


def run(args: argparse.Namespace) -> int:
    """Compile the target and animate it on stdin/stdout."""
    from ..diagnostics import UsageError

    path = Path(args.file)
    if not path.is_file():
        raise UsageError(f"{path}: no such file")
    from .. import compile_lts

    lts = compile_lts(path, target=args.target)
    return run_session(lts, sys.stdin, sys.stdout, echo=not sys.stdin.isatty())
