"""What the routers share: the state of the request's app, cases as JSON, uploaded targets."""

from __future__ import annotations

import json
from typing import Any
from urllib.parse import quote

from fastapi import Request
from starlette.datastructures import UploadFile

from cbr.case import Case, Demonstration
from cbr.service.errors import ServiceError
from cbr.service.models import CaseOut, ImagesOut
from cbr.service.state import ServiceState
from cbr.service.uploads import decode_upload


def service(request: Request) -> ServiceState:
    return request.app.state.service


def case_url(case_id: str) -> str:
    return f"/cases/{quote(case_id, safe='')}"


def case_out(case: Case) -> CaseOut:
    url = case_url(case.id)
    return CaseOut(id=case.id, label=case.label, group=case.group, objects=list(case.objects),
                   metadata={k: v for k, v in case.metadata.items() if not str(k).startswith("_")},
                   has_trajectory=case.trajectory is not None, url=url,
                   images=ImagesOut(initial=f"{url}/images/initial", final=f"{url}/images/final"))


def read_upload(upload: Any, field: str, state: ServiceState) -> bytes:
    """The bytes of an upload (endpoints are plain functions run in the thread pool: the form is
    parsed before they run, and decoding and scoring never block the event loop)."""
    if not isinstance(upload, UploadFile):
        raise ServiceError(422, f"field '{field}': must be a file")
    upload.file.seek(0)
    data = upload.file.read()
    if len(data) > state.limits.max_body:
        raise ServiceError(413, f"field '{field}': over the {state.limits.max_body} bytes allowed")
    return data


def target_from(initial: bytes, final: bytes, state: ServiceState,
                names: tuple[str, str] = ("initial", "final")) -> Demonstration:
    si = decode_upload(initial, names[0], state.limits.max_pixels)
    sf = decode_upload(final, names[1], state.limits.max_pixels)
    return Demonstration(si, sf)


def json_field(text: str | None, field: str) -> Any:
    if text is None or text == "":
        return None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ServiceError(422, f"field '{field}': not JSON ({exc.msg})") from None
