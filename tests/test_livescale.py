"""A memory that takes writes at scale and is served as a robot uses it: a retain into a sampled
fractal memory adds a segment scored with the first segment's feature classes, the fractal
build streams its postings through files, SIFT matching's query cap, GET /metrics of a real
``vcbr serve``, and retrieval sharded on a LocalCluster of two workers ranking as one process
(in this process and through ``vcbr serve --scheduler``)."""

from __future__ import annotations

import httpx
import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case
from cbr.segments import StrategyIndex
from cbr.strategies.fractal import FractalStrategy, build_index, intersections
from cbr.strategies.fractal.index import Classes, build_from
from cbr.strategies.fractal.postings import Postings
from cbr.strategies.sift_matching import SiftMatchingStrategy, distinctive
from tests.serving import FAST, Server, write_config

SHARDED = {**FAST, "strategies": {"sift-matching": {}, "fractal": {"levels": 4, "working_size": [150, 90]},
                                   "change-flow": {}}}


def _reps(rng, n, levels=3):
    common = rng.integers(-2**62, 2**62, 300)
    out = []
    for _ in range(n):
        r = {}
        for lv in range(levels):
            h = np.unique(np.concatenate([rng.integers(-2**62, 2**62, 200), rng.choice(common, 120)]))
            r[f"L{lv}/hash"], r[f"L{lv}/count"] = h, rng.integers(1, 5, len(h)).astype(np.int32)
        out.append(r)
    return out


def _tversky(classes, t, y):
    """The ratio model summed over levels, both sides' features kept by ``classes``."""
    total = 0.0
    for lv, cl in enumerate(classes):
        (ht, ct), (hy, cy) = [(r[f"L{lv}/hash"][cl.kept(r[f"L{lv}/hash"])],
                               r[f"L{lv}/count"][cl.kept(r[f"L{lv}/hash"])]) for r in (t, y)]
        _, a, b = np.intersect1d(ht, hy, return_indices=True)
        inter = np.minimum(ct[a], cy[b]).sum()
        total += inter / (ct.sum() + cy.sum() - inter)
    return total


def test_retains_into_a_sampled_memory_add_segments_scored_with_the_first_ones_classes():
    reps = _reps(np.random.default_rng(0), 60)
    st = FractalStrategy(block_sizes=[96, 48, 24], sample_min_cases=20, shortlist=0, sample=0.25,
                         dense_sample=0.5)
    digests = [f"d{i}" for i in range(60)]
    index = StrategyIndex(st)
    index.update(digests[:40], lambda rows: [reps[i] for i in rows])
    base = index.segments[0]
    prepared = []
    original = st.prepare_like
    st.prepare_like = lambda r, b: prepared.append(len(r)) or original(r, b)   # type: ignore[method-assign]
    for k in range(41, 61):                    # twenty retains, one at a time
        index.update(digests[:k], lambda rows: [reps[i] for i in rows])
    assert index.segments[0] is base and max(prepared) <= index.merge_inline
    assert [s.rows for s in index.segments] == [40, 8, 8, 4]
    classes = [Classes.of(level) for level in base.prepared]
    for target in (reps[3], reps[45], _reps(np.random.default_rng(9), 1)[0]):
        got = index.scores(target, digests, lambda rows: [reps[i] for i in rows])
        np.testing.assert_allclose(got, [_tversky(classes, target, y) for y in reps], rtol=1e-12)
    # the merge a write leaves is compact's, and changes no score; a removal is a tombstone
    before = index.scores(reps[7], digests, lambda rows: [reps[i] for i in rows])
    assert index.compact(digests, lambda rows: [reps[i] for i in rows])
    assert [s.rows for s in index.segments] == [40, 16, 4]
    np.testing.assert_allclose(index.scores(reps[7], digests, lambda rows: [reps[i] for i in rows]), before)
    kept = [i for i in range(60) if i != 50]
    after = index.scores(reps[7], [digests[i] for i in kept], lambda rows: [reps[kept[i]] for i in rows])
    np.testing.assert_allclose(after, before[kept])
    assert index.segments[0] is base


