"""The grid of a sweep: teams x parameters x team sizes x seeds, parsed from the command line and expanded
in one fixed order (the order of the rows of results.csv).

A *team* is a list of (spec, share): `--spec FILE` is a team of one spec, `--team A.fsp:1,B.fsp:1` a
heterogeneous one whose shares are scaled to each team size (1:1 with 4 robots is 2 + 2).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..diagnostics import UsageError, did_you_mean
from ..model.lts import LTS
from ..sim.tasks.registry import REFERENCES, SHAPES, TASK_NAMES, check_task, get_task
from ..sim.tasks.registry import TASKS as REGISTRY

__all__ = ["DEFAULT_STEPS", "PARAMETERS", "REFERENCES", "SHAPES", "Run", "Team", "check_task",
           "expand_grid", "parse_count", "parse_int_list", "parse_params", "parse_team", "spec_team"]

TASKS = TASK_NAMES
DEFAULT_ROBOTS = {name: t.robots for name, t in REGISTRY.items()}
DEFAULT_STEPS = {name: t.steps for name, t in REGISTRY.items()}
DEFAULT_SPEC_LABEL = "default"  # the `specs` column when the task's built-in spec is used


def _positive(name: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--param {name}: {text!r} is not a number") from None
    if not math.isfinite(value) or value <= 0:
        raise UsageError(f"--param {name}: {text!r} must be a positive finite number")
    return value


def _choice(choices: Sequence[str]):
    def parse(name: str, text: str) -> str:
        if text not in choices:
            hint = did_you_mean(text, choices)
            raise UsageError(f"--param {name}: {text!r} is not one of {', '.join(choices)}"
                             + (f" ({hint})" if hint else ""))
        return text
    return parse


def _count(name: str, text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"--param {name}: {text!r} is not a whole number") from None
    if value < 0:
        raise UsageError(f"--param {name}: {text!r} must be >= 0")
    return value


def _non_negative(name: str, text: str) -> float:
    return 0.0 if text.strip() in ("0", "0.0") else _positive(name, text)


def _probability(name: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--param {name}: {text!r} is not a number") from None
    if not 0 <= value < 1:
        raise UsageError(f"--param {name}: {text!r} must be a probability in [0, 1)")
    return value


def _range(name: str, text: str) -> float:
    return math.inf if text.strip().lower() == "inf" else _positive(name, text)


def _parser(kind):
    """The --param parser of a registry parameter kind."""
    if isinstance(kind, tuple):
        return _choice(kind)
    return {"positive": _positive, "non-negative": _non_negative, "count": _count,
            "probability": _probability, "range": _range}[kind]


# task -> parameter -> parser(name, text) -> value; each reaches the task's world (the registry).
# Every run carries every parameter of its task (the default when not swept), so a row says exactly
# what it ran and resumption never confuses a default run with a swept one.
# physical bounds of the positive parameters, with their units: past them the potential fields
# overflow (NaN motor commands) or the run means nothing physically
_BOUNDS = {"radius": (5, "m"), "v_max": (50, "m/s"), "a_max": (500, "m/s^2"),
           "eta": (1e3, "m^2/s^2"), "rho_0": (50, "m"), "spacing": (100, "m"),
           "sensor_noise": (100, "m"), "fov": (360, "deg"),
           "attractors_per_colour_per_robot": (1000, "per colour per robot"),
           "obstacles": (10_000, "obstacles"), "noise_tau": (1e4, "s"), "sensor_bias": (100, "m"),
           "false_rate": (1e3, "1/s"), "give_up": (1e5, "s")}


def _param_parser(name: str, kind):
    """The --param parser of a registry parameter: its kind's, within its physical bounds."""
    base = _parser(kind)
    if name not in _BOUNDS or isinstance(kind, tuple):
        return base
    high, unit = _BOUNDS[name]

    def parse(option: str, text: str):
        value = base(option, text)
        if not value <= high:
            raise UsageError(f"--param {option}: {text!r} is out of range: {option} must be above "
                             f"0 and at most {high:g} {unit}")
        return value
    return parse


