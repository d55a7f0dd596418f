"""The studio in a real browser: type, see diagnostics and traces, click a step, animate, simulate."""

from __future__ import annotations

from playwright.sync_api import expect

TYPED_WRONG = ("A = (go -> x -> y -> A).\n"
               "B = (go -> y -> x -> B).\n"
               "||AB = (A || C).\n")


def _hex(css_rgb: str) -> str:
    """`rgb(44, 160, 44)` as `#2ca02c`."""
    return "#" + "".join(f"{int(v):02x}" for v in css_rgb[css_rgb.index("(") + 1:-1].split(","))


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
    # the canvas and its legend use the CLI renders' palette (fsmlang.sim.palette)
    from pathlib import Path

    from fsmlang.sim import make_task
    from fsmlang.sim.palette import scene_colours

    spec = Path(__file__).resolve().parents[2] / "specs" / "hom_for.fsp"  # the editor's spec
    want = scene_colours(make_task("foraging", spec, 4, 3))["states"]
    got = page.evaluate("[...document.querySelectorAll('#sim-legend span')].map("
                        "s => [s.textContent, getComputedStyle(s.querySelector('i')).backgroundColor])")
    assert {name: _hex(rgb) for name, rgb in got} == want
    expect(page.locator("#sim-plot .u-legend")).to_be_visible()  # the live metric plot
    # seek back to the start: the canvas shows the first frame
    page.locator("#sim-seek").fill("0")
    expect(page.locator("#sim-time")).to_contain_text("step 0")
    # the display options: each robot's sensing range (foraging's 3 m) and its number, on request
    assert page.evaluate("window.studioSim.drawn") == {"range": 0, "ids": []}
    page.check('#sim-show input[value="range"]')
    page.check('#sim-show input[value="ids"]')
    page.wait_for_function("window.studioSim.drawn.range === 4")
    assert page.evaluate("window.studioSim.drawn.ids") == [0, 1, 2, 3]
    assert page.evaluate("window.studioSim.scene.sensing_range") == 3.0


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
    expect(page.locator("#notice")).to_have_text("saved hom_for.fsp")
    # the check of the typed text ends after the save: its verdict does not hide the confirmation
    page.wait_for_function("""() => window.studio.checkText === window.studio.editor.text
        && !document.getElementById("status").classList.contains("busy")""")
    expect(page.locator("#status")).to_have_text("checked: no violation")
    expect(page.locator("#notice")).to_have_text("saved hom_for.fsp")
    expect(other.locator("#banner")).to_contain_text("was just saved in another tab")
    other.locator("#text").click()
    other.keyboard.press("Control+End")
    other.keyboard.type("// from the second tab\n")
    other.click("#save")
    expect(other.locator("#banner")).to_contain_text("was saved elsewhere")
    assert (workspace / "hom_for.fsp").read_text().endswith(type_at_end)  # nothing overwritten
    other.click("#b-overwrite")
    expect(other.locator("#notice")).to_have_text("saved hom_for.fsp")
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
    expect(page.locator("#notice")).to_have_text("saved robots/arm.fsp")
    assert (workspace / "robots" / "arm.fsp").read_text() == "ARM = (pick -> drop -> ARM).\n"
    page.once("dialog", lambda d: d.accept("../escape.fsp"))
    page.click("#new")
    expect(page.locator("#notice")).to_have_text("../escape.fsp: outside the studio's folder")
    assert not (workspace.parent / "escape.fsp").exists()


def test_format_zoom_and_the_controller_download(studio, page, tmp_path):
    from fsmlang.syntax.format import format_source

    open_page(page, studio, "new.fsp")
    messy = "P=(a->b->P|c->STOP).\n"
    type_spec(page, messy)
    expect(page.locator('.target[data-target="P"]')).to_have_count(1)
    page.click("#format")
    expect(page.locator("#notice")).to_have_text("formatted")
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
    expect(page.locator("#notice")).to_contain_text("state P has two transitions on a")
    type_spec(page, "P = (a -> b -> P).\n")
    expect(page.locator('.target[data-target="P"] .verdict[data-check="determinism"]')).to_have_class(
        "verdict pass")
    with page.expect_download() as info:
        page.click("#download")
    assert info.value.suggested_filename == "p_ctrl.py"
    path = tmp_path / "p_ctrl.py"
    info.value.save_as(path)
    assert "class Controller" in path.read_text()


