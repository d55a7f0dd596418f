"""The colours of the simulator's pictures, in one place: the CLI's renders (sim/render.py) and the
studio's canvas (sent in the scene of a run) both read them, so a state has one colour everywhere.

Invariants (tests/sim/test_pictures.py holds them): no state colour is near an object's, a team's, the
ball's or an obstacle's colour, so a DELIVER_RED robot never reads as a red attractor, and the east
team is orange (as docs/simulator.md says), which no state uses.
"""

from __future__ import annotations

from collections.abc import Iterable

OBJECT_COLOURS = {"red": "#d62728", "blue": "#1f77b4"}  # attractors and their bins
TEAM_COLOURS = ("#1c3f94", "#f08c00")  # west dark blue, east orange
BALL_COLOUR = "#ffffff"
OBSTACLE_COLOUR = "#555555"
OFF_COLOUR = "#9e9e9e"  # a robot that is off (or a state no spec names)
TRAIL_COLOUR = "#444444"  # trails of robots with no team

# Distinct colours for states, in the order the run's specs list their states: tab10 and tab20b
# without anything reddish, bluish, orange or grey (the objects', teams' and OFF's colours).
STATE_PALETTE = ("#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf",
                 "#637939", "#7b4173", "#8c6d31", "#e7ba52")


def state_colours(state_names: Iterable[str]) -> dict[str, str]:
    """A colour for every state name (duplicates once, first listing first); OFF is always grey.

    >>> state_colours(["OFF", "WANDER", "ACQUIRE_RED"])
    {'OFF': '#9e9e9e', 'WANDER': '#2ca02c', 'ACQUIRE_RED': '#9467bd'}
    """
    out: dict[str, str] = {}
    k = 0
    for s in state_names:
        if s in out:
            continue
        if s.upper() == "OFF":
            out[s] = OFF_COLOUR
        else:
            out[s] = STATE_PALETTE[k % len(STATE_PALETTE)]
            k += 1
    return out


def run_state_names(sim) -> list[str]:
    """The states of a run's specs, each once, in the order its groups' controllers list them."""
    return [s for g in sim.groups for s in g.controller.state_names]


def scene_colours(sim) -> dict:
    """Every colour a picture of `sim` uses, as JSON for the studio's canvas."""
    return {"states": state_colours(run_state_names(sim)), "objects": dict(OBJECT_COLOURS),
            "teams": list(TEAM_COLOURS), "ball": BALL_COLOUR, "obstacle": OBSTACLE_COLOUR,
            "off": OFF_COLOUR}


def metric_colour(name: str) -> str | None:
    """The colour of a metric named after an object or a team (`delivered_red` red, `goals_east`
    orange), as the studio's live plot draws it; None: the plot's next colour.

    >>> metric_colour("goals_east"), metric_colour("steps")
    ('#f08c00', None)
    """
    words = name.split("_")
    for colour, value in OBJECT_COLOURS.items():
        if colour in words:
            return value
    for team, value in zip(("west", "east"), TEAM_COLOURS):
        if team in words:
            return value
    return None
