"""The FastAPI application: routers per resource, a bearer token, limits, one-line errors.

Every error is a JSON ``{"detail": "<one line>"}``: a missing or malformed field (422), not an
image (415), too large (413), an unknown case or retrieval (404), a duplicate id (409), a bad
token (401; ``/health``, the page shell and the API docs answer without one), a request from
another site's page (403) or for another host name (421, cbr/service/guard.py), anything else the memory refuses (400); the disk full or the library
not writable or readable now (503: ``answer`` maps every ``OSError``, and every error caused by
one, in this one place, whichever route raised it). Only a bug answers 500, also with one
line, and like every other error it keeps the connection open (``CatchAll``).
"""

from __future__ import annotations

import errno
import logging
import secrets
import sqlite3
from typing import Any, Iterable

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from fastapi.security.utils import get_authorization_scheme_param
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from cbr import __version__
from cbr.errors import StoreError, VCBRError
from cbr.service.errors import ServiceError, UploadError
from cbr.service.guard import HostGuard
from cbr.service.metrics import Metrics, Timing
from cbr.service.models import ErrorOut
from cbr.service.state import ServiceState

log = logging.getLogger("cbr.service")
_bearer = HTTPBearer(auto_error=False, description="`vcbr serve --token T` (or VCBR_TOKEN): "
                     "send `Authorization: Bearer T`")
ERRORS: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorOut, "description": text} for code, text in
    ((400, "Refused by the memory"), (401, "Missing or wrong bearer token"),
     (403, "Sent by the web page of another origin"),
     (404, "Unknown case or retrieval"), (413, "Too large"), (415, "Not a PNG or JPEG image"),
     (421, "A Host header this service does not answer to"),
     (422, "A missing or malformed field"), (503, "Out of disk space, or the library cannot be written now"))}
#: errno values of a full disk or quota
NO_SPACE = {errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC)}


MAX_DETAIL = 1000


def one_line(text: Any) -> str:
    """The text on one line, at most ``MAX_DETAIL`` characters (an error may quote a value)."""
    line = " ".join(str(text).split())
    return line if len(line) <= MAX_DETAIL else line[:MAX_DETAIL - 3] + "..."


def _chain(exc: BaseException, suppressed: bool = True) -> Iterable[BaseException]:
    """The exception and those that caused it (``raise ... from``, or raised while handling;
    with ``suppressed=False`` not past a ``raise ... from None``)."""
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen and len(seen) < 20:
        seen.add(id(exc))
        yield exc
        if exc.__cause__ is not None:
            exc = exc.__cause__
        elif suppressed or not exc.__suppress_context__:
            exc = exc.__context__        # type: ignore[assignment]
        else:
            break


def environment_error(exc: BaseException) -> str | None:
    """When ``exc`` is (or was caused by) the machine rather than the request: a full disk
    (looked for along the whole chain), a file system that cannot be written or read, the cache
    database busy or broken, no memory; the one line to answer with 503. None otherwise."""
    for e in _chain(exc):
        if isinstance(e, OSError) and e.errno in NO_SPACE:
            return f"out of disk space ({e.strerror or e}): the write was refused; free some space and retry"
        if isinstance(e, sqlite3.OperationalError) and "full" in str(e):
            return f"out of disk space (the representation cache: {e}); free some space and retry"
    for e in _chain(exc, suppressed=False):
        if isinstance(e, OSError) and not isinstance(e, (FileNotFoundError, NotADirectoryError)):
            what = f" {e.filename}:" if e.filename else ""
            return f"the library cannot be written or read now:{what} {e.strerror or e}"
        if isinstance(e, sqlite3.Error):
            return f"the representation cache cannot be used now: {e}"
        if isinstance(e, MemoryError):
            return "out of memory"
    return None


def answer(exc: BaseException) -> tuple[int, str]:
    """(status, one line) of any exception a route or middleware raised: the one mapping."""
    if isinstance(exc, ServiceError):
        return exc.status, one_line(exc.detail)
    if isinstance(exc, UploadError):
        return exc.status, one_line(exc)
    env = environment_error(exc)
    if env is not None:
        return 503, one_line(env)
    if isinstance(exc, VCBRError):
        text = str(exc)
        if "no case with id" in text:
            return 404, one_line(text)
        if "is a duplicate" in text:
            return 409, one_line(text)
        return (503 if isinstance(exc, StoreError) else 400), one_line(text)
    if isinstance(exc, OSError):            # a file gone between a check and its use
        return 404, one_line(f"a file of the library is gone: {exc.strerror or exc}")
    return 500, one_line(f"internal error: {type(exc).__name__}: {exc}")


