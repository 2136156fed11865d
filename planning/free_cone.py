"""Insertion directions beyond the axes: candidates from the contacts' local free cone.

At the assembled pose, the faces of a base part that touch the moving side (within a gap
`gap` [m]) each forbid, locally, any removal direction r of the moving side with r . n < 0,
n being the base face's outward normal (pointing out of the base, into the moving part).
The removal directions not blocked locally form the polyhedral cone

    C = {r : r . n_i >= 0 for every contact normal n_i}.

A part that slides out along a 30 deg dovetail, a block in a slanted bore, a wedge in a V
pocket: their only way out is a ray of such a cone, not a coordinate axis. This module finds
the contact normals from the meshes and proposes, as extra candidates (insertion direction
d = -r), the cone's extreme rays (r = +-n_i x n_j lying in C; where C holds a whole line,
also n_i x l for each such line l), the contact normals that lie in C (straight off a face)
and a central direction (the normalised sum of the extreme rays that are not part of a line
in C), in that order (central first), deduplicated within `SAME_ANGLE`, at most
`MAX_CANDIDATES` per join. A candidate is only proposed: `planning.sweep`'s exact test is
the judge of every one.

Contacts, per (moving part, base part): triangle pairs whose boxes (widened by `gap`) meet,
whose normals are opposed within `OPPOSED_DEG`, each within `gap` of the other's plane, and
whose projections on the base triangle's plane overlap (a 2-D separating-axis test over the
six edge normals). A contact with a gap wider than `gap` is not seen (a block in a slanted
bore with more clearance than the gap gets no cone); nothing here tries curved or
multi-stage motions.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

Vec = tuple[float, float, float]
OPPOSED_DEG = 20.0
"""Two faces are in contact only if their normals are opposed within this angle [deg]."""
SAME_ANGLE = 1e-3
"""Candidates closer than this angle [rad] (0.057 deg) to an earlier one are the same."""
IN_CONE = 1e-7
"""A direction r is in the cone when r . n >= -IN_CONE for every contact normal n."""
MAX_NORMALS = 96
"""Distinct contact normals kept per join (greedy, spread out, when there are more)."""
CHUNK = 100_000
"""Triangle pairs tested at once (bounds the memory of the contact search)."""
FIRST_PAIRS = 32
"""Triangle pairs per base plane tested first for overlap (one overlapping pair is enough)."""
GROUP_ROWS = 256
"""Planes of the moving part paired with the base's at once (then the cone is checked)."""
CLUSTER = 30.0
"""Base faces whose normals round alike on a grid of 1/CLUSTER (about 2 deg) count as one
contact normal (the first found; flat faces keep their exact normal): a tessellated
cylinder gives one per 2 deg, not one per facet."""
MAX_CANDIDATES = 8
"""At most this many cone candidates per join, on top of the axis candidates."""


def _unit_rows(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=1)
    return v / np.where(n > 0, n, 1.0)[:, None]


class _Planes:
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


