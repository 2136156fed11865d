"""Insertion directions beyond the axes: candidates from the contacts' local free cone.

At the assembled pose, the faces of a base part that touch the moving side (within a gap
`gap` [m]) each forbid, locally, any removal direction r of the moving side with r . n < 0,
n being the base face's outward normal (pointing out of the base, into the moving part).
The removal directions not blocked locally form the polyhedral cone

    C = {r : r . n_i >= 0 for every contact normal n_i}.

A part that slides out along a 30 deg dovetail, a block in a slanted bore, a wedge in a V
pocket: their only way out is a ray of such a cone, not a coordinate axis. The contact
normals come from the meshes (`planning.contact_faces`: faces within the gap, normals
opposed); proposed as extra candidates (insertion direction d = -r), in this order: a
central direction (the normalised sum of the cone's extreme rays that are not part of a line
in C and of the contact normals in C), the extreme rays (r = +-n_i x n_j lying in C; where C
holds a whole line l, also +-n_i x l), the contact normals lying in C (straight off a face);
deduplicated within `SAME_ANGLE`, at most `MAX_CANDIDATES` per join, from at most
`MAX_NORMALS` normals. A candidate is only proposed: `planning.sweep`'s exact test judges
every one. Not tried: other directions inside a wide cone, contacts with more clearance than
the gap, curved or multi-stage motions.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

from planning.contact_faces import Planes, contacts, unit_rows

Vec = tuple[float, float, float]
SAME_ANGLE = 1e-3
"""Candidates closer than this angle [rad] (0.057 deg) to an earlier one are the same."""
IN_CONE = 1e-5
"""A direction r is in the cone when r . n >= -IN_CONE for every contact normal n (normals are
kept to 1e-6: a ray into a face by 1e-5 rad goes 1 um deep over 100 mm; the sweep judges)."""
MAX_NORMALS = 96
"""Distinct contact normals kept per join (greedy, spread out, when there are more)."""
MAX_CANDIDATES = 8
"""At most this many cone candidates per join, on top of the axis candidates."""


def distinct(normals: np.ndarray, limit: int = 10**9) -> np.ndarray:
    """Unit `normals` without repeats (within `SAME_ANGLE`), in a stable order; above `limit`,
    a greedy spread first: each next one the farthest in angle from those kept."""
    if not len(normals):
        return np.zeros((0, 3))
    arr = np.unique(np.round(unit_rows(np.asarray(normals, dtype=float)), 6) + 0.0, axis=0)
    arr = unit_rows(arr)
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
    cross = unit_rows(cross[np.linalg.norm(cross, axis=1) > 1e-9])
    rays = np.vstack([cross, -cross]) if len(cross) else np.zeros((0, 3))
    rays = distinct(rays[inside(rays)])
    line = np.asarray([r for r in rays if inside(-r[None])[0]]).reshape(-1, 3)
    if len(line):  # C holds a line (a slide): its edges across the line are n_i x l
        more = unit_rows(np.cross(np.repeat(n, len(line), axis=0), np.tile(line, (len(n), 1))))
        more = np.vstack([more, -more])
        more = more[np.linalg.norm(more, axis=1) > 0.5]
        rays = distinct(np.vstack([rays, more[inside(more)]]))
    pointed = np.asarray([r for r in rays if not inside(-r[None])[0]]).reshape(-1, 3)
    faces = n[inside(n)]
    out: list[np.ndarray] = []
    gens = np.vstack([pointed, faces]) if len(pointed) else faces
    if len(gens):
        c = unit_rows(gens).sum(axis=0)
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


def _closed(normals: np.ndarray) -> bool:
    """Whether `normals` already make the cone {0} (no candidate: more contacts cannot open it)."""
    return not cone_removals(normals)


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
        self._planes: dict[str, Planes] = {}

    def planes(self, part: str) -> Planes:
        """`part`'s triangles grouped by plane (once per part)."""
        if part not in self._planes:
            self._planes[part] = Planes(self.meshes[part], self.gap)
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
            na, nb = contacts(a, b, self.gap, (self.planes(moving), self.planes(base)), _closed) if near \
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
