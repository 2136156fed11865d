"""Parts as MuJoCo sees them at an insertion: shells of convex prisms.

MuJoCo collides convex shapes only, and a part's convex hull fills its holes. `prisms` makes
a part a shell instead: each triangle of its mesh (or each convex flat face, `trimesh`'s
`facets`) extruded `depth` [m] against its outward normal is one convex piece whose outer
face is the part's surface, so clearances are kept exactly. `is_convex` tells a part that is
its own hull (then the hull is exact); `box_solid` gives a box's corners.
"""

from __future__ import annotations

import numpy as np
import trimesh


def near(lo: np.ndarray, hi: np.ndarray, box: tuple[np.ndarray, np.ndarray], grow: float) -> np.ndarray:
    """Which boxes (lo, hi: N x 3) come within `grow` [m] of `box`."""
    return np.all(lo <= box[1] + grow, axis=1) & np.all(hi >= box[0] - grow, axis=1)


def prisms(mesh: trimesh.Trimesh, m: np.ndarray, keep: np.ndarray, depth: float) -> list[np.ndarray]:
    """The triangles `keep` (mask) of `mesh` placed at `m` (4x4), each extruded `depth` [m]
    against its outward normal: one vertex array (cell frame [m]) per prism. A flat face of
    the mesh (`facets`) that is a convex polygon with all its triangles kept is one prism."""
    v = np.asarray(mesh.vertices) @ m[:3, :3].T + m[:3, 3]
    n = np.asarray(mesh.face_normals) @ m[:3, :3].T
    f = np.asarray(mesh.faces)
    area = np.asarray(mesh.area_faces)
    todo = keep & (area > 1e-10)
    out = []
    normals = np.asarray(mesh.facets_normal)
    if len(normals):
        side = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        us = np.cross(normals, side)
        us /= np.linalg.norm(us, axis=1)[:, None]
        ws = np.cross(normals, us)
    local = np.asarray(mesh.vertices)
    for k, facet in enumerate(mesh.facets):
        if not todo[facet].all():
            continue
        pts = np.unique(f[facet].ravel())
        flat = local[pts]
        if _polygon_area(np.column_stack([flat @ us[k], flat @ ws[k]])) <= area[facet].sum() * (1 + 1e-6):
            top = v[pts]
            out.append(np.vstack([top, top - depth * (normals[k] @ m[:3, :3].T)]))
            todo[facet] = False
    for i in np.nonzero(todo)[0]:
        tri = v[f[i]]
        out.append(np.vstack([tri, tri - depth * n[i]]))
    return out


def _polygon_area(p: np.ndarray) -> float:
    """Area [m^2] of the convex hull of 2-D points `p` (monotone chain)."""
    pts = sorted(map(tuple, p.tolist()))

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        h: list[tuple[float, float]] = []
        for q in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (q[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (q[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(q)
        return h

    hull = half(pts)[:-1] + half(pts[::-1])[:-1]
    return abs(sum(a[0] * b[1] - a[1] * b[0] for a, b in zip(hull, hull[1:] + hull[:1], strict=True))) / 2


def is_convex(mesh: trimesh.Trimesh) -> bool:
    """Whether `mesh` is its own convex hull (volume within 0.05 %)."""
    return bool(mesh.is_watertight) and abs(mesh.volume) >= 0.9995 * mesh.convex_hull.volume


def box_solid(pose: np.ndarray, extents: tuple[float, float, float]) -> np.ndarray:
    """The 8 corners (8 x 3, cell frame [m]) of a box of `extents` centred at `pose` (4x4)."""
    c = trimesh.bounds.corners(np.array([[-e / 2 for e in extents], [e / 2 for e in extents]]))
    return c @ pose[:3, :3].T + pose[:3, 3]
