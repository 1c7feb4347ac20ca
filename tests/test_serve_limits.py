"""`vcbr serve` within its bounds: memory (kept retrievals hold the uploads as sent, under
--keep-mb; large uploads leave no trace; a batch decodes one pair at a time), time (slow and
silent clients closed within the header, body and idle timeouts; connections capped), a full
disk (503 on every write, the library intact, writes again once there is room), a case that
cannot be decoded (set aside and reported, retrievals go on) and a case image swapped under the
server (a symlink out, a FIFO, /dev/zero, a non-image: never served). Loops are bounded in count
and time; servers bind 127.0.0.1."""

from __future__ import annotations

import os
import selectors
import shutil
import socket
import time
from pathlib import Path

import cv2
import httpx
import numpy as np
import pytest
import yaml

from cbr.library import load_library
from cbr.service.client import Client
from tests.serving import Server, big_pair, big_pair_16bit_rgba, fill, rss_mb, small_tmpfs


def _files(a, b) -> dict[str, bytes]:
    return {"initial": a.read_bytes(), "final": b.read_bytes()}


def one_line(response: httpx.Response) -> str:
    doc = response.json()
    assert set(doc) == {"detail"} and "\n" not in doc["detail"] and doc["detail"], doc
    return doc["detail"]


# -- memory ------------------------------------------------------------------------------------
def test_large_uploads_are_kept_as_sent_and_a_batch_decodes_one_pair_at_a_time(serve_template, tmp_path):
    si, sf = big_pair(tmp_path / "big")
    assert si.stat().st_size < 200_000                       # 36 MP in about 125 kB
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server:
        small = serve_template.target("pouring")
        assert httpx.post(f"{server.url}/retrieve", files=_files(*small), timeout=120).status_code == 200
        before = rss_mb(server.proc.pid)
        ids = []
        for _ in range(6):
            response = httpx.post(f"{server.url}/retrieve", files=_files(si, sf), timeout=300)
            assert response.status_code == 200, response.text
            ids.append(response.json()["retrieval_id"])
        grown = rss_mb(server.proc.pid) - before
        assert grown < 150, f"six 36-megapixel retrievals grew the server by {grown:.0f} MB"
        peak = rss_mb(server.proc.pid, "VmHWM")
        pairs = [("initial", si.read_bytes()), ("final", sf.read_bytes())] * 4
        batch = httpx.post(f"{server.url}/retrieve/batch", files=pairs, timeout=600)
        assert batch.status_code == 200 and len(batch.json()["results"]) == 4
        batch_peak = rss_mb(server.proc.pid, "VmHWM") - peak
        print(f"six retrievals grew the server by {grown:.1f} MB (peak {peak - before:.0f} MB over the start); "
              f"a batch of 4 raised the peak by {batch_peak:.1f} MB", flush=True)
        assert batch_peak < 150, f"a batch of 4 raised the peak by {batch_peak:.0f} MB: more than one decoded pair"
        kept = httpx.get(f"{server.url}/info").json()["kept"]
        assert kept["count"] == 11 and kept["bytes"] < 11 * 2 * si.stat().st_size + 11 * 10_000
        assert kept["max_bytes"] == 256 * 1024 * 1024 and kept["evicted"] == 0
        # the pixels come back when a step needs them: reuse and explain of a big retrieval
        with Client(server.url) as client:
            plan = client.reuse(ids[0])
            assert np.array(plan["transform"]).shape == (2, 3)
            assert client.explain(ids[0])["figures"]
        after = rss_mb(server.proc.pid) - before
        print(f"after reuse and explain of a big retrieval: grown {after:.1f} MB", flush=True)
        assert after < 200, f"after reuse and explain of a big retrieval the server had grown {after:.0f} MB"


