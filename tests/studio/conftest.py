"""A studio served on a temporary folder, and a real headless Chromium (Debian's) driven by Playwright.

No skip: where Chromium is missing the tests fail and say how to install it (.ci/run installs it).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    """A folder with the shipped specs and an empty file to type into."""
    for name in ("hom_for.fsp", "team_forage.fsp"):
        shutil.copy(ROOT / "specs" / name, tmp_path / name)
    (tmp_path / "new.fsp").write_text("", encoding="utf-8")
    return tmp_path


@pytest.fixture
def studio(workspace: Path):
    """The studio serving `workspace`."""
    from fsmlang.studio.background import serving

    with serving(workspace) as running:
        yield running


@pytest.fixture(scope="session", autouse=True)
def _patient_expectations():
    """Wait up to 20 s for what the page should show: a busy 2-core CI machine is slow, not wrong."""
    from playwright.sync_api import expect

    expect.set_options(timeout=20_000)


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium, one per test session."""
    if not Path(CHROMIUM).exists():
        pytest.fail("Chromium is not installed: `apt-get install -y chromium` (.ci/run does it)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    """A 1280x800 page whose console errors fail the test."""
    context = browser.new_context(viewport={"width": 1280, "height": 800}, accept_downloads=True)
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(f"{e}\n{e.stack}"))
    pg.errors = errors
    yield pg
    context.close()
    assert not errors, errors
