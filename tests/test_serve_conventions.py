"""`vcbr serve`'s conventions (issue 27, item 10), against real servers: `/health` answers
without the token and then says no more than the status and the case count; the token comes
from `--token-file` or `VCBR_TOKEN`, and `--token` still works but warns that `ps` shows it; a
retrieval says, per strategy, its weight and its own top case with that case's score (checked
against the library in this process); the page asks for the token instead of showing "401", and
shows the per-strategy table. The page's own script runs in node over a small DOM of the served
HTML (tests/test_page.py drives it in chromium where one is installed), talking to the real
server with node's fetch."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import httpx
import pytest
import yaml

from cbr.service.client import Client, ServiceError
from tests.serving import REPO, Server, blank

#: two strategies weighted: the transformation strategy's own best case is not the combined
#: answer's for the pouring target at k=1 (so its score is computed apart from the candidates)
TWO = {"strategies": {"sift-matching": {}, "sift-transformation": {}},
       "combine": {"method": "weighted", "weights": {"sift-matching": 0.7, "sift-transformation": 0.3}},
       "reuse": {"method": "sift-similarity"}}
WARNING = "--token is visible to other users of this machine (ps)"


def _config(tmp_path, doc: dict) -> str:
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump(doc))
    return str(path)


# -- /health without the token -----------------------------------------------------------------
def test_health_answers_without_the_token_and_reveals_only_status_and_count(serve_template, tmp_path):
    lib = serve_template.copy()
    token_file = tmp_path / "token"
    token_file.write_text("from-a-file\n")
    token_file.chmod(0o600)
    with Server(lib, "--config", str(serve_template.config), "--token-file", str(token_file)) as server:
        bare = httpx.get(f"{server.url}/health")
        assert bare.status_code == 200 and bare.json() == {"status": "ok", "cases": 6}
        text = bare.text
        assert str(lib) not in text and "pouring" not in text and "/" not in text     # no path, id, label
        told = httpx.get(f"{server.url}/health", headers={"Authorization": "Bearer from-a-file"})
        assert told.json() == {"status": "ok", "cases": 6, "skipped": 0}
        for wrong in ("Bearer from-a-fil", "Basic ZnJvbS1hLWZpbGU="):          # a token sent is checked
            response = httpx.get(f"{server.url}/health", headers={"Authorization": wrong})
            assert response.status_code == 401 and "token" in response.json()["detail"], wrong
        assert httpx.get(f"{server.url}/info").status_code == 401              # the data still needs it
        with Client(server.url, token="from-a-file") as client:
            assert client.info()["auth"] is True and client.health()["skipped"] == 0
        with Client(server.url, token="nope") as client, pytest.raises(ServiceError) as err:
            client.health()
        assert err.value.status == 401
    assert WARNING not in server.output() and "readable by other users" not in server.output()
    assert "from-a-file" not in server.output()


def test_health_of_a_server_without_a_token_is_whole(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server:
        assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6, "skipped": 0}
        schema = httpx.get(f"{server.url}/openapi.json").json()
        assert "security" not in schema["paths"]["/health"]["get"]              # documented as open
        assert schema["paths"]["/info"]["get"]["security"]


# -- where the token comes from ----------------------------------------------------------------
def _serve_fails(lib, *args: str, env: dict | None = None) -> str:
    done = subprocess.run([sys.executable, "-m", "cbr.cli", "serve", str(lib), "--port", "9", *args],
                          capture_output=True, text=True, timeout=120, cwd=REPO,
                          env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin", **(env or {})})
    assert done.returncode == 2, (args, done.returncode, done.stderr[-500:])
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(("vcbr: error: ", "vcbr serve: error: ")), (args, done.stderr)
    return lines[0]


def test_a_bad_token_file_is_one_line_exit_2(serve_template, tmp_path):
    empty, two, big, spaced = (tmp_path / n for n in ("empty", "two", "big", "spaced"))
    empty.write_text("\n  \n")
    two.write_text("first\nsecond\n")
    big.write_bytes(b"x" * 5000)
    spaced.write_text("a b\n")
    for path, words in ((tmp_path / "missing", "cannot be read"), (tmp_path, "cannot be read"),
                        (empty, "is empty"), (two, "holds 2 lines"), (big, "over 4096 bytes"),
                        (spaced, "printable ASCII")):
        line = _serve_fails(serve_template.lib, "--token-file", str(path))
        assert f"--token-file {path}" in line and words in line, (path, line)
    line = _serve_fails(serve_template.lib, "--token", "a", "--token-file", str(two))
    assert "not allowed with argument" in line


def test_token_flag_still_works_but_warns_and_a_shared_token_file_is_warned_about(serve_template, tmp_path):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), "--token", "on-the-line") as server:
        assert httpx.get(f"{server.url}/info").status_code == 401
        assert httpx.get(f"{server.url}/info", headers={"Authorization": "Bearer on-the-line"}).status_code == 200
    warned = [line for line in server.output().splitlines() if WARNING in line]
    assert len(warned) == 1 and "--token-file" in warned[0] and "VCBR_TOKEN" in warned[0]
    shared = tmp_path / "shared-token"
    shared.write_text("shared\n")
    shared.chmod(0o644)
    with Server(lib, "--config", str(serve_template.config), "--token-file", str(shared)) as server:
        assert httpx.get(f"{server.url}/info", headers={"Authorization": "Bearer shared"}).status_code == 200
    assert f"chmod 600 {shared}" in server.output() and WARNING not in server.output()
    with Server(lib, "--config", str(serve_template.config), env={"VCBR_TOKEN": "from-env"}) as server:
        assert httpx.get(f"{server.url}/info", headers={"Authorization": "Bearer from-env"}).status_code == 200
    assert WARNING not in server.output() and "warning" not in server.output()


# -- per strategy: the weight and its own best case ----------------------------------------------
def test_retrieve_reports_each_strategy_s_weight_and_own_best_case_with_its_score(serve_template, tmp_path):
    from cbr import CaseMemory, Demonstration

    lib = serve_template.copy()
    config = _config(tmp_path, TWO)
    si, sf = serve_template.target("pouring")
    with Server(lib, "--config", config) as server, Client(server.url) as client:
        r = client.retrieve(si, sf, k=1)
        again = client.retrieval(r["retrieval_id"])
        only = client.retrieve(si, sf, k=2, strategy="sift-transformation")
    assert again["strategies"] == r["strategies"] and "confidence" in r
    local = CaseMemory.open(lib, config=config, show_progress=False)
    target = Demonstration.from_paths(si, sf)
    assert [s["name"] for s in r["strategies"]] == ["sift-matching", "sift-transformation"]
    assert {s["name"]: s["weight"] for s in r["strategies"]} == {"sift-matching": 0.7, "sift-transformation": 0.3}
    apart = 0
    for s in r["strategies"]:
        alone = local.retrieve(target, k=1, strategy=s["name"]).best      # the strategy on its own
        best = s["best"]
        assert best["id"] == alone.case.id == r["strategy_best"][s["name"]]
        assert best["label"] == alone.case.label and best["url"] == f"/cases/{best['id'].replace('/', '%2F')}"
        assert best["score"] == pytest.approx(alone.scores[s["name"]], rel=1e-9)
        if best["id"] == r["candidates"][0]["id"]:
            assert best["rank"] == 1 and best["score"] == r["candidates"][0]["scores"][s["name"]]
        else:
            assert best["rank"] is None
            apart += 1
    assert apart >= 1, r["strategies"]             # one own best case was scored apart from the k
    assert [(s["name"], s["weight"], s["best"]["id"]) for s in only["strategies"]] == \
        [("sift-transformation", 1.0, r["strategy_best"]["sift-transformation"])]
    assert only["strategies"][0]["best"]["rank"] == 1


def test_confidence_is_the_retrieval_s_when_it_has_one():
    """The spot for Retrieval.confidence (issue 27): null until the memory gives one."""
    from cbr.retrieval import Retrieval
    from cbr.service.routers.retrievals import confidence_of

    retrieval = Retrieval(target=None, candidates=[], strategy_best={}, weights={})
    expected = getattr(retrieval, "confidence", None)
    assert confidence_of(retrieval) == (None if expected is None else float(expected))
    retrieval.confidence = 0.25
    assert confidence_of(retrieval) == 0.25


# -- the page: asks for the token, shows the strategies ------------------------------------------
HARNESS = r"""
// A small DOM of the served page, enough for app.js, and a scenario: load the page, (type the
// token,) pick two images, retrieve. Prints one JSON snapshot per step.
const fs = require("fs"), vm = require("vm");
const [base, htmlPath, scriptPath, stepsJson] = process.argv.slice(2);
const html = fs.readFileSync(htmlPath, "utf8");
const steps = JSON.parse(stepsJson);