def test_16_bit_rgba_uploads_count_8_bytes_a_pixel_in_the_work_budget(serve_template, tmp_path):
    from concurrent.futures import ThreadPoolExecutor

    si, sf = big_pair_16bit_rgba(tmp_path / "big16")
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server:
        small = serve_template.target("pouring")
        assert httpx.post(f"{server.url}/retrieve", files=_files(*small), timeout=120).status_code == 200
        work = httpx.get(f"{server.url}/info").json()["limits"]["work_bytes"] / 2 ** 20
        before = rss_mb(server.proc.pid, "VmHWM")

        def one(_):
            return httpx.post(f"{server.url}/retrieve", files=_files(si, sf), timeout=600).status_code

        with ThreadPoolExecutor(3) as pool:                 # three at once
            assert list(pool.map(one, range(3))) == [200] * 3
        peak = rss_mb(server.proc.pid, "VmHWM") - before
        print(f"three concurrent retrievals of 16-bit RGBA 6300 x 6300 pairs raised the peak by {peak:.0f} MB "
              f"(work budget {work:.0f} MB)", flush=True)
        assert peak < work, f"the decoded images in flight took {peak:.0f} MB, past the {work:.0f} MB budget"


def test_kept_retrievals_stay_within_keep_mb_oldest_forgotten_first(serve_template, tmp_path):
    lib = serve_template.copy()
    si, sf = serve_template.target("pouring")
    size = si.stat().st_size + sf.stat().st_size
    keep_mb = 0.1                     # about 6 retrievals of these 7 kB JPEG pairs
    with Server(lib, "--config", str(serve_template.config), "--max-upload-mb", "0.1",
                "--keep-mb", str(keep_mb)) as server, Client(server.url) as client:
        ids = [client.retrieve(si, sf)["retrieval_id"] for _ in range(12)]
        kept = client.info()["kept"]
        assert kept["bytes"] <= keep_mb * 1024 * 1024 and kept["max_bytes"] == int(keep_mb * 1024 * 1024)
        assert kept["count"] < 12 and kept["evicted"] == 12 - kept["count"]
        assert kept["count"] >= int(keep_mb * 1024 * 1024 // (size + 20_000))
        for gone in ids[:12 - kept["count"]]:
            response = httpx.get(f"{server.url}/retrievals/{gone}")
            assert response.status_code == 404 and "forgotten" in one_line(response)
        assert client.retrieval(ids[-1])["retrieval_id"] == ids[-1]


def test_reuse_explain_revise_of_a_kept_retrieval_are_those_of_the_decoded_images(serve_template):
    """The kept target is the uploaded bytes, decoded again when needed: reuse gives exactly
    what the library gives for the images themselves, explain draws them, revise retains them."""
    from cbr import CaseMemory, Demonstration

    lib = serve_template.copy()
    si, sf = serve_template.target("pouring", "b")
    png_i = cv2.imencode(".png", cv2.imread(str(si)))[1].tobytes()      # a PNG: lossless when retained
    png_f = cv2.imencode(".png", cv2.imread(str(sf)))[1].tobytes()
    with Server(lib, "--config", str(serve_template.config)) as server, Client(server.url) as client:
        r = client.retrieve(png_i, png_f, k=3)
        for _ in range(3):                                                # released and decoded again
            plans = [client.reuse(r["retrieval_id"], rank=rank) for rank in (1, 2)]
        memory = CaseMemory.open(lib, config=serve_template.config, show_progress=False)
        target = Demonstration.from_paths(si, sf)
        local = memory.retrieve(target, k=3)
        for rank, plan in zip((1, 2), plans):
            want = memory.reuse(local, target, rank=rank)
            assert plan["case_id"] == want.case_id and plan["inliers"] == want.inliers
            np.testing.assert_allclose(plan["trajectory"], want.trajectory, rtol=1e-9)
            np.testing.assert_allclose(plan["transform"], want.transform, rtol=1e-9)
        assert {f["name"] for f in client.explain(r["retrieval_id"])["figures"]} >= {"sift-matching-initial.png"}
        out = client.revise(r["retrieval_id"], label="pouring", retain_as="kept/1")
        assert out["retained"]["id"] == "kept/1"
        stored = {c.id: c for c in load_library(lib)[1]}["kept/1"]
        assert np.array_equal(stored.initial.image, cv2.imdecode(np.frombuffer(png_i, np.uint8), cv2.IMREAD_COLOR))


# -- time: slow, silent and idle clients ---------------------------------------------------------
def _hold(sockets: dict[int, socket.socket], trickle: set[int], seconds: float,
          every: float = 0.25) -> dict[int, tuple[float, bytes]]:
    """Keep the sockets open (those in ``trickle`` sending one more byte every ``every`` s)
    for at most ``seconds``; when each was closed by the server, and all it sent."""
    start = time.monotonic()
    got = {i: b"" for i in sockets}
    closed: dict[int, tuple[float, bytes]] = {}
    next_byte = start
    while len(closed) < len(sockets) and time.monotonic() - start < seconds:
        send = time.monotonic() >= next_byte
        if send:
            next_byte += every
        open_ = {sock: i for i, sock in sockets.items() if i not in closed}
        with selectors.DefaultSelector() as sel:       # epoll: no FD_SETSIZE limit
            for sock in open_:
                sel.register(sock, selectors.EVENT_READ)
            ready = [key.fileobj for key, _ in sel.select(0.02)]
        for sock in ready:
            i = open_[sock]
            try:
                chunk = sock.recv(65536)
            except OSError:
                chunk = b""
            if chunk:
                got[i] += chunk
            else:
                closed[i] = (time.monotonic() - start, got[i])
        if send:
            for sock, i in open_.items():
                if i in trickle and i not in closed:
                    try:
                        sock.send(b"a")
                    except OSError:
                        closed[i] = (time.monotonic() - start, got[i])
    return closed


def test_300_silent_and_slow_header_sockets_are_closed_within_the_header_timeout(serve_template):
    lib = serve_template.copy()
    timeout = 2.0
    with Server(lib, "--config", str(serve_template.config), "--header-timeout", str(timeout),
                "--max-connections", "256") as server:
        sockets: dict[int, socket.socket] = {}
        try:
            for i in range(300):
                sock = socket.create_connection(("127.0.0.1", server.port), timeout=5)
                if i % 2:
                    sock.sendall(b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
                sockets[i] = sock
            opened = time.monotonic()
            closed = _hold(sockets, {i for i in sockets if i % 2}, timeout + 6)
            held = time.monotonic() - opened
            assert len(closed) == 300, f"{300 - len(closed)} sockets still open after {held:.1f} s"
            late = max(t for t, _ in closed.values())
            print(f"300 sockets: the last closed after {late:.2f} s", flush=True)
            assert late < timeout + 3, f"the last socket was closed after {late:.1f} s"
            refused = [got for got in (g for _, g in closed.values()) if b" 503 " in got[:20]]
            timed_out = [got for got in (g for _, g in closed.values()) if b" 408 " in got[:20]]
            print(f"{len(refused)} refused at once (503), {len(timed_out)} timed out (408)", flush=True)
            assert len(refused) >= 300 - 256 - 5 and all(b"connections" in g for g in refused)
            assert timed_out and all(g.endswith(b'"}') for g in timed_out)
        finally:
            for sock in sockets.values():
                sock.close()
        assert httpx.get(f"{server.url}/health", timeout=10).status_code == 200


def test_260_bodies_a_byte_every_2_5_s_are_cut_by_the_minimum_body_rate(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), "--max-connections", "256") as server:
        sockets: dict[int, socket.socket] = {}
        try:
            for i in range(260):
                sock = socket.create_connection(("127.0.0.1", server.port), timeout=5)
                sock.sendall(b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                             b"Content-Length: 100000\r\n\r\n{")
                sockets[i] = sock
            opened = time.monotonic()
            closed = _hold(sockets, set(sockets), 20, every=2.5)
            held = time.monotonic() - opened
            assert len(closed) == 260, f"{260 - len(closed)} slow bodies still open after {held:.1f} s"
            late = max(t for t, _ in closed.values())
            cut = [g for _, g in closed.values() if b" 408 " in g[:20]]
            refused = [g for _, g in closed.values() if b" 503 " in g[:20]]
            print(f"260 slow bodies: the last closed after {late:.2f} s; {len(cut)} answered 408, "
                  f"{len(refused)} 503", flush=True)
            assert late < 10, f"the last slow body was cut after {late:.1f} s (--body-timeout is 120 s)"
            assert len(cut) >= 256 - 5 and all(b"min-body-rate" in g for g in cut), cut[:1]
            health = httpx.get(f"{server.url}/health", timeout=10)   # the others are served again
            assert health.status_code == 200, health.text
        finally:
            for sock in sockets.values():
                sock.close()


def test_a_body_at_the_minimum_rate_is_not_cut_and_one_paused_by_the_server_is_not_either(serve_template):
    lib = serve_template.copy()
    body = b'{"retrieval_id": "' + b"r" * 7950 + b'"}'          # 8 kB at 1.6 kB/s: 5 s
    with Server(lib, "--config", str(serve_template.config), "--min-body-rate", "1024") as server:
        sock = socket.create_connection(("127.0.0.1", server.port), timeout=15)
        try:
            sock.sendall(b"POST /reuse HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                         b"Content-Length: %d\r\n\r\n" % len(body))
            start = time.monotonic()
            for i in range(0, len(body), 400):
                sock.sendall(body[i:i + 400])
                time.sleep(0.25)
            got = b""
            while b"\r\n\r\n" not in got or not got.endswith(b"}"):
                chunk = sock.recv(65536)
                if not chunk:
                    break
                got += chunk
        finally:
            sock.close()
        assert time.monotonic() - start > 5          # past the grace: the rate was checked
        assert got.startswith(b"HTTP/1.1 4") and b" 408 " not in got[:20], got[:200]   # the app answered


def test_a_slow_body_and_an_idle_connection_are_closed(serve_template):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config), "--body-timeout", "2",
                "--idle-timeout", "1") as server:
        slow_body = socket.create_connection(("127.0.0.1", server.port), timeout=5)
        slow_body.sendall(b"POST /revise HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                          b"Content-Length: 1000\r\n\r\n{\"retr")
        idle = socket.create_connection(("127.0.0.1", server.port), timeout=5)
        idle.sendall(b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        closed = _hold({0: slow_body, 1: idle}, {0}, 8)
        slow_body.close()
        idle.close()
        assert 0 in closed and 1.5 < closed[0][0] < 5, closed
        assert 1 in closed and closed[1][0] < 4 and b" 200 " in closed[1][1][:20], closed
        assert httpx.get(f"{server.url}/health", timeout=10).status_code == 200


# -- a full disk -------------------------------------------------------------------------------
def test_a_full_disk_is_503_on_every_write_and_the_library_stays_whole(serve_template, tmp_path):
    with small_tmpfs(tmp_path / "tmpfs", 20) as disk:
        if disk is None:
            pytest.skip("no tmpfs: mounting one needs root and mount(8)")
        lib = shutil.copytree(serve_template.lib, disk / "lib")
        si, sf = serve_template.target("pouring")
        with Server(lib, "--config", str(serve_template.config)) as server:
            url = server.url
            rid = httpx.post(f"{url}/retrieve", files=_files(si, sf), timeout=120).json()["retrieval_id"]
            before = (lib / "cases.yaml").read_bytes()
            filler = fill(disk)
            writes = {
                "POST /cases": lambda: httpx.post(f"{url}/cases", files=_files(si, sf), data={"label": "x", "id": "full/1"}),
                "PATCH /cases/{id}": lambda: httpx.patch(f"{url}/cases/pouring%2Fp1%2Fa-1", json={"label": "x"}),
                "DELETE /cases/{id}": lambda: httpx.delete(f"{url}/cases/pouring%2Fp1%2Fa-1"),
                "POST /revise": lambda: httpx.post(f"{url}/revise", json={"retrieval_id": rid, "label": "pouring"}),
                "POST /revise retain_as": lambda: httpx.post(f"{url}/revise", json={"retrieval_id": rid, "label": "pouring",
                                                                                    "retain_as": "full/2"}),
            }
            for name, call in writes.items():
                response = call()
                assert response.status_code == 503, (name, response.status_code, response.text)
                if name != "POST /cases":   # cv2.imwrite says False, not why (cbr/retained.py)
                    assert "out of disk space" in one_line(response), (name, response.text)
            assert (lib / "cases.yaml").read_bytes() == before
            assert httpx.get(f"{url}/health").status_code == 200
            reads = httpx.get(f"{url}/cases").json()["total"]
            assert reads == 6
            filler.unlink()
            assert httpx.patch(f"{url}/cases/pouring%2Fp1%2Fa-1", json={"label": "relabelled"}).status_code == 200
            assert httpx.post(f"{url}/cases", files=_files(si, sf), data={"label": "x", "id": "room/1"}).status_code == 201
        ids = {c.id: c.label for c in load_library(lib)[1]}
        assert ids["pouring/p1/a-1"] == "relabelled" and "room/1" in ids and not any(i.startswith("full/") for i in ids)


# -- a case that cannot be decoded -------------------------------------------------------------
def test_a_case_that_cannot_be_decoded_is_set_aside_and_reported(serve_template):
    from cbr import CaseMemory

    if not hasattr(CaseMemory, "skipped"):
        pytest.skip("CaseMemory.skipped (setting aside a case that cannot be encoded) is not in this checkout")
    lib = serve_template.copy()
    si, sf = serve_template.target("pouring")
    with Server(lib, "--config", str(serve_template.config)) as server:
        assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6, "skipped": 0}
        (lib / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 200)
        doc = yaml.safe_load((lib / "cases.yaml").read_text())
        entry = dict(doc["cases"][0], id="broken/1", initial="broken.png")
        entry.pop("trajectory", None)
        doc["cases"].append(entry)
        (lib / "cases.yaml.tmp").write_text(yaml.safe_dump(doc, sort_keys=False))
        (lib / "cases.yaml.tmp").replace(lib / "cases.yaml")
        for _ in range(3):
            response = httpx.post(f"{server.url}/retrieve", files=_files(si, sf), timeout=120)
            assert response.status_code == 200, response.text
            assert response.json()["label"] == "pouring"
        health = httpx.get(f"{server.url}/health").json()
        assert health["status"] == "degraded" and health["skipped"] == 1 and health["cases"] == 6
        skipped = httpx.get(f"{server.url}/info").json()["skipped"]
        assert list(skipped) == ["broken/1"] and "\n" not in skipped["broken/1"]
        # set aside, it can still be relabelled and removed by its id, like a refused entry
        patched = httpx.patch(f"{server.url}/cases/broken%2F1", json={"label": "box-closing"})
        assert patched.status_code == 200 and patched.json()["label"] == "box-closing", patched.text
        assert httpx.get(f"{server.url}/health").json()["skipped"] == 1
        gone = httpx.delete(f"{server.url}/cases/broken%2F1")
        assert gone.status_code == 200, gone.text
        assert gone.json()["removed"]["id"] == "broken/1" and gone.json()["cases"] == 6
        assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6, "skipped": 0}
        assert "broken/1" not in {e["id"] for e in yaml.safe_load((lib / "cases.yaml").read_text())["cases"]}
        # set aside again, then taken out of the manifest by another process: no longer reported
        (lib / "cases.yaml.tmp").write_text(yaml.safe_dump(doc, sort_keys=False))
        (lib / "cases.yaml.tmp").replace(lib / "cases.yaml")
        assert httpx.post(f"{server.url}/retrieve", files=_files(si, sf), timeout=120).status_code == 200
        assert httpx.get(f"{server.url}/health").json()["skipped"] == 1
        doc["cases"].pop()
        (lib / "cases.yaml.tmp").write_text(yaml.safe_dump(doc, sort_keys=False))
        (lib / "cases.yaml.tmp").replace(lib / "cases.yaml")
        assert httpx.get(f"{server.url}/health").json() == {"status": "ok", "cases": 6, "skipped": 0}
        assert httpx.get(f"{server.url}/info").json()["skipped"] == {}


