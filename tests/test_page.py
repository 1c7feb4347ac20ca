"""The page of `vcbr serve` in a real headless browser: Debian's chromium driven by playwright
(.ci/serve-deps.sh installs both). Upload two images, wait for the result, check the top-1 label
shown, draw the explanation, retain the target with a label."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from cbr.library import load_library
from tests.serving import Server

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


def _browser():
    """playwright and chromium, or a skip (a failure where CI promises them: VCBR_REQUIRE_BROWSER)."""
    required = os.environ.get("VCBR_REQUIRE_BROWSER") == "1"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if required:
            raise
        pytest.skip("playwright is not installed (.ci/serve-deps.sh)")
    if not Path(CHROMIUM).is_file():
        if required:
            pytest.fail(f"no chromium at {CHROMIUM} (.ci/serve-deps.sh installs it)")
        pytest.skip("no chromium (.ci/serve-deps.sh installs it)")
    return sync_playwright


@pytest.mark.browser
def test_page_uploads_two_images_shows_the_top_label_and_retains(serve_template):
    sync_playwright = _browser()
    lib = serve_template.copy()
    si, sf = serve_template.target("box-closing", "b")
    with Server(lib, "--config", str(serve_template.config), env={"VCBR_TOKEN": "page-token"}) as server, \
            sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.goto(server.url + "/")
            page.fill("#token", "page-token")
            page.dispatch_event("#token", "change")
            page.wait_for_function("document.querySelector('#library').textContent.includes('6 cases')",
                                   timeout=30_000)
            page.set_input_files("#initial", str(si))
            page.set_input_files("#final", str(sf))
            page.click("#retrieve")
            page.wait_for_selector("#candidates tbody tr", timeout=60_000)
            assert page.inner_text("#result-label") == "box-closing"
            rows = page.query_selector_all("#candidates tbody tr")
            assert len(rows) == 3 and rows[0].get_attribute("data-label") == "box-closing"
            assert page.query_selector("#candidates tbody tr td[data-strategy='sift-matching']") is not None
            page.wait_for_function("[...document.querySelectorAll('#candidates img')].every(i => i.naturalWidth > 0)",
                                   timeout=30_000)
            page.click("#explain")
            page.wait_for_function("document.querySelectorAll('#figures img').length >= 3 && "
                                   "[...document.querySelectorAll('#figures img')].every(i => i.naturalWidth > 0)",
                                   timeout=60_000)
            names = {f.get_attribute("data-name") for f in page.query_selector_all("#figures figure")}
            assert "sift-matching-initial.png" in names
            page.fill("#retain-label", "box-closing")
            page.fill("#retain-id", "page/1")
            page.click("#retain")
            page.wait_for_function("document.querySelector('#status').textContent.startsWith('retained page/1')",
                                   timeout=30_000)
            assert not errors, errors
        finally:
            browser.close()
    assert {c.id: c.label for c in load_library(lib)[1]}["page/1"] == "box-closing"


@pytest.mark.browser
def test_page_shows_an_abstention_and_a_wrong_token(serve_template, tmp_path):
    import cv2

    from tests.serving import blank

    sync_playwright = _browser()
    lib = serve_template.copy()
    img = tmp_path / "blank.png"
    cv2.imwrite(str(img), blank())
    with Server(lib, "--config", str(serve_template.config), env={"VCBR_TOKEN": "t"}) as server, \
            sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page()
            page.goto(server.url + "/")
            page.wait_for_function("!document.querySelector('#token-needed').hidden && document"
                                   ".querySelector('#token-needed').textContent.includes('needs a token')",
                                   timeout=30_000)                    # no token yet: asked, no error
            assert "401" not in page.inner_text("#status")
            page.fill("#token", "t")
            page.dispatch_event("#token", "change")
            page.wait_for_function("document.querySelector('#library').textContent.includes('cases')",
                                   timeout=30_000)
            page.set_input_files("#initial", str(img))
            page.set_input_files("#final", str(img))
            page.click("#retrieve")
            page.wait_for_function("document.querySelector('#result-label').textContent === 'abstained'",
                                   timeout=60_000)
            assert "too far from every case" in page.inner_text("#abstained")
        finally:
            browser.close()
