"""`vcbr serve` under hostile requests, by kind: every route under a foreign Host or Origin, every
field of every route with hostile values, broken HTTP, refused start-up flags, and every error
answered in one JSON line on a connection that stays open. Each case is a parameter, so a
failure names its route, field and kind. The memory and time bounds (kept retrievals, slow
clients, a full disk) are tests/test_serve_limits.py."""

from __future__ import annotations

import errno
import hashlib
import sqlite3
import subprocess
import sys
from urllib.parse import quote

import cv2
import httpx
import numpy as np
import pytest

from cbr.errors import InputError, StoreError
from tests.serving import REPO, FAST, InProcess, Server, blank, raw_http

CASE = "pouring%2Fp1%2Fa-1"


def one_line(response: httpx.Response) -> str:
    doc = response.json()
    assert set(doc) == {"detail"} and isinstance(doc["detail"], str) and doc["detail"], doc
    assert "\n" not in doc["detail"] and "\r" not in doc["detail"], doc
    return doc["detail"]


def manifest_digest(lib) -> str:
    return hashlib.sha256((lib / "cases.yaml").read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def hostile(serve_template):
    """One server for the module, a retrieval of it, and the uploads."""
    lib = serve_template.copy()
    si, sf = serve_template.target("pouring")
    files = {"initial": si.read_bytes(), "final": sf.read_bytes()}
    with Server(lib, "--config", str(serve_template.config)) as server:
        rid = httpx.post(f"{server.url}/retrieve", files=files, timeout=60).json()["retrieval_id"]
        yield {"server": server, "lib": lib, "files": files, "rid": rid, "port": server.port}


def routes(ctx) -> dict[str, tuple[str, str, dict]]:
    f, rid = ctx["files"], ctx["rid"]
    pairs = [("initial", f["initial"]), ("final", f["final"])]
    return {
        "GET /health": ("GET", "/health", {}),
        "GET /info": ("GET", "/info", {}),
        "GET /cases": ("GET", "/cases", {}),
        "GET /cases/{id}": ("GET", f"/cases/{CASE}", {}),
        "GET /cases/{id}/images/initial": ("GET", f"/cases/{CASE}/images/initial", {}),
        "GET /retrievals/{id}": ("GET", f"/retrievals/{rid}", {}),
        "GET /retrievals/{id}/explain": ("GET", f"/retrievals/{rid}/explain", {}),
        "GET /": ("GET", "/", {}),
        "GET /static/app.js": ("GET", "/static/app.js", {}),
        "GET /openapi.json": ("GET", "/openapi.json", {}),
        "POST /retrieve": ("POST", "/retrieve", {"files": f}),
        "POST /retrieve/batch": ("POST", "/retrieve/batch", {"files": pairs}),
        "POST /cases": ("POST", "/cases", {"files": f, "data": {"label": "csrf", "id": "csrf/1"}}),
        "POST /reuse": ("POST", "/reuse", {"json": {"retrieval_id": rid}}),
        "POST /revise": ("POST", "/revise", {"json": {"retrieval_id": rid, "label": "pouring",
                                                      "retain_as": "csrf/2"}}),
        "PATCH /cases/{id}": ("PATCH", f"/cases/{CASE}", {"json": {"label": "csrf"}}),
        "DELETE /cases/{id}": ("DELETE", f"/cases/{CASE}", {}),
        "PUT /cases/{id}": ("PUT", f"/cases/{CASE}", {"json": {}}),
    }


ROUTES = list(routes({"files": {"initial": b"", "final": b""}, "rid": "x"}))
WRITES = [r for r in ROUTES if not r.startswith("GET")]
# what a web page of another site, or a DNS-rebound name, makes a browser send
FOREIGN = {
    "Host: another name": ({"Host": "attacker.example"}, 421),
    "Host: another name, the service's port": ({"Host": "attacker.example:{port}"}, 421),
    "Host: a name resolving to 127.0.0.1": ({"Host": "127.0.0.1.nip.io:{port}"}, 421),
    "Host: localhost as a subdomain": ({"Host": "localhost.attacker.example"}, 421),
    "Host: malformed": ({"Host": "127.0.0.1:{port}:1"}, 400),
    "Origin: another site": ({"Origin": "http://evil.example"}, 403),
    "Origin: null (a sandboxed page, a file)": ({"Origin": "null"}, 403),
    "Origin: another port of this machine": ({"Origin": "http://127.0.0.1:9"}, 403),
    "Origin: localhost, another port": ({"Origin": "http://localhost:1"}, 403),
    "Origin: rebound name, the service's port": ({"Origin": "http://attacker.example:{port}",
                                                  "Host": "127.0.0.1:{port}"}, 403),
    "Origin: https, the service's own host and port": ({"Origin": "https://127.0.0.1:{port}"}, 403),
}


def _headers(template: dict[str, str], port: int) -> dict[str, str]:
    return {k: v.replace("{port}", str(port)) for k, v in template.items()}


@pytest.mark.parametrize("kind", list(FOREIGN))
@pytest.mark.parametrize("route", ROUTES)
def test_a_foreign_host_or_origin_is_refused_on_every_route(hostile, route, kind):
    headers, status = FOREIGN[kind]
    method, path, kw = routes(hostile)[route]
    before = manifest_digest(hostile["lib"])
    response = httpx.request(method, hostile["server"].url + path, headers=_headers(headers, hostile["port"]),
                             timeout=60, **kw)
    assert response.status_code == status, (route, kind, response.status_code, response.text[:300])
    one_line(response)
    assert manifest_digest(hostile["lib"]) == before, "a refused request changed the library"


@pytest.mark.parametrize("site", ["cross-site", "same-site"])
@pytest.mark.parametrize("route", WRITES)
def test_a_write_a_browser_marks_as_from_another_site_is_refused(hostile, route, site):
    method, path, kw = routes(hostile)[route]
    before = manifest_digest(hostile["lib"])
    response = httpx.request(method, hostile["server"].url + path, headers={"Sec-Fetch-Site": site},
                             timeout=60, **kw)
    assert response.status_code == 403 and "another site" in one_line(response), (route, response.text)
    assert manifest_digest(hostile["lib"]) == before


OWN = {
    "no Host port": {"Host": "127.0.0.1"},
    "Host localhost": {"Host": "localhost:{port}"},
    "Host [::1]": {"Host": "[::1]:{port}"},
    "Host upper case, final dot": {"Host": "LOCALHOST.:{port}"},
    "Origin: the service's own": {"Origin": "http://127.0.0.1:{port}"},
    "Origin: own, via localhost": {"Origin": "http://localhost:{port}", "Host": "localhost:{port}"},
    "Sec-Fetch-Site: same-origin": {"Sec-Fetch-Site": "same-origin"},
}


@pytest.mark.parametrize("kind", list(OWN))
@pytest.mark.parametrize("route", ["GET /health", "GET /info", "POST /retrieve", "GET /"])
def test_the_service_s_own_names_and_page_are_answered(hostile, route, kind):
    method, path, kw = routes(hostile)[route]
    response = httpx.request(method, hostile["server"].url + path, headers=_headers(OWN[kind], hostile["port"]),
                             timeout=60, **kw)
    assert response.status_code == 200, (route, kind, response.text[:300])


def test_allow_host_and_allow_origin_add_names(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), "--allow-host", "robot-pc.lab",
                "--allow-origin", "http://notebook.lab:8888") as server:
        ok = httpx.get(f"{server.url}/health", headers={"Host": f"robot-pc.lab:{server.port}"})
        assert ok.status_code == 200
        ok = httpx.get(f"{server.url}/health", headers={"Origin": "http://notebook.lab:8888"})
        assert ok.status_code == 200
        for headers in ({"Host": "other.lab"}, {"Origin": "http://notebook.lab:8889"},
                        {"Origin": "https://notebook.lab:8888"}):
            assert httpx.get(f"{server.url}/health", headers=headers).status_code in (403, 421), headers


