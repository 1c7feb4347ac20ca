"""`vcbr serve` as used: a real server process on a loopback port, talked to over HTTP (httpx)
and through the Python client; retrieve, retain, relabel, delete, revise, reuse, explain, auth,
bad inputs, abstention, concurrent writers in several processes."""

from __future__ import annotations

import concurrent.futures as cf
import json
import subprocess
import sys
import threading

import cv2
import httpx
import numpy as np
import pytest
import yaml

from cbr.library import load_library
from cbr.service.client import Client, ServiceError
from tests.serving import REPO, Server, blank, noise, text_page


@pytest.fixture(scope="module")
def served(serve_template):
    """One server over a copy of the template library, for the tests that share it."""
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server:
        yield server, lib, serve_template


def _one_line(response: httpx.Response) -> str:
    doc = response.json()
    assert set(doc) == {"detail"} and isinstance(doc["detail"], str), doc
    assert "\n" not in doc["detail"] and doc["detail"], doc
    return doc["detail"]


def test_health_info_and_the_documented_schema(served):
    server, lib, _ = served
    assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6, "skipped": 0}
    info = httpx.get(f"{server.url}/info").json()
    assert info["cases"] == 6 and info["labels"] == {"box-closing": 3, "pouring": 3}
    assert [s["name"] for s in info["strategies"]] == ["sift-matching"]
    assert info["strategies"][0]["index"]["alive"] == 6 and info["auth"] is False
    assert info["config"]["abstain"]["alpha"] == 0.15 and info["cache"]["index_files"] >= 2
    assert info["skipped"] == {} and info["kept"]["max_count"] == 128
    assert info["kept"]["max_bytes"] == 256 * 1024 * 1024 and info["limits"]["work_bytes"] > 0
    schema = httpx.get(f"{server.url}/openapi.json").json()
    assert {"/retrieve", "/retrieve/batch", "/cases", "/cases/{case_id}", "/reuse", "/revise",
            "/retrievals/{retrieval_id}/explain", "/health", "/info"} <= set(schema["paths"])
    retrieval = schema["components"]["schemas"]["RetrievalOut"]["properties"]
    assert {"retrieval_id", "label", "abstained", "abstain_reason", "candidates", "novelty"} <= set(retrieval)
    assert all("description" in v or "$ref" in v or "items" in v for k, v in retrieval.items()
               if k in ("retrieval_id", "abstained", "novelty"))
    assert "<title>" in httpx.get(f"{server.url}/docs").text


def test_retrieve_reuse_revise_explain(served):
    server, lib, tpl = served
    si, sf = tpl.target("pouring")
    with Client(server.url) as client:
        r = client.retrieve(si, sf, k=3)
        assert r["label"] == "pouring" and not r["abstained"] and r["k"] == 3
        assert [c["rank"] for c in r["candidates"]] == [1, 2, 3]
        scores = [c["score"] for c in r["candidates"]]
        assert scores == sorted(scores, reverse=True)
        assert r["candidates"][0]["scores"]["sift-matching"] == scores[0]
        assert client.retrieval(r["retrieval_id"])["candidates"] == r["candidates"]
        # the same answer as the library in this process
        from cbr import CaseMemory, Demonstration

        local = CaseMemory.open(lib, config=tpl.config, show_progress=False).retrieve(
            Demonstration.from_paths(si, sf), k=3)
        assert [c.case.id for c in local.candidates] == [c["id"] for c in r["candidates"]]
        np.testing.assert_allclose([c.score for c in local.candidates], scores, rtol=1e-9)
        plan = client.reuse(r["retrieval_id"], rank=1)
        case = load_library(lib)[1][[c.id for c in load_library(lib)[1]].index(plan["case_id"])]
        assert np.array(plan["trajectory"]).shape == case.trajectory.shape
        assert np.array(plan["transform"]).shape == (2, 3)
        ex = client.explain(r["retrieval_id"])
        assert ex["case_id"] == r["candidates"][0]["id"]
        names = {f["name"] for f in ex["figures"]}
        assert {"sift-matching-initial.png", "sift-matching-final.png", "contributions.png"} <= names
        png = client.download(next(f["url"] for f in ex["figures"] if f["name"] == "sift-matching-initial.png"))
        assert cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR).shape[1] == 600
        assert ex["case_id"] in client.download(ex["page"]).decode()
        assert client.explain(r["retrieval_id"]) == ex                      # drawn once, kept
        batch = client.retrieve_batch([tpl.target("pouring"), tpl.target("box-closing", "b")], k=2)
        assert [b["label"] for b in batch] == ["pouring", "box-closing"]
        assert len({b["retrieval_id"] for b in batch}) == 2
        only = client.retrieve(si, sf, k=2, strategy="sift-matching")
        assert only["strategy"] == "sift-matching" and only["weights"] == {"sift-matching": 1.0}
        out = client.revise(r["retrieval_id"], label="pouring")
        assert out["correct"] is True and out["retained"] is None
        records = [json.loads(line) for line in (lib / "feedback.jsonl").read_text().splitlines()]
        assert records[-1]["label"] == "pouring" and records[-1]["retrieved"] == r["candidates"][0]["id"]
        assert client.revise(r["retrieval_id"], correct=False)["correct"] is False


