"""What `fsmlang check` imports on a small spec: nothing the verb does not use (start-up is speed).

Checked here (the import set, not the time; benchmarks/bench_startup.py times it):
- no heavy library (FORBIDDEN: numerics, graphs, BDDs, plotting, the cluster, the studio's and
  the language server's libraries, a parser generator's grammar compiler and Earley parsers) and
  none of the standard modules only other paths need (a config reader, hashing, pickling...),
  except what parsing the spec itself imports, which may be no more than PARSING_MAY_IMPORT;
- of fsmlang, only the modules of ALLOWED_FSMLANG (no other verb, no composition, no report
  format but text) and the front end's modules parsing imports;
- no import hook of an editable install (setuptools' finder cost every start about 10 ms).
A composition, by contrast, does bring numpy in.
"""

import json
import subprocess
import sys

PROBE = """
import contextlib, io, json, sys
from fsmlang.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(["check", sys.argv[1]])
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""
# Only what parsing the spec needs: the same text through the parser alone.
PARSE_PROBE = """
import json, sys
from fsmlang.syntax.parser import parse
parse(open(sys.argv[1]).read(), sys.argv[1])
print(json.dumps({"code": 0, "modules": sorted(sys.modules)}))
"""

# Never needed to check one sequential process: compositions, plotting, BDDs, sweeps, the studio,
# the language server, tests' libraries, lark's grammar compiler and Earley parsers; and standard
# modules only other paths use (a configuration file, SARIF's hashes, lark's caches, archives...).
FORBIDDEN = (
    "numpy", "numba", "llvmlite", "scipy", "networkx", "matplotlib", "PIL", "dd", "omega", "dask",
    "distributed", "starlette", "uvicorn", "websockets", "pygls", "lsprotocol", "pygments",
    "hypothesis", "jsonschema", "lark",
    "tomllib", "tomli", "difflib", "hashlib", "pickle", "logging", "zipfile", "subprocess", "asyncio",
    "multiprocessing", "concurrent", "sqlite3", "ssl", "http", "email", "xml", "unittest", "doctest",
)
# Parsing imports nothing heavy: the fast path runs lark's tables generated ahead of time
# (fsmlang/syntax/fsp_tables.json, read by the compiled driver); lark is loaded only for a spec
# with a syntax error.
PARSING_MAY_IMPORT: set[str] = set()
ALLOWED_FSMLANG = {
    "fsmlang", "fsmlang._version", "fsmlang.config", "fsmlang.rules", "fsmlang.records",
    "fsmlang.cli", "fsmlang.commands", "fsmlang.commands.check", "fsmlang.check",
    "fsmlang.diagnostics", "fsmlang.loading", "fsmlang.fileio", "fsmlang.explored", "fsmlang.limits",
    "fsmlang.nesting",
    "fsmlang.syntax", "fsmlang.syntax.nodes", "fsmlang.syntax.parser", "fsmlang.syntax.source",
    "fsmlang.syntax.definition_spans",
    "fsmlang.semantics", "fsmlang.semantics.program", "fsmlang.semantics.elaborate",
    "fsmlang.semantics.scope",
    "fsmlang.model", "fsmlang.model.lts", "fsmlang.model.product", "fsmlang.model.formulas",
    "fsmlang.model.graph",  # plain Python until an array function is called
    "fsmlang.analysis", "fsmlang.analysis.findings", "fsmlang.analysis.system",
    "fsmlang.analysis.sequential", "fsmlang.analysis.search", "fsmlang.analysis.progress",
    "fsmlang.analysis.steps", "fsmlang.analysis.static",
    "fsmlang.report", "fsmlang.report.text", "fsmlang.report.jsonreport",
}


def _imports(tmp_path, text, probe=PROBE):
    spec = tmp_path / "one.fsp"
    spec.write_text(text)
    out = subprocess.run([sys.executable, "-c", probe, str(spec)], capture_output=True, text=True,
                         check=True, cwd=tmp_path)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _forbidden(modules) -> set[str]:
    """The FORBIDDEN top-level packages among `modules`."""
    return {m.split(".")[0] for m in modules} & set(FORBIDDEN)


def test_check_of_one_process_imports_no_heavy_library_and_no_other_verb(tmp_path):
    # a clean process: the lone-process search decides it alone (a finding's places in the spec come
    # from the numpy engine's graph, so a process with a finding is searched there too)
    text = "P = (a -> b -> P | c -> P).\n"
    got = _imports(tmp_path, text)
    assert got["code"] == 0
    mods = got["modules"]
    parse_mods = _imports(tmp_path, text, PARSE_PROBE)["modules"]
    parsing = _forbidden(parse_mods)
    assert parsing <= PARSING_MAY_IMPORT
    assert sorted(_forbidden(mods) - parsing) == []
    allowed = ALLOWED_FSMLANG | {m for m in parse_mods if m.startswith("fsmlang.syntax.")}
    assert sorted(m for m in mods if m.startswith("fsmlang") and m not in allowed) == []
    assert [m for m in mods if m.startswith("__editable__")] == []


def test_the_forbidden_list_catches_what_other_paths_import(tmp_path):
    # the same probe sees the heavy imports of a composition and of the JSON and SARIF reports
    got = _imports(tmp_path, "P = (a -> P).\nQ = (a -> Q).\n||S = (P || Q).\n",
                   PROBE.replace('["check", sys.argv[1]]', '["check", "-f", "sarif", sys.argv[1]]'))
    assert got["code"] == 0
    assert {"numpy", "hashlib"} <= _forbidden(got["modules"])


def test_a_composition_brings_numpy_in(tmp_path):
    got = _imports(tmp_path, "P = (a -> P).\nQ = (a -> Q).\n||S = (P || Q).\n")
    assert got["code"] == 0
    assert "numpy" in got["modules"]
