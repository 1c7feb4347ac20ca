"""Progress output for long work: a bar on a terminal, sparse lines elsewhere (CI logs)."""

from __future__ import annotations

import sys
import time
from typing import Iterable, Iterator, TextIO, TypeVar

T = TypeVar("T")


def progress(items: Iterable[T], total: int, label: str, stream: TextIO | None = None,
             enabled: bool = True) -> Iterator[T]:
    """Yield ``items`` while reporting ``label: done/total`` with rate and time left on stderr."""
    stream = stream or sys.stderr
    if not enabled or total <= 0:
        yield from items
        return
    tty = stream.isatty()
    start = last = time.monotonic()
    done = 0

    def show(final: bool = False) -> None:
        elapsed = time.monotonic() - start
        rate = done / elapsed if elapsed > 0 else 0.0
        left = (total - done) / rate if rate > 0 else 0.0
        width = 24
        filled = int(width * done / total)
        bar = "#" * filled + "-" * (width - filled)
        msg = f"{label}: [{bar}] {done}/{total} {rate:5.1f}/s, {left:4.0f}s left"
        if final:
            msg = f"{label}: {done}/{total} in {elapsed:.1f}s"
        if tty:
            stream.write("\r" + msg.ljust(78) + ("\n" if final else ""))
        else:
            stream.write(msg + "\n")
        stream.flush()

    for item in items:
        yield item
        done += 1
        now = time.monotonic()
        if done < total and now - last >= (0.2 if tty else 10.0):
            last = now
            show()
    show(final=True)
