"""The rule registry: every code a finding or diagnostic carries, with its default severity and an example.

One table that the checks, the configuration, the reports (SARIF `ruleId`, JUnit `type`, JSON `check`
and `code`) and docs/rules.md (fsmlang.report.rules_doc) all read, so a code is spelt one way
everywhere. Codes use underscores; what a user types may use hyphens instead (`releaser-conflict`),
as ruff and mypy accept. This module imports nothing of fsmlang but fsmlang.records (below every
layer): every layer may read it.
"""

from __future__ import annotations

from typing import Literal

from .records import record, seal

__all__ = ["FINDING_CODES", "RULES", "Rule", "Severity", "find_rule", "normalise", "rule"]

Severity = Literal["error", "warning", "note"]
# What a rule is about: a check's answer on a target, or a fault of the input, the run or a controller.
Category = Literal["finding", "syntax", "semantic", "input", "limit", "usage", "note", "controller"]


@record
class Rule:
    """One rule: its code, a short title, its default severity, what it means, and an example.

    `tunable` rules can be selected off, ignored or have their severity changed; the others stop the
    file (it cannot be checked without fixing them). `example` is FSP text that triggers the rule when
    `example_args` are the `fsmlang` arguments after the file (empty: the example is prose).
    """

    code: str
    title: str
    severity: Severity
    category: Category
    summary: str
    example: str
    example_args: tuple[str, ...] = ("check",)
    tunable: bool = True
    shown: str = ""  # how docs/rules.md writes an example too long to print (else the example)


seal(__name__)  # the records above get their methods, made at once


def _rules(*rules: Rule) -> dict[str, Rule]:
    return {r.code: r for r in rules}


# A controllerSpec the environment defeats at once (its second `go` is the violation).
_UNREALISABLE = ("P = (go -> go -> done -> P).\nproperty ONCE = (go -> done -> ONCE).\n"
                 "controllerSpec G = {safety = {ONCE}}\ncontroller ||C = (P)~{G}.")