def test_a_manifest_entry_that_does_not_load_is_reported_removable_and_not_a_wedge(serve_template):
    lib = serve_template.copy()
    si, sf = serve_template.target("pouring")
    with Server(lib, "--config", str(serve_template.config)) as server:
        (lib / "leak.png").symlink_to("/etc/passwd")
        doc = yaml.safe_load((lib / "cases.yaml").read_text())
        first = {k: v for k, v in doc["cases"][0].items() if k != "trajectory"}
        doc["cases"] += [dict(first, id="leak/1", initial="leak.png"),
                         dict(first, id="ansi/1", label="a\x1b[2Jb")]
        (lib / "cases.yaml.tmp").write_text(yaml.safe_dump(doc, sort_keys=False))
        (lib / "cases.yaml.tmp").replace(lib / "cases.yaml")
        response = httpx.post(f"{server.url}/retrieve", files=_files(si, sf), timeout=120)
        assert response.status_code == 200 and response.json()["label"] == "pouring", response.text
        assert httpx.get(f"{server.url}/health").json() == {"status": "degraded", "cases": 6, "skipped": 2}
        skipped = httpx.get(f"{server.url}/info").json()["skipped"]
        assert sorted(skipped) == ["ansi/1", "leak/1"] and "symlink" in skipped["leak/1"]
        assert httpx.get(f"{server.url}/cases/leak%2F1/images/initial").status_code == 404
        gone = httpx.delete(f"{server.url}/cases/leak%2F1")
        assert gone.status_code == 200 and gone.json() == {"id": "leak/1", "removed": None, "cases": 6}
        added = httpx.post(f"{server.url}/cases", files=_files(si, sf), data={"label": "pouring", "id": "new/1"})
        assert added.status_code == 201, added.text
        assert httpx.get(f"{server.url}/health").json() == {"status": "degraded", "cases": 7, "skipped": 1}
    assert Path("/etc/passwd").exists()
    ids = [e["id"] for e in yaml.safe_load((lib / "cases.yaml").read_text())["cases"]]
    assert "leak/1" not in ids and "ansi/1" in ids and "new/1" in ids


