"""Faces of two placed meshes that touch: the contact normals the free cone is built from.

Per pair of meshes (a, b), both sides at once: the outward normals of a's faces touching b
and of b's faces touching a, within a gap `gap` [m]. Two triangles touch when their boxes
(widened by `gap`) meet, their normals are opposed within `OPPOSED_DEG`, each lies within
`gap` of the other's plane, and their projections on the plane overlap (a 2-D
separating-axis test over the six edge normals). A contact with a wider gap is not seen.

Cost: triangles are grouped by plane once per mesh (a flat face is one group, with its exact
normal); group pairs are filtered by normal, box and plane distance before any triangle pair
is built; a plane counts as touching as soon as one of its triangle pairs does, a cluster of
normals within about 2 deg (`CLUSTER`: a tessellated cylinder's facets) as soon as one of
its planes does; and the caller may stop the search once the normals found decide its
question (`closed`: the free cone is {0} and more contacts cannot open it).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import trimesh

OPPOSED_DEG = 20.0
"""Two faces are in contact only if their normals are opposed within this angle [deg]."""
CHUNK = 100_000
"""Triangle pairs tested at once (bounds the memory of the contact search)."""
FIRST_PAIRS = 32
"""Triangle pairs per group pair tested first for overlap (one overlapping pair is enough)."""
GROUP_ROWS = 256
"""Planes of mesh a paired with b's at once (then `closed` is asked)."""
CLUSTER = 30.0
"""Faces whose normals round alike on a grid of 1/CLUSTER (about 2 deg) count as one
contact normal (the first found; flat faces keep their exact normal): a tessellated
cylinder gives one per 2 deg, not one per facet."""


def unit_rows(v: np.ndarray) -> np.ndarray:
    """Each row of `v` (n x 3) divided by its length (zero rows left as they are)."""
    n = np.linalg.norm(v, axis=1)
    return v / np.where(n > 0, n, 1.0)[:, None]


class Planes:
    """A mesh's triangles grouped by plane (normal and offset rounded): per group its unit
    normal, members, bounding box and the range of its vertices' heights over any plane."""

    def __init__(self, mesh: trimesh.Trimesh, gap: float) -> None:
        self.tri = np.asarray(mesh.triangles)
        self.normals = np.asarray(mesh.face_normals)
        off = np.einsum("ij,ij->i", self.normals, self.tri[:, 0])
        key = np.column_stack([np.round(self.normals, 5), np.round(off / max(gap, 1e-12))])
        order = np.lexsort(key.T[::-1])  # triangles of one plane together, planes in a stable order
        starts = np.flatnonzero(np.r_[True, np.any(key[order][1:] != key[order][:-1], axis=1)])
        self.members = np.split(order, starts[1:])
        self.flat, self.start = order, starts
        self.size = np.diff(np.r_[starts, len(order)])
        first = np.asarray([m[0] for m in self.members], dtype=int)
        self.n = self.normals[first]
        self.tlo, self.thi = self.tri.min(axis=1), self.tri.max(axis=1)
        self.lo = np.minimum.reduceat(self.tlo[order], starts)
        self.hi = np.maximum.reduceat(self.thi[order], starts)
        self.cluster = np.unique(np.round(self.n * CLUSTER), axis=0, return_inverse=True)[1].ravel()
        """Groups whose normals are within about 1/CLUSTER rad of each other share a cluster."""


