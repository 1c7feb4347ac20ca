"""Other sites' pages against `vcbr serve` in a real headless chromium (as tests/test_page.py):
a page served from another loopback port posts a multipart `POST /cases` with `fetch` (no
preflight needed) to a server without a token, and a name mapped to 127.0.0.1 (DNS rebinding)
reads `/info`. Both are refused, and the same page succeeds when its origin is allowed: the
check is what stops it (docs/security.md)."""

from __future__ import annotations

import base64
import http.server
import threading

import pytest

from cbr.library import load_library
from tests.serving import Server, free_port
from tests.test_page import ARGS, CHROMIUM, _browser

ATTACK = """<!doctype html><html><body><script>
async function attack() {
  const bytes = (b64) => Uint8Array.from(atob(b64), c => c.charCodeAt(0));
  const form = new FormData();
  form.append("label", "csrf");
  form.append("id", "csrf/page");
  form.append("initial", new Blob([bytes("%(initial)s")], {type: "image/jpeg"}), "i.jpg");
  form.append("final", new Blob([bytes("%(final)s")], {type: "image/jpeg"}), "f.jpg");
  try {
    await fetch("%(service)s/cases", {method: "POST", mode: "no-cors", body: form});
    document.title = "sent";
  } catch (e) { document.title = "error " + e; }
}
attack();
</script></body></html>"""


def _attacker_site(html: str, port: int) -> http.server.ThreadingHTTPServer:
    """``html`` served at http://127.0.0.1:port/ on a thread, until ``shutdown``."""
    class Page(http.server.BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802 - the http.server API
            body = html.encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args):
            pass

    site = http.server.ThreadingHTTPServer(("127.0.0.1", port), Page)
    threading.Thread(target=site.serve_forever, daemon=True).start()
    return site


@pytest.mark.browser
@pytest.mark.parametrize("allowed", [False, True], ids=["refused", "control: origin allowed"])
def test_a_page_of_another_site_cannot_retain_through_the_visitor_s_browser(serve_template, allowed):
    sync_playwright = _browser()
    si, sf = serve_template.target("pouring")
    lib = serve_template.copy()
    site_port = free_port()
    extra = ["--allow-origin", f"http://127.0.0.1:{site_port}"] if allowed else []
    with Server(lib, "--config", str(serve_template.config), *extra) as server:
        html = ATTACK % {"initial": base64.b64encode(si.read_bytes()).decode(),
                         "final": base64.b64encode(sf.read_bytes()).decode(), "service": server.url}
        site = _attacker_site(html, site_port)
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
                try:
                    page = browser.new_page()
                    page.goto(f"http://127.0.0.1:{site_port}/")
                    page.wait_for_function("document.title !== ''", timeout=30_000)
                    assert page.title() == "sent"
                finally:
                    browser.close()
        finally:
            site.shutdown()
            site.server_close()
        ids = {c.id for c in load_library(lib)[1]}
        assert ("csrf/page" in ids) is allowed, (allowed, sorted(ids), server.output()[-500:])


@pytest.mark.browser
def test_a_name_rebound_to_127_0_0_1_cannot_read_the_library(serve_template):
    sync_playwright = _browser()
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM,
                                    args=[*ARGS, "--host-resolver-rules=MAP attacker.example 127.0.0.1"])
        try:
            page = browser.new_page()
            for path in ("/info", "/cases", "/"):
                response = page.goto(f"http://attacker.example:{server.port}{path}")
                assert response.status == 421, (path, response.status)
                assert "pouring" not in page.content()
            assert page.goto(f"http://127.0.0.1:{server.port}/info").status == 200    # its own name
        finally:
            browser.close()
