"""What the routers share: the state of the request's app, cases as JSON, uploaded targets."""

from __future__ import annotations

import json
from typing import Any
from urllib.parse import quote

from fastapi import Request
from starlette.datastructures import UploadFile

from cbr.case import MAX_ID, MAX_LABEL, Case, Demonstration, check_text
from cbr.errors import InputError
from cbr.service.errors import ServiceError
from cbr.service.models import CaseOut, ImagesOut
from cbr.service.state import ServiceState
from cbr.service.uploads import check_upload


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
    """The uploaded pair as a target whose images are the bytes received, their headers checked;
    they are decoded under ``state.decoding.use`` (``target.load()`` there: a 415 at once)."""
    return Demonstration(check_upload(initial, names[0], state.limits.max_pixels),
                         check_upload(final, names[1], state.limits.max_pixels))


def text_field(value: str | None, field: str, kind: str = "label") -> str | None:
    """A case id (``kind="id"``), label or group as sent, or 422 naming the field when it is
    blank, longer than the library allows or not printable (cbr/case.py ``check_text``)."""
    if value is None:
        return None
    if not value.strip():
        raise ServiceError(422, f"field '{field}': must not be blank")
    try:
        check_text(value, f"field '{field}'", MAX_ID if kind == "id" else MAX_LABEL)
    except InputError as exc:
        raise ServiceError(422, str(exc)) from None
    return value


#: a JSON form field (metadata) at most this long and this deeply nested
MAX_JSON_FIELD = 64 * 1024
MAX_JSON_DEPTH = 32


def json_field(text: str | None, field: str) -> Any:
    """A form field holding JSON, refused with 422 when it is not JSON, longer than
    ``MAX_JSON_FIELD`` or nested deeper than ``MAX_JSON_DEPTH`` (checked before parsing)."""
    if text is None or text == "":
        return None
    if len(text) > MAX_JSON_FIELD:
        raise ServiceError(422, f"field '{field}': {len(text)} characters of JSON, more than {MAX_JSON_FIELD}")
    if _depth(text) > MAX_JSON_DEPTH:
        raise ServiceError(422, f"field '{field}': JSON nested more than {MAX_JSON_DEPTH} levels deep")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ServiceError(422, f"field '{field}': not JSON ({exc.msg})") from None
    except (RecursionError, ValueError) as exc:        # too deep after all; too many digits
        raise ServiceError(422, f"field '{field}': not JSON ({type(exc).__name__})") from None


def _depth(text: str) -> int:
    """How deeply JSON text nests (brackets outside strings); linear, no recursion.

    >>> _depth('[1, {"a": "[[[", "b": [2]}]'), _depth('["]]]", [[]]]'), _depth('"x"')
    (3, 3, 0)
    """
    depth = deepest = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth -= 1
    return deepest
