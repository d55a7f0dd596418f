"""Classes 4, 5, 7 and 8 of issue 12: files without a process, literals and input files, positions,
well-formed reports for any bytes."""

import json
import os
import re
import xml.dom.minidom
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmlang.analysis.findings import FileResult
from fsmlang.diagnostics import Span, error
from fsmlang.report import junit, sarif

SPECS = Path(__file__).resolve().parents[2] / "specs"


def _pos(path, line=None):
    """A regex for `path:LINE:COL:` with a real position."""
    return re.escape(str(path)) + (rf":{line}:" if line else r":[1-9]\d*:") + r"[1-9]\d*:"


@pytest.mark.parametrize("verb", [
    ["check"], ["table"], ["lts"], ["compile"], ["draw", "-o", "{tmp}/x.svg"],
    ["simulate", "foraging", "--steps", "1", "--spec"],
    ["sweep", "foraging", "--steps", "1", "--seeds", "1", "--workers", "0", "--out", "{tmp}/sw",
     "--spec"],
])
def test_a_file_of_declarations_only_is_a_positioned_input_error(cli, tmp_path, verb):
    f = tmp_path / "decl.fsp"
    f.write_text("// nothing to run\nconst N = 3\nrange R = 0..N\n")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in verb]
    code, out, err = cli(*argv, f) if verb[0] not in ("draw",) else cli(verb[0], f, *argv[1:])
    assert code == 2, err
    assert re.search(_pos(f, 2) + " error: the file defines no process to check", out + err)


def test_a_huge_integer_literal_is_a_positioned_error(cli, tmp_path):
    f = tmp_path / "big.fsp"
    f.write_text("const N = " + "9" * 5000 + "\nP = (a -> P).\n")
    code, out, _ = cli("check", f)
    assert code == 2
    assert f"{f}:1:11: error: the number 999999999999... (5000 digits) is too large: LTSA's " \
           "integers are 32-bit (at most 2147483647)" in out


@pytest.mark.parametrize("literal, ok", [("2147483647", True), ("2147483648", False),
                                         ("00000000000000000001", True)])
def test_the_32_bit_boundary(cli, tmp_path, literal, ok):
    f = tmp_path / "n.fsp"
    f.write_text(f"const N = {literal}\nP = (a[N] -> P).\n")
    code, out, _ = cli("check", f)
    assert (code == 0) == ok, out


def test_dev_zero_stops_at_the_size_cap(cli):
    code, out, _ = cli("check", "/dev/zero", "--max-file-size", "1M")
    assert code == 2 and "/dev/zero: error: is larger than 1 MiB, the limit for a spec file" in out


def test_a_file_past_max_file_size_is_refused_by_every_verb(cli, tmp_path):
    f = tmp_path / "p.fsp"
    f.write_text("P = (a -> P).\n" * 10)
    for verb in ("check", "table", "lts", "fmt"):
        code, out, err = cli(verb, f, "--max-file-size", "64")
        assert code == 2 and "is larger than 64 bytes" in out + err, verb


def test_a_fifo_without_a_writer_does_not_hang(cli, tmp_path):
    fifo = tmp_path / "spec.fsp"
    os.mkfifo(fifo)
    code, out, _ = cli("check", fifo)
    assert code == 2 and f"{fifo}:1:1: error: the file has no definitions" in out


BODY = ["P = (a -> P).", "", "||S = (P || Q)."]  # the error is on line 3, column 13


@pytest.mark.parametrize("newline, bom", [("\n", ""), ("\r\n", ""), ("\r", ""), ("\u2028", ""),
                                          ("\n", "\ufeff"), ("\r\n", "\ufeff")])
def test_line_breaks_and_bom_are_read_alike_by_every_verb(cli, tmp_path, newline, bom):
    f = tmp_path / "s.fsp"
    f.write_bytes((bom + newline.join(BODY) + newline).replace("(a", "(\fa").encode("utf-8"))
    for verb in ("check", "table", "lts", "compile"):
        code, out, err = cli(verb, f)
        text = out + err
        assert code == 2, (verb, text)
        assert f"{f}:3:13: error: the process 'Q' is not defined" in text, (verb, text)
        if "\n    ||S = (P || Q).\n" in text:  # the caret sits under Q on the right line
            assert "\n    ||S = (P || Q).\n                ^" in text


def test_an_empty_set_as_a_process_has_a_position_and_a_sarif_region(cli, tmp_path):
    f = tmp_path / "e.fsp"
    f.write_text("P = (a -> {}).\n")
    code, out, _ = cli("check", f)
    assert code == 2 and f"{f}:1:11: error: '{{}}' is an action, but a process" in out
    code, out, _ = cli("check", f, "--format", "sarif")
    region = json.loads(out)["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["region"]
    assert region["startLine"] == 1 and region["startColumn"] == 11


def test_compiling_a_property_names_the_file(cli, tmp_path):
    f = tmp_path / "prop.fsp"
    f.write_text("property P = (a -> b -> P).\n")
    code, _, err = cli("compile", f)
    assert code == 2 and "<string>" not in err and f"{f}:1:10: error: state P reaches ERROR" in err


def _result(path: str, message: str, source: str) -> FileResult:
    return FileResult(path, source, (error("syntax", message, Span(1, 1, 1, 2, path), message),), ())


ANY_TEXT = st.text(alphabet=st.characters(codec=None, exclude_categories=()), max_size=40)
# what a path from the OS can hold: no NUL; surrogates only as undecodable bytes (surrogateescape)
A_PATH = st.text(st.one_of(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                           st.sampled_from([chr(c) for c in range(0xDC80, 0xDD00)])),
                 min_size=1, max_size=40)


@settings(max_examples=150, deadline=None)
@given(path=A_PATH, message=ANY_TEXT, source=ANY_TEXT)
def test_junit_and_sarif_are_well_formed_for_any_text(path, message, source):
    results = [_result(path or "x", message, source)]
    doc = junit.render(results)
    xml.dom.minidom.parseString(doc.encode("utf-8"))  # well-formed XML 1.0
    log = sarif.render(results)
    json.loads(log.encode("utf-8"))  # valid UTF-8 JSON


def test_a_control_character_in_a_spec_gives_well_formed_junit(cli, tmp_path):
    f = tmp_path / "c\x01.fsp"
    f.write_bytes(b"P = (a\x01 -> P).\n")
    code, out, _ = cli("check", f, "--format", "junit")
    assert code == 2
    xml.dom.minidom.parseString(out.encode("utf-8"))
    assert "\\x01" in out