def test_cases_retain_relabel_delete(served):
    server, lib, tpl = served
    si, sf = tpl.target("box-closing", "novel")
    with Client(server.url) as client:
        before = client.health()["cases"]
        new = client.add_case(si, sf, label="box-closing", id="served/1", group="p7",
                              metadata={"operator": "ann", "take": 2})
        assert new["id"] == "served/1" and new["group"] == "p7" and new["metadata"] == {"operator": "ann", "take": 2}
        assert client.health()["cases"] == before + 1
        response = httpx.post(f"{server.url}/cases", data={"label": "box-closing"},
                              files={"initial": si.open("rb"), "final": sf.open("rb")})
        assert response.status_code == 201 and response.headers["location"] == response.json()["url"]
        generated = response.json()["id"]
        assert generated.startswith("retained/")
        assert client.image("served/1", "initial") == (lib / "retained" / "served%2F1" / "initial.png").read_bytes()
        decoded = cv2.imdecode(np.frombuffer(client.image("served/1", "final"), np.uint8), cv2.IMREAD_COLOR)
        assert decoded.shape == cv2.imread(str(sf)).shape
        assert client.image("pouring/p1/a-1", "initial") == (lib / "pouring/p1/a-1-initial.jpg").read_bytes()
        changed = client.update_case("served/1", label="closing", metadata={"take": None, "ok": True})
        assert changed["label"] == "closing" and changed["metadata"] == {"operator": "ann", "ok": True}
        assert client.case("served/1")["label"] == "closing"
        assert [c["id"] for c in client.cases(label="closing")["cases"]] == ["served/1"]
        on_disk = {c.id: c for c in load_library(lib)[1]}
        assert on_disk["served/1"].label == "closing" and on_disk["served/1"].metadata["ok"] is True
        # the retained case is found by retrieval at once: the index was updated
        top = client.retrieve(si, sf, k=1)["candidates"][0]
        assert top["id"] in ("served/1", generated) and top["score"] == pytest.approx(1.0)
        gone = client.delete_case("served/1")
        assert gone["removed"]["id"] == "served/1" and gone["cases"] == before + 1
        assert not (lib / "retained" / "served%2F1").exists()
        assert "served/1" not in {c.id for c in load_library(lib)[1]}
        client.delete_case(generated)
        assert client.retrieve(si, sf, k=1)["candidates"][0]["id"] not in ("served/1", generated)
        page = client.cases(offset=2, limit=2)
        assert page["total"] == before and len(page["cases"]) == 2
        assert [c["id"] for c in page["cases"]] == [c.id for c in load_library(lib)[1]][2:4]
        with pytest.raises(ServiceError) as err:
            client.case("served/1")
        assert err.value.status == 404


def _png_header(width: int, height: int) -> bytes:
    import struct
    import zlib

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    chunk = b"IHDR" + ihdr
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", len(ihdr)) + chunk + struct.pack(">I", zlib.crc32(chunk))


