"""The fuzzing harness shared by the suite's fuzz test and benchmarks/fuzz.py.

One input is run in-process through the front end, every check (`check_file`, which compiles every
target) and the verified formatter, under a small state budget and a CPU-time alarm. The outcome
is one of: "ok" (accepted), "input" (a positioned FsmlangError), "unpositioned" (an error without
line and column), "internal" (any other exception: what exit 3 would be), "hang" (past the alarm).
"""

from __future__ import annotations

import random
import re
import signal
import tempfile
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

MAX_STATES = 2_000  # per target: fuzz inputs must be cheap (past it: a positioned state-explosion)
ALARM_SECONDS = 20  # [CPU seconds] an input still running after this is a hang (CPU time, so
# that a busy shared machine does not turn a slow start into a "hang")
CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus"
_TOKEN = re.compile(r"\s+|[A-Za-z_][A-Za-z0-9_]*|\d+|->|\.\.|::|\|\||&&|[^\sA-Za-z0-9_]")


class Hang(Exception):
    """Raised by the alarm: the input ran too long."""


def _alarm(signum, frame):
    raise Hang()


def run_one(text: str | bytes, folder: Path) -> tuple[str, str]:
    """(outcome, detail) of one input; see the module docstring."""
    from fsmlang.check import check_file
    from fsmlang.diagnostics import FsmlangError
    from fsmlang.syntax.format import verified_format

    path = folder / "fuzz.fsp"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    old = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, ALARM_SECONDS)
    try:
        result = check_file(str(path), max_states=MAX_STATES)
        for d in result.diagnostics:
            if d.severity == "error" and d.span.line <= 0 and d.code not in ("io",):
                return "unpositioned", f"{d.code}: {d.message}"
        parsed = result.source and not any(d.code in ("syntax", "empty", "nesting", "binary",
                                                       "encoding") for d in result.diagnostics)
        try:
            formatted = verified_format(result.source, str(path)) if parsed else None
        except FsmlangError as e:
            if result.targets and any(d.code == "format" for d in e.diagnostics):
                return "internal", f"fmt changed the meaning: {e}"
            formatted = None
        if formatted is not None and verified_format(formatted, str(path)) != formatted:
            return "internal", "fmt is not idempotent"
        errors = [d for d in result.diagnostics if d.severity == "error"]
        return ("input" if errors else "ok"), ""
    except Hang:
        return "hang", f"over {ALARM_SECONDS} CPU seconds"
    except FsmlangError as e:
        if any(d.span.line <= 0 for d in e.diagnostics):
            return "unpositioned", str(e)
        return "input", ""
    except RecursionError as e:
        return "internal", f"RecursionError: {e}"
    except Exception as e:  # noqa: BLE001 - exactly what the fuzzer looks for
        return "internal", f"{type(e).__name__}: {e}"
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)


def corpus_texts() -> list[str]:
    """The LTSA corpus specs (from ../shared/corpus) as text."""
    return [p.read_text(encoding="utf-8", errors="replace")
            for p in sorted(CORPUS.glob("*.lts"))] + [
        p.read_text(encoding="utf-8", errors="replace") for p in sorted(CORPUS.glob("*.fsp"))]


def mutate(text: str, rnd: random.Random) -> str | bytes:
    """One mutant: a byte flip, token deletion, duplication, swap, or truncation."""
    kind = rnd.choice(("flip", "delete", "duplicate", "swap", "truncate", "splice"))
    if kind == "flip":
        data = bytearray(text.encode("utf-8"))
        for _ in range(rnd.randint(1, 3)):
            if data:
                data[rnd.randrange(len(data))] = rnd.randrange(256)
        return bytes(data)
    if kind == "truncate":
        return text[:rnd.randrange(len(text) + 1)]
    tokens = _TOKEN.findall(text)
    if not tokens:
        return text
    i = rnd.randrange(len(tokens))
    if kind == "delete":
        del tokens[i:i + rnd.randint(1, 3)]
    elif kind == "duplicate":
        tokens[i:i] = tokens[i:i + rnd.randint(1, 4)]
    elif kind == "swap":
        j = rnd.randrange(len(tokens))
        tokens[i], tokens[j] = tokens[j], tokens[i]
    else:
        j = rnd.randrange(len(tokens))
        tokens[i:i] = tokens[j:j + rnd.randint(1, 8)]
    return "".join(tokens)