# -- start-up flags ----------------------------------------------------------------------------
REFUSED_FLAGS = {
    "--token ''": (["--token", ""], {}),
    "--token of spaces": (["--token", "   "], {}),
    "an empty VCBR_TOKEN": ([], {"VCBR_TOKEN": ""}),
    "a VCBR_TOKEN of spaces": ([], {"VCBR_TOKEN": " "}),
    "a token with a space": (["--token", "a b"], {}),
    "a token not ASCII": (["--token", "tök"], {}),
    "a token with a newline": (["--token", "a\nb"], {}),
    "--allow-origin not an origin": (["--allow-origin", "evil"], {}),
    "--allow-origin with a path": (["--allow-origin", "http://x.lab/page"], {}),
    "--allow-host with a port": (["--allow-host", "x.lab:80"], {}),
    "--allow-host a URL": (["--allow-host", "http://x.lab"], {}),
    "--keep-mb under --max-upload-mb": (["--keep-mb", "1"], {}),
    "--keep-mb 0": (["--keep-mb", "0", "--max-upload-mb", "0.001"], {}),
    "--header-timeout 0": (["--header-timeout", "0"], {}),
    "--body-timeout -1": (["--body-timeout", "-1"], {}),
    "--idle-timeout 0": (["--idle-timeout", "0"], {}),
    "--max-connections 0": (["--max-connections", "0"], {}),
    "--min-body-rate -1": (["--min-body-rate", "-1"], {}),
    "--min-body-rate nan": (["--min-body-rate", "nan"], {}),
}


