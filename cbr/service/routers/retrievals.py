"""Retrievals: retrieve one or several targets (two images, or a recording in ``video``), then
reuse, revise or explain a retrieval."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from fastapi import APIRouter, File, Form, Request, UploadFile
from fastapi.responses import FileResponse

from cbr.service.errors import ServiceError
from cbr.service.kept import candidate_images
from cbr.fusion import weights_used
from cbr.memory import Retrieval
from cbr.service.models import (BatchOut, CandidateOut, ExplainOut, FigureOut, ImagesOut, RetrievalOut,
                                ReuseIn, ReuseOut, ReviseIn, ReviseOut, StrategyBestOut, StrategyOut)
from cbr.service.routers.common import (TRAJECTORY_HELP, case_out, case_url, once, pair_or_video, read_upload,
                                        service, target_from, text_field)
from cbr.service.state import Kept, ServiceState

router = APIRouter(tags=["retrievals"])

K_HELP = "How many cases (1..max_k)"
STRATEGY_HELP = "Rank by this configured strategy alone"


def _check_k(state: ServiceState, k: int) -> None:
    if not 1 <= k <= state.limits.max_k:
        raise ServiceError(422, f"field 'k': must be between 1 and {state.limits.max_k}, not {k}")


def _images(url: str) -> ImagesOut:
    return ImagesOut(initial=f"{url}/images/initial", final=f"{url}/images/final")


def per_strategy(memory, retrieval: Retrieval, strategy: str | None) -> list[dict[str, Any]]:
    """Per strategy that took part, in the config's order: its weight in the combination and its
    own top case with its raw score. The score is the candidate's when that case is among the k;
    otherwise it is scored again, against that one case, from the target's representation (run
    under the read lock, before the service drops the representations). A flat combination's
    weights are those fusion used (cbr/fusion.py ``weights_used``: 1 for a strategy the
    config's weights do not name, which ``Retrieval.weights`` leaves out)."""
    ranked = {c.case.id: c for c in retrieval.candidates}
    names = [n for n in memory.strategies if n in retrieval.strategy_best or n in retrieval.weights]
    weights = dict(retrieval.weights)
    if strategy is None and memory.config.pipeline is None and names:
        weights = weights_used(names, memory.config.combine, retrieval.weights or None)
    out = []
    for name in names:
        best_id = retrieval.strategy_best.get(name)
        best = None
        if best_id is not None:
            cand = ranked.get(best_id)
            if cand is not None and name in cand.scores:
                score = float(cand.scores[name])
            else:
                rep = retrieval.target_representations[name]
                score = float(memory.retriever.similarity_at(name, rep, [memory.index_of(best_id)])[0][0])
            case = memory.case(best_id)
            best = {"id": case.id, "label": case.label, "score": score,
                    "rank": cand.rank if cand is not None else None, "url": case_url(case.id)}
        weight = weights.get(name)
        out.append({"name": name, "weight": None if weight is None else float(weight), "best": best})
    return out


def confidence_of(retrieval: Retrieval) -> float | None:
    """The retrieval's confidence in [0, 1], or None.

    ISSUE 27 (confidence): ``Retrieval.confidence`` is being added by another change; until a
    ``Retrieval`` has it this is None, and the answer's ``confidence`` is null."""
    value = getattr(retrieval, "confidence", None)
    return None if value is None else float(value)


def _retrieval_out(rid: str, kept: Kept) -> RetrievalOut:
    r = kept.retrieval
    cands = []
    for c in r.candidates:
        url = case_url(c.case.id)
        cands.append(CandidateOut(rank=c.rank, id=c.case.id, label=c.case.label, score=c.score,
                                  scores=c.scores, url=url, images=_images(url)))
    strategies = [StrategyOut(name=s["name"], weight=s["weight"],
                              best=None if s["best"] is None else
                              StrategyBestOut(**s["best"], images=_images(s["best"]["url"])))
                  for s in kept.strategies]
    return RetrievalOut(retrieval_id=rid, label=r.label, abstained=r.abstained,
                        abstain_reason=r.abstain_reason, novelty=r.novelty, k=kept.k,
                        strategy=kept.strategy, candidates=cands, confidence=confidence_of(r),
                        strategies=strategies, strategy_best=r.strategy_best,
                        weights=r.weights, signals=r.signals, diagnostics=r.diagnostics)


def _retrieve(state: ServiceState, initial: bytes, final: bytes, k: int, strategy: str | None,
              names: tuple[str, str] = ("initial", "final"), trajectory=None) -> RetrievalOut:
    target = target_from(initial, final, state, names, trajectory)
    with state.decoding.use([target.initial, target.final]):
        target.load()                       # a 415 before any lock
        with state.reading() as memory:
            if strategy is not None and strategy not in memory.strategies:
                raise ServiceError(422, f"field 'strategy': {ascii(strategy[:80])} is not configured; configured: "
                                        f"{', '.join(memory.strategies)}")
            retrieval = memory.retrieve(target, k=k, strategy=strategy)
            strategies = per_strategy(memory, retrieval, strategy)
    # kept: the candidates and the uploaded bytes (the pixels were released above); the target's
    # representations (~1 MB each) are in the store if explain needs them
    retrieval.target_representations = {}
    retrieval.target = target
    kept = Kept(target, retrieval, k, strategy, strategies=strategies)
    return _retrieval_out(state.keep_retrieval(kept), kept)


@router.post("/retrieve", response_model=RetrievalOut, summary="The k cases most similar to a demonstration",
             dependencies=[once("initial", "final", "video", "trajectory", "k", "strategy")])
def retrieve(request: Request,
             initial: UploadFile | None = File(None, description="Initial-state image S_i (PNG or JPEG)"),
             final: UploadFile | None = File(None, description="Final-state image S_f (PNG or JPEG)"),
             video: UploadFile | None = File(None, description="Instead of initial and final: a recording "
                                             "(a video file OpenCV reads, within the request's size, 900 "
                                             "frames and 120 s); S_i and S_f are picked from it (docs/video.md)"),
             trajectory: UploadFile | None = File(None, description=TRAJECTORY_HELP),
             k: int = Form(3, description=K_HELP),
             strategy: str | None = Form(None, description=STRATEGY_HELP)) -> RetrievalOut:
    state = service(request)
    _check_k(state, k)
    si, sf, rows, chosen = pair_or_video(state, initial, final, video, trajectory)
    out = _retrieve(state, si, sf, k, strategy or None, trajectory=rows)
    if chosen is not None:
        out.diagnostics = [f"keyframes: {chosen['reason']}", *out.diagnostics]
        out.keyframes = chosen
    return out


@router.post("/retrieve/batch", response_model=BatchOut,
             summary="Several targets: repeat the fields initial and final, paired in order")
def retrieve_batch(request: Request,
                   initial: list[UploadFile] = File(..., description="Initial-state images, one per target"),
                   final: list[UploadFile] = File(..., description="Final-state images, in the same order"),
                   k: int = Form(3, description=K_HELP),
                   strategy: str | None = Form(None, description=STRATEGY_HELP)) -> BatchOut:
    state = service(request)
    _check_k(state, k)
    if len(initial) != len(final):
        raise ServiceError(422, f"field 'final': {len(final)} final images for {len(initial)} initial ones")
    if len(initial) > state.limits.max_batch:
        raise ServiceError(413, f"field 'initial': {len(initial)} targets; at most {state.limits.max_batch} a batch")
    out = []
    for i, (a, b) in enumerate(zip(initial, final)):
        out.append(_retrieve(state, read_upload(a, f"initial[{i}]", state),
                             read_upload(b, f"final[{i}]", state), k, strategy or None,
                             (f"initial[{i}]", f"final[{i}]")))
    return BatchOut(results=out)


def _kept(state: ServiceState, rid: str) -> Kept:
    kept = state.kept(rid)
    if kept is None:
        stats = state.retrievals.stats()
        raise ServiceError(404, f"no retrieval with id {ascii(rid[:80])} (unknown, or forgotten: the service keeps "
                                f"the last {stats['max_count']} within {stats['max_bytes']} bytes, --keep "
                                "and --keep-mb)")
    return kept


@router.get("/retrievals/{retrieval_id}", response_model=RetrievalOut, summary="A kept retrieval")
def get_retrieval(request: Request, retrieval_id: str) -> RetrievalOut:
    return _retrieval_out(retrieval_id, _kept(service(request), retrieval_id))


@router.post("/reuse", response_model=ReuseOut, summary="A retrieved case's action model in the target's frame")
def reuse(request: Request, body: ReuseIn) -> ReuseOut:
    state = service(request)
    kept = _kept(state, body.retrieval_id)
    if body.rank > len(kept.retrieval.candidates):
        raise ServiceError(422, f"field 'rank': the retrieval has {len(kept.retrieval.candidates)} candidates")
    with state.decoding.use([kept.target.initial], also=candidate_images(kept.retrieval)):
        with state.reading() as memory:
            plan = memory.reuse(kept.retrieval, kept.target, rank=body.rank)
    return ReuseOut(retrieval_id=body.retrieval_id, rank=body.rank,
                    case_id=kept.retrieval.candidates[body.rank - 1].case.id,
                    trajectory=plan.trajectory.tolist(), transform=plan.transform.tolist(),
                    inliers=int(plan.inliers), estimated=bool(plan.estimated), reason=plan.reason)


@router.post("/revise", response_model=ReviseOut, summary="Say whether a retrieval was right; retain the target")
def revise(request: Request, body: ReviseIn) -> ReviseOut:
    state = service(request)
    kept = _kept(state, body.retrieval_id)
    if body.label is None and body.correct is None:
        raise ServiceError(422, "field 'label': give the true label or correct")
    text_field(body.label, "label")
    text_field(body.retain_as, "retain_as", "id")
    with state.decoding.use([kept.target.initial, kept.target.final]):
        if body.retain_as is not None:
            with state.reading() as memory:
                memory.prepare_case(kept.target)
        with state.writing() as memory:
            correct = memory.revise(kept.target, kept.retrieval, label=body.label, correct=body.correct,
                                    retain_as=body.retain_as)
            retained = case_out(memory.case(body.retain_as)) if body.retain_as is not None else None
            records = len(memory.feedback())
    return ReviseOut(retrieval_id=body.retrieval_id, correct=correct, feedback_records=records,
                     retained=retained)


@router.get("/retrievals/{retrieval_id}/explain", response_model=ExplainOut,
            summary="Why the best case was retrieved: each strategy's figures and a page")
def explain(request: Request, retrieval_id: str) -> ExplainOut:
    from cbr.visualisation.explain import explain as draw

    state = service(request)
    kept = _kept(state, retrieval_id)
    if not kept.retrieval.candidates:
        raise ServiceError(404, "the retrieval has no candidate to explain")
    case = kept.retrieval.best.case
    out = state.explain_dir / retrieval_id
    with state.explain_lock(retrieval_id):
        manifest = out / "figures.json"
        if not manifest.is_file():
            with state.decoding.use([kept.target.initial, kept.target.final], also=[case.initial, case.final]), \
                    state.reading() as memory:
                if case.id not in memory:
                    raise ServiceError(404, f"case {case.id} was removed since the retrieval")
                drawn = draw(memory, kept.target, kept.retrieval, out)
            manifest.write_text(json.dumps([{"name": f.name, "caption": f.caption, "counts": f.counts}
                                            for f in drawn]))
        figures = json.loads(manifest.read_text())
    base = f"/retrievals/{retrieval_id}/explain/files"
    return ExplainOut(retrieval_id=retrieval_id, case_id=case.id, page=f"{base}/index.html",
                      figures=[FigureOut(name=f["name"], caption=f["caption"], url=f"{base}/{f['name']}",
                                         counts={k: int(v) for k, v in f["counts"].items()})
                               for f in figures])


@router.get("/retrievals/{retrieval_id}/explain/files/{name}", response_class=FileResponse,
            summary="A file of an explanation (a PNG figure or index.html)")
def explain_file(request: Request, retrieval_id: str, name: str) -> FileResponse:
    state = service(request)
    _kept(state, retrieval_id)
    folder = state.explain_dir / retrieval_id
    if "/" in name or name.startswith(".") or not (folder / name).is_file() or name == "figures.json":
        raise ServiceError(404, f"no file {name!r} in the explanation (GET /retrievals/{retrieval_id}/explain first)")
    kind = "text/html" if name.endswith(".html") else "image/png" if name.endswith(".png") else None
    return FileResponse(Path(folder) / name, media_type=kind)