def test_a_build_spilled_to_files_equals_one_in_memory(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    reps = _reps(np.random.default_rng(1), 50, levels=1)
    hashes, counts = [r["L0/hash"] for r in reps], [r["L0/count"] for r in reps]
    postings = Postings(bits=3, budget=4096)          # spills every few cases
    for h, c in zip(hashes, counts):
        postings.add(h, c)
    assert list(tmp_path.glob("vcbr-postings-*/*.bin"))
    spilled = build_from(postings, 0.1, "count", 0.5, 0.5)
    assert not list(tmp_path.glob("vcbr-postings-*"))          # deleted once read
    whole = build_index(hashes, counts, 0.1, "count", 0.5, 0.5)
    for t in range(5):
        a, fa = intersections(spilled, hashes[t], counts[t])
        b, fb = intersections(whole, hashes[t], counts[t])
        np.testing.assert_array_equal(a, b)
        assert fa == fb


def test_the_query_cap_matches_the_most_distinctive_descriptors_only():
    rng = np.random.default_rng(2)
    d = rng.integers(0, 256, (300, 128)).astype(np.uint8)
    d[1] = d[0]                                        # a duplicate: the least distinctive pair
    keep = distinctive(d, 100)
    assert len(keep) == 100 and 0 not in keep and 1 not in keep and list(keep) == sorted(keep)
    cases = [{f"{st}/{k}": v for st in ("initial", "final") for k, v in
              (("descriptors", rng.integers(0, 256, (300, 128)).astype(np.uint8)),
               ("points", rng.random((300, 2)).astype(np.float32)))} for _ in range(6)]
    target = {"initial/descriptors": d, "initial/points": rng.random((300, 2)).astype(np.float32),
              "final/descriptors": d[:50], "final/points": rng.random((50, 2)).astype(np.float32)}
    capped, full = SiftMatchingStrategy(query_cap=100), SiftMatchingStrategy(query_cap=0)
    small = capped.capped(target)
    assert len(small["initial/descriptors"]) == 100 and len(small["final/descriptors"]) == 50
    np.testing.assert_array_equal(small["initial/descriptors"], d[keep])
    assert capped.capped(small) is small                             # under the cap: as it is
    # a memory scanned exactly matches every feature; with the shortlist the cap holds
    exact = capped.prepare(cases)
    np.testing.assert_array_equal(capped.similarity(target, exact), full.similarity(target, exact))
    pytest.importorskip("faiss")
    short = SiftMatchingStrategy(query_cap=100, shortlist=4, ann_min_cases=0)
    ann = short.prepare(cases)
    assert ann["initial"].ann is not None
    np.testing.assert_array_equal(short.similarity(target, ann),
                                  SiftMatchingStrategy(query_cap=0, shortlist=4, ann_min_cases=0)
                                  .similarity(small, ann))


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as c, \
            distributed.Client(c) as client:
        yield c, client


def _ranking(memory, target):
    r = memory.retrieve(target, k=len(memory))
    return [(c.case.id, round(c.score, 12)) for c in r.candidates], r.best.case.label


def test_sharded_retrieval_ranks_as_one_process_through_retains_and_removals(serve_template, cluster):
    from cbr.shards import ShardedIndex, shard

    _, client = cluster
    lib = serve_template.copy()
    config = Config.from_dict(SHARDED)
    one = CaseMemory.open(lib, config=config, show_progress=False)
    many = CaseMemory.open(lib, config=config, show_progress=False)
    assert len(shard(many, client)) == 2
    index = many.retriever.indexes["fractal"]
    assert isinstance(index, ShardedIndex) and len(index.segments) == 2
    assert {next(iter(w)) for w in client.who_has([s.prepared for s in index.segments]).values()} \
        == set(client.scheduler_info()["workers"])               # one shard on each worker
    targets = [Demonstration.from_paths(*serve_template.target(s, k)) for s in ("pouring", "box-closing")
               for k in ("a", "b")]
    for t in targets:
        assert _ranking(many, t) == _ranking(one, t)
    si, sf = serve_template.target("box-closing", "novel")
    many.retain(Case.from_paths(si, sf, id="shard/1", label="box-closing"))
    # a byte-identical twin: its chunk of the same content must not share the first's Dask key,
    # and the two tie to the last bit as in one process
    many.retain(Case.from_paths(si, sf, id="shard/2", label="box-closing"))
    many.remove(many.cases[0].id)
    one.refresh()
    assert len(one) == len(many) == 7          # the index holds the twins' one content once
    assert sum(s.n_alive for s in index.segments) == len({c.digest() for c in many.cases}) == 6
    for t in targets:
        assert _ranking(many, t) == _ranking(one, t)


def _until(check, seconds=60.0):
    import time

    end = time.monotonic() + seconds
    while not check():
        assert time.monotonic() < end, "the cluster did not change in time"
        time.sleep(0.2)


def test_a_worker_that_dies_has_its_shards_prepared_again_on_the_workers_left(serve_template):
    """Its own cluster (the module's stays whole): a worker killed, the next retrieval ranks as one
    process (its shards prepared again on the workers left); no worker left, one line."""
    import os

    distributed = pytest.importorskip("distributed")
    from cbr.errors import StoreError
    from cbr.shards import shard

    lib = serve_template.copy()
    config = Config.from_dict(SHARDED)
    one = CaseMemory.open(lib, config=config, show_progress=False)
    many = CaseMemory.open(lib, config=config, show_progress=False)
    target = Demonstration.from_paths(*serve_template.target("pouring", "a"))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0", silence_logs=50) as c, \
            distributed.Client(c) as client:
        shard(many, client)
        assert _ranking(many, target) == _ranking(one, target)
        victim = sorted(client.scheduler_info()["workers"])[0]
        try:
            client.run(os._exit, 1, workers=[victim])
        except Exception:      # the worker's connection closes under the call  # noqa: S110
            pass
        _until(lambda: victim not in client.scheduler_info()["workers"])
        assert _ranking(many, target) == _ranking(one, target)
        index = many.retriever.indexes["fractal"]
        assert victim not in {index._worker_of(seg) for seg in index.segments}
        c.scale(0)
        _until(lambda: not client.scheduler_info()["workers"])
        with pytest.raises(StoreError, match="no worker left"):
            many.retrieve(target)


def test_vcbr_serve_scheduler_answers_as_one_process_and_counts_in_metrics(serve_template, cluster,
                                                                          tmp_path):
    c, _ = cluster
    lib = serve_template.copy()
    cfg = write_config(tmp_path, SHARDED)
    si, sf = serve_template.target("pouring", "b")
    local = CaseMemory.open(lib, config=cfg, show_progress=False).retrieve(Demonstration.from_paths(si, sf), k=6)
    files = {"initial": si.read_bytes(), "final": sf.read_bytes()}
    with Server(lib, "--config", str(cfg), "--scheduler", c.scheduler_address, timeout=600) as server:
        r = [httpx.post(f"{server.url}/retrieve", files=files, data={"k": "6"}, timeout=120).json()
             for _ in range(2)]
        assert httpx.post(f"{server.url}/cases", files=files, data={"label": "pouring", "id": "m/1"},
                          timeout=120).status_code == 201
        metrics = httpx.get(f"{server.url}/metrics")
        assert "sharded on 2 workers" in server.output()
    assert r[0]["candidates"] == r[1]["candidates"]
    assert [x["id"] for x in r[0]["candidates"]] == [x.case.id for x in local.candidates]
    np.testing.assert_allclose([x["score"] for x in r[0]["candidates"]], [x.score for x in local.candidates])
    # GET /metrics: the Prometheus text format, per route template, the memory's figures
    assert metrics.status_code == 200 and metrics.headers["content-type"].startswith("text/plain")
    lines = dict(line.rsplit(" ", 1) for line in metrics.text.splitlines() if line and line[0] != "#")
    assert float(lines['vcbr_requests_total{method="POST",route="/retrieve",status="200"}']) == 2
    assert float(lines['vcbr_requests_total{method="POST",route="/cases",status="201"}']) == 1
    assert float(lines['vcbr_request_seconds_count{method="POST",route="/retrieve"}']) == 2
    assert float(lines['vcbr_request_seconds_bucket{le="+Inf",method="POST",route="/retrieve"}']) == 2
    assert float(lines["vcbr_cases"]) == 7 and float(lines["vcbr_peak_resident_bytes"]) > 0
    assert float(lines['vcbr_index_segments{strategy="fractal"}']) == 3       # 2 shards + the retain


def test_metrics_keep_method_labels_bounded():
    from cbr.service.metrics import METHODS, Metrics

    m = Metrics(state=None)          # the memory collector reads the state only when rendered
    for i in range(50):
        m.observe(f"MX{i}", "unmatched", 405, 0.001)
    m.observe("GET", "/health", 200, 0.001)
    methods = {s.labels["method"] for f in m.requests.collect() for s in f.samples}
    assert methods == {"other", "GET"} and methods - {"other"} <= METHODS


@pytest.mark.parametrize("address", ["garbage", "tcp://host:0", "tcp://host:70000", "tcp://host", "", "http://h:1/x"])
def test_a_scheduler_address_of_the_wrong_form_is_refused_at_once(address):
    from cbr.errors import InputError
    from cbr.shards import check_address

    with pytest.raises(InputError, match="not a scheduler address"):
        check_address(address)
    check_address("tcp://127.0.0.1:8786")


def test_a_scheduler_that_is_gone_is_one_line_not_an_internal_error():
    """The client of a killed scheduler knows no workers (its scheduler_info has none, or raises):
    a query is one StoreError line (503 in the service), not KeyError 'workers' (500)."""
    from cbr.errors import StoreError
    from cbr.shards import ShardedIndex

    class Gone:
        def __init__(self, fail):
            self.fail = fail

        def scheduler_info(self):
            if self.fail:
                raise OSError("Timed out trying to connect")
            return {}

    for fail in (False, True):
        index = ShardedIndex(SiftMatchingStrategy(), Gone(fail), ["tcp://127.0.0.1:1"])
        with pytest.raises(StoreError, match="the Dask scheduler does not answer"):
            index._live()


def test_health_is_503_while_the_cluster_holding_the_shards_is_gone(toy_library):
    """GET /health said ok while every retrieval was a 503 (the scheduler gone): a load balancer
    kept sending robots there. It is 503 "unavailable" with the reason now, and HEAD /metrics
    answers as GET does (a probe that sends HEAD got 405)."""
    pytest.importorskip("fastapi")
    import httpx

    from cbr.memory import CaseMemory
    from cbr.service.app import create_app
    from cbr.service.state import ServiceState
    from cbr.shards import ShardedIndex
    from tests.serving import InProcess

    class Gone:
        def scheduler_info(self):
            raise OSError("Timed out trying to connect")

    memory = CaseMemory.open(toy_library, {"strategies": {"test-histogram": {}}})
    server = InProcess(create_app(ServiceState(memory, token="t")))
    auth = {"Authorization": "Bearer t"}
    try:
        assert httpx.get(f"{server.url}/health", headers=auth).json()["status"] == "ok"
        assert httpx.head(f"{server.url}/metrics", headers=auth).status_code == 200
        memory.retriever.indexes["gone"] = ShardedIndex(SiftMatchingStrategy(), Gone(), ["tcp://127.0.0.1:1"])
        r = httpx.get(f"{server.url}/health", headers=auth)
        assert r.status_code == 503 and r.json()["status"] == "unavailable", r.text
        assert "the Dask scheduler does not answer" in r.json()["reason"]
        anonymous = httpx.get(f"{server.url}/health")
        assert anonymous.status_code == 503 and "reason" not in anonymous.json()
    finally:
        server.stop()