@pytest.mark.parametrize("kind", list(REFUSED_FLAGS))
def test_a_bad_start_up_flag_or_an_empty_token_is_one_line_exit_2(serve_template, kind):
    args, env = REFUSED_FLAGS[kind]
    done = subprocess.run([sys.executable, "-m", "cbr.cli", "serve", str(serve_template.lib), "--port", "9",
                           *args], capture_output=True, text=True, timeout=120, cwd=REPO,
                          env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin", **env})
    assert done.returncode == 2, (kind, done.returncode, done.stderr[-500:])
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vcbr: error: "), (kind, done.stderr)


# -- every field, hostile values ---------------------------------------------------------------
BAD_TEXT = {"NUL": "a\x00b", "newline": "a\nb", "ANSI escape": "\x1b[31mred", "tab": "a\tb",
            "right-to-left override": "a\u202eb", "100,000 characters": "x" * 100_000, "blank": "  "}
BAD_META = {"nested 100,000 deep": "[" * 100_000, "nested 40 deep": '{"a": ' * 40 + "1" + "}" * 40,
            "not JSON": "{oops", "a list": "[1]", "a reserved key": '{"label": "x"}',
            "a private key": '{"_x": 1}', "infinite": '{"a": 1e400}', "NaN": '{"a": NaN}',
            "70 kB": '{"a": "' + "x" * 70_000 + '"}', "huge integer": '{"a": ' + "9" * 5000 + "}"}
#: metadata JSON can carry but UTF-8 (the manifest) cannot: refused as invalid text, 422 exactly
SURROGATES = {"a lone surrogate value": '{"a": "x\\ud800"}', "a lone surrogate key": '{"\\ud800": 1}',
              "a lone surrogate deep in a list": '{"a": {"b": [1, "\\udfff"]}}',
              "a lone surrogate nested key": '{"a": {"\\udc80x": 1}}'}


def _png(img) -> bytes:
    return cv2.imencode(".png", img)[1].tobytes()


def _png_ihdr(width: int, height: int) -> bytes:
    import struct
    import zlib

    chunk = b"IHDR" + struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + chunk + struct.pack(">I", zlib.crc32(chunk))


BAD_IMAGES = {
    "empty": b"", "text": b"hello", "a GIF": b"GIF89a" + b"\x00" * 40, "a BMP": b"BM" + b"\x00" * 60,
    "a PNG header only": _png_ihdr(300, 180), "a PNG of 70000 x 70000": _png_ihdr(70000, 70000),
    "a PNG of 0 x 100": _png_ihdr(0, 100), "a truncated PNG": _png(blank())[:80],
    "a 4 x 4 PNG": _png(np.zeros((4, 4), np.uint8)), "a JPEG without frame": b"\xff\xd8\xff\xe0\x00\x04ab\xff\xd9",
    "a JPEG cut short": cv2.imencode(".jpg", blank())[1].tobytes()[:200],
}
GOOD_IMAGES = {"grey": _png(blank()[:, :, 0]), "16-bit": _png((blank()[:, :, 0].astype(np.uint16) * 200)),
               "with alpha": _png(np.dstack([blank(), np.full(blank().shape[:2], 255, np.uint8)])),
               "a JPEG": cv2.imencode(".jpg", blank())[1].tobytes()}


def field_cases(ctx) -> dict[str, tuple[str, str, dict, set[int]]]:
    f, rid = ctx["files"], ctx["rid"]
    out: dict[str, tuple[str, str, dict, set[int]]] = {}
    for name, value in BAD_TEXT.items():
        for field in ("id", "label", "group"):
            data = {"label": "x", field: value}
            out[f"POST /cases {field}: {name}"] = ("POST", "/cases", {"files": f, "data": data}, {422})
        out[f"PATCH /cases label: {name}"] = ("PATCH", f"/cases/{CASE}", {"json": {"label": value}}, {422})
        for field in ("label", "retain_as"):
            body = {"retrieval_id": rid, "label": "pouring", field: value}
            out[f"POST /revise {field}: {name}"] = ("POST", "/revise", {"json": body}, {422})
        out[f"POST /retrieve strategy: {name}"] = ("POST", "/retrieve", {"files": f, "data": {"strategy": value}},
                                                   {422})
        if len(value) < 1000:        # a longer path: BROKEN_HTTP (httpx refuses to send it)
            out[f"GET /cases/{{id}}: {name}"] = ("GET", f"/cases/{quote(value, safe='')}", {}, {404})
    for tail in ("images/initial", "images/final", "images/final/"):   # its URL: another's image
        out[f"POST /cases id: ending {tail}"] = ("POST", "/cases", {"files": f, "data": {"label": "x", "id": f"q/{tail}"}},
                                                  {422})
        body = {"retrieval_id": rid, "label": "pouring", "retain_as": f"q/{tail}"}
        out[f"POST /revise retain_as: ending {tail}"] = ("POST", "/revise", {"json": body}, {422})
    for name, value in BAD_META.items():
        out[f"POST /cases metadata: {name}"] = ("POST", "/cases", {"files": f, "data": {"label": "x", "metadata": value}},
                                                {400, 422})
    for name, value in SURROGATES.items():
        out[f"POST /cases metadata: {name}"] = ("POST", "/cases", {"files": f, "data": {"label": "x", "metadata": value}},
                                                {422})
        out[f"PATCH /cases metadata: {name}"] = ("PATCH", f"/cases/{CASE}", {"content": b'{"metadata": ' + value.encode() + b"}",
                                                 "headers": {"content-type": "application/json"}}, {422})
    for field in ("initial", "final"):                 # a file field sent twice: never one kept silently
        twice = [("initial", f["initial"]), ("final", f["final"]), (field, f[field])]
        out[f"POST /cases {field} sent twice"] = ("POST", "/cases", {"files": twice, "data": {"label": "x"}}, {422})
        out[f"POST /retrieve {field} sent twice"] = ("POST", "/retrieve", {"files": twice}, {422})
    for name, body in {"metadata nested 100,000 deep": b'{"metadata": {"a": ' + b"[" * 100_000 + b"]" * 100_000 + b"}}",
                       "metadata nested 40 deep": b'{"metadata": ' + b'{"a": ' * 40 + b"1" + b"}" * 41,
                       "metadata infinite": b'{"metadata": {"a": 1e400}}', "label a number": b'{"label": 5}',
                       "a JSON list": b"[1, 2]", "not JSON": b"{nope", "metadata a list": b'{"metadata": [1]}',
                       "not UTF-8": b'{"label": "\xff\xfe"}'}.items():
        out[f"PATCH /cases body: {name}"] = ("PATCH", f"/cases/{CASE}", {"content": body,
                                             "headers": {"content-type": "application/json"}}, {400, 422})
    for name, data in BAD_IMAGES.items():
        for field in ("initial", "final"):
            files = dict(f, **{field: data})
            for route in ("/retrieve", "/cases"):
                out[f"POST {route} {field}: {name}"] = ("POST", route, {"files": files, "data": {"label": "x"}},
                                                        {400, 413, 415})
            pairs = [("initial", f["initial"]), ("final", f["final"]), ("initial", files["initial"]),
                     ("final", files["final"])]
            out[f"POST /retrieve/batch {field}[1]: {name}"] = ("POST", "/retrieve/batch", {"files": pairs},
                                                               {400, 413, 415})
    for name, data in GOOD_IMAGES.items():
        out[f"POST /retrieve initial: {name}"] = ("POST", "/retrieve", {"files": dict(f, initial=data)}, {200})
    for name, k in {"0": "0", "-1": "-1", "a float": "1.5", "1e3": "1e3", "huge": "9" * 40, "text": "three",
                    "NUL": "1\x00"}.items():
        out[f"POST /retrieve k: {name}"] = ("POST", "/retrieve", {"files": f, "data": {"k": k}}, {422})
    out["POST /retrieve k: empty (the default)"] = ("POST", "/retrieve", {"files": f, "data": {"k": ""}}, {200})
    many = [("initial", f["initial"]), ("final", f["final"])] * 33
    out["POST /retrieve/batch: 33 targets"] = ("POST", "/retrieve/batch", {"files": many}, {413})
    out["POST /retrieve/batch: no target"] = ("POST", "/retrieve/batch", {"data": {"k": "1"}}, {422})
    out["POST /retrieve: an image as text"] = ("POST", "/retrieve", {"data": {"initial": "x", "final": "y"}}, {422})
    for name, body in {"rank 0": {"rank": 0}, "rank huge": {"rank": 10 ** 30}, "rank a float": {"rank": 1.5},
                       "rank a list": {"rank": [1]}, "an unknown field": {"bogus": 1},
                       "retrieval_id 100,000 characters": {"retrieval_id": "r" * 100_000},
                       "retrieval_id a number": {"retrieval_id": 5}}.items():
        out[f"POST /reuse {name}"] = ("POST", "/reuse", {"json": {"retrieval_id": rid, **body}}, {404, 422})
    for name, body in {"correct not a bool": {"correct": "maybe"}, "nothing said": {},
                       "contradiction": {"label": "pouring", "correct": False}}.items():
        out[f"POST /revise {name}"] = ("POST", "/revise", {"json": {"retrieval_id": rid, **body}}, {400, 422})
    for name, query in {"offset -1": "offset=-1", "limit 0": "limit=0", "limit 10^6": "limit=1000000",
                        "offset huge": "offset=" + "9" * 30, "label NUL": "label=%00"}.items():
        out[f"GET /cases?{name}"] = ("GET", f"/cases?{query}", {}, {200, 422})
    for name, file in {"..": "..%2F..%2Fcases.yaml", "dot file": ".lock", "figures.json": "figures.json",
                       "NUL": "index.html%00", "absolute": "%2Fetc%2Fpasswd"}.items():
        out[f"GET explain file: {name}"] = ("GET", f"/retrievals/{rid}/explain/files/{file}", {}, {404})
    for which in ("middle", "%2E%2E", "initial%00"):
        out[f"GET case image: {which}"] = ("GET", f"/cases/{CASE}/images/{which}", {}, {404, 422})
    return out


FIELD_CASES = list(field_cases({"files": {"initial": b"", "final": b""}, "rid": "x"}))


@pytest.mark.parametrize("case", FIELD_CASES)
def test_every_field_refuses_hostile_values_in_one_line(hostile, case):
    method, path, kw, allowed = field_cases(hostile)[case]
    url = hostile["server"].url
    before = manifest_digest(hostile["lib"])
    with httpx.Client(base_url=url, timeout=120) as client:
        response = client.request(method, path, **kw)
        assert response.status_code in allowed, (case, response.status_code, response.text[:300])
        if response.status_code >= 400:
            one_line(response)
            assert manifest_digest(hostile["lib"]) == before, "a refused request changed the library"
        again = client.get("/health")          # the same connection, still served
        assert again.status_code == 200 and again.json()["cases"] == 6


BROKEN_HTTP = {
    "garbage request line": (b"GARBAGE\r\n\r\n", 400),
    "a head of 300 kB": (b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + b"a" * 300_000 + b"\r\n\r\n", 400),
    "a path of 100 kB": (b"GET /cases/" + b"a" * 100_000 + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
    "no Host in HTTP/1.1": (b"GET /health HTTP/1.1\r\n\r\n", 400),
    "two Host headers": (b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nHost: evil.example\r\n\r\n", 400),
    "a Content-Length not a number": (b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: x\r\n\r\n", 400),
    "a negative Content-Length": (b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: -1\r\n\r\n", 400),
    "Content-Length and chunked": (b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 3\r\n"
                                   b"Transfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 422),   # chunked wins: no body
    "a Content-Length over the limit": (b"POST /retrieve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: "
                                        b"99999999999\r\n\r\n", 413),
    "bad chunk size": (b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n", 400),
    "HTTP/1.0 without Host": (b"GET /health HTTP/1.0\r\n\r\n", 200),
    "a NUL in the path": (b"GET /cases/a\x00b HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 400),
    "a path of 15 kB": (b"GET /cases/" + b"a" * 15_000 + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
}


@pytest.mark.parametrize("kind", list(BROKEN_HTTP))
def test_broken_http_is_one_json_line(hostile, kind):
    data, status = BROKEN_HTTP[kind]
    got_status, got = raw_http(hostile["port"], data, timeout=15)
    assert got_status == status, (kind, got[:300])
    body = got.partition(b"\r\n\r\n")[2]
    if status >= 400:
        assert body.startswith(b'{"detail":') and b"\n" not in body and len(body) < 1100, (kind, got[:300])
    assert httpx.get(f"{hostile['server'].url}/health").status_code == 200


# -- errors keep the connection; the disk full is 503 on every write ---------------------------
@pytest.fixture(scope="module")
def inproc(serve_template):
    """The app of a warm memory served by uvicorn on a thread of this process, with a route
    that fails like a bug (``/boom``), so a test can make the memory's writes fail."""
    from cbr import CaseMemory
    from cbr.service.app import create_app
    from cbr.service.state import ServiceState

    memory = CaseMemory.open(serve_template.copy(), config=FAST, show_progress=False)
    state = ServiceState(memory)
    state.warm()
    app = create_app(state)

    @app.get("/boom")
    def boom() -> None:
        raise RuntimeError("a bug\non two lines")

    with InProcess(app) as server:
        si, sf = serve_template.target("pouring")
        files = {"initial": si.read_bytes(), "final": sf.read_bytes()}
        rid = httpx.post(f"{server.url}/retrieve", files=files, timeout=60).json()["retrieval_id"]
        yield {"server": server, "state": state, "files": files, "rid": rid}
    state.close()


def _port_of(response: httpx.Response) -> int:
    return response.extensions["network_stream"].get_extra_info("client_addr")[1]


ERROR_KINDS = {
    "404 unknown case": (404, "GET", "/cases/nope", {}),
    "405 method": (405, "PUT", "/health", {}),
    "422 missing field": (422, "POST", "/retrieve", {"files": {"final": b"x"}}),
    "415 not an image": (415, "POST", "/retrieve", {"files": {"initial": b"hello", "final": b"hello"}}),
    "413 declared too large": (413, "POST", "/revise", {"content": b"x" * (33 * 1024 * 1024),
                                                       "headers": {"content-type": "application/json"}}),
    "403 foreign origin": (403, "POST", "/revise", {"json": {}, "headers": {"Origin": "http://evil.example"}}),
    "421 foreign host": (421, "GET", "/info", {"headers": {"Host": "evil.example"}}),
    "500 a bug": (500, "GET", "/boom", {}),
}


@pytest.mark.parametrize("kind", list(ERROR_KINDS))
def test_an_error_answer_keeps_the_keep_alive_connection(inproc, kind):
    status, method, path, kw = ERROR_KINDS[kind]
    with httpx.Client(base_url=inproc["server"].url, timeout=60) as client:
        first = client.get("/health")
        bad = client.request(method, path, **kw)
        assert bad.status_code == status, (kind, bad.text[:300])
        detail = one_line(bad)
        if status == 500:
            assert detail == "internal error: RuntimeError: a bug on two lines"
        assert bad.headers.get("connection", "").lower() != "close", kind
        good = client.get("/health")
        assert good.status_code == 200
        assert _port_of(first) == _port_of(bad) == _port_of(good), f"{kind}: the connection was dropped"


def _enospc() -> OSError:
    return OSError(errno.ENOSPC, "No space left on device", "/lib/cases.yaml.tmp")


def _wrapped(kind: type) -> Exception:
    try:
        try:
            raise _enospc()
        except OSError as exc:
            if kind is StoreError:
                raise StoreError(f"cannot write the manifest: {exc.strerror}") from exc
            raise kind(f"cannot write: {exc.strerror}") from None
    except Exception as outer:      # noqa: BLE001
        return outer


FULL = {
    "OSError ENOSPC": lambda: _enospc(),
    "OSError EDQUOT": lambda: OSError(errno.EDQUOT, "Disk quota exceeded"),
    "StoreError from ENOSPC": lambda: _wrapped(StoreError),
    "InputError raised on ENOSPC (from None)": lambda: _wrapped(InputError),
    "RuntimeError raised on ENOSPC (from None)": lambda: _wrapped(RuntimeError),
    "sqlite3 disk full": lambda: sqlite3.OperationalError("database or disk is full"),
}
WRITE_CALLS = {
    "POST /cases": ("retain", "POST", "/cases", lambda c: {"files": c["files"], "data": {"label": "x", "id": "full/1"}}),
    "PATCH /cases/{id}": ("relabel", "PATCH", f"/cases/{CASE}", lambda c: {"json": {"label": "x"}}),
    "DELETE /cases/{id}": ("remove", "DELETE", f"/cases/{CASE}", lambda c: {}),
    "POST /revise": ("revise", "POST", "/revise", lambda c: {"json": {"retrieval_id": c["rid"], "label": "pouring"}}),
    "POST /revise retain_as": ("revise", "POST", "/revise",
                               lambda c: {"json": {"retrieval_id": c["rid"], "label": "pouring", "retain_as": "full/2"}}),
}


@pytest.mark.parametrize("error", list(FULL))
@pytest.mark.parametrize("route", list(WRITE_CALLS))
def test_out_of_space_is_503_on_every_write(inproc, monkeypatch, route, error):
    method_name, method, path, kw = WRITE_CALLS[route]

    def full(*args, **kwargs):
        raise FULL[error]()

    monkeypatch.setattr(inproc["state"].memory, method_name, full)
    with httpx.Client(base_url=inproc["server"].url, timeout=60) as client:
        response = client.request(method, path, **kw(inproc))
        assert response.status_code == 503, (route, error, response.text)
        assert "disk space" in one_line(response), response.text
        again = client.get("/health")
        assert again.status_code == 200 and _port_of(again) == _port_of(response)


@pytest.mark.parametrize("error", ["EROFS", "EACCES", "EIO"])
def test_a_library_that_cannot_be_written_is_503(inproc, monkeypatch, error):
    def refuse(*args, **kwargs):
        raise OSError(getattr(errno, error), f"{error} says the system", "/lib/cases.yaml")

    monkeypatch.setattr(inproc["state"].memory, "relabel", refuse)
    response = httpx.patch(f"{inproc['server'].url}/cases/{CASE}", json={"label": "x"})
    assert response.status_code == 503 and "cannot be written or read now" in one_line(response)