# -- a case's image file swapped under a running server ----------------------------------------
SWAPS = {
    "a symlink to a secret outside the library": "pouring/p1/a-1-initial.jpg",
    "a text file (not an image) inside the library": "pouring/p1/b-1-initial.jpg",
    "a FIFO (nothing ever written to it)": "box-closing/p1/a-1-initial.jpg",
    "a symlink to /dev/zero": "box-closing/p1/b-1-initial.jpg",
    "deleted": "pouring/p1/novel-1-initial.jpg",
}


@pytest.fixture(scope="module")
def swapped(serve_template, tmp_path_factory):
    lib = serve_template.copy()
    with Server(lib, "--config", str(serve_template.config)) as server:
        yield server, lib, tmp_path_factory.mktemp("outside")


@pytest.mark.parametrize("kind", list(SWAPS))
def test_a_case_image_swapped_under_the_server_is_never_served_as_it_is_now(swapped, kind):
    server, lib, outside = swapped
    name = SWAPS[kind]
    case_id = name.rsplit("-", 1)[0]
    secret = outside / "secret.txt"
    secret.write_text("SECRET-CONTENT-4711")
    path = lib / name
    assert httpx.get(f"{server.url}/cases/{case_id.replace('/', '%2F')}/images/initial").status_code == 200
    path.unlink()
    if "outside" in kind:
        path.symlink_to(secret)
    elif "text file" in kind:
        path.write_text("SECRET-CONTENT-4711")
    elif "FIFO" in kind:
        os.mkfifo(path)
    elif "dev/zero" in kind:
        path.symlink_to("/dev/zero")
    t = time.monotonic()
    response = httpx.get(f"{server.url}/cases/{case_id.replace('/', '%2F')}/images/initial", timeout=30)
    assert time.monotonic() - t < 10, "the read waited"
    assert response.status_code == 404 and b"SECRET" not in response.content, (kind, response.text[:200])
    one_line(response)
    assert httpx.get(f"{server.url}/health").status_code == 200


def test_the_service_runs_opencv_and_blas_on_one_thread_each():
    import subprocess
    import sys

    code = ("from cbr.service.server import one_library_thread; one_library_thread(); "
            "import cv2, threadpoolctl; print(cv2.getNumThreads(), "
            "sorted({i['num_threads'] for i in threadpoolctl.threadpool_info()}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "OMP_NUM_THREADS": "2", "OPENBLAS_NUM_THREADS": "2"})
    assert out.returncode == 0, out.stderr
    assert out.stdout.split(None, 1) == ["1", "[1]\n"]