def test_bad_requests_are_4xx_with_one_line(served):
    server, lib, tpl = served
    si, sf = tpl.target("pouring")
    good = {"initial": si.read_bytes(), "final": sf.read_bytes()}
    rid = Client(server.url).retrieve(si, sf)["retrieval_id"]
    url = server.url
    ok_png = cv2.imencode(".png", blank())[1].tobytes()
    cases = [
        (422, "initial", lambda: httpx.post(f"{url}/retrieve", files={"final": good["final"]})),
        (422, "final", lambda: httpx.post(f"{url}/retrieve", files={"initial": good["initial"]})),
        (422, "initial", lambda: httpx.post(f"{url}/retrieve", data={"initial": "x"}, files={"final": good["final"]})),
        (415, "not a PNG or JPEG", lambda: httpx.post(f"{url}/retrieve", files={"initial": b"hello", "final": good["final"]})),
        (415, "does not decode", lambda: httpx.post(f"{url}/retrieve", files={"initial": ok_png[:60], "final": good["final"]})),
        (413, "pixels", lambda: httpx.post(f"{url}/retrieve", files={"initial": _png_header(20000, 20000), "final": good["final"]})),
        (400, "empty", lambda: httpx.post(f"{url}/retrieve", files={"initial": b"", "final": good["final"]})),
        (400, "too small", lambda: httpx.post(f"{url}/retrieve", files={"initial": cv2.imencode(".png", np.zeros((4, 4), np.uint8))[1].tobytes(), "final": good["final"]})),
        (422, "'k'", lambda: httpx.post(f"{url}/retrieve", data={"k": "0"}, files=good)),
        (422, "'k'", lambda: httpx.post(f"{url}/retrieve", data={"k": "three"}, files=good)),
        (422, "'k'", lambda: httpx.post(f"{url}/retrieve", data={"k": "100000"}, files=good)),
        (422, "not configured", lambda: httpx.post(f"{url}/retrieve", data={"strategy": "fractal"}, files=good)),
        (422, "final images", lambda: httpx.post(f"{url}/retrieve/batch", files=[("initial", good["initial"]), ("initial", good["initial"]), ("final", good["final"])])),
        (404, "no case", lambda: httpx.get(f"{url}/cases/nope")),
        (404, "no case", lambda: httpx.get(f"{url}/cases/nope/images/initial")),
        (422, "which", lambda: httpx.get(f"{url}/cases/pouring%2Fp1%2Fa-1/images/middle")),
        (404, "no case", lambda: httpx.delete(f"{url}/cases/nope")),
        (404, "no case", lambda: httpx.patch(f"{url}/cases/nope", json={"label": "x"})),
        (422, "bogus", lambda: httpx.patch(f"{url}/cases/pouring%2Fp1%2Fa-1", json={"bogus": 1})),
        (422, "label", lambda: httpx.patch(f"{url}/cases/pouring%2Fp1%2Fa-1", json={})),
        (400, "reserved", lambda: httpx.patch(f"{url}/cases/pouring%2Fp1%2Fa-1", json={"metadata": {"label": "x"}})),
        (422, "label", lambda: httpx.post(f"{url}/cases", files=good)),
        (422, "metadata", lambda: httpx.post(f"{url}/cases", data={"label": "x", "metadata": "{oops"}, files=good)),
        (422, "metadata", lambda: httpx.post(f"{url}/cases", data={"label": "x", "metadata": "[1, 2]"}, files=good)),
        (409, "duplicate", lambda: httpx.post(f"{url}/cases", data={"label": "x", "id": "pouring/p1/a-1"}, files=good)),
        (404, "no retrieval", lambda: httpx.post(f"{url}/reuse", json={"retrieval_id": "nope"})),
        (422, "rank", lambda: httpx.post(f"{url}/reuse", json={"retrieval_id": rid, "rank": 0})),
        (422, "rank", lambda: httpx.post(f"{url}/reuse", json={"retrieval_id": rid, "rank": 99})),
        (422, "label", lambda: httpx.post(f"{url}/revise", json={"retrieval_id": rid})),
        (400, "contradicts", lambda: httpx.post(f"{url}/revise", json={"retrieval_id": rid, "label": "pouring", "correct": False})),
        (422, "JSON", lambda: httpx.post(f"{url}/revise", content=b"{nope", headers={"content-type": "application/json"})),
        (404, "no retrieval", lambda: httpx.get(f"{url}/retrievals/nope/explain")),
        (404, "", lambda: httpx.get(f"{url}/retrievals/{rid}/explain/files/..%2F..%2Fcases.yaml")),
        (404, "no file", lambda: httpx.get(f"{url}/retrievals/{rid}/explain/files/figures.json")),
        (404, "no file", lambda: httpx.get(f"{url}/retrievals/{rid}/explain/files/.lock")),
        (404, "Not Found", lambda: httpx.get(f"{url}/nothing")),
        (405, "Method Not Allowed", lambda: httpx.put(f"{url}/health")),
    ]
    for status, words, call in cases:
        response = call()
        assert response.status_code == status, (status, words, response.status_code, response.text)
        assert words.lower() in _one_line(response).lower(), (words, response.text)
    assert httpx.get(f"{url}/health").json()["cases"] == 6       # nothing was retained


