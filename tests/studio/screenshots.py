"""The screenshots of docs/studio.md (1280x800), taken from a live studio in headless Chromium.

    .venv/bin/python -m tests.studio.screenshots      # writes docs/studio/*.png
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from playwright.sync_api import expect, sync_playwright

from fsmlang.studio.background import serving

from .conftest import CHROMIUM, CHROMIUM_ARGS, ROOT

OUT = ROOT / "docs" / "studio"
TYPO = ("// Two robots that must both pick up before either moves on.\n"
        "ARM_A = (pick -> lift -> move -> ARM_A).\n"
        "ARM_B = (pick -> move -> lift -> ARM_B).\n"
        "||CELL = (ARM_A || ARM_C).\n")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    folder = Path(tempfile.mkdtemp())
    for name in ("hom_for.fsp", "team_forage.fsp"):
        shutil.copy(ROOT / "specs" / name, folder / name)
    (folder / "cell.fsp").write_text("", encoding="utf-8")
    with serving(folder) as studio, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 800})

        def shot(name: str) -> None:
            # on state, not on time: the fonts loaded and two frames painted since the last change
            page.wait_for_function("document.fonts.status === 'loaded'")
            page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
            page.screenshot(path=str(OUT / f"{name}.png"))
            print("wrote", OUT / f"{name}.png")

        # 1. typing: a misspelled name, squiggled, with its hover message and hint
        page.goto(studio.page("cell.fsp"))
        expect(page.locator("body[data-ready='1']")).to_have_count(1)
        page.locator("#text").click()
        page.keyboard.type(TYPO, delay=1)
        squiggle = page.locator("#hl .sq-error")
        expect(squiggle).to_have_text("ARM_C")
        box = squiggle.bounding_box()
        page.mouse.move(box["x"] + 10, box["y"] + box["height"] / 2)
        expect(page.locator("#tooltip")).to_be_visible()
        shot("diagnostics")

        # 2. fixed: the deadlock, its trace, a step clicked (source and drawing highlighted)
        page.locator("#text").click()
        page.keyboard.press("Control+End")
        for _ in range(3):
            page.keyboard.press("ArrowLeft")
        page.keyboard.press("Backspace")
        page.keyboard.type("B")
        steps = page.locator('.target[data-target="CELL"] .finding[data-check=deadlock] .steps li')
        expect(steps.first).to_be_visible(timeout=30_000)
        steps.first.click()
        expect(page.locator("#drawing g.node.st-deadlock")).to_have_count(1)
        page.mouse.move(5, 790)
        shot("checks")

        # 3. the unsafe team: a property trace on a composition past the drawing limit
        page.click("#save")
        expect(page.locator("#notice")).to_have_text("saved cell.fsp")
        page.select_option("#file", "team_forage.fsp")
        steps = page.locator('.target[data-target="UNSAFE_TEAM"] .finding[data-check=property] .steps li')
        expect(steps.first).to_be_visible(timeout=30_000)
        steps.nth(4).click()
        page.click("button[data-tab=draw]")
        expect(page.locator("#draw-note")).to_contain_text("UNSAFE_TEAM: 896 states", timeout=30_000)
        expect(page.locator("#drawing g.node.st-current")).to_have_count(1, timeout=30_000)
        shot("draw-size-guard")

        # 4. the drawing of HOM_FOR, and the animator after three actions
        page.select_option("#file", "hom_for.fsp")
        expect(page.locator('.target[data-target="HOM_FOR"]')).to_have_count(1)
        page.click("button[data-tab=animate]")
        expect(page.locator('#anim-state[data-target="HOM_FOR"]')).to_have_count(1)
        for action in ("on", "red_visible", "red_in_gripper"):
            page.locator(f'#anim-actions button.enabled[data-action="{action}"]').click()
        expect(page.locator("#drawing g.node.st-current title")).to_have_text("s5")
        shot("animate")
        page.click("button[data-tab=draw]")
        shot("draw")

        # 5. Table 1
        page.click("button[data-tab=table]")
        shot("table")

        # 6. a foraging run driven by the editor's spec, part way
        page.click("button[data-tab=simulate]")
        page.fill("#sim-steps", "3000")
        page.click("#sim-start")
        page.wait_for_function("window.studioSim.frames.length > 250", timeout=120_000)
        shot("simulate")
        page.evaluate("window.studioSim.running && window.studioSim.stop()")  # unless it has finished
        browser.close()
    shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
