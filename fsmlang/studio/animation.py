"""The studio's animator: fsmlang's own `Animator` (the `fsmlang animate` logic) on the model the page
shows, its state shaped as JSON for the buttons, the history and the drawing."""

from __future__ import annotations

from ..analysis.animator import SEE_HELP, Animator
from ..model.lts import ERROR, LTS


def lts_of(model: dict) -> LTS:
    """The LTS of a model as `analysis.model` sends it to the page."""
    return LTS(model["name"], tuple(model["states"]), tuple(model["actions"]),
               tuple(tuple(t) for t in model["transitions"]), frozenset(model["end_states"]))


class StudioAnimator:
    """One tab's walk through the drawn target's LTS."""

    def __init__(self, target: str, model: dict) -> None:
        self.target = target
        self.animator = Animator(lts_of(model))

    def snapshot(self, message: str | None = None) -> dict:
        """What the page shows: the state, the enabled moves (numbered as `step` takes them), the
        whole alphabet, the path taken, and whether the walk is stuck (deadlock, END or ERROR)."""
        a = self.animator
        lts = a.lts
        enabled = a.enabled()
        return {
            "target": self.target,
            "state": a.state,
            "name": lts.state_name(a.state),
            "alphabet": list(lts.alphabet),
            "enabled": [[action, d, lts.state_name(d)] for action, d in enabled],
            "path": [[lts.actions[act], d, lts.state_name(d)] for act, d in a.path],
            "stuck": None if enabled else
            "error" if a.state == ERROR else "end" if a.state in lts.end_states else "deadlock",
            **({"message": message} if message else {}),
        }

    def do(self, op: str, choice=None, actions=None) -> dict:
        """Apply one request of the page: reset, back, step (a 1-based choice) or walk (by names)."""
        a = self.animator
        if op == "reset":
            a.reset()
        elif op == "back":
            if not a.back():
                return self.snapshot("already at the start state")
        elif op == "step":
            if not isinstance(choice, int) or isinstance(choice, bool) or \
                    not 1 <= choice <= len(a.enabled()):
                return self.snapshot(f"no action numbered {choice!r} here")
            a.step(choice)
        elif op == "walk":  # a trace by action names; a name enabled twice takes its first move
            for name in actions or []:
                numbers = [i for i, (act, _) in enumerate(a.enabled(), 1) if act == name]
                if not numbers:
                    resolved = a.resolve(str(name))  # says why (not enabled, not in the alphabet)
                    why = resolved.removesuffix(f" {SEE_HELP}").removesuffix(".") \
                        if isinstance(resolved, str) else None
                    return self.snapshot(why)
                a.step(numbers[0])
        else:
            return self.snapshot(f"unknown animator request {op!r}")
        return self.snapshot()