def _expand(a: Planes, b: Planes, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every triangle pair (i of a, j of b) of the group pairs (x[k], y[k]), and each one's k."""
    sa, sb = a.size[x], b.size[y]
    t = sa * sb
    k = np.repeat(np.arange(len(x)), t)
    e = np.arange(int(t.sum())) - np.repeat(np.cumsum(t) - t, t)
    return a.flat[a.start[x[k]] + e // sb[k]], b.flat[b.start[y[k]] + e % sb[k]], k


def _pairs_touching(a: Planes, b: Planes, i: np.ndarray, j: np.ndarray, k: np.ndarray, gap: float) -> np.ndarray:
    """Which group pairs k[...] have a triangle pair (i, j) overlapping in projection: first
    at most `FIRST_PAIRS` triangle pairs per group pair (one is enough), then the rest of
    the group pairs not found that way. The distinct k found."""
    by = np.argsort(k, kind="stable")
    starts = np.flatnonzero(np.r_[True, np.diff(k[by]) != 0]) if len(k) else np.zeros(0, dtype=int)
    rank = np.empty(len(k), dtype=int)
    rank[by] = np.arange(len(k)) - np.repeat(starts, np.diff(np.r_[starts, len(k)]))
    first = rank < FIRST_PAIRS
    hit = first.copy()
    hit[first] = _projections_overlap(a.tri[i[first]], b.tri[j[first]], b.normals[j[first]], 1e-3 * gap)
    rest = ~first & ~np.isin(k, k[hit])
    hit[rest] = _projections_overlap(a.tri[i[rest]], b.tri[j[rest]], b.normals[j[rest]], 1e-3 * gap)
    return np.unique(k[hit])


def _group_pairs(a: Planes, b: Planes, rows: np.ndarray, cols: np.ndarray, gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Plane groups (i among a's `rows`, j among b's `cols`) that may touch: opposed normals
    within `OPPOSED_DEG`, boxes within `gap`, and a's box within `gap` of b's plane."""
    opposed = a.n[rows] @ b.n[cols].T < -math.cos(math.radians(OPPOSED_DEG))
    i, j = np.nonzero(opposed)
    i, j = rows[i], cols[j]
    ok = np.all(a.lo[i] <= b.hi[j] + gap, axis=1) & np.all(b.lo[j] <= a.hi[i] + gap, axis=1)
    i, j = i[ok], j[ok]
    centre, half = 0.5 * (a.lo[i] + a.hi[i]), 0.5 * (a.hi[i] - a.lo[i])
    h = np.einsum("kj,kj->k", centre - b.tri[b.flat[b.start[j]], 0], b.n[j])
    reach = np.einsum("kj,kj->k", half, np.abs(b.n[j]))  # the box's half-extent along the normal
    ok = (h - reach <= gap) & (h + reach >= -gap)
    return i[ok], j[ok]


def _slab_meets(tri: np.ndarray, n: np.ndarray, p: np.ndarray, gap: float) -> np.ndarray:
    """Whether each triangle tri[k] (3 x 3) reaches within `gap` of the plane (n[k], p[k])."""
    s = np.einsum("kij,kj->ki", tri - p[:, None, :], n)
    return (s.min(axis=1) <= gap) & (s.max(axis=1) >= -gap)


def _projections_overlap(ta: np.ndarray, tb: np.ndarray, n: np.ndarray, eps: float) -> np.ndarray:
    """Whether the projections of triangles ta[k] and tb[k] on the plane normal to n[k]
    overlap by more than `eps` [m] along every separating axis (their six edge normals)."""
    helper = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
    u = unit_rows(np.cross(n, helper))
    v = np.cross(n, u)
    pa = np.stack([np.einsum("kij,kj->ki", ta, u), np.einsum("kij,kj->ki", ta, v)], axis=2)  # k x 3 x 2
    pb = np.stack([np.einsum("kij,kj->ki", tb, u), np.einsum("kij,kj->ki", tb, v)], axis=2)
    ok = np.ones(len(n), dtype=bool)
    for poly in (pa, pb):
        for e in range(3):
            edge = poly[:, (e + 1) % 3] - poly[:, e]
            axis = np.stack([-edge[:, 1], edge[:, 0]], axis=1)
            axis /= np.maximum(np.linalg.norm(axis, axis=1), 1e-300)[:, None]
            sa, sb = np.einsum("kij,kj->ki", pa, axis), np.einsum("kij,kj->ki", pb, axis)
            overlap = np.minimum(sa.max(axis=1), sb.max(axis=1)) - np.maximum(sa.min(axis=1), sb.min(axis=1))
            ok &= overlap > eps
    return ok


def contact_normals(moving: trimesh.Trimesh, base: trimesh.Trimesh, gap: float,
                    planes: tuple[Planes, Planes] | None = None) -> np.ndarray:
    """Distinct outward normals (k x 3, unit) of the faces of `base` in contact with `moving`
    within `gap` [m] (both meshes placed, closed and wound outward; see the module docstring)."""
    return contacts(moving, base, gap, planes)[1]


def contacts(a_mesh: trimesh.Trimesh, b_mesh: trimesh.Trimesh, gap: float,
             planes: tuple[Planes, Planes] | None = None,
             closed: Callable[[np.ndarray], bool] = lambda normals: False) -> tuple[np.ndarray, np.ndarray]:
    """The outward normals (k x 3, unit, distinct) of the faces of each mesh in contact with
    the other within `gap` [m]: (a's, b's). Triangles are grouped by plane first; a plane is
    in contact as soon as one of its triangles is, and a cluster of normals (`CLUSTER`) as
    soon as one of its planes is. The search stops once `closed(normals)` holds for each
    side's normals found (the free cone uses: they make the cone {0}, which more contacts
    cannot open)."""
    none = (np.zeros((0, 3)), np.zeros((0, 3)))
    lo = np.maximum(a_mesh.bounds[0], b_mesh.bounds[0]) - gap
    hi = np.minimum(a_mesh.bounds[1], b_mesh.bounds[1]) + gap
    if np.any(lo > hi):
        return none
    a, b = planes if planes is not None else (Planes(a_mesh, gap), Planes(b_mesh, gap))

    def near(p: Planes) -> np.ndarray:
        return np.flatnonzero(np.all(p.lo <= hi, axis=1) & np.all(p.hi >= lo, axis=1))

    rows_all, cols = near(a), near(b)
    if not len(rows_all) or not len(cols):
        return none
    fa: dict[int, int] = {}  # cluster of a's normals -> the first of its groups found in contact
    fb: dict[int, int] = {}
    open_a = open_b = True  # whether each side's cone is still more than {0}
    spread = rows_all[np.argsort((np.arange(len(rows_all)) * 0.6180339887498949) % 1.0, kind="stable")]
    for rows in np.array_split(spread, max(1, math.ceil(len(spread) / GROUP_ROWS))):
        gi, gj = _group_pairs(a, b, rows, cols, gap)
        work = np.cumsum(a.size[gi] * b.size[gj])
        done = 0
        while done < len(gi):
            upto = max(done + 1, int(np.searchsorted(work, (work[done - 1] if done else 0) + CHUNK, side="right")))
            x, y = gi[done:upto], gj[done:upto]
            done = upto
            new_a = open_a & ~np.isin(a.cluster[x], list(fa))
            new_b = open_b & ~np.isin(b.cluster[y], list(fb))
            keep = new_a | new_b
            if not np.any(keep):
                continue
            x, y = x[keep], y[keep]
            i, j, k = _expand(a, b, x, y)
            ok = np.all(a.tlo[i] <= b.thi[j] + gap, axis=1) & np.all(b.tlo[j] <= a.thi[i] + gap, axis=1)
            i, j, k = i[ok], j[ok], k[ok]
            ok = _slab_meets(a.tri[i], b.normals[j], b.tri[j, 0], gap) & _slab_meets(b.tri[j], a.normals[i], a.tri[i, 0], gap)
            for z in _pairs_touching(a, b, i[ok], j[ok], k[ok], gap):
                fa.setdefault(int(a.cluster[x[z]]), int(x[z]))
                fb.setdefault(int(b.cluster[y[z]]), int(y[z]))
        open_a = open_a and not (fa and closed(a.n[list(fa.values())]))
        open_b = open_b and not (fb and closed(b.n[list(fb.values())]))
        if not open_a and not open_b:
            break

    def out(p: Planes, found: dict[int, int]) -> np.ndarray:
        if not found:
            return np.zeros((0, 3))
        return unit_rows(np.unique(np.round(p.n[sorted(found.values())], 6) + 0.0, axis=0))

    return out(a, fa), out(b, fb)
