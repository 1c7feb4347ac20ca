"""The FastAPI application: routers per resource, a bearer token, limits, one-line errors.

Every error is a JSON ``{"detail": "<one line>"}`` with a 4xx status: a missing or malformed
field (422), not an image (415), too large (413), an unknown case or retrieval (404), a
duplicate id (409), a bad token (401), anything else the memory refuses (400). Only a bug
answers 500, also with one line.
"""

from __future__ import annotations

import logging
import secrets
from typing import Any

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from cbr import __version__
from cbr.errors import ConfigError, InputError, StoreError, VCBRError
from cbr.service.errors import ServiceError, UploadError
from cbr.service.models import ErrorOut
from cbr.service.state import ServiceState

log = logging.getLogger("cbr.service")
_bearer = HTTPBearer(auto_error=False, description="`vcbr serve --token T` (or VCBR_TOKEN): "
                     "send `Authorization: Bearer T`")
ERRORS: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorOut, "description": text} for code, text in
    ((400, "Refused by the memory"), (401, "Missing or wrong bearer token"),
     (404, "Unknown case or retrieval"), (413, "Too large"), (415, "Not a PNG or JPEG image"),
     (422, "A missing or malformed field"))}


def status_of(exc: VCBRError) -> int:
    """The HTTP status of an error the memory raised."""
    if isinstance(exc, UploadError):
        return exc.status
    text = str(exc)
    if "no case with id" in text:
        return 404
    if "is a duplicate" in text:
        return 409
    if isinstance(exc, StoreError):
        return 503
    return 400 if isinstance(exc, (InputError, ConfigError)) else 400


def one_line(text: Any) -> str:
    return " ".join(str(text).split())


class BodyLimit:
    """Refuses a request body over ``limit`` bytes with 413, by its Content-Length or, when it
    has none (chunked), as soon as the bytes received pass the limit."""

    def __init__(self, app: ASGIApp, limit: int):
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        too_big = JSONResponse({"detail": f"the request body is over the {self.limit} bytes allowed "
                                          "(--max-upload-mb)"}, status_code=413)
        if declared is not None:
            try:
                if int(declared) > self.limit:
                    await too_big(scope, receive, send)
                    return
            except ValueError:
                await JSONResponse({"detail": "a malformed Content-Length header"}, 400)(scope, receive, send)
                return
        received = 0
        started = False

        async def limited_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.limit:
                    raise _TooBig()
            return message

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, limited_receive, tracking_send)
        except _TooBig:
            if not started:
                await too_big(scope, receive, send)


class _TooBig(Exception):
    pass


def create_app(state: ServiceState) -> FastAPI:
    """The application over one service state (a warm memory)."""
    from cbr.service.routers import cases, info, page, retrievals

    async def authorise(creds: HTTPAuthorizationCredentials | None = Depends(_bearer)) -> None:
        if state.token is None:
            return
        if creds is None or creds.scheme.lower() != "bearer" or \
                not secrets.compare_digest(creds.credentials.encode(), state.token.encode()):
            raise StarletteHTTPException(401, "a bearer token is required: Authorization: Bearer <token>"
                                         if creds is None else "the bearer token is wrong",
                                         headers={"WWW-Authenticate": "Bearer"})

    app = FastAPI(title="visual-cbr", version=__version__,
                  description="Retrieve, retain and explain skill demonstrations by visual similarity "
                              "(docs/serve.md). Images are multipart file fields `initial` and `final`.")
    app.state.service = state
    guarded = [Depends(authorise)]
    app.include_router(info.router, dependencies=guarded, responses=ERRORS)
    app.include_router(cases.router, dependencies=guarded, responses=ERRORS)
    app.include_router(retrievals.router, dependencies=guarded, responses=ERRORS)
    app.include_router(page.router)       # the page shell and its script: no library data

    @app.exception_handler(RequestValidationError)
    async def invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = exc.errors()
        first = errors[0] if errors else {"loc": (), "msg": "invalid request"}
        where = [str(p) for p in first.get("loc", ()) if p not in ("body", "query", "path", "form")]
        name = where[0] if where else "request"
        msg = str(first.get("msg", "invalid"))
        if first.get("type") == "missing":
            msg = "is missing"
        if first.get("type") == "json_invalid":
            return JSONResponse({"detail": "the request body is not valid JSON"}, status_code=422)
        if not where or not isinstance(first.get("loc", ())[-1], str):
            name = "body"
        return JSONResponse({"detail": one_line(f"field '{name}': {msg}")}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        if isinstance(exc.__cause__, _TooBig):   # FastAPI turned the body limit into a parse error
            return JSONResponse({"detail": f"the request body is over the {state.limits.max_body} "
                                           "bytes allowed (--max-upload-mb)"}, status_code=413)
        return JSONResponse({"detail": one_line(exc.detail)}, status_code=exc.status_code,
                            headers=getattr(exc, "headers", None))

    @app.exception_handler(ServiceError)
    async def service_error(request: Request, exc: ServiceError) -> JSONResponse:
        return JSONResponse({"detail": one_line(exc.detail)}, status_code=exc.status)

    @app.exception_handler(VCBRError)
    async def refused(request: Request, exc: VCBRError) -> JSONResponse:
        return JSONResponse({"detail": one_line(exc)}, status_code=status_of(exc))

    @app.exception_handler(Exception)
    async def bug(request: Request, exc: Exception) -> JSONResponse:
        log.exception("internal error on %s %s", request.method, request.url.path)
        return JSONResponse({"detail": one_line(f"internal error: {type(exc).__name__}: {exc}")},
                            status_code=500)

    app.add_middleware(BodyLimit, limit=state.limits.max_body)
    return app
