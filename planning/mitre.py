"""Inward offsets at sharp vertices: the mitre point of the adjacent face planes moved in.

`planning.mesh_prep.shrink` moves most vertices along their (angle-weighted) vertex normal.
At a vertex where that normal makes a wide angle with an adjacent face (75.5 deg or more: a
dovetail groove's flank meeting a floor and a side face not square to it, a thread's root,
a sharp wedge), moving along the normal moves that face's plane in by much less than the
offset, or out. There, the vertex is moved instead to the point nearest to it that lies at
least `offset` inside every adjacent face's plane:

    d = argmin |d|  subject to  n_f . d <= -offset  for every adjacent face f   (1)

(n_f the unit outward face normals). With one, two or three independent planes that is the
mitre point where each plane has moved in by exactly `offset` (at a cube's corner
offset x (1, 1, 1)); with more it is the least move that satisfies all of them. (1) is a
least-distance programme, solved exactly by the Lawson-Hanson reduction to non-negative
least squares (`scipy.optimize.nnls`): for G = -N, h = offset x 1, minimise
|E u - e4| over u >= 0 with E = [G^T; h^T]; the residual r = E u - e4 is zero exactly when
(1) has no solution, else d = -r[:3] / r[3].

(1) has no solution only when no direction moves every adjacent plane inward at all (the
normals are not within an open hemisphere: a strongly twisted saddle); such a vertex is not
moved (`step` 0), which moves no plane outward.
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

SHARP_COS = 0.25
"""A vertex whose normal's cosine with some adjacent face's normal is below this gets the
mitre offset (1) instead of the normal offset (which, capped at 4 x the offset, would move
that face's plane in by less than the offset, or out)."""


def mitre(normals: np.ndarray, offset: float) -> np.ndarray:
    """The least move d [m] (3,) that takes every plane with unit outward normal in `normals`
    (k x 3) in by at least `offset` [m] (see (1) in the module doc); zeros when none exists."""
    n = np.asarray(normals, dtype=float)
    e = np.vstack([-n.T, np.ones((1, len(n)))])  # unit offset: scaled at the end
    target = np.array([0.0, 0.0, 0.0, 1.0])
    u = scipy.optimize.nnls(e, target)[0]
    r = e @ u - target
    if not r[3] < -1e-9:  # r = 0 (infeasible): r[3] = u . 1 - 1 is -1 at u = 0, rises to 0
        return np.zeros(3)
    d = -r[:3] / r[3]
    if np.any(n @ d > -1 + 1e-7):  # nnls stopped short of the optimum (it does not here): not trusted
        return np.zeros(3)
    return d * offset


def sharp_moves(vn: np.ndarray, fn: np.ndarray, faces: np.ndarray, offset: float,
                cos: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The vertices of a mesh that get the mitre offset, and their moves.

    vn: vertex normals (n x 3), fn: unit face normals (m x 3; zero rows for degenerate faces,
    which constrain nothing), faces (m x 3); `cos`: each vertex's least cosine between its
    normal and its faces' normals, if known (the caller's, when every face has a normal).
    A vertex is sharp when its normal is not a unit vector or some adjacent face with a
    normal has cosine below `SHARP_COS` with it.
    Returns (indices of the sharp vertices, unit move directions (k x 3, zero where none),
    lengths of their mitre moves [m] (k,), 0 where (1) has no solution)."""
    faces = np.asarray(faces)
    valid = np.einsum("ij,ij->i", fn, fn) > 0.25
    every = bool(valid.all())
    if cos is None or not every:
        cos = np.full(len(vn), np.inf)
        for k in range(3):
            np.minimum.at(cos, faces[valid, k], np.einsum("ij,ij->i", vn[faces[valid, k]], fn[valid]))
    corners = faces[valid] if not every else faces
    used = np.zeros(len(vn), dtype=bool)
    used[corners.ravel()] = True
    unit = np.abs(np.einsum("ij,ij->i", vn, vn) - 1.0) < 1e-6
    is_sharp = used & ((cos < SHARP_COS) | ~unit)
    sharp = np.flatnonzero(is_sharp)
    if not len(sharp):
        return sharp, np.zeros((0, 3)), np.zeros(0)
    face_of = np.flatnonzero(valid) if not every else np.arange(len(faces))
    hit = np.flatnonzero(is_sharp[corners].ravel())  # corners (row-major) at sharp vertices
    corner_vertex, corner_face = corners.ravel()[hit], face_of[hit // 3]
    order = np.argsort(corner_vertex, kind="stable")
    corner_vertex, corner_face = corner_vertex[order], corner_face[order]
    bounds = np.searchsorted(corner_vertex, np.concatenate([sharp, [np.iinfo(np.int64).max]]))
    dirs, lengths = np.zeros((len(sharp), 3)), np.zeros(len(sharp))
    for i in range(len(sharp)):
        d = mitre(fn[corner_face[bounds[i]:bounds[i + 1]]], offset)
        length = float(np.linalg.norm(d))
        if length > 0:
            dirs[i], lengths[i] = d / length, length
    return sharp, dirs, lengths
