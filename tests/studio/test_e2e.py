"""The studio in a real browser: type, see diagnostics and traces, click a step, animate, simulate."""

from __future__ import annotations

from playwright.sync_api import expect

TYPED_WRONG = ("A = (go -> x -> y -> A).\n"
               "B = (go -> y -> x -> B).\n"
               "||AB = (A || C).\n")


def open_page(page, studio, file: str) -> None:
    """Open the studio on `file` and wait until the page has loaded it."""
    page.goto(studio.page(file))
    expect(page.locator("body[data-ready='1']")).to_have_count(1)


def type_spec(page, text: str) -> None:
    """Replace the editor's text by typing it key by key, as a person would."""
    box = page.locator("#text")
    box.click()
    page.keyboard.press("Control+A")
    page.keyboard.press("Delete")
    page.keyboard.type(text, delay=2)


def test_deadlock_diagnostic_trace_step_and_animation(studio, page):
    open_page(page, studio, "new.fsp")
    type_spec(page, TYPED_WRONG)
    # the front end's diagnostic: in the problems list, squiggled in the source, with a hover message
    problem = page.locator("#problems .row").first
    expect(problem).to_contain_text("the process 'C' is not defined")
    expect(problem).to_contain_text("3:")
    squiggle = page.locator("#hl .sq-error")
    expect(squiggle).to_have_text("C")
    box = squiggle.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    expect(page.locator("#tooltip")).to_be_visible()
    expect(page.locator("#tooltip")).to_contain_text("not defined")

    # fix the name: the check finds the deadlock, with its trace
    page.keyboard.press("Control+End")
    for _ in range(3):
        page.keyboard.press("ArrowLeft")
    page.keyboard.press("Backspace")
    page.keyboard.type("B")
    expect(page.locator("#problems")).to_contain_text("no problems")
    target = page.locator('.target[data-target="AB"]')
    expect(target.locator('.verdict[data-check="deadlock"]')).to_have_class("verdict fail")
    steps = target.locator(".finding[data-check=deadlock] .steps li")
    expect(steps).to_have_count(1)
    expect(steps.first).to_contain_text("go")

    # clicking the step highlights the action's places in the source and the state in the drawing
    steps.first.click()
    marks = page.locator("#hl .hl-step")
    expect(marks).to_have_count(2)  # `go` in A and in B
    expect(marks.first).to_have_text("go")
    expect(page.locator("#drawing g.node.st-deadlock")).to_have_count(1)
    expect(page.locator("#drawing g.node.st-deadlock title")).to_have_text("s1")

    # animate three actions of A; back undoes one
    page.click("button[data-tab=animate]")
    page.select_option("#anim-target", "A")
    expect(page.locator('#anim-state[data-target="A"]')).to_have_count(1)
    for action in ("go", "x", "y"):
        page.locator(f'#anim-actions button.enabled[data-action="{action}"]').click()
    expect(page.locator("#anim-history li")).to_have_count(3)
    expect(page.locator("#anim-state")).to_contain_text("state 0")
    expect(page.locator("#anim-actions button")).to_have_count(3)  # the whole alphabet
    expect(page.locator("#anim-actions button.enabled")).to_have_count(1)
    expect(page.locator("#drawing g.node.st-current title")).to_have_text("s0")
    page.click("#anim-back")
    expect(page.locator("#anim-history li")).to_have_count(2)
    expect(page.locator("#drawing g.node.st-current title")).to_have_text("s2")

    # replay the counterexample in the animator: it ends in the deadlock
    page.select_option("#anim-replay", label="AB: deadlock (1 steps)")
    expect(page.locator('#anim-state[data-target="AB"]')).to_contain_text("DEADLOCK")
    expect(page.locator("#anim-history li")).to_have_text(["go → (1,1)"])  # LTSA's short state names

    # a text that does not parse: its diagnostic shows, the last good drawing stays (greyed)
    nodes = page.locator("#drawing g.node").count()
    page.locator("#text").click()
    page.keyboard.press("Control+End")
    page.keyboard.type("Q = (a -> ")
    expect(page.locator("#problems .row").first).to_contain_text("error")
    expect(page.locator("#drawing")).to_have_class("drawing stale")
    assert page.locator("#drawing g.node").count() == nodes > 0


def test_foraging_run_moves_the_robots(studio, page):
    open_page(page, studio, "hom_for.fsp")
    expect(page.locator(".target h3").first).to_contain_text("HOM_FOR")
    page.click("button[data-tab=simulate]")
    page.select_option("#sim-task", "foraging")
    page.fill("#sim-steps", "400")
    page.click("#sim-start")
    expect(page.locator("#sim-note")).to_contain_text("finished", timeout=60_000)
    frames = page.evaluate("window.studioSim.frames.length")
    assert frames == 400 // 5 + 1
    first, last = page.evaluate("[window.studioSim.frames[0].pos, window.studioSim.frames.at(-1).pos]")
    moved = [abs(a[0] - b[0]) + abs(a[1] - b[1]) for a, b in zip(first, last)]
    assert len(moved) == 4 and min(moved) > 0.1, moved
    states = page.evaluate("window.studioSim.frames.at(-1).states")
    assert set(states) <= {"OFF", "WANDER", "ACQUIRE_RED", "DELIVER_RED", "ACQUIRE_BLUE", "DELIVER_BLUE"}
    expect(page.locator("#sim-legend")).to_contain_text("WANDER")
    expect(page.locator("#sim-plot .u-legend")).to_be_visible()  # the live metric plot
    # seek back to the start: the canvas shows the first frame
    page.locator("#sim-seek").fill("0")
    expect(page.locator("#sim-time")).to_contain_text("step 0")