def test_abstains_on_blank_noise_and_unrelated_images(served):
    server, _, tpl = served
    with Client(server.url) as client:
        for name, (a, b) in {"blank": (blank(), blank()), "noise": (noise(1), noise(2)),
                             "text page": (text_page(1), text_page(2))}.items():
            r = client.retrieve(a, b, k=2)
            assert r["abstained"] is True and r["label"] is None, name
            assert "too far from every case" in r["abstain_reason"] and r["candidates"], name
            assert r["novelty"]["sift-matching"] <= 1 / 7, name
        for skill, kind in (("pouring", "a"), ("box-closing", "b"), ("pouring", "novel")):
            r = client.retrieve(*tpl.target(skill, kind), k=1)
            assert r["abstained"] is False and r["label"] == skill, (skill, kind, r["abstain_reason"])


def test_token_is_required_everywhere_but_the_page_and_health(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), env={"VCBR_TOKEN": "s3cret"}) as server:
        si, sf = serve_template.target("pouring")
        files = {"initial": si.read_bytes(), "final": sf.read_bytes()}
        calls = [("GET", "/info", {}), ("GET", "/cases", {}),
                 ("GET", "/cases/pouring%2Fp1%2Fa-1/images/initial", {}), ("POST", "/retrieve", {"files": files}),
                 ("POST", "/cases", {"files": files, "data": {"label": "x"}}),
                 ("DELETE", "/cases/pouring%2Fp1%2Fa-1", {}), ("POST", "/revise", {"json": {"retrieval_id": "x"}})]
        for method, path, kw in calls:
            for headers in ({}, {"Authorization": "Bearer wrong"}, {"Authorization": "Basic czNjcmV0"}):
                response = httpx.request(method, server.url + path, headers=headers, **kw)
                assert response.status_code == 401, (method, path, headers, response.text)
                assert "token" in _one_line(response)
        assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6}   # no more
        assert httpx.get(f"{server.url}/").status_code == 200                     # the page shell
        assert httpx.get(f"{server.url}/static/app.js").status_code == 200
        with Client(server.url, token="s3cret") as client:
            assert client.health()["cases"] == 6
            assert client.retrieve(si, sf)["label"] == "pouring"
            assert client.info()["auth"] is True
        assert len(load_library(lib)[1]) == 6                                  # nothing changed
    assert "bearer token required" in server.output() and "127.0.0.1" in server.output()


def test_upload_limits(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), "--max-upload-mb", "0.05",
                "--max-pixels", "40000") as server:
        si, sf = serve_template.target("pouring")
        heavy = cv2.imencode(".png", noise(3, (120, 200)))[1].tobytes()     # ~70 KB: over 0.05 MB
        assert len(heavy) > 0.05 * 1024 * 1024
        response = httpx.post(f"{server.url}/retrieve", files={"initial": heavy, "final": heavy})
        assert response.status_code == 413 and "bytes" in _one_line(response)
        big = cv2.imencode(".jpg", np.zeros((300, 300, 3), np.uint8))[1].tobytes()
        response = httpx.post(f"{server.url}/retrieve", files={"initial": big, "final": big})
        assert response.status_code == 413 and "300 x 300" in _one_line(response)

        def chunks():   # no Content-Length: counted as it arrives
            yield (b'--zz\r\nContent-Disposition: form-data; name="initial"; filename="a.png"\r\n'
                   b"Content-Type: image/png\r\n\r\n")
            for _ in range(4):
                yield b"x" * 20_000

        response = httpx.post(f"{server.url}/retrieve", content=chunks(),
                              headers={"content-type": "multipart/form-data; boundary=zz"})
        assert response.status_code == 413 and "bytes" in _one_line(response)
        ok = cv2.imencode(".jpg", cv2.resize(cv2.imread(str(si)), (200, 120)))[1].tobytes()
        ok2 = cv2.imencode(".jpg", cv2.resize(cv2.imread(str(sf)), (200, 120)))[1].tobytes()
        assert httpx.post(f"{server.url}/retrieve", files={"initial": ok, "final": ok2}).status_code == 200


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "cbr.cli", *args], capture_output=True, text=True,
                          cwd=REPO, env=env, timeout=300)