def _expand(a: _Planes, b: _Planes, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every triangle pair (i of a, j of b) of the group pairs (x[k], y[k]), and each one's k."""
    sa, sb = a.size[x], b.size[y]
    t = sa * sb
    k = np.repeat(np.arange(len(x)), t)
    e = np.arange(int(t.sum())) - np.repeat(np.cumsum(t) - t, t)
    return a.flat[a.start[x[k]] + e // sb[k]], b.flat[b.start[y[k]] + e % sb[k]], k


def _pairs_touching(a: _Planes, b: _Planes, i: np.ndarray, j: np.ndarray, k: np.ndarray, gap: float) -> np.ndarray:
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


def _group_pairs(a: _Planes, b: _Planes, rows: np.ndarray, cols: np.ndarray, gap: float) -> tuple[np.ndarray, np.ndarray]:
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
    u = _unit_rows(np.cross(n, helper))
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
                    planes: tuple[_Planes, _Planes] | None = None) -> np.ndarray:
    """Distinct outward normals (k x 3, unit) of the faces of `base` in contact with `moving`
    within `gap` [m] (both meshes placed, closed and wound outward; see the module docstring)."""
    return contacts(moving, base, gap, planes)[1]


def contacts(a_mesh: trimesh.Trimesh, b_mesh: trimesh.Trimesh, gap: float,
             planes: tuple[_Planes, _Planes] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The outward normals (k x 3, unit, distinct) of the faces of each mesh in contact with
    the other within `gap` [m]: (a's, b's). Triangles are grouped by plane first; a plane is
    in contact as soon as one of its triangles is, and a cluster of normals (`CLUSTER`) as
    soon as one of its planes is. The search stops once each side's normals found make its
    cone {0}: more contacts cannot open it, so those are enough for every join."""
    none = (np.zeros((0, 3)), np.zeros((0, 3)))
    lo = np.maximum(a_mesh.bounds[0], b_mesh.bounds[0]) - gap
    hi = np.minimum(a_mesh.bounds[1], b_mesh.bounds[1]) + gap
    if np.any(lo > hi):
        return none
    a, b = planes if planes is not None else (_Planes(a_mesh, gap), _Planes(b_mesh, gap))

    def near(p: _Planes) -> np.ndarray:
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
        open_a = open_a and not (fa and not cone_removals(a.n[list(fa.values())]))
        open_b = open_b and not (fb and not cone_removals(b.n[list(fb.values())]))
        if not open_a and not open_b:
            break

    def out(p: _Planes, found: dict[int, int]) -> np.ndarray:
        if not found:
            return np.zeros((0, 3))
        return _unit_rows(np.unique(np.round(p.n[sorted(found.values())], 6) + 0.0, axis=0))

    return out(a, fa), out(b, fb)


def distinct(normals: np.ndarray, limit: int = 10**9) -> np.ndarray:
    """Unit `normals` without repeats (within `SAME_ANGLE`), in a stable order; above `limit`,
    a greedy spread first: each next one the farthest in angle from those kept."""
    if not len(normals):
        return np.zeros((0, 3))
    arr = np.unique(np.round(_unit_rows(np.asarray(normals, dtype=float)), 6) + 0.0, axis=0)
    arr = _unit_rows(arr)
    if len(arr) > limit:
        chosen = [0]
        best = arr @ arr[0]
        while len(chosen) < limit:
            k = int(np.argmin(best))
            chosen.append(k)
            best = np.maximum(best, arr @ arr[k])
        arr = arr[sorted(chosen)]
    kept = np.zeros_like(arr)
    count = 0
    same = math.cos(SAME_ANGLE)
    for n in arr:
        if not count or float(np.max(kept[:count] @ n)) < same:
            kept[count] = n
            count += 1
    return kept[:count]


def cone_removals(normals: np.ndarray) -> list[Vec]:
    """Removal directions (unit) proposed by the cone {r : r . n >= 0} of `normals` (k x 3):
    central direction, extreme rays, normals in the cone; empty when the cone is {0} or there
    is no contact. Deduplicated within `SAME_ANGLE`, at most `MAX_CANDIDATES`."""
    n = distinct(normals, MAX_NORMALS)
    if not len(n):
        return []

    def inside(r: np.ndarray) -> np.ndarray:
        return np.all(r @ n.T >= -IN_CONE, axis=1) if len(r) else np.zeros(0, dtype=bool)

    a, b = np.triu_indices(len(n), 1)
    cross = np.cross(n[a], n[b])
    cross = _unit_rows(cross[np.linalg.norm(cross, axis=1) > 1e-9])
    rays = np.vstack([cross, -cross]) if len(cross) else np.zeros((0, 3))
    rays = distinct(rays[inside(rays)])
    line = np.asarray([r for r in rays if inside(-r[None])[0]]).reshape(-1, 3)
    if len(line):  # C holds a line (a slide): its edges across the line are n_i x l
        more = _unit_rows(np.cross(np.repeat(n, len(line), axis=0), np.tile(line, (len(n), 1))))
        more = np.vstack([more, -more])
        more = more[np.linalg.norm(more, axis=1) > 0.5]
        rays = distinct(np.vstack([rays, more[inside(more)]]))
    pointed = np.asarray([r for r in rays if not inside(-r[None])[0]]).reshape(-1, 3)
    faces = n[inside(n)]
    out: list[np.ndarray] = []
    gens = np.vstack([pointed, faces]) if len(pointed) else faces
    if len(gens):
        c = _unit_rows(gens).sum(axis=0)
        if np.linalg.norm(c) > 1e-6 and inside((c / np.linalg.norm(c))[None])[0]:
            out.append(c / np.linalg.norm(c))
    out += list(rays) + list(faces)
    unique: list[Vec] = []
    for r in out:
        v = (float(r[0]) + 0.0, float(r[1]) + 0.0, float(r[2]) + 0.0)
        if not any(_cos(v, u) > math.cos(SAME_ANGLE) for u in unique):
            unique.append(v)
    return unique[:MAX_CANDIDATES]


def _cos(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class FreeCone:
    """Cone candidates of the joins of one design: contact normals per (moving part, base
    part), found on first use from the placed, prepared meshes [m]; the candidates per set of
    normals are cached, so joins with the same contacts cost one look-up."""

    def __init__(self, meshes: dict[str, trimesh.Trimesh], gap: float) -> None:
        self.meshes = meshes
        self.gap = gap
        self._pair: dict[tuple[str, str], tuple[int, ...]] = {}
        self._table: list[np.ndarray] = []
        self._index: dict[tuple[float, float, float], int] = {}
        self._cands: dict[frozenset[int], list[Vec]] = {}
        self._near: dict[str, tuple[str, ...]] = {}
        self._planes: dict[str, _Planes] = {}

    def planes(self, part: str) -> _Planes:
        """`part`'s triangles grouped by plane (once per part)."""
        if part not in self._planes:
            self._planes[part] = _Planes(self.meshes[part], self.gap)
        return self._planes[part]

    def partners(self, part: str) -> tuple[str, ...]:
        """The other parts whose bounding boxes come within `gap` of `part`'s."""
        if part not in self._near:
            lo, hi = self.meshes[part].bounds
            self._near[part] = tuple(k for k, m in self.meshes.items() if k != part
                                     and np.all(m.bounds[0] <= hi + self.gap) and np.all(m.bounds[1] >= lo - self.gap))
        return self._near[part]

    def _ids(self, normals: np.ndarray) -> tuple[int, ...]:
        out = []
        for nv in normals:
            key = (round(float(nv[0]), 9) + 0.0, round(float(nv[1]), 9) + 0.0, round(float(nv[2]), 9) + 0.0)
            if key not in self._index:
                self._index[key] = len(self._table)
                self._table.append(np.asarray(nv, dtype=float))
            out.append(self._index[key])
        return tuple(out)

    def pair(self, moving: str, base: str) -> tuple[int, ...]:
        """Ids (into the normal table) of the outward normals of `base`'s faces touching `moving`
        (both sides of a pair are found at once)."""
        key = (moving, base)
        if key not in self._pair:
            a, b = self.meshes[moving], self.meshes[base]
            near = np.all(a.bounds[0] <= b.bounds[1] + self.gap) and np.all(b.bounds[0] <= a.bounds[1] + self.gap)
            na, nb = contacts(a, b, self.gap, (self.planes(moving), self.planes(base))) if near \
                else (np.zeros((0, 3)), np.zeros((0, 3)))
            self._pair[key], self._pair[(base, moving)] = self._ids(nb), self._ids(na)
        return self._pair[key]

    def normals(self, base: frozenset[str], moving: frozenset[str]) -> np.ndarray:
        """Every contact normal (k x 3) between the two sides, out of the base."""
        ids = sorted({i for m in moving for b in self.partners(m) if b in base for i in self.pair(m, b)})
        return np.asarray([self._table[i] for i in ids]).reshape(-1, 3)

    def insertions(self, base: frozenset[str], moving: frozenset[str]) -> list[Vec]:
        """Cone candidates of the join as insertion directions (unit, the meshes' frame)."""
        ids = frozenset(i for m in moving for b in self.partners(m) if b in base for i in self.pair(m, b))
        if ids not in self._cands:
            removals = cone_removals(np.asarray([self._table[i] for i in sorted(ids)]).reshape(-1, 3))
            self._cands[ids] = [(-r[0] + 0.0, -r[1] + 0.0, -r[2] + 0.0) for r in removals]
        return self._cands[ids]
