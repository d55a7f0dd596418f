"""The table-driven controller in plain standard-library Python, shared by the runtime and generated code.

`fsmlang.controller.runtime.Controller` subclasses `TableController`, and `fsmlang compile` copies the
text below the marker line into every generated module, so both behave identically by construction.
This file must therefore import only the standard library and pass `ruff check` on its own.
"""

# --- standalone: the text below is copied verbatim into generated controller modules ---
import difflib
from collections import deque
from collections.abc import Callable, Mapping, Sequence

NOT_ENABLED = -2  # next-state table entry: the state does not offer this releaser


class TransitionError(ValueError):
    """An action was fired that the current state does not offer."""

    def __init__(self, message: str, state: str, action: str, enabled: tuple) -> None:
        super().__init__(message)
        self.state = state
        self.action = action
        self.enabled = enabled


def _hint(name: str, candidates: Sequence[str]) -> str:
    """'; did you mean 'x'?' for the closest candidate, or ''."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


class TableController:
    """A deterministic controller driven by a next-state table over its releasers.

    `state` is the current state's name; `enabled()` the actions possible now, in spec order;
    `fire(action)` takes a transition; `step(releasers)` fires the first enabled action, in spec order,
    whose releaser is true; `history` holds the last `history_limit` actions fired.
    """

    def __init__(
        self,
        name: str,
        state_names: Sequence[str],
        releasers: Sequence[str],
        next_state: Sequence[Sequence[int]],
        end_states: Sequence[int] = (),
        history_limit: int = 1000,
    ) -> None:
        self.name = name
        self.state_names = tuple(state_names)
        self.releasers = tuple(releasers)
        self.end_states = frozenset(end_states)
        n = len(self.state_names)
        if n == 0 or len(next_state) != n:
            raise ValueError(f"controller {name}: need one table row per state, {n} states")
        for row in next_state:
            if len(row) != len(self.releasers) or any(
                    d != NOT_ENABLED and not 0 <= d < n for d in row):
                raise ValueError(f"controller {name}: bad table row {tuple(row)}")
        # _moves[s]: releaser name -> next state index, in spec order (dicts keep insertion order)
        self._moves = tuple(
            {self.releasers[a]: d for a, d in enumerate(row) if d != NOT_ENABLED}
            for row in next_state
        )
        self._enabled = tuple(tuple(m) for m in self._moves)
        self._known = frozenset(self.releasers)
        self._state = 0  # invariant: always a valid state index, never ERROR
        self.history: deque = deque(maxlen=history_limit)
        self._observers: list = []

    @property
    def state(self) -> str:
        """The current state's name."""
        return self.state_names[self._state]

    @property
    def state_index(self) -> int:
        """The current state's number (0 is the start state)."""
        return self._state

    @property
    def at_end(self) -> bool:
        """Whether the controller has terminated successfully (FSP END)."""
        return self._state in self.end_states

    def enabled(self) -> tuple:
        """The actions possible now, in spec order."""
        return self._enabled[self._state]

    def fire(self, action: str) -> str:
        """Take the transition on `action` and return the new state's name; TransitionError if not enabled."""
        moves = self._moves[self._state]
        if action not in moves:
            state, enabled = self.state, self._enabled[self._state]
            offered = ", ".join(enabled) if enabled else "nothing"
            typo = "" if action in self._known else (
                f" ({action!r} is not an action of this spec{_hint(action, self.releasers)})")
            raise TransitionError(
                f"{self.name}: {action!r} is not enabled in state {state}; enabled: {offered}{typo}",
                state, action, enabled)
        source = self._state
        self._state = moves[action]
        self.history.append(action)
        for observer in self._observers:
            observer(action, self.state_names[source], self.state_names[self._state])
        return self.state_names[self._state]

    def step(self, releasers: Mapping[str, bool]) -> str:
        """Fire the first enabled action, in spec order, whose releaser is true, else stay; the state."""
        if not self._known.issuperset(releasers):
            unknown = sorted(set(releasers) - self._known)
            raise ValueError(
                f"{self.name}: unknown releaser {unknown[0]!r}{_hint(unknown[0], self.releasers)} "
                f"(releasers: {', '.join(self.releasers)})")
        for action in self._enabled[self._state]:
            if releasers.get(action):
                return self.fire(action)
        return self.state_names[self._state]

    def reset(self) -> None:
        """Return to the start state and forget the history."""
        self._state = 0
        self.history.clear()

    def add_observer(self, observer: Callable[[str, str, str], None]) -> None:
        """Call `observer(action, source, target)` after every transition fired."""
        self._observers.append(observer)

    def remove_observer(self, observer: Callable[[str, str, str], None]) -> None:
        """Stop calling `observer`."""
        self._observers.remove(observer)

    def __repr__(self) -> str:
        return f"<Controller {self.name} in {self.state}>"