def test_server_and_cli_writers_at_once_keep_every_case_and_reads_see_them(serve_template):
    lib = serve_template.copy()
    config = str(serve_template.config)
    demos = [serve_template.target(s, k) for s in ("pouring", "box-closing") for k in ("a", "b", "novel")]
    with Server(lib, "--config", config) as server:
        errors: list[str] = []

        def serve_writer(w: int) -> None:
            with Client(server.url) as client:
                for i in range(4):
                    si, sf = demos[(w + i) % len(demos)]
                    try:
                        client.add_case(si, sf, label="via-server", id=f"server/{w}/{i}")
                    except ServiceError as exc:
                        errors.append(str(exc))

        def cli_writer(j: int) -> subprocess.CompletedProcess:
            si, sf = demos[j]
            return _cli("retain", str(lib), "--initial", str(si), "--final", str(sf), "--label", "via-cli",
                        "--id", f"cli/{j}", "--config", config)

        with cf.ThreadPoolExecutor(5) as pool:
            clis = [pool.submit(cli_writer, j) for j in range(3)]
            servers = [pool.submit(serve_writer, w) for w in range(2)]
            results = [f.result() for f in clis]
            [f.result() for f in servers]
        assert not errors and all(r.returncode == 0 for r in results), (errors, [r.stderr for r in results])
        ids = {c.id for c in load_library(lib)[1]}
        want = {f"server/{w}/{i}" for w in range(2) for i in range(4)} | {f"cli/{j}" for j in range(3)}
        assert want <= ids and len(ids) == 6 + len(want)
        with Client(server.url) as client:
            assert {c["id"] for c in client.all_cases()} == ids       # reads see the CLI's cases
            assert client.health()["cases"] == len(ids)
            assert client.case("cli/1")["label"] == "via-cli"
            top = client.retrieve(*demos[2], k=20)
            assert {"cli/2"} <= {c["id"] for c in top["candidates"]}
            # a CLI removal is seen too
            assert _cli("remove", str(lib), "cli/0", "--config", config).returncode == 0
            assert "cli/0" not in {c["id"] for c in client.all_cases()}
            assert client.info()["refreshes"] >= 1                   # a read re-read the manifest


def test_missing_extra_is_one_line_exit_2(toy_library):
    code = ("import sys; sys.modules['fastapi'] = None\n"
            "from cbr.cli import main\n"
            f"sys.exit(main(['serve', {str(toy_library)!r}]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO,
                         env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"})
    assert out.returncode == 2
    assert out.stderr.strip() == "vcbr serve needs the serve extra: pip install 'visual-cbr[serve]'"


def test_binds_loopback_unless_told():
    from cbr.cli import build_parser
    from cbr.service.server import is_loopback

    args = build_parser().parse_args(["serve", "lib"])
    assert args.host == "127.0.0.1" and is_loopback(args.host) and args.token is None
    assert is_loopback("::1") and is_loopback("localhost") and not is_loopback("0.0.0.0")


def test_rw_lock_lets_reads_overlap_and_writes_exclude():
    from cbr.service.state import RWLock

    lock, inside, peak, log = RWLock(), [0], [0], []
    gate = threading.Barrier(3)

    def reader() -> None:
        with lock.read():
            inside[0] += 1
            peak[0] = max(peak[0], inside[0])
            gate.wait(timeout=5)                    # three readers inside at once
            inside[0] -= 1

    def writer() -> None:
        with lock.write():
            log.append(inside[0])

    threads = [threading.Thread(target=reader) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=10)
    w = [threading.Thread(target=writer) for _ in range(3)]
    for t in w:
        t.start()
    for t in w:
        t.join(timeout=10)
    assert peak[0] == 3 and log == [0, 0, 0]


def test_config_abstain_section_is_validated(tmp_path):
    from cbr import Config
    from cbr.errors import ConfigError

    ok = Config.from_dict({"strategies": {"sift-matching": {}}, "abstain": {"alpha": 0.05,
                           "min_similarity": {"sift-matching": 0.02}}})
    assert ok.abstain.alpha == 0.05 and ok.abstain.min_similarity == {"sift-matching": 0.02}
    assert Config.from_dict({"strategies": {"sift-matching": {}}}).abstain is None
    for bad, words in (({"alpha": 1.5}, "between 0 and 1"), ({"alpha": "x"}, "between 0 and 1"),
                       ({"strategies": ["fractal"]}, "not configured"), ({"bogus": 1}, "unknown key"),
                       ({"min_similarity": {"sift-matching": "high"}}, "must be a number")):
        with pytest.raises(ConfigError, match=words):
            Config.from_dict({"strategies": {"sift-matching": {}}, "abstain": bad})
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({"strategies": {"sift-matching": {}}, "abstain": {"alpha": 0.2}}))
    assert Config.load(path).abstain.alpha == 0.2


