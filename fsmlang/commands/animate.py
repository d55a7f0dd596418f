"""`fsmlang animate FILE [--target T] [--trace TRACE]`: LTSA's animator in the terminal.

Shows the current state, the enabled actions numbered and the rest of the alphabet as not enabled
(LTSA's animator ticks the enabled ones of the whole alphabet); a command is a number or an action
name, `back`, `trace`, `reset`, `help` or `quit`. In a terminal the line editor is the standard
library's readline (through `cmd`): Up and Down recall earlier commands, Tab completes the enabled
actions and the commands. It also reads lines from a pipe, so a session can be scripted:
`printf 'on\\nred_visible\\nback\\ntrace\\nquit\\n' | fsmlang animate specs/hom_for.fsp`.
`--trace FILE` (from `fsmlang check --trace-dir` or `--format json`) loads a counterexample: `next`
(or an empty line) takes its next step, `replay` takes all that are left, state by state.
"""

from __future__ import annotations

import argparse
import cmd
import sys
from pathlib import Path
from typing import TextIO

from ..analysis.animator import HELP, Animator
from ..model.lts import LTS
from ._replay import end_divergence

REPLAY_HELP = "replaying a trace: next (or an empty line) takes its next step, replay all the rest"
COMMANDS = ("back", "trace", "reset", "help", "quit", "next", "replay")


def register(parser: argparse.ArgumentParser) -> None:
    """The verb's arguments."""
    parser.add_argument("file", metavar="FILE", help="an FSP file (.fsp or .lts), or an .aut automaton")
    parser.add_argument("--target", "-t", metavar="T",
                        help="the process or composite to animate (default: LTSA's choice)")
    parser.add_argument("--trace", metavar="FILE",
                        help="replay a counterexample: a trace file of `check --trace-dir`, or a "
                             "`check --format json` report (its first finding with a trace)")
    parser.add_argument("--long-names", action="store_true",
                        help="name composite states by their components' full path-like names")


class _Shell(cmd.Cmd):
    """The animator's command loop: readline editing, history and completion in a terminal."""

    intro = None

    def __init__(self, anim: Animator, stdin: TextIO, stdout: TextIO, echo: bool, trace=None,
                 changed: str | None = None):
        interactive = stdin.isatty() if hasattr(stdin, "isatty") else False
        super().__init__(completekey="tab" if interactive else None, stdin=stdin, stdout=stdout)
        self.use_rawinput = interactive
        self.prompt = "> "
        self.anim = anim
        self.echo = echo
        self.trace = trace  # the fsmlang.report.tracefile.Trace being replayed, or None
        self.plan: list[str] = [*trace.actions, *trace.cycle] if trace is not None else []
        self.done = 0  # how many of the plan's steps were taken, in order from the start
        self.changed = changed  # why the spec may not be the trace's, when it may not be

    # ---- output ----------------------------------------------------------------------------------
    def say(self, *lines: str) -> None:
        self.stdout.write("\n".join(lines) + "\n")

    def _where(self) -> list[str]:
        lines = self.anim.describe()
        if self.plan:
            if self.done < len(self.plan):
                lines.append(f"  replay: step {self.done + 1} of {len(self.plan)} is "
                             f"{self.plan[self.done]} (next, or an empty line)")
            else:
                found = f"; check reported state {self.trace.final_state}" \
                    if self.trace.final_state else ""
                lines.append(f"  replay: the end of the trace ({len(self.plan)} steps{found})")
                off = end_divergence(self.trace, self.anim, self._loop_start())
                if off:
                    lines.append(f"  replay diverged at its end: {off}{self._why()}")
        return lines

    def _loop_start(self) -> int:
        """The state after the trace's prefix (where its cycle begins)."""
        k = len(self.trace.actions)
        return self.anim.path[k - 1][1] if k else 0

    def _why(self) -> str:
        """Why a replay may diverge, when something is known."""
        return f" ({self.changed})" if self.changed else ""

    # ---- the loop --------------------------------------------------------------------------------
    def precmd(self, line: str) -> str:
        if self.echo and line != "EOF":
            self.stdout.write(line.strip() + "\n")
        return line.strip()

    def emptyline(self) -> bool:
        if self.plan and self.done < len(self.plan):
            return self.do_next("")
        return False

    def default(self, line: str) -> bool:
        if line == "EOF":  # end of input ends the session
            self.say("")
            return True
        if line in ("exit", "q"):
            return True
        choice = self.anim.resolve(line)
        if isinstance(choice, str):
            self.say(choice)
            return False
        action = self.anim.enabled()[choice - 1][0]
        self._take(choice)
        self.say(f"-> {action}", *self._where())
        return False

    def _take(self, choice: int) -> None:
        """Step, keeping the replay's place when the step is the trace's next one."""
        action = self.anim.enabled()[choice - 1][0]
        on_plan = self.plan and self.done < len(self.plan) and self.plan[self.done] == action \
            and len(self.anim.path) == self.done
        self.anim.step(choice)
        if on_plan:
            self.done += 1

    # ---- commands --------------------------------------------------------------------------------
    def do_quit(self, arg: str) -> bool:
        """Leave the animator."""
        return True

    def do_help(self, arg: str) -> bool:
        """The list of commands."""
        self.say(HELP, *([REPLAY_HELP] if self.plan else []))
        return False

    def do_trace(self, arg: str) -> bool:
        """The actions taken from the start."""
        self.say("trace:", *([f"    {a}" for a in self.anim.trace] or ["    (empty)"]))
        return False

    def do_reset(self, arg: str) -> bool:
        """Back to the start state (a replay starts again too)."""
        self.anim.reset()
        self.done = 0
        self.say(*self._where())
        return False

    def do_back(self, arg: str) -> bool:
        """Undo the last step."""
        if self.anim.back():
            self.done = min(self.done, len(self.anim.path))
            self.say(*self._where())
        else:
            self.say("already at the start state")
        return False

    def do_next(self, arg: str) -> bool:
        """Take the replayed trace's next step."""
        if not self.plan:
            self.say("no trace is being replayed (animate FILE --trace TRACE)")
            return False
        if self.done >= len(self.plan) or len(self.anim.path) != self.done:
            self.say("not on the trace here: reset, or back to where it was left"
                     if self.done < len(self.plan) else "the trace has no more steps")
            return False
        action = self.plan[self.done]
        choice = self.anim.resolve(action)
        if isinstance(choice, str):
            here = self.anim.lts.state_name(self.anim.state)
            self.say(f"replay diverged at step {self.done + 1} of {len(self.plan)}: {action} is not "
                     f"enabled in state {here}{self._why()}")
            return False
        self._take(choice)
        self.say(f"-> {action}", *self._where())
        return False

    def do_replay(self, arg: str) -> bool:
        """Take every step of the replayed trace that is left, state by state."""
        if not self.plan:
            return self.do_next(arg)
        while self.done < len(self.plan) and len(self.anim.path) == self.done:
            before = self.done
            self.do_next("")
            if self.done == before:
                break
        return False

    # ---- completion: the enabled actions first, then the commands --------------------------------
    def completenames(self, text: str, *ignored) -> list[str]:
        enabled = [a for a, _ in self.anim.enabled()]
        commands = COMMANDS if self.plan else COMMANDS[:-2]  # next and replay only with a trace
        words = list(dict.fromkeys([*enabled, *commands]))
        return [w for w in words if w.startswith(text)]

    def completedefault(self, text: str, line: str, begidx: int, endidx: int) -> list[str]:
        return self.completenames(text)

    def parseline(self, line: str):
        """Whole lines are commands: an action name such as `r.1.on` is never split at its dots."""
        line = line.strip()
        if not line:
            return None, None, line
        name = line if line in COMMANDS else None
        return name, "", line


