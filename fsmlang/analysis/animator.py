"""LTSA's animator as a value: a walk through an LTS, its enabled moves, its history and step back.

The terminal animator (`fsmlang animate`) and the studio's animator both drive this one class.
"""

from __future__ import annotations

from ..model.lts import ERROR, LTS

HELP = "commands: a number or an action name, back, trace, reset, help, quit"
SEE_HELP = "Type help for the commands."  # ends the message of a command that is no move here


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
        others = [a for a in self.lts.alphabet if a not in actions]
        if others:
            lines.append("  not enabled: " + ", ".join(others))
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
        known = command in self.lts.actions
        if hint is None and not known:  # a slip of an action that is not enabled here either
            hint = did_you_mean(command, self.lts.alphabet)
            hint = hint and f"{hint} It is not enabled here either."
        text = f"'{command}' is not enabled here" + ("" if known else " (not in the alphabet)")
        return text + (f"; {hint}" if hint else ".") + f" {SEE_HELP}"