class El {
  constructor(tag, attrs = {}) {
    this.tagName = tag.toUpperCase(); this.attrs = Object.assign({}, attrs); this.children = [];
    this.listeners = {}; this.textContent = ""; this.value = attrs.value || ""; this.className = "";
    this.hidden = "hidden" in attrs; this.files = []; this.src = ""; this.focused = false;
    this.dataset = {};
    if (tag === "table") { this.tHead = new El("thead"); this.tBodies = [new El("tbody")]; }
  }
  setAttribute(k, v) { this.attrs[k] = String(v); }
  getAttribute(k) { return k in this.attrs ? this.attrs[k] : null; }
  addEventListener(type, fn) { (this.listeners[type] = this.listeners[type] || []).push(fn); }
  dispatch(type) { return Promise.all((this.listeners[type] || []).map((fn) => fn({ target: this }))); }
  append(...kids) { this.children.push(...kids); }
  replaceChildren(...kids) { this.children = kids; }
  focus() { this.focused = true; }
  get length() { return this.children.length; }
  set length(n) { this.children = this.children.slice(0, n); }
  get selectedOptions() { return this.children.filter((c) => c.attrs.value === this.value); }
}
const byId = {};
for (const m of html.matchAll(/<(\w+)([^>]*?)\sid="([^"]+)"([^>]*)>/g)) {
  const attrs = {};
  for (const a of (m[2] + " " + m[4]).matchAll(/([\w-]+)(?:="([^"]*)")?/g)) attrs[a[1]] = a[2] ?? "";
  byId[m[3]] = new El(m[1], attrs);
}
const tokenLabel = /<label class="token"([^>]*)>/.exec(html)[1];
const body = new El("body");
body.dataset.auth = /<body data-auth="(\w+)"/.exec(html)[1];
const store = new Map();
const calls = [];
let inflight = 0;
const context = {
  document: { getElementById: (id) => byId[id] || null, createElement: (t) => new El(t), body },
  localStorage: { getItem: (k) => store.has(k) ? store.get(k) : null, setItem: (k, v) => store.set(k, String(v)) },
  fetch: (path, options = {}) => {
    calls.push([path, (options.headers || {}).Authorization || null]);
    inflight += 1;
    return fetch(base + path, options).finally(() => { inflight -= 1; });
  },
  FormData, Blob, URL, console, Promise, Error, Object, Number, JSON, setTimeout,
};
if (steps.stored) store.set("vcbr-token", steps.stored);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(fn, ms = 60000) {
  const end = Date.now() + ms;
  while (Date.now() < end) { if (fn()) return true; await sleep(50); }
  return false;
}
async function idle() {            // no call in flight for 300 ms
  let quiet = 0;
  while (quiet < 6) { await sleep(50); quiet = inflight ? 0 : quiet + 1; }
}
const text = (e) => e.textContent === "" && e.children.length ? e.children.map(text).join(" ") : String(e.textContent);
function snapshot(step) {
  const rows = byId["strategies"].tBodies[0].children.map((r) => ({
    strategy: r.attrs["data-strategy"], best: r.attrs["data-best"], cells: r.children.map(text) }));
  return { step, library: byId["library"].textContent, status: byId["status"].textContent,
           statusClass: byId["status"].className, ask: byId["token-needed"].hidden ? null : byId["token-needed"].textContent,
           tokenFieldHidden: /hidden/.test(tokenLabel), tokenFocused: byId["token"].focused,
           label: byId["result-label"].textContent,
           confidence: byId["confidence"].hidden ? null : byId["confidence"].textContent,
           strategies: rows, calls: calls.splice(0) };
}
(async () => {
  vm.runInNewContext(fs.readFileSync(scriptPath, "utf8"), context);
  await idle();
  const out = [snapshot("opened")];
  if (steps.token !== undefined) {
    byId["token"].value = steps.token;
    await byId["token"].dispatch("change");
    await idle();
    out.push(snapshot("token typed"));
  }
  if (steps.images) {
    for (const [which, path] of [["initial", steps.images[0]], ["final", steps.images[1]]]) {
      byId[which].files = [new Blob([fs.readFileSync(path)], { type: "image/jpeg" })];
      await byId[which].dispatch("change");
    }
    byId["k"].value = String(steps.k || 1);
    await byId["retrieve"].dispatch("click");
    await until(() => byId["status"].textContent.startsWith("retrieval ") || byId["status"].className === "error");
    await idle();
    out.push(snapshot("retrieved"));
  }
  console.log(JSON.stringify(out));
})().catch((e) => { console.error(String(e && e.stack || e)); process.exit(1); });
"""


def _page(server: Server, tmp_path, **steps) -> list[dict]:
    """Run the served page's script in node over the served HTML: a snapshot per step."""
    html, script, harness = tmp_path / "index.html", tmp_path / "app.js", tmp_path / "harness.js"
    html.write_text(httpx.get(f"{server.url}/").text)                 # the shell needs no token
    script.write_text(httpx.get(f"{server.url}/static/app.js").text)
    harness.write_text(HARNESS)
    done = subprocess.run([shutil.which("node"), str(harness), server.url, str(html), str(script),
                           json.dumps(steps)], capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


needs_node = pytest.mark.skipif(shutil.which("node") is None, reason="no node to run the page's script")


@needs_node
def test_the_page_asks_for_the_token_instead_of_showing_401_then_shows_the_strategies(serve_template, tmp_path):
    lib = serve_template.copy()
    config = _config(tmp_path, TWO)
    si, sf = serve_template.target("pouring")
    with Server(lib, "--config", config, env={"VCBR_TOKEN": "page-token"}) as server:
        opened, typed, retrieved = _page(server, tmp_path, token="page-token", images=[str(si), str(sf)], k=1)
        with Client(server.url, token="page-token") as client:
            expected = client.retrieve(si, sf, k=1)
    # before a token: a question, no error, and no call for data made
    assert opened["ask"] and "needs a token" in opened["ask"] and opened["tokenFocused"]
    assert "401" not in opened["status"] and opened["statusClass"] != "error" and opened["calls"] == []
    assert not opened["tokenFieldHidden"] and opened["library"] == "token needed"
    # the token typed: the library loads, every call carries it
    assert typed["ask"] is None and typed["library"].endswith("6 cases") and typed["status"] == ""
    assert typed["calls"] and all(auth == "Bearer page-token" for _, auth in typed["calls"])
    # a retrieval: per strategy, its weight, its own best case, its label, its score, its rank
    assert retrieved["label"] == expected["label"] == "pouring", retrieved["status"]
    rows = {row["strategy"]: row for row in retrieved["strategies"]}
    assert list(rows) == ["sift-matching", "sift-transformation"]
    for s in expected["strategies"]:
        best = s["best"]
        assert rows[s["name"]]["best"] == best["id"]
        rank = "-" if best["rank"] is None else str(best["rank"])
        assert rows[s["name"]]["cells"] == [s["name"], f"{s['weight']:.3f}", best["id"], best["label"],
                                            f"{best['score']:.3f}", rank]
    assert "-" in [row["cells"][5] for row in rows.values()]       # one own best case is not the answer
    if expected["confidence"] is None:
        assert retrieved["confidence"] is None
    else:
        assert retrieved["confidence"] == f"confidence {expected['confidence']:.3f}"


@needs_node
def test_the_page_says_a_stored_token_was_refused_and_needs_none_without_auth(serve_template, tmp_path):
    import cv2

    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), env={"VCBR_TOKEN": "right"}) as server:
        (opened,) = _page(server, tmp_path, stored="wrong")
    assert opened["ask"] and "refused" in opened["ask"] and "401" not in opened["status"]
    assert opened["statusClass"] != "error" and opened["calls"] == [["/info", "Bearer wrong"]]
    img = tmp_path / "blank.jpg"
    cv2.imwrite(str(img), blank())
    with Server(lib, "--config", str(serve_template.config)) as server:
        opened, retrieved = _page(server, tmp_path, images=[str(img), str(img)], k=2)
    assert opened["ask"] is None and opened["tokenFieldHidden"] and opened["library"].endswith("6 cases")
    assert retrieved["label"] == "abstained" and [r["strategy"] for r in retrieved["strategies"]] == ["sift-matching"]
    assert retrieved["strategies"][0]["cells"][1] == "1.000"                 # its weight alone


def test_modules_stay_small():
    for path in [*(REPO / "cbr" / "service").rglob("*.py"), REPO / "cbr" / "cli" / "serve.py"]:
        assert len(path.read_text().splitlines()) < 500, path
    assert os.path.getsize(REPO / "cbr" / "service" / "static" / "app.js") < 20_000
