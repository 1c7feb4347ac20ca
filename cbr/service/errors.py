"""Errors that carry their HTTP status."""

from __future__ import annotations

from cbr.errors import InputError


class ServiceError(Exception):
    """An error with its HTTP status (raised by the routers)."""

    def __init__(self, status: int, detail: str):
        super().__init__(detail)
        self.status = status
        self.detail = detail


class UploadError(InputError):
    """A bad upload; ``status`` is the HTTP status it answers with."""

    def __init__(self, message: str, status: int = 400):
        super().__init__(message)
        self.status = status