def status_of(exc: VCBRError) -> int:
    """The HTTP status of an error the memory raised."""
    return answer(exc)[0]


class CatchAll:
    """Any exception no handler answered becomes its one-line answer (a bug: 500), sent as a
    response rather than re-raised, so the server keeps the keep-alive connection (uvicorn
    closes a connection whose application raised)."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, tracking_send)
        except Exception as exc:   # noqa: BLE001 - the last resort: one line, never a dropped connection
            status, detail = answer(exc)
            if status >= 500:
                log.log(logging.ERROR if status == 500 else logging.WARNING, "%s on %s %s: %s", status,
                        scope.get("method"), scope.get("path"), detail, exc_info=status == 500)
            if started:
                raise                     # half an answer sent: only closing can end it
            await JSONResponse({"detail": detail}, status_code=status)(scope, receive, send)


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


def create_app(state: ServiceState, bind: str = "127.0.0.1", allow_hosts: Iterable[str] = (),
               allow_origins: Iterable[str] = ()) -> FastAPI:
    """The application over one service state (a warm memory), answering to the loopback
    names, ``bind`` and ``allow_hosts``, and to pages of its own origin and ``allow_origins``."""
    from cbr.service.routers import cases, info, page, retrievals

    HostGuard(None, bind=bind, hosts=list(allow_hosts), origins=list(allow_origins))   # checked now

    def check(creds: HTTPAuthorizationCredentials | None) -> None:
        """401 unless the bearer token sent is the service's."""
        if creds is None or creds.scheme.lower() != "bearer" or \
                not secrets.compare_digest(creds.credentials.encode(), str(state.token).encode()):
            raise StarletteHTTPException(401, "a bearer token is required: Authorization: Bearer <token>"
                                         if creds is None else "the bearer token is wrong",
                                         headers={"WWW-Authenticate": "Bearer"})

    async def authorise(creds: HTTPAuthorizationCredentials | None = Depends(_bearer)) -> None:
        if state.token is not None:
            check(creds)

    async def public(request: Request) -> None:
        """/health answers without a token (``request.state.authorised`` says whether one was
        sent and right); a wrong one is still 401, so a client can check its token there. The
        header is read here rather than by a security scheme, so /docs shows the route open."""
        request.state.authorised = state.token is None
        header = request.headers.get("authorization")
        if state.token is not None and header is not None:
            scheme, credentials = get_authorization_scheme_param(header)
            check(HTTPAuthorizationCredentials(scheme=scheme, credentials=credentials)
                  if scheme.lower() == "bearer" and credentials else None)
            request.state.authorised = True

    app = FastAPI(title="visual-cbr", version=__version__,
                  description="Retrieve, retain and explain skill demonstrations by visual similarity "
                              "(docs/serve.md). Images are multipart file fields `initial` and `final`.")
    app.state.service = state
    app.state.metrics = Metrics(state)      # GET /metrics (routers/info.py), timed by ``Timing``
    guarded = [Depends(authorise)]
    app.include_router(info.public, dependencies=[Depends(public)], responses=ERRORS)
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

    async def refused(request: Request, exc: Exception) -> JSONResponse:
        status, detail = answer(exc)
        if status >= 500:
            log.warning("%s on %s %s: %s", status, request.method, request.url.path, detail)
        return JSONResponse({"detail": detail}, status_code=status)

    for kind in (ServiceError, VCBRError, OSError, sqlite3.Error, MemoryError):
        app.add_exception_handler(kind, refused)
    # middleware: the last added runs first: CatchAll, then the Host and Origin checks (before
    # any body is read), then the body limit
    app.add_middleware(BodyLimit, limit=state.limits.max_body)
    app.add_middleware(HostGuard, bind=bind, hosts=list(allow_hosts), origins=list(allow_origins))
    app.add_middleware(CatchAll)
    app.add_middleware(Timing, metrics=app.state.metrics)
    return app