def test_a_long_message_stays_on_one_line_and_the_panes_stay_put(studio, page):
    open_page(page, studio, "hom_for.fsp")
    expect(page.locator("#status")).to_have_text("checked: no violation")
    header, panes = page.locator("header").bounding_box(), page.locator("main").bounding_box()
    long = "the check stopped: " + "a very long limit message naming every component, " * 12
    page.evaluate("(t) => { window.studio.status(t); window.studio.notice('saved ' + t); }", long)
    assert page.locator("header").bounding_box() == header
    assert page.locator("main").bounding_box() == panes
    for part in ("#status", "#notice"):
        box = page.locator(part).bounding_box()
        assert box["x"] + box["width"] <= 1280 and box["height"] <= header["height"]
        assert box["width"] >= 200  # the status does not squeeze the confirmation away, nor it the status
    assert page.locator("#status").get_attribute("title") == long  # the whole text on hover


def test_a_large_targets_neighbourhood_is_readable_and_the_menu_says_what_is_drawn(studio, page):
    open_page(page, studio, "team_forage.fsp")
    steps = page.locator('.target[data-target="UNSAFE_TEAM"] .finding[data-check=property] .steps li')
    expect(steps.first).to_be_visible()
    steps.nth(4).click()
    page.click("button[data-tab=draw]")
    expect(page.locator("#draw-note")).to_contain_text("UNSAFE_TEAM: 896 states")
    expect(page.locator("#drawing g.node.st-current")).to_have_count(1)
    expect(page.locator("#draw-view")).to_have_value("neighbourhood")
    full = page.locator('#draw-view option[value="full"]')
    assert full.is_disabled() and "896 states: past the limit" in full.inner_text()
    # drawn no smaller than READABLE_SCALE, the current state in view, its label >= 9 px high
    assert page.evaluate("window.studio.drawing.scale") >= 0.8
    label = page.locator("#drawing g.node.st-current text").first.bounding_box()
    pane = page.locator("#drawing").bounding_box()
    assert label["height"] >= 9
    assert pane["x"] <= label["x"] and label["x"] + label["width"] <= pane["x"] + pane["width"]
    assert pane["y"] <= label["y"] and label["y"] + label["height"] <= pane["y"] + pane["height"]
    # a target that fits: the whole LTS again, the option enabled
    page.select_option("#draw-target", "BIN")
    expect(page.locator("#draw-view")).to_have_value("full")
    assert not full.is_disabled()


def test_the_table_shows_every_column(studio, page):
    open_page(page, studio, "team_forage.fsp")
    expect(page.locator('.target[data-target="SAFE_TEAM"]')).to_have_count(1)
    page.click("button[data-tab=table]")
    page.select_option("#table-target", "SAFE_TEAM")
    expect(page.locator("#table h4").first).to_have_text("Process SAFE_TEAM")
    columns = page.locator("#table .cols > div")
    expect(columns).to_have_count(4)
    expect(columns.nth(3).locator("td").nth(1)).to_have_text("(OFF,OFF,OFF,BIN,ONE_AT_BIN)")
    # one look at the laid-out page (the table may be drawn again meanwhile, with the same content)
    pane, heads, boxes, first = page.evaluate("""() => {
        const r = (e) => { const b = e.getBoundingClientRect(); return [b.left, b.top, b.right, b.bottom]; };
        const cols = [...document.querySelectorAll("#table .cols > div")];
        return [r(document.getElementById("pane-table")), cols.map((c) => c.querySelector("h4").textContent),
                cols.map(r), r(cols[3].querySelectorAll("td")[1])];
    }""")
    assert heads == ["States #", "Alphabet", "Transitions", "States"]
    for head, (x0, y0, x1, _) in zip(heads, boxes):
        # in the pane, side by side, from the top: none cut off or pushed below 2,000 transitions
        assert pane[0] <= x0 and x1 <= pane[2], head
        assert y0 < pane[1] + 60, head
    assert first[1] < pane[3]  # the first state in view


def test_an_error_at_the_end_of_a_line_is_squiggled_visibly(studio, page):
    open_page(page, studio, "new.fsp")
    type_spec(page, "P = (a -> P).\nQ = (b -> Q)\n")
    problem = page.locator("#problems .row").first
    expect(problem).to_contain_text("2:13")  # the line's end: missing '.'
    expect(problem).to_contain_text("missing '.'")
    mark = page.locator("#hl .sq-error")
    expect(mark).to_have_count(1)
    box = mark.bounding_box()
    assert box["width"] >= 5  # a blank after "Q = (b -> Q)", underlined
    # red pixels of the wavy underline just under the blank
    import io

    import numpy as np
    from PIL import Image

    shot = Image.open(io.BytesIO(page.screenshot(clip={"x": box["x"], "y": box["y"],
                                                        "width": box["width"], "height": box["height"] + 6})))
    rgb = np.asarray(shot.convert("RGB")).astype(int)
    red = int(((rgb[..., 0] > 150) & (rgb[..., 1] < 110) & (rgb[..., 2] < 110)).sum())
    assert red >= 3
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    expect(page.locator("#tooltip")).to_be_visible()