def test_load_run_loses_nothing_and_every_answer_is_well_formed(serve_template):
    from cbr.service.bench import run_load

    lib = serve_template.copy()
    demos = [serve_template.target(s, k) for s in ("pouring", "box-closing") for k in ("a", "b", "novel")]
    cases = [(si, sf, "pouring" if "pouring" in str(si) else "box-closing") for si, sf in demos]
    with Server(lib, "--config", str(serve_template.config)) as server:
        result = run_load(server.url, demos, cases, clients=4, retrieves=50, writers=2, retains=20)
        assert result.errors == []
        assert len(result.latencies["retrieve"]) == 200 and len(result.latencies["retain"]) == 40
        want = {f"load/{w}/{i}" for w in range(2) for i in range(20)}
        assert set(result.retained) == want
        with Client(server.url) as client:
            listed = {c["id"] for c in client.all_cases()}
            assert want <= listed and len(listed) == 46 == client.health()["cases"]
            info = client.info()["strategies"][0]["index"]
            assert info["alive"] == 46                           # the index covers every case
    on_disk = load_library(lib)[1]
    assert {c.id for c in on_disk} == listed
    assert {c.id: c.label for c in on_disk}["load/0/0"] == cases[0][2]


def test_api_and_cli_abstain_on_a_blank_target_and_answer_a_real_one(serve_template, tmp_path):
    from cbr import CaseMemory, Demonstration

    lib = serve_template.copy()
    memory = CaseMemory.open(lib, config=serve_template.config, show_progress=False)
    r = memory.retrieve(Demonstration(blank(), blank()), k=2)
    assert r.abstained and r.label is None and "sift-matching: best score 0" in r.abstain_reason
    assert r.to_dict()["abstained"] is True and r.to_dict()["label"] is None
    real = memory.retrieve(Demonstration.from_paths(*serve_template.target("pouring", "b")))
    assert not real.abstained and real.label == "pouring" and real.abstain_reason == ""
    for name, img in (("si.png", blank()), ("sf.png", blank())):
        cv2.imwrite(str(tmp_path / name), img)
    args = ("retrieve", str(lib), "--initial", str(tmp_path / "si.png"), "--final", str(tmp_path / "sf.png"),
            "--config", str(serve_template.config), "-k", "2")
    table = _cli(*args)
    assert table.returncode == 0 and table.stdout.splitlines()[0].startswith("abstained: too far from every case")
    doc = json.loads(_cli(*args, "--json").stdout)["results"][0]
    assert doc["abstained"] is True and doc["label"] is None and len(doc["candidates"]) == 2
    si, sf = serve_template.target("pouring", "b")
    ok = json.loads(_cli("retrieve", str(lib), "--initial", str(si), "--final", str(sf), "--config",
                         str(serve_template.config), "--json").stdout)["results"][0]
    assert ok["abstained"] is False and ok["label"] == "pouring"


def test_sigterm_stops_the_service_and_takes_its_temporary_folder_with_it(serve_template, tmp_path):
    """uvicorn re-raises SIGTERM after its graceful shutdown; with the default handler the
    process ended there and left its explanation folder (vcbr-explain-*) in the temporary folder
    at every stop of a service manager. It exits 0 through its clean-up now."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    server = Server(serve_template.copy(), "--config", str(serve_template.config), env={"TMPDIR": str(tmp)})
    try:
        assert [p.name[:13] for p in tmp.iterdir()] == ["vcbr-explain-"]
    finally:
        server.proc.terminate()
        assert server.proc.wait(timeout=30) == 0, server.output()
    assert list(tmp.iterdir()) == []
