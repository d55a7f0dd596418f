"""MTSA-only syntax named where a parse stops: what the construct is, and what LTSA writes instead.

MTSA (the LTSA fork for controller synthesis) reads a superset of FSP. fsmlang reads the parts of it
that synthesis needs (controllerSpec, `controller ||C = (E)~{G}.`, heuristic, fluents, ltl_property);
every other MTSA construct is refused by LTSA 3, and by fsmlang with these words instead of a bare
"unexpected X". The table follows MTSA's own lexer and parser (its SymbolTable and LTSCompiler).
"""

from __future__ import annotations

import re

from ..records import record, seal

_NO_LTSA = "MTSA syntax that LTSA does not accept"
_SYNTHESIS = "fsmlang reads MTSA's synthesis as: controller ||C = (Plant)~{Goal}."

# Words that start a whole MTSA definition: word -> what the definition is.
_DEFINITIONS = {
    "def": "a function definition (def F(x) = expression)",
    "exploration": "an exploration definition",
    "distribution": "a distribution definition",
    "updatingController": "an updating-controller definition",
    "graphUpdate": "a graph-update definition",
    "controlstack": "a control-stack definition",
    "eTS": "an existential triggered scenario",
    "uTS": "a universal triggered scenario",
    "stepwiseController": "a stepwise controller definition",
}
_DEFINITION_HINTS = {
    "def": "LTSA has no functions: write the expression where it is used, or a const for a fixed value",
}
# Words MTSA puts before a process or composite definition: word -> what they ask for.
_MODIFIERS = {
    "optimistic": "the optimistic LTS of a modal transition system",
    "pessimistic": "the pessimistic LTS of a modal transition system",
    "closure": "a closure of a modal transition system",
    "abstract": "an abstraction of a modal transition system",
    "component": "a component of a composite",
    "starenv": "a star environment",
    "plant": "a plant for synthesis",
    "checkCompatibility": "a compatibility check",
    "controlled_det": "a controllable determinisation",
    "rtc": "a synchronous (RTC) controller",
    "rtcAnalysis": "an RTC controller analysis",
    "probabilistic": "a probabilistic automaton",
    "mdp": "a Markov decision process",
    "monolithicDirector": "a monolithic director",
    "enactment": "an enactment",
    "gr": "a GR(1) controller ('gr' is MTSA's other name for 'controller')",
}
# controllerSpec clauses of MTSA that fsmlang does not read.
_SPEC_CLAUSES = frozenset({
    "failure", "buchi", "permissive", "concurrencyFluents", "activityFluents", "lazyness",
    "non_transient", "reachability", "test_latency", "exceptionHandling", "checkCompatibility",
    "disturbances", "strategy", "strategy_old", "controlled_det", "partialOrderReduction",
})
_SPEC_READ = "safety, assumption, liveness, controllable, marking and nonblocking"
_PREFIX_WORDS = r"(?:property|minimal|deterministic|compose|" + "|".join(_MODIFIERS) + r")"
_LINE_START = re.compile(r"(?:^|\n)[ \t]*(?:" + _PREFIX_WORDS + r"\s+)*$")
_OPERAND_BEFORE = re.compile(r"[A-Za-z0-9_)\]]\s*$")
_OPERAND_AFTER = re.compile(r"\s*[A-Za-z0-9_(]")
_EXPRESSION_PLACE = re.compile(r"(?:^|\n)[ \t]*(?:const|range)\b[^\n]*$")
_FOREACH = re.compile(r"\(\s*(foreach)\b[^()]*$")
_PROBABILITY = re.compile(r"->\s*\{(?:\s*(?:[0-9]*\.?[0-9]+|[A-Z][A-Za-z0-9_]*))?\s*$")
_PROBABILITY_BODY = re.compile(r"(?:[0-9]*\.?[0-9]+|[A-Z][A-Za-z0-9_]*)\s*:")


@record
class MtsaConstruct:
    """An MTSA-only construct found at a syntax error: its offsets in the text and the words for it."""

    start: int
    end: int
    message: str
    hint: str | None


seal(__name__)


def mtsa_construct(code: str, offset: int, expects_definition: bool) -> MtsaConstruct | None:
    """The MTSA-only construct that the parse stopped at `offset` in `code` (comments blanked), if any.

    `expects_definition` says the parser wanted the start of a definition there (a keyword MTSA
    reads as a definition start is then an MTSA definition, not a misspelt process name).
    """
    before = code[:offset]
    for rule in (_definition_word, _spec_clause, _foreach, _maybe_or_conditional, _division,
                 _power, _decimal, _probabilistic, _weight, _mts_composition, _error_set, _tilde):
        found = rule(code, offset, before, expects_definition)
        if found is not None:
            return found
    return None


def _word_at(code: str, offset: int) -> str:
    m = re.match(r"[A-Za-z_][A-Za-z0-9_]*", code[offset:])
    return m.group(0) if m else ""


def _definition_word(code, offset, before, expects_definition):
    word = _word_at(code, offset)
    if word not in _DEFINITIONS and word not in _MODIFIERS:
        return None
    if not (expects_definition or _LINE_START.search(before)):
        return None
    end = offset + len(word)
    if word in _DEFINITIONS:
        return MtsaConstruct(offset, end, f"'{word}' starts {_DEFINITIONS[word]}: {_NO_LTSA}",
                             _DEFINITION_HINTS.get(word))
    return MtsaConstruct(offset, end, f"'{word}' asks for {_MODIFIERS[word]}: {_NO_LTSA}",
                         _SYNTHESIS if word in ("gr", "plant", "controlled_det", "rtc") else None)


