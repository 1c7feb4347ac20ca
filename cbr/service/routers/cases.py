"""The cases: list, read (with their images), retain, relabel, remove."""

from __future__ import annotations

import mimetypes
from typing import Literal

from fastapi import APIRouter, File, Form, Query, Request, Response, UploadFile

from cbr.case import Case, image_size
from cbr.errors import InputError
from cbr.service.errors import ServiceError
from cbr.service.models import CaseListOut, CaseOut, CasePatch, DeletedOut
from cbr.service.routers.common import (TRAJECTORY_HELP, case_out, json_field, metadata_field, once,
                                        pair_or_video, service, target_from, text_field)

router = APIRouter(tags=["cases"])


@router.get("/cases", response_model=CaseListOut, summary="The cases, in library order")
def list_cases(request: Request, offset: int = Query(0, ge=0), limit: int = Query(100, ge=1, le=1000),
               label: str | None = Query(None, description="Only cases with this label")) -> CaseListOut:
    with service(request).reading() as memory:
        cases = [c for c in memory.cases if label is None or c.label == label]
        return CaseListOut(total=len(cases), offset=offset, limit=limit,
                           cases=[case_out(c) for c in cases[offset:offset + limit]])


@router.post("/cases", response_model=CaseOut, status_code=201, summary="Retain a labelled demonstration",
             dependencies=[once("initial", "final", "video", "trajectory", "label", "id", "group", "metadata")])
def add_case(request: Request, response: Response,
                   initial: UploadFile | None = File(None, description="Initial-state image S_i (PNG or JPEG)"),
                   final: UploadFile | None = File(None, description="Final-state image S_f (PNG or JPEG)"),
                   video: UploadFile | None = File(None, description="Instead of initial and final: a recording "
                                                   "whose S_i and S_f are found in it, as for POST /retrieve"),
                   label: str = Form(..., min_length=1),
                   id: str | None = Form(None, description="Case id (default: retained/<n>)"),
                   group: str | None = Form(None, description="Who demonstrated"),
                   metadata: str | None = Form(None, description="A JSON object of free metadata"),
                   trajectory: UploadFile | None = File(None, description=TRAJECTORY_HELP)) -> CaseOut:
    state = service(request)
    si, sf, rows, _ = pair_or_video(state, initial, final, video, trajectory)
    target = target_from(si, sf, state, trajectory=rows)
    meta = metadata_field(json_field(metadata, "metadata")) or {}
    text_field(label, "label")
    stored = _retain(state, target, label, text_field(id or None, "id", "id"), text_field(group or None, "group"),
                     meta)
    response.headers["Location"] = case_out(stored).url
    return case_out(stored)


def _retain(state, target, label, case_id, group, meta) -> Case:
    from cbr.retained import RESERVED_KEYS

    bad = [k for k in meta if k in RESERVED_KEYS or str(k).startswith("_")]
    if bad:
        raise ServiceError(422, f"field 'metadata': key {bad[0]!r} is reserved")
    with state.decoding.use([target.initial, target.final]):
        target.load()                       # a 415 before any lock
        with state.reading() as memory:     # encoded while other reads go on, not under the write lock
            memory.prepare_case(target)
        with state.writing() as memory:
            for attempt in range(20):
                cid = case_id or _next_id(memory, attempt)
                case = Case(target.initial, target.final, trajectory=target.trajectory, id=cid, label=label,
                            group=group, metadata=meta)
                try:
                    return memory.retain(case)
                except InputError as exc:
                    if case_id is not None or "is a duplicate" not in str(exc):
                        raise
                    memory.refresh()          # another process took that id: the next one
        raise ServiceError(409, "could not find a free case id; give one")


def _next_id(memory, attempt: int) -> str:
    n = len(memory) + 1 + attempt
    while f"retained/{n:05d}" in memory:
        n += 1
    return f"retained/{n:05d}"


@router.get("/cases/{case_id:path}/images/{which}", summary="A case's image",
            response_class=Response, responses={200: {"content": {"image/*": {}}}})
def case_image(request: Request, case_id: str, which: Literal["initial", "final"]) -> Response:
    """The image file's bytes, read as the library reads it (a regular file inside the library,
    bounded: ``ImageSource.file_bytes``) and only when they are an image, never whatever a path
    names by the time it is sent."""
    with service(request).reading() as memory:
        case = memory.case(case_id)
        src = case.initial if which == "initial" else case.final
    if src.path is None:
        raise ServiceError(404, f"case {case_id}: the {which} image is not a file")
    try:
        data = src.file_bytes()
    except InputError as exc:
        raise ServiceError(404, f"case {case_id}: the {which} image cannot be served: {exc}") from None
    if image_size(data) is None:
        raise ServiceError(404, f"case {case_id}: the {which} image file is not an image")
    kind = mimetypes.guess_type(src.path.name)[0] or "application/octet-stream"
    return Response(data, media_type=kind)


@router.get("/cases/{case_id:path}", response_model=CaseOut, summary="One case")
def get_case(request: Request, case_id: str) -> CaseOut:
    with service(request).reading() as memory:
        return case_out(memory.case(case_id))


@router.patch("/cases/{case_id:path}", response_model=CaseOut, summary="Change a case's label or metadata")
def patch_case(request: Request, case_id: str, patch: CasePatch) -> CaseOut:
    if patch.label is None and patch.metadata is None:
        raise ServiceError(422, "field 'label': give a label and/or metadata")
    text_field(patch.label, "label")
    metadata_field(patch.metadata)
    with service(request).writing() as memory:
        return case_out(memory.relabel(case_id, label=patch.label, metadata=patch.metadata))


@router.delete("/cases/{case_id:path}", response_model=DeletedOut, summary="Remove a case")
def delete_case(request: Request, case_id: str) -> DeletedOut:
    with service(request).writing() as memory:
        removed = memory.remove(case_id)
        return DeletedOut(id=case_id, removed=None if removed is None else case_out(removed),
                          cases=len(memory))
