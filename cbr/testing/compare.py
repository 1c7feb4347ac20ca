"""How the battery compares what a strategy gives: representations bit for bit, scores up to
float32 rounding (``SCORE_RTOL``, ``SCORE_ATOL``)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

#: scores that must be equal are compared up to float32 rounding; representations bit for bit
SCORE_RTOL, SCORE_ATOL = 1e-6, 1e-9


def difference(a: Mapping[str, np.ndarray], b: Mapping[str, np.ndarray]) -> str | None:
    """What differs between two representations (fields, dtypes, values), or None.

    >>> x = {"v": np.array([1.0, np.nan])}
    >>> difference(x, {"v": np.array([1.0, np.nan])}) is None, difference(x, {"v": np.zeros(2)})
    (True, "field 'v' differs")
    """
    if set(a) != set(b):
        return f"fields {sorted(a)} vs {sorted(b)}"
    for key in sorted(a):
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if x.dtype != y.dtype or x.shape != y.shape:
            return f"field {key!r} is {x.dtype}{list(x.shape)} vs {y.dtype}{list(y.shape)}"
        same = np.array_equal(x, y, equal_nan=True) if x.dtype.kind in "fc" else np.array_equal(x, y)
        if not same:
            return f"field {key!r} differs"
    return None


def close(a: np.ndarray, b: np.ndarray) -> bool:
    """Scores equal up to float32 rounding (a product over another number of rows may round
    otherwise): relative 1e-6, absolute 1e-9."""
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=SCORE_RTOL, atol=SCORE_ATOL,
                                                   equal_nan=True))
