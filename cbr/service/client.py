"""A Python client of ``vcbr serve`` (httpx): one method per endpoint, JSON back as dicts.

>>> from cbr.service.client import Client                            # doctest: +SKIP
>>> with Client("http://127.0.0.1:8000", token="...") as vcbr:      # doctest: +SKIP
...     r = vcbr.retrieve("si.jpg", "sf.jpg", k=3)
...     print(r["label"], r["abstained"], [c["id"] for c in r["candidates"]])
...     vcbr.revise(r["retrieval_id"], label="pouring", retain_as="pouring/new")

An image is a path, encoded bytes (PNG or JPEG), or a uint8 array (sent as PNG). Any 4xx or 5xx
answer raises ``ServiceError`` with the status and the service's one-line ``detail``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterable, Sequence
from urllib.parse import quote

import httpx
import numpy as np

class ServiceError(Exception):
    """An error answer: ``status`` (HTTP) and ``detail`` (the service's one line)."""

    def __init__(self, status: int, detail: str):
        super().__init__(f"{status}: {detail}")
        self.status = status
        self.detail = detail


def _file(image: Any, name: str) -> tuple[str, bytes, str]:
    if isinstance(image, (str, Path)):
        path = Path(image)
        kind = "image/png" if path.suffix.lower() == ".png" else "image/jpeg"
        return path.name, path.read_bytes(), kind
    if isinstance(image, (bytes, bytearray, memoryview)):
        data = bytes(image)
        return f"{name}.png" if data[:4] == b"\x89PNG" else f"{name}.jpg", data, \
            "image/png" if data[:4] == b"\x89PNG" else "image/jpeg"
    if isinstance(image, np.ndarray):
        import cv2

        ok, buf = cv2.imencode(".png", image)
        if not ok:
            raise ValueError(f"{name}: cannot encode the array as PNG")
        return f"{name}.png", buf.tobytes(), "image/png"
    raise TypeError(f"{name}: an image is a path, bytes or a numpy array, not {type(image).__name__}")


def _trajectory(traj: Any) -> tuple[str, bytes, str]:
    """An action model as the ``trajectory`` field: a CSV path, or an N x k array."""
    if isinstance(traj, (str, Path)):
        return Path(traj).name, Path(traj).read_bytes(), "text/csv"
    rows = np.asarray(traj, dtype=np.float64)
    if rows.ndim != 2:
        raise ValueError(f"trajectory: an N x k array, not one of shape {rows.shape}")
    cols = ",".join(["x", "y", "z", "gripper"][:rows.shape[1]] + [f"c{i}" for i in range(4, rows.shape[1])])
    text = cols + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"
    return "trajectory.csv", text.encode(), "text/csv"


def _demonstration(initial: Any, final: Any, video: Any) -> dict[str, tuple[str, bytes, str]]:
    """The file fields of a demonstration: ``video`` (a path or bytes), or the two images."""
    if video is not None:
        body = Path(video).read_bytes() if isinstance(video, (str, Path)) else bytes(video)
        return {"video": ("video", body, "application/octet-stream")}
    return {"initial": _file(initial, "initial"), "final": _file(final, "final")}


class Client:
    """The endpoints of ``vcbr serve`` (docs/serve.md)."""

    def __init__(self, base_url: str = "http://127.0.0.1:8000", token: str | None = None,
                 timeout: float = 120.0, **httpx_options: Any):
        headers = {"Authorization": f"Bearer {token}"} if token else {}
        self.http = httpx.Client(base_url=base_url, headers=headers, timeout=timeout, **httpx_options)

    def close(self) -> None:
        self.http.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _call(self, method: str, path: str, **kw: Any) -> httpx.Response:
        response = self.http.request(method, path, **kw)
        if response.status_code >= 400:
            try:
                detail = response.json().get("detail", response.text)
            except (json.JSONDecodeError, AttributeError):
                detail = response.text
            raise ServiceError(response.status_code, str(detail))
        return response

    def _json(self, method: str, path: str, **kw: Any) -> Any:
        return self._call(method, path, **kw).json()

    # -- info ---------------------------------------------------------------------------------
    def health(self) -> dict[str, Any]:
        """Status and case count; answered without a token (then without ``skipped``), but a
        wrong token raises ``ServiceError`` 401, so this checks one."""
        return self._json("GET", "/health")

    def info(self) -> dict[str, Any]:
        return self._json("GET", "/info")

    # -- retrievals ---------------------------------------------------------------------------
    def retrieve(self, initial: Any = None, final: Any = None, k: int = 3, strategy: str | None = None,
                 trajectory: Any = None, video: str | Path | bytes | None = None) -> dict[str, Any]:
        """The k cases nearest a demonstration: two images, or ``video`` (a recording's path or
        bytes); ``trajectory`` its action model (with a video: one row per frame)."""
        data = {"k": str(k)}
        if strategy:
            data["strategy"] = strategy
        files = _demonstration(initial, final, video)
        if trajectory is not None:
            files["trajectory"] = _trajectory(trajectory)
        return self._json("POST", "/retrieve", data=data, files=files)

    def retrieve_batch(self, targets: Iterable[tuple[Any, Any]], k: int = 3,
                       strategy: str | None = None) -> list[dict[str, Any]]:
        files = []
        for i, (a, b) in enumerate(targets):
            files += [("initial", _file(a, f"initial{i}")), ("final", _file(b, f"final{i}"))]
        data = {"k": str(k)}
        if strategy:
            data["strategy"] = strategy
        return self._json("POST", "/retrieve/batch", data=data, files=files)["results"]

    def retrieval(self, retrieval_id: str) -> dict[str, Any]:
        return self._json("GET", f"/retrievals/{quote(retrieval_id, safe='')}")

    def reuse(self, retrieval_id: str, rank: int = 1) -> dict[str, Any]:
        return self._json("POST", "/reuse", json={"retrieval_id": retrieval_id, "rank": rank})

    def revise(self, retrieval_id: str, label: str | None = None, correct: bool | None = None,
               retain_as: str | None = None) -> dict[str, Any]:
        body = {"retrieval_id": retrieval_id, "label": label, "correct": correct, "retain_as": retain_as}
        return self._json("POST", "/revise", json={k: v for k, v in body.items() if v is not None})

    def explain(self, retrieval_id: str) -> dict[str, Any]:
        return self._json("GET", f"/retrievals/{quote(retrieval_id, safe='')}/explain")

    def download(self, url: str) -> bytes:
        """The bytes at a URL the service gave (an image, a figure, the explanation page)."""
        return self._call("GET", url).content

    # -- cases --------------------------------------------------------------------------------
    def add_case(self, initial: Any = None, final: Any = None, label: str = "", id: str | None = None,
                 group: str | None = None, metadata: dict[str, Any] | None = None,
                 trajectory: Any = None, video: str | Path | bytes | None = None) -> dict[str, Any]:
        """Retain a labelled demonstration: two images, or ``video`` (its keyframes), with
        ``trajectory`` its action model (with a video: one row per frame)."""
        data = {"label": label}
        if id is not None:
            data["id"] = id
        if group is not None:
            data["group"] = group
        if metadata is not None:
            data["metadata"] = json.dumps(metadata)
        files = _demonstration(initial, final, video)
        if trajectory is not None:
            files["trajectory"] = _trajectory(trajectory)
        return self._json("POST", "/cases", data=data, files=files)

    def cases(self, offset: int = 0, limit: int = 100, label: str | None = None) -> dict[str, Any]:
        params: dict[str, Any] = {"offset": offset, "limit": limit}
        if label is not None:
            params["label"] = label
        return self._json("GET", "/cases", params=params)

    def all_cases(self, label: str | None = None) -> list[dict[str, Any]]:
        out: list[dict[str, Any]] = []
        while True:
            page = self.cases(offset=len(out), limit=1000, label=label)
            out += page["cases"]
            if len(out) >= page["total"] or not page["cases"]:
                return out

    def case(self, case_id: str) -> dict[str, Any]:
        return self._json("GET", f"/cases/{quote(case_id, safe='')}")

    def update_case(self, case_id: str, label: str | None = None,
                    metadata: dict[str, Any] | None = None) -> dict[str, Any]:
        body: dict[str, Any] = {}
        if label is not None:
            body["label"] = label
        if metadata is not None:
            body["metadata"] = metadata
        return self._json("PATCH", f"/cases/{quote(case_id, safe='')}", json=body)

    def delete_case(self, case_id: str) -> dict[str, Any]:
        return self._json("DELETE", f"/cases/{quote(case_id, safe='')}")

    def image(self, case_id: str, which: str = "initial") -> bytes:
        return self._call("GET", f"/cases/{quote(case_id, safe='')}/images/{which}").content


__all__: Sequence[str] = ["Client", "ServiceError"]