# The order is the SARIF rules' index order: findings first, then diagnostics by category.
RULES: dict[str, Rule] = _rules(
    Rule("deadlock", "Deadlock", "error", "finding",
         "A reachable state has no outgoing transition and is not END.",
         "STUCK = (on -> STOP)."),
    Rule("property", "Safety property violation", "error", "finding",
         "A trace leads a safety property into its ERROR state.",
         "property SAFE = (a -> b -> SAFE).\nP = (b -> P).\n||S = (P || SAFE)."),
    Rule("progress", "Progress violation", "error", "finding",
         "A terminal set of states contains none of a progress property's actions (or, without "
         "progress properties, misses some action). Ignoring it skips the progress search.",
         "P = (a -> Q), Q = (b -> Q).\nprogress A = {a}"),
    Rule("ltl", "LTL assertion violation", "error", "finding",
         "A trace or lasso violates an `assert` formula. Ignoring it skips the LTL checks.",
         "P = (a -> b -> P).\nassert ALWAYS_A = [] a"),
    Rule("nondeterminism", "Nondeterministic choice", "warning", "finding",
         "A state has two transitions on the same action to different states: ordinary FSP, but a "
         "controller must be deterministic, so it is an error with --controllers and in "
         "`fsmlang compile`.",
         "COIN = (toss -> heads -> COIN | toss -> tails -> COIN)."),
    Rule("unreachable", "Unreachable state", "warning", "finding",
         "A local process is never reached from the start of its definition.",
         "P = (a -> P), Q = (b -> P)."),
    Rule("releaser_conflict", "Releaser conflict", "warning", "finding",
         "Two releasers enabled in one state can be perceived at once; the controller's step() lets "
         "the first in spec order win (reported with --controllers).",
         "R = (on -> W), W = (red -> R | blue -> R).", ("check", "--controllers")),
    Rule("synthesis", "Unrealisable controller", "error", "finding",
         "The environment can defeat a `controller`'s controllerSpec whatever the controller does; "
         "the trace (and, for liveness, the cycle) is its counter-strategy (docs/synthesis.md).",
         _UNREALISABLE),
    Rule("syntax", "Syntax error", "error", "syntax",
         "The text does not follow the FSP grammar.", "P = (a -> -> P).", tunable=False),
    Rule("nesting", "Nesting too deep", "error", "syntax",
         "Brackets are nested deeper than the parser allows.",
         "P = " + "(" * 300 + "a -> STOP" + ")" * 300 + ".", tunable=False,
         shown="P = ((( ... 300 brackets ... (a -> STOP) ... ))).  // deeper than 200"),
    Rule("empty", "No definitions", "error", "syntax",
         "The file holds no definitions (only comments or white space).", "// nothing here",
         tunable=False),
    Rule("undefined", "Undefined name", "error", "semantic",
         "A process, constant, range, set, fluent or assertion is used but never defined (an "
         "undefined local process is LTSA's warning instead: undefined_state).",
         "P = (a -> P).\n||S = (P || Q).", tunable=False),
    Rule("duplicate", "Defined twice", "error", "semantic",
         "Two definitions (or two local processes) have the same name.",
         "P = (a -> P).\nP = (b -> P).", tunable=False),
    Rule("division_by_zero", "Division by zero", "error", "semantic",
         "An expression divides by zero.", "const N = 1/0\nP = (a[N] -> P).", tunable=False),
    Rule("unguarded_recursion", "Unguarded recursion", "error", "semantic",
         "A process refers to itself before taking any action.", "P = P.", tunable=False),
    Rule("recursion", "Recursive definition", "error", "semantic",
         "A composition contains itself, or processes refer to each other with no action between.",
         "||C = (C).", tunable=False),
    Rule("arity", "Wrong number of arguments", "error", "semantic",
         "A parameterised process is given the wrong number of arguments.",
         "P(N=1) = (a[N] -> STOP).\n||C = P(1, 2).", tunable=False),
    Rule("semantic", "Meaningless definition", "error", "semantic",
         "The text parses but a range, guard, alphabet or label does not make sense.",
         "range R = 2..1\nP = (a[i:R] -> P).", tunable=False),
    Rule("property_tau", "Property with a hidden action", "error", "semantic",
         "A `property` process has a tau move (a hidden action); LTSA refuses it too.",
         "property P = (a -> b -> P)\\{a}.", tunable=False),
    Rule("import", "Unreadable import", "error", "input",
         "An `import` names a file that cannot be read as an Aldebaran (.aut) process.",
         'import P = "missing.aut"', tunable=False),
    Rule("ltl_not_safety", "Not a safety formula", "error", "semantic",
         "A `constraint` or `ltl_property` formula has violations that are infinite only, so no "
         "safety process can be built from it (LTSA refuses it too).",
         "P = (a -> P).\nltl_property L = []<> a", tunable=False),
    Rule("format", "Layout would change the meaning", "error", "syntax",
         "`fmt` found that its canonical layout of the file parses differently from the file "
         "itself; the file is left as it is (a bug of the formatter to report).",
         "", (), tunable=False),
    Rule("no_target", "Nothing to check", "error", "semantic",
         "The file defines no process or composite for LTSA's DEFAULT target.",
         "const N = 3", tunable=False),
    Rule("unrealisable", "Unrealisable controller in use", "error", "semantic",
         "A composition (or `compile`, `simulate`) uses a `controller` whose controllerSpec cannot be "
         "met; the message gives the environment's counter-strategy.",
         _UNREALISABLE + "\n||CLOSED = (C || P).", tunable=False),
    Rule("temporal_goal", "Temporal controllerSpec goal", "error", "semantic",
         "A controllerSpec's assumption or liveness names an `assert` with a temporal operator; "
         "MTSA's goals are propositions over fluents (GR(1) reads each as infinitely often).",
         "P = (a -> b -> P).\nassert A = []a\ncontrollerSpec G = {liveness = {A}}\n"
         "controller ||C = (P)~{G}.", tunable=False),
    Rule("not_property", "Safety goal that is no property", "error", "semantic",
         "A controllerSpec's safety names a process that is not a `property`.",
         "P = (a -> P).\nQ = (a -> Q).\ncontrollerSpec G = {safety = {Q}}\ncontroller ||C = (P)~{G}.",
         tunable=False),
    Rule("unknown_action", "Action the environment lacks", "error", "semantic",
         "A controllerSpec's controllable or marking set names an action the environment does not have.",
         "P = (a -> P).\ncontrollerSpec G = {controllable = {b}}\ncontroller ||C = (P)~{G}.",
         tunable=False),
    Rule("env_nondeterminism", "Environment the controller cannot follow", "error", "semantic",
         "A controller's environment has a hidden move or two moves on one action from one state, "
         "so the controller could not tell its state from the actions it sees.",
         "P = (a -> P | a -> STOP).\ncontrollerSpec G = {controllable = {a}}\n"
         "controller ||C = (P)~{G}.", tunable=False),
    Rule("undefined_state", "Undefined indexed state", "warning", "semantic",
         "An index leaves the range of its definition; the state is taken to be ERROR, as LTSA does.",
         "C = C[0],\nC[i:0..1] = (up -> C[i+1] | down -> C[0])."),
    Rule("ltl_alphabet", "LTL formula names an action the target lacks", "warning", "semantic",
         "An `assert` names an action outside the target's alphabet (itself, or as what changes one "
         "of its fluents). LTSA lets it happen freely, "
         "so `<> b` holds and `[] !b` is violated by a `b` the target can never do; the verdicts "
         "stay LTSA's, the warning points at the action.",
         "P = (a -> P).\nassert B = <> b"),
    Rule("io", "Unreadable file", "error", "input",
         "The file or folder does not exist, cannot be read, or a folder holds no spec files.",
         "", ("check", "missing.fsp"), tunable=False),
    Rule("binary", "Binary file", "error", "input",
         "The file contains NUL bytes: it is not text.", "", (), tunable=False),
    Rule("aut", "Malformed .aut file", "error", "input",
         "An Aldebaran .aut automaton (read by `equiv` and `lts`) has a bad header or transition line, "
         "or a state past the count its header declares.", "", (), tunable=False),
    Rule("encoding", "Not UTF-8", "error", "input",
         "The file is not UTF-8 text (an error), or bytes in a comment are not UTF-8 (a warning).",
         "", ()),
    Rule("unknown_target", "Unknown target", "error", "usage",
         "`--target` names no process or composite of the file.",
         "P = (a -> P).", ("check", "--target", "Q"), tunable=False),
    Rule("config", "Bad configuration", "error", "usage",
         "A `[tool.fsmlang]` table or `fsmlang.toml` is not valid TOML, has an unknown key, or names "
         "an unknown rule (the command line's own mistakes exit 2 before any file is read).",
         "", (), tunable=False),
    Rule("unknown_rule", "Unknown rule in a suppression comment", "error", "usage",
         "A `// fsmlang: ignore[...]` comment names a rule that does not exist.",
         "P = (a -> P). // fsmlang: ignore[no_such_rule]", tunable=False),
    Rule("state_explosion", "State space limit", "error", "limit",
         "A state space grew past --max-states or --max-memory (or the BDD engine past "
         "--max-nodes), its work ran past --time-limit, elaborating one process made more "
         "states and transitions than --max-states allows, or a range has more than ten million values.",
         "P = (a -> b -> c -> P).", ("check", "--max-states", "2"), tunable=False),
    Rule("symbolic", "Checked with BDDs", "note", "note",
         "Which engine answered: the BDD engine checks deadlock, safety, progress and LTL "
         "(priority needs the explicit engine).",
         "A = (a -> A).\nB = (b -> B).\n||C = (A || B).", ("check", "--engine", "symbolic")),
    Rule("reduction", "Checked with partial-order reduction", "note", "note",
         "Deadlock and safety followed stubborn sets (progress not selected): the same verdicts, "
         "valid traces, counts of the reduced graph; `--reduction none` searches everything.",
         "A = (a -> b -> A).\nB = (c -> d -> B).\n||C = (A || B).", ("check", "--ignore", "progress")),
    Rule("controller_tau", "Internal step in a controller", "error", "controller",
         "A controller would take an internal (tau) transition; it moves only on releasers.",
         "P = (a -> b -> P)\\{a}.", ("compile",), tunable=False),
    Rule("controller_error", "ERROR in a controller", "error", "controller",
         "A controller could enter ERROR; keep ERROR in properties and run them as monitors.",
         "P = (a -> ERROR | b -> P).", ("compile",), tunable=False),
)

# The checks a target's findings come from (JSON `check`), in report order.
FINDING_CODES: tuple[str, ...] = tuple(c for c, r in RULES.items() if r.category == "finding")


def normalise(name: str) -> str:
    """A rule name as the user typed it, in the registry's spelling (lower case, underscores)."""
    return name.strip().lower().replace("-", "_")


def find_rule(name: str) -> Rule | None:
    """The rule `name` means (hyphens or underscores, any case), or None."""
    return RULES.get(normalise(name))


def rule(code: str) -> Rule:
    """The registered rule of a code a finding or diagnostic carries; KeyError for an unknown one."""
    return RULES[normalise(code)]