# Characters a file from elsewhere may hold: NUL, accents, CJK, emoji, line and paragraph
# separators, a byte-order mark or zero-width space mid-file, NBSP, a lone CR, escape, DEL, a lone
# surrogate (written as surrogatepass bytes: not UTF-8), ligatures, combining marks, non-ASCII digits.
ODD_CHARACTERS = ("\x00", "é", "中", "😀", "\u2028", "\u2029", "\ufeff", "\u200b", "\xa0", "\r",
                  "\x1b", "\x7f", "\udcff", "ﬁ", "Ä", "\u0301", "٣", "²", "\u212a", "\t")
HUGE_NUMBERS = ("2147483647", "2147483648", "4294967296", "9223372036854775808", "1" + "0" * 100,
                "00000000000000000000000000001", "0x10", "1e3")


def targeted(text: str, rnd: random.Random) -> str:
    """One mutant of the kinds a file written elsewhere has: an odd character between tokens, a NUL
    byte anywhere, CRLF or CR line ends, a number past 32 bits, a name 50,000 characters long."""
    kind = rnd.choice(("char", "char", "nul", "crlf", "cr", "number", "long_name"))
    tokens = _TOKEN.findall(text)
    if kind == "char":
        tokens.insert(rnd.randrange(len(tokens) + 1), rnd.choice(ODD_CHARACTERS))
        return "".join(tokens)
    if kind == "nul":
        i = rnd.randrange(len(text) + 1)
        return text[:i] + "\x00" + text[i:]
    if kind in ("crlf", "cr"):
        return text.replace("\n", "\r\n" if kind == "crlf" else "\r")
    wanted = str.isdigit if kind == "number" else (lambda t: t[:1].isalpha() or t[:1] == "_")
    places = [i for i, t in enumerate(tokens) if wanted(t)]
    if not places:
        return text
    i = rnd.choice(places)
    if kind == "number":
        tokens[i] = rnd.choice(HUGE_NUMBERS)
        return "".join(tokens)
    name = tokens[i]  # every occurrence, so that the long name is still the same name
    return "".join(t + "x" * 50_000 if t == name else t for t in tokens)


