"""The fractal codes of one abstraction level: the block search (paper section 4.1).

For every b x b grid block s of the source image, the block d of the other image (its grid, or
dense windows at a stride) and the dihedral transform k that minimise the photometric error
||k(s) + c - d||^2, c the mean colour shift. The search is a nearest-neighbour problem over
mean-removed block vectors:

    ||k(s)' - d'||^2 = ||s'||^2 + ||d'||^2 - 2 k(s)' . d'

so one level is one matrix product (every source block against all 8 transforms of every
candidate block, the tie-break and colour terms folded in as extra columns) followed by one
argmin, with a tiny squared-distance term that makes the nearest of equally good blocks win.
Also here: the levels' block sizes, and the one-BLAS-thread guard that makes the codes the
same bits on any machine.
"""

from __future__ import annotations

import math
import threading
from contextlib import contextmanager
from typing import Any, Iterator, Sequence

import numpy as np

# Dihedral transforms of a square block, in the order the paper lists its six, then the two
# diagonal reflections. Ties between transforms go to the lower index (identity first).
TRANSFORM_NAMES = ("identity", "rot90", "rot180", "rot270", "flip-h", "flip-v", "transpose",
                   "anti-transpose")
TRANSFORM_SETS = {"paper": (0, 1, 2, 3, 4, 5), "dihedral": tuple(range(8))}
INVERSE = (0, 3, 2, 1, 4, 5, 6, 7)  # rot90 <-> rot270; the reflections are their own inverse


def dihedral(blocks: np.ndarray, k: int) -> np.ndarray:
    """Apply dihedral transform ``k`` to the last two (square) axes of ``blocks``.

    rot90 etc. are clockwise, as in the paper; flip-h mirrors left-right, flip-v top-bottom.
    """
    if k == 0:
        return blocks
    if k == 1:
        return np.rot90(blocks, -1, axes=(-2, -1))
    if k == 2:
        return np.rot90(blocks, 2, axes=(-2, -1))
    if k == 3:
        return np.rot90(blocks, 1, axes=(-2, -1))
    if k == 4:
        return blocks[..., ::-1]
    if k == 5:
        return blocks[..., ::-1, :]
    if k == 6:
        return np.swapaxes(blocks, -2, -1)
    if k == 7:
        return np.rot90(np.swapaxes(blocks, -2, -1), 2, axes=(-2, -1))
    raise ValueError(f"unknown transform index {k}")


