"""``vcbr serve``: the case memory as an HTTP service a robot or a notebook calls, and a page.

One process holds one warm ``CaseMemory`` (its prepared indexes loaded from ``.vcbr-index/``);
reads run concurrently, writes one at a time and through the library's inter-process lock, and
each request first picks up what other processes wrote (docs/serve.md). The package is the top
layer beside the CLI: ``app`` builds the FastAPI application from routers per resource
(``routers.info``: health, info and metrics (``metrics``), ``routers.cases``, ``routers.retrievals``, ``routers.page``),
``state`` holds the memory and its locks, ``client`` is the Python client, ``bench`` the load
run of ``vcbr bench --serve``.

Its dependencies are the ``serve`` extra; ``missing_extra`` is the one place that checks them.
"""

from __future__ import annotations

import importlib

EXTRA_HINT = "vcbr serve needs the serve extra: pip install 'visual-cbr[serve]'"
_MODULES = ("fastapi", "uvicorn", "httpx", "multipart", "jinja2", "prometheus_client")


def missing_extra() -> str | None:
    """The first module of the ``serve`` extra that cannot be imported, or None."""
    for name in _MODULES:
        try:
            importlib.import_module(name)
        except ImportError:
            return name
    return None
