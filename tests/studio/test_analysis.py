"""What the studio's page is told about a text: diagnostics, places of trace steps, models, views."""

from __future__ import annotations

from pathlib import Path

from fsmlang.studio import analysis

ROOT = Path(__file__).resolve().parents[2]
TEAM = (ROOT / "specs" / "team_forage.fsp").read_text(encoding="utf-8")


def test_a_word_or_an_empty_buffer_is_text_never_a_file_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "hom_for").write_text("P = (a -> P).\n")  # a file the word could name
    for text in ("hom_for", ""):
        d = analysis.diagnose(text)
        assert not d["ok"] and "no such file" not in d["diagnostics"][0]["message"]
    assert analysis.diagnose("hom_for")["diagnostics"][0]["message"].startswith("unexpected 'hom_for'")


def test_each_step_of_the_unsafe_teams_trace_is_placed_on_its_prefixes():
    (t,) = [t for t in analysis.check(TEAM)["targets"] if t["name"] == "UNSAFE_TEAM"]
    (f,) = [f for f in t["findings"] if f["check"] == "property"]
    lines = TEAM.splitlines()

    def text(place):
        line, col, end_line, end_col = place
        assert line == end_line
        return lines[line - 1][col - 1:end_col - 1]

    assert len(f["places"]) == len(f["trace"]) == 10
    for action, places in zip(f["trace"], f["places"]):
        assert places, action
        assert action.split(".")[-1] in {text(p).split(".")[-1] for p in places}
    # r.1.enter_bin moves the robot and the property: both prefixes are shown
    assert sorted(text(p) for p in f["places"][4]) == ["enter_bin", "r[i:R].enter_bin"]


def test_models_within_the_limit_and_the_limit_message_past_it():
    m = analysis.model(TEAM, "UNSAFE_TEAM")
    assert m["ok"] and len(m["lts"]["states"]) == 896 and m["dot"] is None  # past the drawing limit
    small = analysis.model("P = (a -> b -> P).\n", None)
    assert small["target"] == "P" and small["dot"].startswith('digraph "P"')
    assert analysis.model("P = (a -> P).\n", "DEFAULT")["lts"]["states"] == ["P"]
    big = "range R = 0..9\nP = P[0],\nP[i:R] = (t -> P[(i + 1) % 10]).\n||BIG = (c[1..6]:P).\n"
    (d,) = analysis.model(big, "BIG")["diagnostics"]
    assert d["message"].startswith("BIG: more than 50,000 states") and d["line"] == 4
    assert analysis.model(TEAM, "NOPE")["diagnostics"][0]["message"] == \
        "no process or composite named 'NOPE'"


def test_the_size_guards_views():
    m = analysis.model(TEAM, "UNSAFE_TEAM")
    view = analysis.neighbourhood_dot(m["lts"], [0, 895])
    assert view["ids"][:2] == [0, 895] and len(view["ids"]) <= analysis.NEIGHBOURHOOD_LIMIT
    assert 'digraph "UNSAFE_TEAM"' in view["dot"]
    small = analysis.minimised_dot(TEAM, "UNSAFE_TEAM")
    assert small["ok"] and small["states"] == 490 and small["dot"] is None
    assert analysis.minimised_dot("P = (a -> b -> P).\n", "P")["dot"].startswith('digraph "P"')


def test_the_animator_is_fsmlang_animates_walk_through_the_model():
    from fsmlang.studio.animation import StudioAnimator

    hom = (ROOT / "specs" / "hom_for.fsp").read_text(encoding="utf-8")
    m = analysis.model(hom, None)
    a = StudioAnimator(m["target"], m["lts"])
    s = a.do("walk", actions=["on", "red_visible", "red_in_gripper"])
    assert (s["state"], s["name"], s["stuck"]) == (5, "DELIVER_RED", None)
    assert s["enabled"] == [["close_to_red_bin", 1, "WANDER"]] and len(s["alphabet"]) == 10
    assert [p[0] for p in a.do("back")["path"]] == ["on", "red_visible"]
    assert a.do("step", choice=7)["message"] == "no action numbered 7 here"
    assert a.do("walk", actions=["off"])["message"] == "'off' is not enabled here"
    assert a.do("reset")["path"] == []
    dead = analysis.model("A = (go -> x -> y -> A).\nB = (go -> y -> x -> B).\n||AB = (A || B).\n", "AB")
    s = StudioAnimator("AB", dead["lts"]).do("walk", actions=["go"])
    assert s["stuck"] == "deadlock" and s["enabled"] == []
    err = analysis.model("property P = (a -> b -> P).\n", "P")
    assert StudioAnimator("P", err["lts"]).do("walk", actions=["b"])["stuck"] == "error"