def derive_block_sizes(width: int, height: int, levels: int, min_block: int) -> list[int]:
    """Block size of each abstraction level, coarsest first.

    Preferred: divisors of gcd(width, height) between ``min_block`` and min(width, height) / 3
    (the coarsest grid has at least 3 blocks across), so every grid tiles the image exactly; for
    300 x 180 these are exactly 60, 30, 20, 15, 12, 10, 6 (7 levels, the paper's count). If the
    divisors are too few, sizes are spaced geometrically between the same bounds and the grid
    drops the right/bottom remainder.
    """
    top = max(min_block, min(width, height) // 3)
    g = math.gcd(width, height)
    divisors = [d for d in range(min_block, top + 1) if g % d == 0]
    if len(divisors) >= levels:
        picks = np.unique(np.round(np.geomspace(1, len(divisors), levels)).astype(int) - 1)
        if len(picks) == levels:
            return sorted((divisors[i] for i in picks), reverse=True)
        return sorted(divisors[-levels:], reverse=True) if levels <= len(divisors) else divisors
    sizes = np.unique(np.round(np.geomspace(min_block, top, levels)).astype(int))
    return sorted(sizes.tolist(), reverse=True)


def _grid_blocks(img: np.ndarray, b: int) -> tuple[np.ndarray, np.ndarray]:
    """Cut a (C, H, W) image into grid blocks: (N, C, b, b) and their top-left (x, y)."""
    c, h, w = img.shape
    ny, nx = h // b, w // b
    blocks = img[:, : ny * b, : nx * b].reshape(c, ny, b, nx, b).transpose(1, 3, 0, 2, 4)
    ys, xs = np.mgrid[0:ny, 0:nx]
    pos = np.stack([xs.ravel() * b, ys.ravel() * b], axis=1)
    return blocks.reshape(ny * nx, c, b, b), pos


def _dense_blocks(img: np.ndarray, b: int, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """All b x b windows of a (C, H, W) image at ``stride``: (M, C, b, b) and their (x, y)."""
    win = np.lib.stride_tricks.sliding_window_view(img, (b, b), axis=(1, 2))[:, ::stride, ::stride]
    c, ny, nx = win.shape[:3]
    blocks = np.ascontiguousarray(win.transpose(1, 2, 0, 3, 4)).reshape(ny * nx, c, b, b)
    ys, xs = np.mgrid[0:ny, 0:nx]
    return blocks, np.stack([xs.ravel() * stride, ys.ravel() * stride], axis=1)


_blas = threading.Lock()
_blas_users = 0
_blas_limiter: Any = None
_blas_controller: Any = None      # found once per process (a scan of the loaded libraries)


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """BLAS on one thread while any search runs: OpenBLAS rounds a float32 product
    differently with another thread count, so without this the codes (errors, and a near tie
    between blocks) would depend on the machine's cores and on OMP/OPENBLAS_NUM_THREADS, and a
    worker process or cluster node would not encode byte for byte what one process does."""
    global _blas_users, _blas_limiter, _blas_controller
    with _blas:
        if _blas_controller is None:
            from threadpoolctl import ThreadpoolController

            _blas_controller = ThreadpoolController()
        if _blas_users == 0:
            _take_blas_control()
            _blas_limiter = _blas_controller.limit(limits=1, user_api="blas")
        _blas_users += 1
    try:
        yield
    finally:
        with _blas:
            _blas_users -= 1
            if _blas_users == 0:
                _take_blas_control()
                _blas_limiter.restore_original_limits()
                _blas_limiter = None


def _take_blas_control() -> None:
    """Let this thread set OpenBLAS's (process-wide) thread count: threadpoolctl lets only the
    first thread that set it do so while that thread lives, and silently ignores the others,
    so a search on a worker thread after one on the main thread would run on every core and
    round differently. ``_blas`` is held: no other search sets or restores the limit now."""
    import threadpoolctl

    clear = getattr(getattr(threadpoolctl, "OpenBLASController", None), "clear_controlling_thread", None)
    if clear is not None:     # older threadpoolctl releases: any thread may set the limit
        clear(force=True)


def search_level(src: np.ndarray, dst: np.ndarray, b: int, transforms: Sequence[int],
                 dense_stride: int = 0, shift_gain: float = 1.0,
                 tie_weight: float = 0.5) -> np.ndarray:
    """Fractal codes of one level: for every grid block of ``src`` the best block of ``dst``.

    ``src``/``dst`` are (C, H, W) float32. Returns an (N, 6 + C) float32 array with columns
    sx, sy, dx, dy, k, error, c_0..c_{C-1} (positions in pixels, error = sum of squared residuals).
    ``shift_gain`` is the colour-shift contraction gamma: c = gamma * (mean(d) - mean(k(s))).
    """
    src, dst = np.asarray(src, np.float32), np.asarray(dst, np.float32)
    s_blocks, s_pos = _grid_blocks(src, b)
    if dense_stride > 0:
        d_blocks, d_pos = _dense_blocks(dst, b, dense_stride)
    else:
        d_blocks, d_pos = _grid_blocks(dst, b)
    n, c = s_blocks.shape[:2]
    m = d_blocks.shape[0]
    s_mean = s_blocks.mean(axis=(2, 3), dtype=np.float32)               # (N, C)
    d_mean = d_blocks.mean(axis=(2, 3), dtype=np.float32)               # (M, C)
    s_c = (s_blocks - s_mean[:, :, None, None]).reshape(n, -1)
    d_c = d_blocks - d_mean[:, :, None, None]
    dim = s_c.shape[1]
    # k(s) . d == s . k^-1(d): transform the candidates, so that one contiguous argmin over
    # (N, K*M) finds transform and block at once; columns are transform-major, so exact ties
    # go to the lower transform index (identity first).
    # Every term of the cost is a dot product of a source row and a candidate row, so one matrix
    # product computes all of it (row constants, which do not move the argmin, are left out):
    #   -2 s'.d' + |d'|^2                      photometric error of mean-removed blocks
    #   + lam |p_s - p_d|^2                    tie-break: the nearest of equal blocks wins
    #   + q |mu_s - mu_d|^2                    colour left over by a contracted shift
    # lam makes the tie-break at most tie_weight squared grey levels per value at the image
    # diagonal; q = b^2 (1 - gamma)^2.
    sp, dp = s_pos.astype(np.float32), d_pos.astype(np.float32)
    lam = np.float32(tie_weight * dim / (src.shape[2] ** 2 + src.shape[1] ** 2))
    q = np.float32((b * b) * (1.0 - shift_gain) ** 2)
    d_norm = np.einsum("ij,ij->i", d_c.reshape(m, -1), d_c.reshape(m, -1))
    const = d_norm + lam * np.einsum("ij,ij->i", dp, dp) + q * np.einsum("ij,ij->i", d_mean, d_mean)
    s_aug = np.concatenate([s_c, np.ones((n, 1), np.float32), sp, s_mean], axis=1)
    d_tail = np.concatenate([const[:, None], -2 * lam * dp, -2 * q * d_mean], axis=1)
    d_aug = np.concatenate([np.concatenate([-2 * dihedral(d_c, INVERSE[k]).reshape(m, -1), d_tail], axis=1)
                            for k in transforms])
    with one_blas_thread():                    # the same bits on any machine (see there)
        cost = s_aug @ d_aug.T                                            # (N, K*M)
    best = cost.argmin(axis=1)
    rows = np.arange(n)
    kk, j = np.divmod(best, m)
    k = np.asarray(transforms)[kk]
    tie = lam * np.einsum("ij,ij->i", sp - dp[j], sp - dp[j])
    row_const = np.einsum("ij,ij->i", s_c, s_c) + lam * np.einsum("ij,ij->i", sp, sp) + \
        q * np.einsum("ij,ij->i", s_mean, s_mean)
    err = cost[rows, best] + row_const - tie
    shift = shift_gain * (d_mean[j] - s_mean)                            # (N, C)
    out = np.empty((n, 6 + c), dtype=np.float32)
    out[:, 0:2] = s_pos
    out[:, 2:4] = d_pos[j]
    out[:, 4] = k
    out[:, 5] = np.maximum(err, 0.0)
    out[:, 6:] = shift
    return out