def _spec_clause(code, offset, before, expects_definition):
    word = _word_at(code, offset)
    if word not in _SPEC_CLAUSES:
        return None
    opened = before.rfind("controllerSpec")
    if opened < 0 or before.count("{", opened) <= before.count("}", opened):
        return None
    return MtsaConstruct(offset, offset + len(word),
                         f"'{word}' is a controllerSpec clause of MTSA that fsmlang does not read "
                         "(LTSA has no controllerSpec)", f"fsmlang reads the clauses {_SPEC_READ}")


def _foreach(code, offset, before, expects_definition):
    m = _FOREACH.search(before)
    if m is None:
        return None
    return MtsaConstruct(m.start(1), m.end(1),
                         f"'foreach' (a choice repeated over a range) is {_NO_LTSA}",
                         "LTSA binds the index in the action itself: (a[i:R] -> P)")


def _maybe_or_conditional(code, offset, before, expects_definition):
    if not code.startswith("?", offset):
        return None
    if before[-1:].isalnum() or before[-1:] == "_":
        label = re.search(r"[A-Za-z_][A-Za-z0-9_]*$", before)
        start = label.start() if label else offset
        return MtsaConstruct(start, offset + 1,
                             f"'{code[start:offset + 1]}' (a maybe transition of a modal transition "
                             f"system) is {_NO_LTSA}", "LTSA's transitions are all required: write "
                             f"'{code[start:offset]}'")
    return MtsaConstruct(offset, offset + 1, f"'c ? x : y' (a conditional expression) is {_NO_LTSA}",
                         "in a process write if c then P else Q, or guard the choices with "
                         "when (c) ... | when (!c) ...")


def _division(code, offset, before, expects_definition):
    if not code.startswith("\\", offset):
        return None
    after = code[offset + 1:]
    in_expression = (_EXPRESSION_PLACE.search(before) or before.count("[") > before.count("]")
                     or before.count("(") > before.count(")"))
    if not (in_expression and _OPERAND_BEFORE.search(before) and _OPERAND_AFTER.match(after)):
        return None
    return MtsaConstruct(offset, offset + 1, f"'\\' as integer division is {_NO_LTSA}",
                         "LTSA divides integers with '/': write N / 2")


def _power(code, offset, before, expects_definition):
    if code.startswith("**", offset) or (code.startswith("*", offset) and before.endswith("*")):
        start = offset if code.startswith("**", offset) else offset - 1
        return MtsaConstruct(start, start + 2, f"'**' (a power) is {_NO_LTSA}",
                             "LTSA has no power operator: multiply (N * N) or write the value")
    return None


def _decimal(code, offset, before, expects_definition):
    m = re.match(r"[0-9]*\.[0-9]+", code[offset:]) if code.startswith(".", offset) else None
    digits = re.search(r"[0-9]+$", before)
    if m is None or digits is None:
        return None
    number = digits.group(0) + m.group(0)
    return MtsaConstruct(digits.start(), offset + len(m.group(0)),
                         f"'{number}' (a decimal number) is {_NO_LTSA}", "LTSA's numbers are integers")


def _probabilistic(code, offset, before, expects_definition):
    m = _PROBABILITY.search(before)
    start = before.find("{", m.start()) if m else -1
    if m is None or not _PROBABILITY_BODY.match(code[start + 1:].lstrip()):
        return None
    return MtsaConstruct(start, start + 1,
                         f"'{{p : P + q : Q}}' (a probabilistic choice) is {_NO_LTSA}",
                         "LTSA has no probabilities: a choice (a -> P | a -> Q) keeps the alternatives")


def _weight(code, offset, before, expects_definition):
    m = re.search(r"[(|]\s*(\()\s*$", before)
    if m is None or not re.match(r"[0-9]*\.?[0-9]+\s*\)\s*[a-z_\[{]", code[offset:]):
        return None
    return MtsaConstruct(m.start(1), code.index(")", offset) + 1,
                         f"'({code[offset:code.index(')', offset)].strip()})' before an action (a weight "
                         f"of a probabilistic choice) is {_NO_LTSA}",
                         "LTSA has no probabilities: write the choice without weights, (a -> P | b -> Q)")


def _mts_composition(code, offset, before, expects_definition):
    m = re.match(r"\+\+|\+c[ar]\b", code[offset:])
    if m is None:
        return None
    what = "a merge" if m.group(0) == "++" else "a composition of modal transition systems"
    return MtsaConstruct(offset, offset + len(m.group(0)), f"'{m.group(0)}' ({what}) is {_NO_LTSA}",
                         "LTSA composes processes in parallel with '||'")


def _error_set(code, offset, before, expects_definition):
    if not (code.startswith("!", offset) and re.match(r"!\s*(?:\{|[A-Z])", code[offset:])
            and re.search(r"[)\]}A-Za-z0-9_]\s*$", before)):
        return None
    return MtsaConstruct(offset, offset + 1,
                         f"'! {{...}}' after a definition (actions that lead to ERROR) is {_NO_LTSA}",
                         "LTSA writes such an action into the process: (bad -> ERROR)")


def _tilde(code, offset, before, expects_definition):
    if not code.startswith("~", offset):
        return None
    if re.match(r"~\s*\{", code[offset:]):
        return MtsaConstruct(offset, offset + 1,
                             f"'~{{Goal}}' outside a controller definition is {_NO_LTSA}", _SYNTHESIS)
    return MtsaConstruct(offset, offset + 1, f"'~' (a bitwise not) is {_NO_LTSA}", None)