def test_the_highlighters_keywords_are_the_grammars():
    from fsmlang.studio.analysis import syntax
    from fsmlang.syntax.format import KEYWORDS

    words = set(syntax()["keywords"])
    assert {"const", "range", "property", "progress", "fluent", "assert", "when", "forall"} <= words
    assert words - KEYWORDS == set()  # every one the formatter knows as a keyword too
    assert {"U", "W", "X"}.isdisjoint(words)


def test_highlighting_follows_the_projects_tokenizer(studio, page):
    from pathlib import Path

    from fsmlang.syntax.format import tokenize

    open_page(page, studio, "team_forage.fsp")
    text = (Path(__file__).resolve().parents[2] / "specs" / "team_forage.fsp").read_text()
    text += "\n/* unclosed comment"
    got = page.evaluate("(t) => window.studio.editor.tokenize(t).map(k => [k.kind, k.start, k.end])", text)
    kinds = {"const": "keyword"}
    want = [[t.kind, t.offset, t.offset + len(t.text)] for t in tokenize(text)]
    assert [[kinds.get(k, k), a, b] for k, a, b in got] == want


def test_a_save_in_one_tab_warns_the_other_and_its_save_asks(studio, page, workspace):
    open_page(page, studio, "hom_for.fsp")
    other = page.context.new_page()
    open_page(other, studio, "hom_for.fsp")
    type_at_end = "// from the first tab\n"
    page.locator("#text").click()
    page.keyboard.press("Control+End")
    page.keyboard.type(type_at_end)
    page.click("#save")
    expect(page.locator("#status")).to_have_text("saved hom_for.fsp")
    expect(other.locator("#banner")).to_contain_text("was just saved in another tab")
    other.locator("#text").click()
    other.keyboard.press("Control+End")
    other.keyboard.type("// from the second tab\n")
    other.click("#save")
    expect(other.locator("#banner")).to_contain_text("was saved elsewhere")
    assert (workspace / "hom_for.fsp").read_text().endswith(type_at_end)  # nothing overwritten
    other.click("#b-overwrite")
    expect(other.locator("#status")).to_have_text("saved hom_for.fsp")
    assert (workspace / "hom_for.fsp").read_text().endswith("// from the second tab\n")


def test_a_new_file_is_made_under_the_folder_and_opened(studio, page, workspace):
    open_page(page, studio, "hom_for.fsp")
    page.once("dialog", lambda d: d.accept("robots/arm.fsp"))
    page.click("#new")
    expect(page.locator("#file")).to_have_value("robots/arm.fsp")
    type_spec(page, "ARM = (pick -> drop -> ARM).\n")
    expect(page.locator('.target[data-target="ARM"] .verdict[data-check="deadlock"]')).to_have_class(
        "verdict pass")
    page.keyboard.press("Control+s")
    expect(page.locator("#status")).to_have_text("saved robots/arm.fsp")
    assert (workspace / "robots" / "arm.fsp").read_text() == "ARM = (pick -> drop -> ARM).\n"
    page.once("dialog", lambda d: d.accept("../escape.fsp"))
    page.click("#new")
    expect(page.locator("#status")).to_have_text("../escape.fsp: outside the studio's folder")
    assert not (workspace.parent / "escape.fsp").exists()


def test_format_zoom_and_the_controller_download(studio, page, tmp_path):
    from fsmlang.syntax.format import format_source

    open_page(page, studio, "new.fsp")
    messy = "P=(a->b->P|c->STOP).\n"
    type_spec(page, messy)
    expect(page.locator('.target[data-target="P"]')).to_have_count(1)
    page.click("#format")
    expect(page.locator("#status")).to_have_text("formatted")
    assert page.input_value("#text") == format_source(messy)

    # pan and zoom the drawing
    expect(page.locator("#drawing g.node")).to_have_count(4)  # three states and the start point
    before = page.eval_on_selector("#svg-host", "e => e.style.transform")
    page.mouse.move(960, 500)
    page.mouse.wheel(0, -300)
    page.wait_for_function("(b) => document.getElementById('svg-host').style.transform !== b", arg=before)
    zoomed = page.eval_on_selector("#svg-host", "e => e.style.transform")
    page.mouse.down()
    page.mouse.move(900, 450)
    page.mouse.up()
    assert page.eval_on_selector("#svg-host", "e => e.style.transform") != zoomed

    # a nondeterministic choice cannot be a controller: the reason, no download
    type_spec(page, "P = (a -> P | a -> STOP).\n")
    expect(page.locator('.target[data-target="P"] .verdict[data-check="determinism"]')).to_have_class(
        "verdict warn")  # a warning for a process, an error for a controller
    page.click("#download")
    expect(page.locator("#status")).to_contain_text("state P has two transitions on a")
    type_spec(page, "P = (a -> b -> P).\n")
    expect(page.locator('.target[data-target="P"] .verdict[data-check="determinism"]')).to_have_class(
        "verdict pass")
    with page.expect_download() as info:
        page.click("#download")
    assert info.value.suggested_filename == "p_ctrl.py"
    path = tmp_path / "p_ctrl.py"
    info.value.save_as(path)
    assert "class Controller" in path.read_text()
