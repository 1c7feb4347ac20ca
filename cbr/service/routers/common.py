"""What the routers share: the state of the request's app, cases as JSON, uploaded targets."""

from __future__ import annotations

from typing import Any
from urllib.parse import quote

from fastapi import Depends, Request
from starlette.datastructures import UploadFile

from cbr.case import MAX_ID, MAX_LABEL, Case, Demonstration, check_text
from cbr.errors import InputError
from cbr.files import load_json
from cbr.library import MAX_METADATA_DEPTH, MAX_METADATA_JSON, parse_trajectory, plain
from cbr.service.errors import ServiceError
from cbr.service.models import CaseOut, ImagesOut
from cbr.service.state import ServiceState
from cbr.service.uploads import check_upload, video_keyframes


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
                names: tuple[str, str] = ("initial", "final"), trajectory=None) -> Demonstration:
    """The uploaded pair as a target whose images are the bytes received, their headers checked;
    they are decoded under ``state.decoding.use`` (``target.load()`` there: a 415 at once)."""
    return Demonstration(check_upload(initial, names[0], state.limits.max_pixels),
                         check_upload(final, names[1], state.limits.max_pixels), trajectory=trajectory)


TRAJECTORY_HELP = ("The action model: a CSV as `--trajectory` reads it (a header line, then x, y[, ...] "
                   "rows, x and y in the images' pixels); with a video, the one logged while filming, one "
                   "row per frame, cut to S_i..S_f")


def pair_or_video(state: ServiceState, initial: Any, final: Any, video: Any,
                  trajectory: Any) -> tuple[bytes, bytes, Any, dict | None]:
    """The S_i and S_f bytes of a request that sends ``initial`` and ``final``, or ``video`` (its
    keyframes), with the ``trajectory`` field's action model (cut to the keyframes' rows with a
    video) and the keyframes chosen (``Keyframes.summary``; None for images); 422 naming the
    field otherwise."""
    rows = trajectory_field(trajectory, state)
    if video is not None:
        if initial is not None or final is not None:
            raise ServiceError(422, "field 'video': send a video or the images initial and final, not both")
        si, sf, chosen, rows = video_keyframes(read_upload(video, "video", state), "video",
                                               state.limits.max_pixels, rows)
        return si, sf, rows, chosen
    if initial is None or final is None:
        raise ServiceError(422, f"field '{'initial' if initial is None else 'final'}': required "
                                "(or send a video)")
    return read_upload(initial, "initial", state), read_upload(final, "final", state), rows, None


def trajectory_field(upload: Any, state: ServiceState, field: str = "trajectory"):
    """The action model of an upload field (CSV, cbr/library.py ``parse_trajectory``), or None
    when it was not sent; 422 naming the field when it is not one."""
    if upload is None:
        return None
    data = read_upload(upload, field, state)
    try:
        return parse_trajectory(data.decode("utf-8"), f"field '{field}'")
    except UnicodeDecodeError as exc:
        raise ServiceError(422, f"field '{field}': not UTF-8 text (byte {exc.start})") from None
    except InputError as exc:
        raise ServiceError(422, str(exc)) from None


#: a case id ending so would have the URL of another case's image (GET /cases/{id}/images/{which})
IMAGE_ROUTE_TAILS = ("/images/initial", "/images/final")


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
    if kind == "id" and value.rstrip("/").endswith(IMAGE_ROUTE_TAILS):
        raise ServiceError(422, f"field '{field}': an id may not end in /images/initial or "
                           "/images/final: its URL would be its own image's")
    return value


def json_field(text: str | None, field: str) -> Any:
    """A form field holding JSON, refused with 422 when it is not JSON, larger than
    ``MAX_METADATA_JSON`` or nested deeper than ``MAX_METADATA_DEPTH`` (checked before parsing;
    the limits of ``vcbr relabel --metadata``)."""
    if text is None or text == "":
        return None
    try:
        return load_json(text, MAX_METADATA_JSON, MAX_METADATA_DEPTH, f"field '{field}'", InputError)
    except InputError as exc:
        raise ServiceError(422, str(exc)) from None


def metadata_field(value: Any, field: str = "metadata") -> Any:
    """Metadata as sent (a JSON object), or 422 naming the field when it is not one or holds what
    the manifest cannot store (cbr/library.py ``plain``: NaN, nesting too deep, a string or key
    that is not valid text, such as a lone surrogate ``"\\ud800"``)."""
    if value is None:
        return None
    if not isinstance(value, dict):
        raise ServiceError(422, f"field '{field}': must be a JSON object")
    try:
        plain(value, f"field '{field}'")
    except InputError as exc:
        raise ServiceError(422, str(exc)) from None
    return value


def once(*names: str) -> Any:
    """A dependency refusing a form that repeats one of the fields ``names`` (422 naming it): a
    route taking one ``initial`` must not keep one of two silently."""
    async def check(request: Request) -> None:
        form = await request.form()       # parsed once already, for the route: cached
        for name in names:
            count = len(form.getlist(name))
            if count > 1:
                raise ServiceError(422, f"field '{name}': sent {count} times, once at most")
    return Depends(check)
