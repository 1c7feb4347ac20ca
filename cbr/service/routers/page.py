"""GET /: a small page to look at retrievals (a jinja2 template, vanilla JS, no build step).

The page shell and its script hold no library data, so they are served without the token;
everything the page shows comes from the API with the token the page asks for.
"""

from __future__ import annotations

from importlib.resources import files

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, Response

from cbr import __version__
from cbr.service.errors import ServiceError

router = APIRouter(tags=["page"])
_STATIC = {"app.js": "text/javascript; charset=utf-8", "app.css": "text/css; charset=utf-8"}


def _asset(*parts: str) -> str:
    return files("cbr.service").joinpath(*parts).read_text(encoding="utf-8")


@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def page(request: Request) -> HTMLResponse:
    from jinja2 import Environment

    template = Environment(autoescape=True).from_string(_asset("templates", "index.html"))
    state = request.app.state.service
    return HTMLResponse(template.render(version=__version__, auth=state.token is not None))


@router.get("/static/{name}", include_in_schema=False)
def static(name: str) -> Response:
    if name not in _STATIC:
        raise ServiceError(404, f"no static file {name!r}")
    return Response(_asset("static", name), media_type=_STATIC[name],
                    headers={"Cache-Control": "no-cache"})
