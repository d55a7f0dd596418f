"""Class 6 of issue 12: fmt never changes meaning, keeps line endings and BOM, stdin, --diff, links."""

import pytest

import fsmlang.syntax.format as F
from fsmlang.diagnostics import FspSyntaxError
from fsmlang.syntax.format import same_ast, verified_format
from fsmlang.syntax.parser import parse

HEAD = "P = (a -> P).\n"


@pytest.mark.parametrize("body", [
    "||S = a.b:P.", "||S = {a,b}.c::P.", "||S = p[1].q:P.", "||S = a.b.c:P.", "||S = a.b::P.",
    "||S = {x,y}.z:P.", "||S = p[1].q[2].r:P.", "||S = (a.b:P || c.d:P).",
    "||S = a .b:P.", "||S = forall [i:0..1] p[i].q:P.", "||S = a.b:(P || Q).\nQ = (b -> Q).",
    "||S = a.{b,c}::P.",
])
def test_label_dots_in_composites_stay_joined(body):
    text = HEAD + body + "\n"
    out = verified_format(text)
    assert same_ast(parse(out), parse(text))
    assert verified_format(out) == out


def test_a_layout_that_would_change_the_meaning_is_refused(monkeypatch):
    monkeypatch.setattr(F, "format_source", lambda text, path="<string>": text.replace("a.b", "a.\nb"))
    with pytest.raises(FspSyntaxError) as e:
        verified_format(HEAD + "||S = a.b:P.\n", "s.fsp")
    d = e.value.diagnostics[0]
    assert d.code == "format" and (d.span.path, d.span.line) == ("s.fsp", 2)
    assert "would change this spec's meaning" in d.message


def test_cli_refuses_and_leaves_the_file(cli, tmp_path, monkeypatch):
    f = tmp_path / "s.fsp"
    f.write_text(HEAD + "||S = a.b:P.\n")
    monkeypatch.setattr(F, "format_source", lambda text, path="<string>": text.replace("a.b", "a.\nb"))
    code, _, err = cli("fmt", f)
    assert code == 2 and "would change this spec's meaning" in err
    assert f.read_text() == HEAD + "||S = a.b:P.\n"


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
@pytest.mark.parametrize("bom", [b"", b"\xef\xbb\xbf"])
def test_line_endings_and_bom_are_kept(cli, tmp_path, newline, bom):
    f = tmp_path / "s.fsp"
    f.write_bytes(bom + f"P=(a->P).{newline}||S = a.b:P.{newline}".encode())
    code, _, _ = cli("fmt", f)
    assert code == 0
    assert f.read_bytes() == bom + f"P = (a -> P).{newline}||S = a.b:P.{newline}".encode()


def test_stdin_to_stdout(cli, monkeypatch):
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"P=(a->P).\n")))
    code, out, _ = cli("fmt", "-")
    assert code == 0 and out == "P = (a -> P).\n"


def test_diff_prints_and_writes_nothing(cli, tmp_path):
    f = tmp_path / "s.fsp"
    f.write_text("P=(a->P).\n")
    code, out, _ = cli("fmt", "--diff", f)
    assert code == 0 and "-P=(a->P).\n+P = (a -> P).\n" in out
    assert f.read_text() == "P=(a->P).\n"


def test_a_symlink_rewrites_its_target(cli, tmp_path):
    target = tmp_path / "real.fsp"
    target.write_text("P=(a->P).\n")
    link = tmp_path / "link.fsp"
    link.symlink_to(target)
    assert cli("fmt", link)[0] == 0
    assert link.is_symlink() and target.read_text() == "P = (a -> P).\n"


def test_non_utf8_comment_bytes_are_not_lost(cli, tmp_path):
    f = tmp_path / "s.fsp"
    data = b"// caf\xe9\nP=(a->P).\n"
    f.write_bytes(data)
    code, _, err = cli("fmt", f)
    assert code == 2 and "fmt would lose them" in err and f.read_bytes() == data