# Constructs repeated n times: each bracket kind nested, each prefix or operator chained, each list
# made long. {n} is the count; every one is valid FSP (or an LTSA error) at any n.
STRUCTURES = {
    "parens": lambda n: "P = " + "(" * n + "a -> P" + ")" * n + ".\n",
    "set braces": lambda n: "set S = " + "{" * n + "a" + "}" * n + "\nP = (S -> P).\n",
    "index brackets": lambda n: "const N = 1\nP = (a[" + "(" * n + "N" + ")" * n + "] -> P).\n",
    "composition parens": lambda n: "P = (a -> P).\n||S = " + "(" * n + "P" + ")" * n + ".\n",
    "relabel braces": lambda n: "P = (a -> P)/" + "{" * n + "b/a" + "}" * n + ".\n",
    "fluent braces": lambda n: "P = (a -> b -> P).\nfluent F = <" + "{" * n + "a" + "}" * n
    + ", b>\nassert A = []F\n",
    "ltl parens": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = " + "(" * n + "F"
    + ")" * n + "\n",
    "expression parens": lambda n: "const N = " + "(" * n + "1" + ")" * n + "\nP = (a[N] -> P).\n",
    "unary minus": lambda n: "const N = " + "-" * n + "1\nP = (a[N] -> P).\n",
    "unary not": lambda n: "const N = " + "!" * n + "1\nP = (a[N] -> P).\n",
    "ltl not": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = " + "!" * n + "F\n",
    "ltl next": lambda n: "P = (a -> b -> P).\nfluent F = <a, b>\nassert A = " + "X " * n + "F\n",
    "sum": lambda n: "const N = " + " + ".join(["1"] * n) + "\nP = (a[N] -> P).\n",
    "choice": lambda n: "P = (" + " | ".join(f"a{i} -> P" for i in range(n)) + ").\n",
    "prefix chain": lambda n: "P = (" + " -> ".join(f"a{i}" for i in range(n)) + " -> P).\n",
    "local processes": lambda n: "P = Q0,\n" + ",\n".join(f"Q{i} = (a{i} -> Q{i + 1})"
                                                             for i in range(n)) + f",\nQ{n} = (b -> P).\n",
    "nested if": lambda n: "P = " + "if 1 then " * n + "(a -> P).\n",
    "nested forall": lambda n: "P = (a -> P).\n||S = " + "forall[i:1..1] " * n + "P.\n",
    "label prefixes": lambda n: "P = (a -> P).\n||S = " + "x:" * n + "P.\n",
    "sharing": lambda n: "P = (a -> P).\n||S = " + "{x,y}::" * n + "P.\n",
    "label sets": lambda n: "set S = {" + ".".join(["{a,b}"] * n) + "}\nP = (a -> P) + S.\n",
    "indices": lambda n: "P = (a" + "[1]" * n + " -> P).\n",
    "dotted label": lambda n: "P = (" + ".".join(["a"] * n) + " -> P).\n",
    "parallel": lambda n: "P = (a -> P).\n||S = (" + " || ".join(["P"] * n) + ").\n",
    "sequence": lambda n: "E = (e -> END).\nP = " + ";".join(["E"] * n) + ";P.\n",
    "set elements": lambda n: "set S = {" + ", ".join(f"a{i}" for i in range(n)) + "}\n"
    "P = (a0 -> P) + S.\n",
}


def structure(rnd: random.Random) -> str:
    """One of STRUCTURES at a size from 10 to 10,000, or just inside the nesting bound (a bracket
    kind nested 199 deep, where each walk of each layer must still fit the stack)."""
    from fsmlang.nesting import MAX_NESTING

    sizes = (10, 100, MAX_NESTING - 2, MAX_NESTING - 1, 1000, 10_000)
    return STRUCTURES[rnd.choice(sorted(STRUCTURES))](rnd.choice(sizes))


def snippets(texts: list[str]) -> list[str]:
    """Runs of one to four consecutive definitions of the corpus (cheap inputs that still mean
    something: a definition ends with a '.' at the end of a line)."""
    out = []
    for text in texts:
        defs = [d for d in re.split(r"(?<=\.)[ \t]*\n", text) if d.strip()]
        for i in range(len(defs)):
            for k in (1, 2, 4):
                if i + k <= len(defs):
                    out.append("\n".join(defs[i:i + k]) + "\n")
    return out


def mutants(seed: int, whole: bool = False, mixed: bool = False) -> Iterator[str | bytes]:
    """An endless stream of corpus mutants, reproducible from `seed`: of whole files, or of
    snippets of a few definitions (the default: a tenth of the cost). `mixed`: three in ten are
    targeted mutants (odd characters, line ends, numbers, names) and one in ten a repeated
    structure (the costlier kinds)."""
    rnd = random.Random(seed)
    texts = corpus_texts()
    pool = texts if whole else snippets(texts)
    while True:
        roll = rnd.random() if mixed else 1.0
        if roll < 0.1:
            yield structure(rnd)
        elif roll < 0.4:
            yield targeted(rnd.choice(pool), rnd)
        else:
            yield mutate(rnd.choice(pool), rnd)


def grammar_strategy():
    """Hypothesis strategy: strings drawn from fsmlang/syntax/fsp.lark, tokens spaced apart."""
    from importlib import resources

    from hypothesis import strategies as st
    from hypothesis.extra.lark import from_lark
    from lark import Lark

    text = resources.files("fsmlang.syntax").joinpath("fsp.lark").read_text(encoding="utf-8")
    lark = Lark(text, parser="lalr", lexer="contextual", maybe_placeholders=True)
    explicit = {"UPPERID": st.sampled_from(["P", "Q", "R", "S", "N", "T"]),
                "LOWERID": st.sampled_from(["a", "b", "c", "i", "x"]),
                "INT": st.sampled_from(["0", "1", "2", "3", "99999999999"]),
                "LABEL_DOT": st.just("."), "END_DOT": st.just(".\n"),
                "QUOTED": st.just("'a"), "STRING": st.just('"f"'),
                "WS": st.sampled_from([" ", "\n", " \r\n", "\t"]),
                "COMMENT": st.just("// c\n"), "BLOCK_COMMENT": st.just("/* c */")}
    for term in lark.terminals:  # keywords and operators, spaced so that neighbours never merge
        if term.name not in explicit and term.pattern.type == "str":
            explicit[term.name] = st.just(term.pattern.value + " ")
    for name in ("UPPERID", "LOWERID", "INT"):
        explicit[name] = explicit[name].map(lambda t: t + " ")
    return from_lark(lark, start="start", explicit=explicit)


class Tally:
    """Counts of outcomes and the first few failing inputs."""

    def __init__(self) -> None:
        self.counts: Counter[str] = Counter()
        self.failures: list[tuple[str, str, str | bytes]] = []

    def add(self, outcome: str, detail: str, text: str | bytes) -> None:
        self.counts[outcome] += 1
        if outcome in ("internal", "hang", "unpositioned") and len(self.failures) < 20:
            self.failures.append((outcome, detail, text))

    @property
    def bad(self) -> int:
        return self.counts["internal"] + self.counts["hang"] + self.counts["unpositioned"]


def temp_folder() -> tempfile.TemporaryDirectory:
    """A folder for the input file."""
    return tempfile.TemporaryDirectory(prefix="fsmlang-fuzz-")