PARAMETERS = {name: {p: _param_parser(p, param.kind) for p, param in t.all_params().items()}
              for name, t in REGISTRY.items()}


def default_params(task: str) -> dict[str, object]:
    """The value each parameter of `task` has when it is not swept (the simulator's defaults)."""
    return get_task(task).defaults()


def format_value(value: object) -> str:
    """The canonical CSV text of a value: ints plainly, floats to 12 significant digits, None empty.

    12 digits drop the last bits of float noise (0.20249999999999999 is written 0.2025).
    """
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return format(value, ".12g")
    return str(value)


def parse_int_list(option: str, text: str, minimum: int = 1) -> tuple[int, ...]:
    """'2,4,8' -> (2, 4, 8); every item an integer >= minimum, none repeated."""
    items = [t.strip() for t in str(text).split(",")]
    out: list[int] = []
    for item in items:
        try:
            value = int(item)
        except ValueError:
            raise UsageError(f"{option}: {item!r} is not an integer (in {text!r})") from None
        if value < minimum:
            raise UsageError(f"{option}: {value} must be >= {minimum} (in {text!r})")
        if value in out:
            raise UsageError(f"{option}: {value} is given twice (in {text!r})")
        out.append(value)
    return tuple(out)


def parse_count(option: str, value: object, minimum: int = 1) -> int:
    """An integer option >= minimum, or UsageError naming the option."""
    if isinstance(value, bool):
        raise UsageError(f"{option} must be an integer >= {minimum}, got {value!r}")
    try:
        number = int(str(value))
    except ValueError:
        raise UsageError(f"{option} must be an integer >= {minimum}, got {value!r}") from None
    if number < minimum:
        raise UsageError(f"{option} must be an integer >= {minimum}, got {value!r}")
    return number


def parse_params(task: str, texts: Sequence[str]) -> tuple[tuple[str, tuple[object, ...]], ...]:
    """['v_max=0.4,0.5'] -> (('v_max', (0.4, 0.5)),), in the order given, each value checked."""
    known = PARAMETERS[task]
    out: list[tuple[str, tuple[object, ...]]] = []
    for text in texts:
        name, sep, values = str(text).partition("=")
        name = name.strip()
        if not sep or not name or not values.strip():
            raise UsageError(f"--param needs NAME=V1,V2,..., got {text!r}")
        if name not in known:
            hint = did_you_mean(name, tuple(known))
            options = ", ".join(known) if known else "none"
            raise UsageError(f"--param: {task} has no parameter {name!r} (it has: {options})"
                             + (f"; {hint}" if hint else ""))
        if name in (n for n, _ in out):
            raise UsageError(f"--param {name} is given twice")
        parsed = tuple(known[name](name, v.strip()) for v in values.split(","))
        if len(set(parsed)) != len(parsed):
            raise UsageError(f"--param {name}: a value is given twice (in {text!r})")
        out.append((name, parsed))
    return tuple(out)


@dataclass(frozen=True)
class TeamMember:
    """One spec of a team: the file as given (its label), its compiled LTS, its share of the team."""

    label: str
    lts: LTS | None
    share: int
    sha256: str = ""  # of the file's bytes ("" for the built-in spec): what resumption matches


