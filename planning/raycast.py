"""Ray against triangles, for the few places planning shoots rays at a mesh.

One vectorised Moller-Trumbore test over every triangle (numpy): containment by ray parity
(`planning.feasibility_paper.inside`), segment crossings (`planning.sweep`), hole and finger
rays (`planning.physical`, `planning.grasps`). `triangle_boxes` and `near` let a caller with
many rays against one mesh test only the triangles whose boxes the ray's segment meets.
"""

from __future__ import annotations

import numpy as np


def ray_triangles(tri: np.ndarray, origin: np.ndarray, direction: np.ndarray, min_t: float = 0.0,
                  eps: float = 1e-18) -> tuple[np.ndarray, np.ndarray]:
    """The ray parameters `t` (in units of |direction|) and triangle indices at which
    `origin + t * direction` crosses the triangles `tri` (n x 3 x 3), for t > `min_t`.

    Triangles whose plane holds the ray (|det| <= `eps`) are not crossed.
    """
    d = np.asarray(direction, dtype=float)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > eps
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = np.asarray(origin, dtype=float) - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    idx = np.nonzero(ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > min_t))[0]
    return t[idx], idx


def triangle_boxes(tri: np.ndarray, pad: float) -> tuple[np.ndarray, np.ndarray]:
    """Each triangle's bounding box (n x 3 lows, n x 3 highs), widened by `pad` on every side."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]  # three element-wise passes: faster than a reduce over axis 1
    return np.minimum(np.minimum(a, b), c) - pad, np.maximum(np.maximum(a, b), c) + pad


def near(lo: np.ndarray, hi: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Indices of the boxes [lo, hi] (n x 3) that meet the box spanned by points `a` and `b`:
    the only triangles a segment from `a` to `b` can cross, if the boxes are the triangles'
    own widened a little past rounding (`triangle_boxes`)."""
    return np.nonzero(np.all(lo <= np.maximum(a, b), axis=1) & np.all(hi >= np.minimum(a, b), axis=1))[0]


def segment_pairs(tri: np.ndarray, origin: np.ndarray, direction: np.ndarray, eps: float) -> np.ndarray:
    """Ray parameters (units of |direction|) at which ray i (`origin[i]`, `direction[i]`)
    crosses triangle i (`tri[i]`), the same test as `ray_triangles` row by row; inf where it
    does not cross (or the triangle's plane holds the ray: |det| <= `eps`)."""
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > eps
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = np.einsum("ij,ij->i", q, direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    return np.where(ok & (u >= 0) & (v >= 0) & (u + v <= 1), t, np.inf)


def boxes_meeting_any(alo: np.ndarray, ahi: np.ndarray, blo: np.ndarray, bhi: np.ndarray, drop: int,
                      work: float = 8.0) -> np.ndarray | None:
    """Which boxes [alo[i], ahi[i]] (n x 3) meet at least one box [blo[j], bhi[j]] (m x 3),
    or None if that would take more than about `work` x (n + m) grid entries or box pairs
    (then nothing is known: the caller keeps every box). The boxes are binned in a uniform
    grid over the two axes other than `drop` (an axis along which the a-boxes may be long),
    and only boxes sharing a cell are compared, on all three axes."""
    if not len(alo) or not len(blo):
        return np.zeros(len(alo), dtype=bool)
    near_a = np.all(blo <= ahi.max(axis=0), axis=1) & np.all(bhi >= alo.min(axis=0), axis=1)
    blo, bhi = blo[near_a], bhi[near_a]  # only the b-boxes that meet the a-boxes' hull
    if not len(blo):
        return np.zeros(len(alo), dtype=bool)
    max_cells = int(work * (len(alo) + len(blo))) + 1000
    axes = [i for i in range(3) if i != drop]
    lo = np.maximum(alo[:, axes].min(axis=0), blo[:, axes].min(axis=0))
    # cell size: the median box size, doubled while the boxes would fill too many cells
    size = np.concatenate([ahi[:, axes] - alo[:, axes], bhi[:, axes] - blo[:, axes]]).max(axis=1)
    h = max(float(np.median(size)), 1e-12)
    spans = np.concatenate([alo[:, axes], blo[:, axes]]), np.concatenate([ahi[:, axes], bhi[:, axes]])
    for _ in range(8):
        n = np.floor((spans[1] - lo) / h) - np.maximum(np.floor((spans[0] - lo) / h), -1) + 1
        if float(np.sum(n[:, 0] * n[:, 1])) <= max_cells:
            break
        h *= 2.0

    def cells(low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        i0 = np.floor((low[:, axes] - lo) / h).astype(np.int64)
        i1 = np.floor((high[:, axes] - lo) / h).astype(np.int64)
        i0, i1 = np.maximum(i0, -1), np.maximum(i1, -1)
        n = (i1 - i0 + 1)
        count = n[:, 0] * n[:, 1]
        if int(count.sum()) > max_cells:
            return None
        owner = np.repeat(np.arange(len(low)), count)
        k = np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)
        cx = i0[owner, 0] + k // n[owner, 1]
        cy = i0[owner, 1] + k % n[owner, 1]
        return (cx + 1) * (1 << 31) + (cy + 1), owner

    ca, cb = cells(alo, ahi), cells(blo, bhi)
    if ca is None or cb is None:
        return None
    (ka, oa), (kb, ob) = ca, cb
    order = np.argsort(kb, kind="stable")
    kb, ob = kb[order], ob[order]
    start, stop = np.searchsorted(kb, ka, "left"), np.searchsorted(kb, ka, "right")
    count = stop - start
    if int(count.sum()) > max_cells:
        return None
    i = np.repeat(oa, count)
    j = ob[np.repeat(start, count) + (np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count))]
    meets = np.all(alo[i] <= bhi[j], axis=1) & np.all(ahi[i] >= blo[j], axis=1)
    out = np.zeros(len(alo), dtype=bool)
    out[i[meets]] = True
    return out