def run_session(lts: LTS, stdin: TextIO, stdout: TextIO, echo: bool = False,
                trace=None, changed: str | None = None) -> int:
    """Run the animator on `lts`, reading commands from `stdin` until `quit` or end of input.

    `echo` repeats each command after the prompt, so a scripted session reads as a transcript;
    `trace` (a fsmlang.report.tracefile.Trace) is a counterexample to replay step by step, and
    `changed` why the spec may not be the one it was found in (said when the replay diverges).
    """
    shell = _Shell(Animator(lts), stdin, stdout, echo, trace, changed)
    shell.say(f"Animating {lts.name}: {lts.n_states} states, {lts.n_transitions} transitions", HELP)
    if trace is not None:
        whose = f" of {trace.target}" if trace.target else ""
        shell.say(f"the {trace.check} trace{whose}, {len(shell.plan)} steps; {REPLAY_HELP}")
        if changed:
            shell.say(f"note: {changed}; the replay may diverge")
    shell.say(*shell._where())
    try:
        shell.cmdloop()
    except KeyboardInterrupt:
        shell.say("")
    return 0


def run(args: argparse.Namespace) -> int:
    """Compile the target and animate it on stdin/stdout."""
    from ..diagnostics import UsageError
    from ._target import load_target

    path = Path(args.file)
    if str(path) == "-":
        raise UsageError("-: animate reads its commands from the standard input, so the spec must "
                         "be a file")
    if not path.exists():  # a folder or FIFO is the loader's to explain
        raise UsageError(f"{path}: no such file")
    trace = changed = None
    if args.trace:
        from ..report.tracefile import read_trace

        trace = read_trace(args.trace, args.target)
    from_trace = args.target is None and trace is not None and trace.target  # its own target
    try:
        t = load_target(path, trace.target if from_trace else args.target, long_names=args.long_names)
    except UsageError as e:
        if not from_trace:
            raise
        raise UsageError(f"--trace {args.trace}: a {trace.check} trace of {trace.target}"
                         + (f" (in {trace.file})" if trace.file else "") + f"; {e}") from None
    if trace is not None:
        from ._replay import changed_since, refuse_foreign

        refuse_foreign(trace, args.trace, t.name, t.lts)
        changed = changed_since(trace, path)
    return run_session(t.lts, sys.stdin, sys.stdout, echo=not sys.stdin.isatty(), trace=trace,
                       changed=changed)