@dataclass(frozen=True)
class Team:
    """A team composition; `specs` is its label in results.csv."""

    members: tuple[TeamMember, ...]

    @property
    def specs(self) -> str:
        """'a.fsp' for one spec, 'a.fsp:1,b.fsp:1' for a mixed team, 'default' for the built-in."""
        if len(self.members) == 1:
            return self.members[0].label
        return ",".join(f"{m.label}:{m.share}" for m in self.members)

    @property
    def content(self) -> str:
        """The `spec_sha256` column: each member's content hash (with its share in a mixed team)."""
        if len(self.members) == 1:
            return self.members[0].sha256
        return ",".join(f"{m.sha256}:{m.share}" for m in self.members)

    @property
    def total(self) -> int:
        """Sum of the shares."""
        return sum(m.share for m in self.members)

    def counts_for(self, robots: int) -> tuple[int, ...]:
        """Robots per member for a team of `robots`, the shares scaled exactly, else UsageError."""
        total = self.total
        if any(robots * m.share % total for m in self.members):
            raise UsageError(f"--robots {robots} cannot be split as the team {self.specs} "
                             f"(shares {':'.join(str(m.share) for m in self.members)} must scale "
                             f"to whole robots)")
        return tuple(robots * m.share // total for m in self.members)


def _spec_label(path: str) -> str:
    return Path(path).as_posix()


def spec_sha256(path: str) -> str:
    """The SHA-256 of a spec file's bytes (capped read): a run is identified by what it ran."""
    import hashlib

    from ..fileio import read_limited

    return hashlib.sha256(read_limited(path)).hexdigest()


def compile_spec(path: str) -> LTS:
    """The LTS of a spec file through the one loader, or UsageError when the file is missing."""
    from ..sim.tasks.registry import read_spec

    return read_spec(path)


def parse_team(text: str) -> Team:
    """'a.fsp:2,b.fsp:2' -> a Team with each spec compiled; shares are integers >= 1."""
    members = []
    for item in str(text).split(","):
        path, sep, share = item.strip().rpartition(":")
        if not sep or not path:
            raise UsageError(f"--team needs SPEC:COUNT,..., got {item.strip()!r} (in {text!r})")
        count = parse_count(f"--team {path}", share.strip())
        members.append(TeamMember(_spec_label(path), compile_spec(path), count, spec_sha256(path)))
    labels = [m.label for m in members]
    if len(set(labels)) != len(labels):
        raise UsageError(f"--team names a spec twice (in {text!r})")
    return Team(tuple(members))


def spec_team(path: str | None) -> Team:
    """The team of one spec (the task's built-in spec when `path` is None)."""
    if path is None:
        return Team((TeamMember(DEFAULT_SPEC_LABEL, None, 1),))
    return Team((TeamMember(_spec_label(path), compile_spec(path), 1, spec_sha256(path)),))


@dataclass(frozen=True, eq=False)
class Run:
    """One simulation of the grid; `key()` identifies it in results.csv (resumption)."""

    task: str
    team: Team
    robots: int
    seed: int
    steps: int
    params: tuple[tuple[str, object], ...]

    def key_fields(self) -> dict[str, str]:
        """The identifying columns as written in results.csv: key columns, then every parameter."""
        from .._version import __version__

        fields = {"task": self.task, "specs": self.team.specs, "robots": str(self.robots),
                  "seed": str(self.seed), "steps": str(self.steps),
                  "spec_sha256": self.team.content, "fsmlang": __version__}
        fields.update({name: format_value(v) for name, v in self.params})
        return fields

    def key(self) -> tuple[str, ...]:
        """The identity of the run for resumption: task, spec contents, robots, seed, steps,
        fsmlang's version and every parameter; the spec's path text (`specs`) is not part of it."""
        fields = self.key_fields()
        return tuple(fields[c] for c in fields if c != "specs")

    def counts(self) -> tuple[int, ...]:
        """Robots per team member (soccer deals a team over one side's five roles)."""
        return self.team.counts_for(get_task(self.task).side or self.robots)


def expand_grid(task: str, teams: Sequence[Team], robots: Sequence[int] | None, seeds: int,
                steps: int, params: Sequence[tuple[str, Sequence[object]]]) -> list[Run]:
    """Every run, in the grid's order: team, then parameter values, then team size, then seed.

    Each run's params hold every parameter of the task in PARAMETERS order, unswept ones at default.
    """
    names = [n for n, _ in params]
    defaults = default_params(task)
    runs = []
    for team in teams:
        sizes = tuple(robots) if robots else (
            get_task(task).fixed_robots or (team.total if len(team.members) > 1
                                            else DEFAULT_ROBOTS[task]),)
        for values in itertools.product(*(v for _, v in params)):
            for n in sizes:
                team.counts_for(get_task(task).side or n)  # a split that fails, fails before any run
                chosen = {**defaults, **dict(zip(names, values))}
                full = tuple((p, chosen[p]) for p in PARAMETERS[task])
                for seed in range(seeds):
                    runs.append(Run(task, team, n, seed, steps, full))
    return runs
