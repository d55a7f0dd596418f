"""DOT and Mermaid drawings of an LTS: every state and transition, awkward names made safe."""

import re
import shutil
import xml.etree.ElementTree as ET

from fsmlang.report.dot import edge_label, lts_to_dot, lts_to_svg
from fsmlang.report.mermaid import escape_label, lts_to_mermaid


def test_dot_has_every_state_and_transition(hom_for_lts):
    dot = lts_to_dot(hom_for_lts)
    assert dot.startswith('digraph "HOM_FOR" {')
    assert len(re.findall(r"^  s\d+ \[label=", dot, re.MULTILINE)) == 6
    assert len(re.findall(r"^  s\d+ -> s\d+ ", dot, re.MULTILINE)) == 10
    assert f'  s0 -> s1 [label={edge_label(["on"])}];' in dot
    assert "__start -> s0;" in dot


def test_dot_quotes_names_and_draws_error_and_end(odd_lts):
    dot = lts_to_dot(odd_lts)
    assert r'label="2: say \"hi\"; ok"' in dot
    assert "err [label=\"-1: ERROR\"" in dot and "s1 -> err" in dot
    assert "s3 [label=\"3: E\", shape=doublecircle]" in dot


def test_graphviz_renders_svg(hom_for_lts, odd_lts):
    for lts in (hom_for_lts, odd_lts):
        svg = lts_to_svg(lts)
        root = ET.fromstring(svg)
        assert root.tag.endswith("svg")
        assert "WANDER" in svg or "ERROR" in svg


def test_svg_is_none_without_graphviz(hom_for_lts, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert lts_to_svg(hom_for_lts) is None


def test_mermaid_state_ids_and_labels(hom_for_lts):
    text = lts_to_mermaid(hom_for_lts)
    lines = text.splitlines()
    assert lines[0] == "stateDiagram-v2"
    assert '    state "WANDER" as s1' in lines
    assert "    [*] --> s0" in lines
    assert "    s0 --> s1 : on" in lines
    assert sum(1 for line in lines if re.match(r"    s\d+ --> s\d+ : ", line)) == 10


def test_mermaid_escapes_awkward_names(odd_lts):
    text = lts_to_mermaid(odd_lts)
    assert '    state "C[2]" as s0' in text
    assert '    state "(a,b)" as s1' in text
    assert '    state "say #quot;hi#quot;#59; ok" as s2' in text
    assert "    s1 --> s2 : x#58;y" in text
    assert "    s1 --> err : bad" in text and "class err error" in text
    assert "    s3 --> [*]" in text
    # every line is one statement: ids are plain words, labels hold no quote or semicolon raw
    for line in text.splitlines()[1:]:
        assert '"' not in line or re.fullmatch(r'    state "[^"]*" as (s\d+|err)', line)


def test_escape_label_round_trip_free_of_syntax():
    assert escape_label('a:b;c"d#e{f}') == "a#58;b#59;c#quot;d#35;e#123;f#125;"
